#include "session_section.h"

#include <cmath>
#include <sstream>

using nlohmann::json;

namespace spin::app {

namespace {

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

const json& emptyObject() {
  static const json empty = json::object();
  return empty;
}

} // namespace

SessionIn::SessionIn(const SessionContext& context, const json& object, std::string where, bool present)
    : context_(context), object_(object), where_(std::move(where)), present_(present),
      error_(std::make_shared<std::string>()) {}

SessionIn::SessionIn(const SessionIn& parent, const json& object, std::string where, bool present)
    : context_(parent.context_), object_(object), where_(std::move(where)), present_(present), error_(parent.error_) {}

const json* SessionIn::find(const char* key, bool required) {
  if (!ok()) return nullptr;
  if (!object_.is_object()) return fail(where_, "is not an object"), nullptr;
  const auto it = object_.find(key);
  if (it == object_.end()) {
    if (required) fail(name(key), "is missing");
    return nullptr;
  }
  return &*it;
}

void SessionIn::number(const char* key, double& out, double lo, double hi, bool required) {
  const json* v = find(key, required);
  if (!v) return;
  if (!v->is_number()) return fail(name(key), "is not a number");
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    return fail(name(key), "is " + v->dump() + ", outside [" + fmt(lo) + ", " + fmt(hi) + "]");
  out = x;
}

void SessionIn::number(const char* key, float& out, double lo, double hi) {
  double x = out;
  number(key, x, lo, hi);
  out = static_cast<float>(x);
}

void SessionIn::integer(const char* key, long& out, long lo, long hi, bool required) {
  const json* v = find(key, required);
  if (!v) return;
  if (!v->is_number_integer()) return fail(name(key), "is not an integer");
  const auto x = v->get<long long>();
  if (x < lo || x > hi) return fail(name(key), "is " + v->dump() + ", outside [" + fmt(lo) + ", " + fmt(hi) + "]");
  out = static_cast<long>(x);
}

void SessionIn::integer(const char* key, int& out, int lo, int hi, bool required) {
  long x = out;
  integer(key, x, lo, hi, required);
  out = static_cast<int>(x);
}

void SessionIn::boolean(const char* key, bool& out) {
  const json* v = find(key, false);
  if (!v) return;
  if (!v->is_boolean()) return fail(name(key), "is not true or false");
  out = v->get<bool>();
}

void SessionIn::string(const char* key, std::string& out, bool required) {
  const json* v = find(key, required);
  if (!v) return;
  if (!v->is_string()) return fail(name(key), "is not a string");
  out = v->get<std::string>();
}

void SessionIn::choice(const char* key, const std::vector<const char*>& names, int& out) {
  std::string s;
  string(key, s);
  if (s.empty()) return;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) {
      out = static_cast<int>(i);
      return;
    }
  fail(name(key), "is \"" + s + "\", not one of the known names");
}

void SessionIn::vec3(const char* key, float* out, double lo, double hi) {
  const json* v = find(key, false);
  if (!v) return;
  if (!v->is_array() || v->size() != 3) return fail(name(key), "is not an array of 3 numbers");
  float tmp[3];
  for (int i = 0; i < 3; ++i) {
    const json& x = (*v)[static_cast<std::size_t>(i)];
    if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < lo || x.get<double>() > hi)
      return fail(name(key), "has an entry that is not a number in [" + fmt(lo) + ", " + fmt(hi) + "]");
    tmp[i] = x.get<float>();
  }
  for (int i = 0; i < 3; ++i) out[i] = tmp[i];
}

SessionIn SessionIn::child(const char* key) {
  const json* v = find(key, false);
  SessionIn c(*this, v ? *v : emptyObject(), name(key), v != nullptr);
  if (v && !v->is_object()) c.fail(c.where_, "is not an object");
  return c;
}

SessionIn SessionIn::at(const json& object, std::string where) {
  return SessionIn(*this, object, std::move(where), true);
}

void SessionIn::fail(const std::string& field, const std::string& what) {
  if (error_->empty()) *error_ = context_.file + ": " + field + " " + what;
}

std::string SessionIn::name(const char* key) const {
  const auto renamed = names_.find(key);
  if (renamed != names_.end()) return renamed->second;
  return where_.empty() ? std::string(key) : where_ + "." + key;
}

} // namespace spin::app
