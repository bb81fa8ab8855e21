#include "session_json.h"

#include <cmath>
#include <limits>
#include <utility>

namespace spin::app {

using nlohmann::json;

namespace {

// One pass of nlohmann's SAX parser that builds the tree itself (nlohmann's own callback parser rescans an
// array at the end of every object in it: quadratic in a session of 10^6 handles), following where each event
// is with a stack of the containers open, each with the key it sits under. The numbers of rho, mask and
// boundary.base go to `arrays`; every other value counts against kSessionFixedValues, and nesting against
// kMaxSessionDepth, each stopping the parse when passed.
class SessionTree {
public:
  enum class Stop { None, TooDeep, TooMany };
  Stop stop = Stop::None;
  std::string syntaxError;

  SessionTree(json& root, SessionArrays& arrays) : root_(root), a_(arrays) {}

  bool null() { return scalar(json(nullptr)); }
  bool boolean(bool b) { return scalar(json(b)); }
  bool number_integer(json::number_integer_t v) { return number(static_cast<double>(v), true, json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return number(static_cast<double>(v), true, json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return number(v, false, json(v)); }
  bool string(json::string_t& s) { return scalar(json(std::move(s))); }
  bool binary(json::binary_t& b) { return scalar(json(std::move(b))); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    stack_.back().lastKey = std::move(k);
    return other();
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    syntaxError = e.what();
    return false;
  }

private:
  struct Frame {
    json* node = nullptr; // null for a base entry (its numbers are in arrays.base)
    bool isArray = false, baseEntry = false;
    std::string key, lastKey; // the key this container sits under; the last key read inside it
  };

  // The per-face array an element goes into now, or null.
  SessionNumbers* perFace() {
    if (stack_.size() != 2 || stack_[0].isArray || !stack_[1].isArray) return nullptr;
    return stack_[1].key == "rho" ? &a_.rho : stack_[1].key == "mask" ? &a_.mask : nullptr;
  }
  // Whether the first n containers open are the boundary's object: "boundary" in the root (version 1) or
  // "tools"."boundary".
  bool boundaryObject(std::size_t n) const {
    if (n == 2) return !stack_[0].isArray && !stack_[1].isArray && stack_[1].key == "boundary";
    if (n == 3)
      return !stack_[0].isArray && !stack_[1].isArray && stack_[1].key == "tools" && !stack_[2].isArray &&
             stack_[2].key == "boundary";
    return false;
  }
  // Whether an element now is an element of boundary.base.
  bool inBase() const {
    const std::size_t n = stack_.size();
    return (n == 3 || n == 4) && boundaryObject(n - 1) && stack_[n - 1].isArray && stack_[n - 1].key == "base";
  }
  bool inBaseEntry() const { return !stack_.empty() && stack_.back().baseEntry; }

  // An element of a captured array that is not a number where one belongs.
  bool capturedNonNumber() {
    if (SessionNumbers* n = perFace()) {
      if (n->firstBad < 0) n->firstBad = static_cast<long>(n->values.size());
      n->values.push_back(std::numeric_limits<double>::quiet_NaN());
      return true;
    }
    if (inBaseEntry()) {
      a_.base.back().numbers = false;
      ++a_.base.back().count;
      return true;
    }
    if (inBase()) {
      if (a_.baseFirstBad < 0) a_.baseFirstBad = static_cast<long>(a_.base.size());
      a_.base.emplace_back().count = -1;
      return true;
    }
    return false;
  }

  bool number(double v, bool integer, json value) {
    if (SessionNumbers* n = perFace()) {
      n->values.push_back(v);
      return true;
    }
    if (inBaseEntry()) {
      SessionBaseEntry& e = a_.base.back();
      if (e.count == 0) e.integerVertex = integer;
      if (e.count < 4) e.v[e.count] = v;
      ++e.count;
      return true;
    }
    return scalar(std::move(value));
  }

  bool scalar(json value) {
    if (capturedNonNumber()) return true;
    if (!other()) return false;
    add(std::move(value));
    return true;
  }

  // Adds a value to the container open (or makes it the root); returns where it is.
  json* add(json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& top = stack_.back();
    if (!top.node) return nullptr; // inside a container kept out of the tree
    if (top.isArray) {
      top.node->push_back(std::move(value));
      return &top.node->back();
    }
    json& slot = (*top.node)[top.lastKey];
    slot = std::move(value);
    return &slot;
  }

  bool open(bool isArray) {
    if (static_cast<int>(stack_.size()) >= kMaxSessionDepth) {
      stop = Stop::TooDeep;
      return false;
    }
    Frame f;
    f.isArray = isArray;
    if (!stack_.empty() && !stack_.back().isArray) f.key = stack_.back().lastKey;
    if (isArray && inBase()) { // [vertex, tx, ty, tz]
      a_.base.emplace_back();
      f.baseEntry = true;
      stack_.push_back(std::move(f));
      return true;
    }
    // A container inside rho, mask or a base entry is a bad element, and its contents are kept out of the tree.
    const bool outOfTree = capturedNonNumber() || (!stack_.empty() && !stack_.back().node);
    if (!other()) return false;
    if (!outOfTree) f.node = add(isArray ? json::array() : json::object());
    if (isArray && stack_.size() == 1 && !stack_[0].isArray && (f.key == "rho" || f.key == "mask"))
      (f.key == "rho" ? a_.rho : a_.mask).present = true;
    if (isArray && f.key == "base" && boundaryObject(stack_.size())) {
      a_.baseTwice = a_.basePresent;
      a_.basePresent = true;
    }
    stack_.push_back(std::move(f));
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  bool other() {
    if (++others_ <= kSessionFixedValues) return true;
    stop = Stop::TooMany;
    return false;
  }

  json& root_;
  SessionArrays& a_;
  std::vector<Frame> stack_;
  std::uint64_t others_ = 0;
};

// The byte where nesting first passes kMaxSessionDepth (the SAX interface gives no position).
std::size_t deepBracket(const std::string& text) {
  int level = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++level > kMaxSessionDepth) return i;
    } else if (c == ']' || c == '}') {
      --level;
    }
  }
  return text.size();
}

} // namespace

Status parseSessionJson(const std::string& path, std::string& text, json& tree, SessionArrays& arrays) {
  json built;
  SessionArrays captured;
  SessionTree builder(built, captured);
  bool parsed = false;
  try {
    parsed = json::sax_parse(text, &builder, json::input_format_t::json, true, /*ignore_comments=*/false);
  } catch (const json::exception& e) { // a number outside double range (406)
    return Status::invalid(path + ": not a valid session (JSON: " + e.what() + ")");
  }
  if (builder.stop == SessionTree::Stop::TooDeep)
    return Status::invalid(path + ": not a valid session (nested deeper than " + std::to_string(kMaxSessionDepth) +
                           " levels at byte " + std::to_string(deepBracket(text)) + ")");
  if (builder.stop == SessionTree::Stop::TooMany)
    return Status::invalid(path + ": not a valid session (more than " + std::to_string(kSessionFixedValues) +
                           " JSON values besides rho, mask and boundary.base, more than a session holds)");
  if (!parsed) return Status::invalid(path + ": not a valid session (JSON: " + builder.syntaxError + ")");
  text = std::string(); // the tree and the arrays hold it now
  tree = std::move(built);
  arrays = std::move(captured);
  return Status::success();
}

} // namespace spin::app
