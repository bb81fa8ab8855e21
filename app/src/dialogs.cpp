#include "dialogs.h"

#include "session.h"

#include <algorithm>

namespace spin::app {

const std::vector<std::string> kMeshExtensions = {".obj"};
const std::vector<std::string> kOpenExtensions = {".obj", kSessionExtension};
const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".tga", ".bmp", ".psd",
                                                   ".gif", ".hdr", ".pic",  ".pnm", ".pgm", ".ppm"};

bool isImagePath(const std::string& path) {
  const std::string e = lowerExtension(path);
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), e) != kImageExtensions.end();
}

bool Dialogs::open(const std::string& title, FileDialogMode mode, std::vector<std::string> extensions,
                   const std::string& startPath, Chosen chosen, std::function<void()> extraWidgets) {
  if (dialog_.isOpen()) return false;
  dialog_.open(title, mode, std::move(extensions), startPath);
  if (extraWidgets) dialog_.setExtraWidgets(std::move(extraWidgets));
  chosen_ = std::move(chosen);
  return true;
}

void Dialogs::draw() {
  if (!dialog_.draw()) return;
  Chosen chosen = std::move(chosen_);
  chosen_ = nullptr;
  if (chosen) chosen(dialog_.path());
}

} // namespace spin::app
