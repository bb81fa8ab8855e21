#include "dialogs.h"

#include "session.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace spin::app {

const std::vector<std::string> kMeshExtensions = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb"};
const std::vector<std::string> kOpenExtensions = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb", kSessionExtension};
const std::vector<std::string> kExportExtensions = {".obj", ".ply", ".glb"};

bool isMeshPath(const std::string& path) {
  const std::string e = lowerExtension(path);
  return std::find(kMeshExtensions.begin(), kMeshExtensions.end(), e) != kMeshExtensions.end();
}
const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".tga", ".bmp", ".psd",
                                                   ".gif", ".hdr", ".pic",  ".pnm", ".pgm", ".ppm"};

bool isImagePath(const std::string& path) {
  const std::string e = lowerExtension(path);
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), e) != kImageExtensions.end();
}

bool Dialogs::open(const std::string& title, FileDialogMode mode, std::vector<std::string> extensions,
                   const std::string& startPath, Chosen chosen, std::function<void()> extraWidgets) {
  if (dialog_.isOpen()) return false;
  dialog_.open(title, mode, std::move(extensions), startFor(mode, startPath));
  if (extraWidgets) dialog_.setExtraWidgets(std::move(extraWidgets));
  chosen_ = std::move(chosen);
  return true;
}

std::string Dialogs::startFor(FileDialogMode mode, const std::string& startPath) const {
  namespace fs = std::filesystem;
  const fs::path given(startPath);
  // The folder last chosen in, with the name the caller suggests.
  if (!lastFolder_.empty()) return (fs::path(lastFolder_) / given.filename()).string();
  // The first time: the caller's folder (the mesh's), unless a save could not write there (the installed demo's
  // folder): then the working folder, else the home folder.
  if (mode != FileDialogMode::Save || given.parent_path().empty() || ::access(given.parent_path().c_str(), W_OK) == 0)
    return startPath;
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec && ::access(cwd.c_str(), W_OK) == 0) return (cwd / given.filename()).string();
  const char* home = std::getenv("HOME");
  return home && *home ? (fs::path(home) / given.filename()).string() : startPath;
}

void Dialogs::draw() {
  if (!dialog_.draw()) return;
  Chosen chosen = std::move(chosen_);
  chosen_ = nullptr;
  remember(dialog_.path());
  if (chosen) chosen(dialog_.path());
}

void Dialogs::remember(const std::string& chosenPath) {
  lastFolder_ = std::filesystem::path(chosenPath).parent_path().string();
}

} // namespace spin::app
