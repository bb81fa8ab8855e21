#include "file_dialog.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace fs = std::filesystem;

namespace spin::app {

namespace {

std::string toLower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string absolutePath(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) return path;
  return p.lexically_normal().string();
}

std::string withoutTrailingSlash(std::string p) {
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

std::string humanSize(std::uintmax_t bytes) {
  char buffer[32];
  if (bytes < 1024)
    std::snprintf(buffer, sizeof buffer, "%ju B", bytes);
  else if (bytes < 1024 * 1024)
    std::snprintf(buffer, sizeof buffer, "%.1f KB", bytes / 1024.0);
  else
    std::snprintf(buffer, sizeof buffer, "%.1f MB", bytes / (1024.0 * 1024.0));
  return buffer;
}

} // namespace

// === Paths

std::string configDirectory() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && xdg[0] == '/') return std::string(xdg) + "/spinpaint";
  const char* home = std::getenv("HOME");
  if (home && home[0]) return std::string(home) + "/.config/spinpaint";
  return "";
}

std::string lowerExtension(const std::string& path) {
  return toLower(fs::path(path).extension().string());
}

std::string fileName(const std::string& path) {
  return fs::path(withoutTrailingSlash(path)).filename().string();
}

Status writeTextAtomically(const std::string& path, const std::string& text) {
  std::error_code ec;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) return Status::fail(StatusCode::IoError, path + ": cannot create the folder (" + ec.message() + ")");
  return spin::writeTextAtomically(path, text);
}

// === Recent files

RecentFiles::RecentFiles(std::string storePath) : storePath_(std::move(storePath)) {}

Status RecentFiles::load() {
  paths_.clear();
  if (storePath_.empty()) return Status::success();
  std::error_code ec;
  if (!fs::exists(storePath_, ec)) return Status::success();
  std::string text;
  // A few paths: 1 MB is far more than kMaxRecent of them (readFileBounded: never a FIFO or a device).
  if (Status st = readFileBounded(storePath_, 1u << 20, text, "recent-files list"); !st.ok())
    return Status::fail(StatusCode::IoError, st.message);
  std::string line;
  for (std::size_t pos = 0; nextLine(text, pos, line) && static_cast<int>(paths_.size()) < kMaxRecent;) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (std::find(paths_.begin(), paths_.end(), line) == paths_.end()) paths_.push_back(line);
  }
  return Status::success();
}

Status RecentFiles::add(const std::string& path) {
  const std::string p = absolutePath(path);
  paths_.erase(std::remove(paths_.begin(), paths_.end(), p), paths_.end());
  paths_.insert(paths_.begin(), p);
  if (static_cast<int>(paths_.size()) > kMaxRecent) paths_.resize(kMaxRecent);
  return save();
}

Status RecentFiles::remove(const std::string& path) {
  const std::string p = absolutePath(path);
  paths_.erase(std::remove(paths_.begin(), paths_.end(), p), paths_.end());
  return save();
}

Status RecentFiles::clear() {
  paths_.clear();
  return save();
}

Status RecentFiles::save() const {
  if (storePath_.empty()) return Status::success();
  std::string text;
  for (const std::string& p : paths_) text += p + "\n";
  return writeTextAtomically(storePath_, text);
}

// === Directory listing

Status listDirectory(const std::string& directory, const std::vector<std::string>& extensions, bool showHidden,
                     std::vector<DirEntry>& out) {
  out.clear();
  std::error_code ec;
  fs::directory_iterator it(directory, fs::directory_options::skip_permission_denied, ec);
  if (ec) return Status::invalid(directory + ": cannot list the folder (" + ec.message() + ")");
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) return Status::invalid(directory + ": cannot list the folder (" + ec.message() + ")");
    const fs::directory_entry& e = *it;
    DirEntry entry;
    entry.name = e.path().filename().string();
    if (!showHidden && !entry.name.empty() && entry.name[0] == '.') continue;
    std::error_code typeError;
    entry.isDirectory = e.is_directory(typeError); // follows symbolic links
    if (!entry.isDirectory) {
      if (!e.is_regular_file(typeError)) continue;
      if (!extensions.empty() &&
          std::find(extensions.begin(), extensions.end(), lowerExtension(entry.name)) == extensions.end())
        continue;
      entry.size = e.file_size(typeError);
    }
    out.push_back(std::move(entry));
  }
  std::sort(out.begin(), out.end(), [](const DirEntry& a, const DirEntry& b) {
    if (a.isDirectory != b.isDirectory) return a.isDirectory;
    const std::string la = toLower(a.name), lb = toLower(b.name);
    return la != lb ? la < lb : a.name < b.name;
  });
  return Status::success();
}

