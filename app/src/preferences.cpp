#include "preferences.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace spin::app {

namespace fs = std::filesystem;

namespace {
constexpr std::uintmax_t kMaxPreferencesBytes = 64 * 1024;
}

Status loadPreferences(const std::string& path, Preferences& out) {
  out = Preferences{};
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return Status::success(); // the first start
  std::string text;
  if (Status s = readFileBounded(path, kMaxPreferencesBytes, text, "preferences file"); !s.ok()) return s;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::invalid(path + ": the preferences are not a JSON object");
  Preferences p;
  if (j.contains("keymap")) {
    if (!j["keymap"].is_string() || !parseKeymapPreset(j["keymap"].get<std::string>(), p.keymap))
      return Status::invalid(path + ": \"keymap\" must be \"spinpaint\" or \"blender\"");
  }
  out = p;
  return Status::success();
}

Status savePreferences(const std::string& path, const Preferences& p) {
  nlohmann::json j;
  j["keymap"] = keymapPresetName(p.keymap);
  return writeTextAtomically(path, j.dump(2) + "\n");
}

} // namespace spin::app
