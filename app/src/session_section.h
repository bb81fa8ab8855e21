#pragma once
// A tool's section of a session ("tools": {"brush": {...}, "boundary": {...}}): the tool writes it as a JSON
// object (Tool::saveSession) and reads it back through SessionIn (Tool::restoreSession), which checks each field
// as it is read and keeps the first problem, naming the file and the field ("s.spinpaint: tools.brush.radius is
// -1, outside [1e-09, 1e+09]"). A section the file does not have reads as an empty one: every field its default.
//
// Reading is in two steps so that a bad session changes nothing: every section is read and checked first (on
// the loading thread; a reader looks at `in` only, never at the tool's state), and what each returns
// (SessionRestore) is run on the UI thread once the whole session has read without a problem.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace spin::app {

struct SessionArrays; // session_json.h
struct SessionData;   // session.h

/// What a section's reader may know besides its section.
struct SessionContext {
  std::string file;                      // for messages
  int nVertices = 0, nFaces = 0;         // the mesh the session was saved with
  const SessionArrays* arrays = nullptr; // the numbers kept out of the tree (session_json.h: boundary.base)
  const SessionData* session = nullptr;  // the document's fields (rho, its image...), read before the sections
};

/// Reads the fields of one JSON object; the first problem is kept (and later reads do nothing).
class SessionIn {
public:
  /// A section at `where` ("tools.brush"); `present`: the file has it.
  SessionIn(const SessionContext& context, const nlohmann::json& object, std::string where, bool present = true);

  bool ok() const { return error_->empty(); }
  const std::string& error() const { return *error_; }
  bool present() const { return present_; }
  const SessionContext& context() const { return context_; }
  const std::string& where() const { return where_; }

  /// The value at `key`, or null (with a problem when `required`, or when this is not an object).
  const nlohmann::json* find(const char* key, bool required = false);
  void number(const char* key, double& out, double lo, double hi, bool required = false);
  void number(const char* key, float& out, double lo, double hi);
  void integer(const char* key, int& out, int lo, int hi, bool required = false);
  void integer(const char* key, long& out, long lo, long hi, bool required = false);
  void boolean(const char* key, bool& out);
  void string(const char* key, std::string& out, bool required = false);
  /// A string that must be one of `names`; `out` gets its index.
  void choice(const char* key, const std::vector<const char*>& names, int& out);
  /// An array of 3 numbers in [lo, hi].
  void vec3(const char* key, float* out, double lo, double hi);
  /// The object at `key` (an empty one when absent; a problem when it is not an object) as a section of its own
  /// whose problems are this one's.
  SessionIn child(const char* key);
  /// Any JSON value (an element of an array) read as an object named `where`, sharing this one's problems.
  SessionIn at(const nlohmann::json& object, std::string where);
  /// Records a problem with the field named `field` in full ("tools.brush.mode").
  void fail(const std::string& field, const std::string& what);
  /// The full name of a field of this object.
  std::string name(const char* key) const;
  /// Names a child object otherwise than "<where>.<key>" (an older layout's "camera" read as the display's).
  void rename(const std::string& key, std::string fullName) { names_[key] = std::move(fullName); }

private:
  SessionIn(const SessionIn& parent, const nlohmann::json& object, std::string where, bool present);

  const SessionContext& context_;
  const nlohmann::json& object_;
  std::string where_;
  bool present_ = true;
  std::shared_ptr<std::string> error_;
  std::map<std::string, std::string> names_;
};

/// What applies a section that read without a problem (run on the UI thread).
using SessionRestore = std::function<void()>;
/// Reads one section; returns what applies it (nullptr: nothing to apply).
using SessionSectionReader = std::function<SessionRestore(SessionIn&)>;

/// The sections a session's reader knows, by id, in the order they are applied (the Tools panel's).
struct SessionSchema {
  std::vector<std::pair<std::string, SessionSectionReader>> sections;
};

} // namespace spin::app