// === The browser

void FileDialog::open(const std::string& title, FileDialogMode mode, std::vector<std::string> extensions,
                      const std::string& startPath) {
  title_ = title;
  mode_ = mode;
  extensions_ = std::move(extensions);
  for (std::string& e : extensions_) e = toLower(e);
  error_.clear();
  chosen_.clear();
  name_.clear();
  confirmOverwrite_ = false;
  extra_ = nullptr;

  std::error_code ec;
  std::string start = startPath.empty() ? fs::current_path(ec).string() : absolutePath(startPath);
  if (!fs::is_directory(start, ec)) {
    if (mode_ == FileDialogMode::Save || fs::exists(start, ec)) name_ = fs::path(start).filename().string();
    start = fs::path(start).parent_path().string();
  }
  if (start.empty() || !changeDirectory(start)) {
    const std::string cwd = fs::current_path(ec).string();
    if (!changeDirectory(cwd)) changeDirectory("/");
  }
  open_ = true;
  justOpened_ = true;
}

bool FileDialog::changeDirectory(const std::string& directory) {
  const std::string dir = withoutTrailingSlash(absolutePath(directory));
  std::vector<DirEntry> listed;
  const Status s = listDirectory(dir, allFiles_ ? std::vector<std::string>{} : extensions_, showHidden_, listed);
  if (!s.ok()) {
    error_ = s.message;
    pathField_ = directory_;
    return false;
  }
  directory_ = dir;
  pathField_ = dir;
  entries_ = std::move(listed);
  error_.clear();
  confirmOverwrite_ = false;
  return true;
}

bool FileDialog::goToParent() {
  const fs::path parent = fs::path(directory_).parent_path();
  if (parent.empty() || parent == fs::path(directory_)) return false;
  return changeDirectory(parent.string());
}

bool FileDialog::matchesFilter(const std::string& name) const {
  return allFiles_ || extensions_.empty() ||
         std::find(extensions_.begin(), extensions_.end(), lowerExtension(name)) != extensions_.end();
}

bool FileDialog::choose(const std::string& fullPath) {
  std::error_code ec;
  const std::string p = absolutePath(fullPath);
  if (mode_ == FileDialogMode::Open) {
    if (!fs::exists(p, ec)) {
      error_ = p + ": no such file";
      return false;
    }
    if (fs::is_directory(p, ec)) {
      changeDirectory(p);
      return false;
    }
  } else {
    if (fs::is_directory(p, ec)) {
      changeDirectory(p);
      return false;
    }
    const fs::path parent = fs::path(p).parent_path();
    if (!fs::is_directory(parent, ec)) {
      error_ = parent.string() + ": no such folder";
      return false;
    }
    if (fs::exists(p, ec) && !confirmOverwrite_) {
      confirmOverwrite_ = true; // the next accept() replaces it
      name_ = fs::path(p).filename().string();
      error_ = fileName(p) + " exists: press Replace to write over it";
      return false;
    }
  }
  chosen_ = p;
  error_.clear();
  confirmOverwrite_ = false;
  open_ = false;
  return true;
}

bool FileDialog::submitPath(const std::string& typed) {
  if (typed.empty()) return false;
  fs::path p(typed);
  if (typed[0] == '~') {
    const char* home = std::getenv("HOME");
    if (home) p = fs::path(std::string(home) + typed.substr(1));
  }
  if (p.is_relative()) p = fs::path(directory_) / p;
  std::error_code ec;
  if (fs::is_directory(p, ec)) {
    changeDirectory(p.string());
    return false;
  }
  if (mode_ == FileDialogMode::Save || fs::exists(p, ec)) return choose(p.string());
  error_ = p.string() + ": no such file or folder";
  pathField_ = directory_;
  return false;
}

bool FileDialog::accept() {
  if (name_.empty()) {
    error_ = mode_ == FileDialogMode::Open ? "select a file" : "type a file name";
    return false;
  }
  std::string name = name_;
  // Save: add the first filtered extension when the name has none of them.
  if (mode_ == FileDialogMode::Save && !extensions_.empty() && !matchesFilter(name)) name += extensions_.front();
  if (name.find('/') != std::string::npos) return submitPath(name);
  return choose((fs::path(directory_) / name).string());
}

bool FileDialog::draw() {
  if (!open_) return false;
  const std::string popupId = title_ + "##spinpaint-file-dialog";
  if (justOpened_) {
    ImGui::OpenPopup(popupId.c_str());
    justOpened_ = false;
  }
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(ImVec2(std::min(720.0f, viewport->Size.x * 0.9f), std::min(520.0f, viewport->Size.y * 0.9f)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(viewport->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool keepOpen = true;
  bool chosen = false;
  if (!ImGui::BeginPopupModal(popupId.c_str(), &keepOpen)) {
    if (!keepOpen) open_ = false;
    return false;
  }

  // Top row: parent folder, editable path.
  if (ImGui::Button("Up")) goToParent();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Parent folder");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-FLT_MIN);
  if (ImGui::InputText("##path", &pathField_, ImGuiInputTextFlags_EnterReturnsTrue)) chosen = submitPath(pathField_);

  // Listing.
  // Below the listing: the file name, the filter row, the options, the message (when there is one) and the
  // buttons, so that a message never pushes the buttons out of the window.
  const float footer =
      ImGui::GetFrameHeightWithSpacing() * 3.2f + (extra_ ? ImGui::GetFrameHeightWithSpacing() : 0) +
      (error_.empty() ? 0.0f
                      : ImGui::CalcTextSize(error_.c_str(), nullptr, false, ImGui::GetContentRegionAvail().x).y +
                            ImGui::GetStyle().ItemSpacing.y);
  ImGui::BeginChild("##entries", ImVec2(0, -footer), true);
  std::string enter; // a folder double-clicked or a file double-clicked, handled after the loop
  bool enterIsFile = false;
  if (ImGui::Selectable("[..]", false, ImGuiSelectableFlags_AllowDoubleClick) && ImGui::IsMouseDoubleClicked(0))
    enter = "..";
  for (const DirEntry& e : entries_) {
    const std::string label = e.isDirectory ? "[" + e.name + "]" : e.name;
    const bool selected = !e.isDirectory && e.name == name_;
    if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      if (!e.isDirectory) {
        name_ = e.name;
        confirmOverwrite_ = false;
        error_.clear();
      }
      if (ImGui::IsMouseDoubleClicked(0)) {
        enter = e.name;
        enterIsFile = !e.isDirectory;
      }
    }
    if (!e.isDirectory) {
      ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 90.0f);
      ImGui::TextDisabled("%s", humanSize(e.size).c_str());
    }
  }
  if (entries_.empty())
    ImGui::TextDisabled(extensions_.empty() || allFiles_ ? "(empty folder)" : "(no matching files)");
  ImGui::EndChild();
  if (enter == "..")
    goToParent();
  else if (!enter.empty() && !enterIsFile)
    changeDirectory((fs::path(directory_) / enter).string());
  else if (!enter.empty())
    chosen = choose((fs::path(directory_) / enter).string());

  // File name, filter, options.
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("File");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-FLT_MIN);
  if (ImGui::InputText("##name", &name_, ImGuiInputTextFlags_EnterReturnsTrue)) chosen = chosen || accept();
  std::string filter;
  for (const std::string& e : extensions_) filter += (filter.empty() ? "*" : " *") + e;
  if (!filter.empty()) {
    ImGui::TextDisabled("Filter: %s", filter.c_str());
    ImGui::SameLine();
    if (ImGui::Checkbox("All files", &allFiles_)) changeDirectory(directory_);
    ImGui::SameLine();
  }
  if (ImGui::Checkbox("Hidden", &showHidden_)) changeDirectory(directory_);
  if (extra_) extra_();

  // Error line and buttons.
  if (!error_.empty()) { // wrapped: a long path stays inside the dialog
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
  }
  const char* okLabel = mode_ == FileDialogMode::Open ? "Open" : (confirmOverwrite_ ? "Replace" : "Save");
  if (ImGui::Button(okLabel, ImVec2(100, 0))) chosen = chosen || accept();
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
    open_ = false;
  }
  if (!keepOpen) open_ = false;
  if (!open_) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return chosen;
}

} // namespace spin::app
