// The editor's outputs: the deformed mesh (at once or on the background writer; an OBJ with its materials and
// textures beside it, a PLY with rho and Q per face, a glb with its textures embedded; what it could not keep said
// in the status line and a dialog) and screenshots.

#include "editor.h"

#include "ui_widgets.h"

#include "spin/base/atomic_write.h"

#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace spin::app {

namespace {

// The export as its extension says: an OBJ with its own material library and textures beside it (copyMaterials),
// a PLY or glb by writeMesh (the glb embeds its textures; the PLY names the first).
Status writeExport(const ObjModel& model, const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                   const MeshWriteExtras& extras, std::vector<std::string>& warnings) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj") return writeMesh(path, model, positions, extras);
  ObjModel out;
  Status s = copyMaterials(model, path, out, warnings);
  if (s.ok()) s = writeObj(path, out, positions);
  return s;
}

} // namespace

// rho (as the solver saw it) and the last solve's Q per polygon, for a PLY export.
MeshWriteExtras Editor::exportExtras() const {
  MeshWriteExtras extras;
  if (!doc_.loaded()) return extras;
  const Eigen::VectorXd rho = doc_.effectiveRho();
  if (rho.size() == doc_.mesh->nFaces()) extras.rho = perPolygon(doc_.model, *doc_.mesh, rho);
  const SolveSummary& last = lastSolve();
  if (last.valid && last.result.qcPerFace.size() == doc_.mesh->nFaces())
    extras.qc = perPolygon(doc_.model, *doc_.mesh, last.result.qcPerFace);
  return extras;
}

Status Editor::exportDeformed(const std::string& path, ExportFrame frame) {
  Status s;
  if (!doc_.loaded())
    s = Status::invalid("nothing to export: open a mesh first");
  else if (!doc_.hasDeformed)
    s = Status::invalid("nothing to export yet: solve first");
  if (s.ok()) {
    const std::vector<Eigen::Vector3d> positions = exportPositions(frame);
    // The MTL and its textures beside the OBJ (unless it goes to the mesh's own folder), then the OBJ.
    // All of them or none: a failure part-way leaves every file as it was.
    std::vector<std::string> warnings;
    OutputGroup files;
    s = writeExport(doc_.model, path, positions, exportExtras(), warnings);
    if (s.ok()) s = files.commit();
    reportExport(path, warnings, s.ok() ? "" : s.message);
    return s;
  }
  messages_.error(s.message);
  return s;
}

void Editor::reportExport(const std::string& path, const std::vector<std::string>& warnings, const std::string& error) {
  for (const std::string& w : warnings) messages_.warning(w);
  if (!error.empty()) {
    messages_.error(error);
    return;
  }
  if (warnings.empty()) {
    messages_.info("exported " + path);
    return;
  }
  // What is missing from the export is said where it cannot be missed: the status line and a dialog.
  const std::string summary = "exported " + fileName(path) + ", but " + std::to_string(warnings.size()) +
                              (warnings.size() == 1 ? " texture was" : " textures were") + " not exported";
  messages_.warning(summary + " (View > Messages)");
  std::string text = summary + ":\n";
  for (std::size_t i = 0; i < warnings.size() && i < 12; ++i) text += "\n- " + warnings[i];
  if (warnings.size() > 12) text += "\n- ... and " + std::to_string(warnings.size() - 12) + " more (View > Messages)";
  messages_.alert(text, "Export incomplete");
}

std::vector<Eigen::Vector3d> Editor::exportPositions(ExportFrame frame) const {
  const TriMesh& m = *doc_.mesh;
  std::vector<Eigen::Vector3d> positions = doc_.model.positions; // unused `v` keep theirs
  for (std::size_t i = 0; i < positions.size() && i < m.objToVertex.size(); ++i)
    if (m.objToVertex[i] >= 0) positions[i] = doc_.deformed.row(m.objToVertex[i]).transpose();
  if (frame == ExportFrame::Normalised) {
    Eigen::Vector3d centre;
    double radius = 1;
    viewport_.boundsOf(true, centre, radius);
    for (Eigen::Vector3d& p : positions) p = (p - centre) / radius;
  }
  return positions;
}

void Editor::exportDeformedAsync(const std::string& path, ExportFrame frame) {
  if (!doc_.loaded() || !doc_.hasDeformed) {
    shownToUser(exportDeformed(path, frame)); // says why not
    return;
  }
  auto model = std::make_shared<const ObjModel>(doc_.model);
  auto positions = std::make_shared<const std::vector<Eigen::Vector3d>>(exportPositions(frame));
  auto warnings = std::make_shared<std::vector<std::string>>();
  auto extras = std::make_shared<const MeshWriteExtras>(exportExtras());
  exportingPath_ = path;
  exportWarnings_ = warnings;
  exportRequest_ =
      exporter_.submit([path, model, positions, warnings, extras](const CancelToken&, TaskProgress& progress) {
        progress.set(0.0, "writing");
        OutputGroup files; // all of them or none
        Status s = writeExport(*model, path, *positions, *extras, *warnings);
        if (s.ok()) s = files.commit();
        return s.ok() ? std::string() : s.message;
      });
}

void Editor::pollExport() {
  std::optional<TaskWorker::Finished> done = exporter_.takeFinished();
  if (!done || done->generation != exportRequest_) return;
  exportRequest_ = 0;
  const std::vector<std::string> warnings = exportWarnings_ ? *exportWarnings_ : std::vector<std::string>();
  exportWarnings_.reset();
  reportExport(exportingPath_, warnings, done->error);
}

Status Editor::screenshot(const std::string& path, const ScreenshotOptions& options) {
  const Status s = viewport_.screenshot(path, options, [this](render::DrawOptions& o) { decorate(o); });
  if (s.ok())
    messages_.info("screenshot " + path);
  else
    messages_.error(s.message);
  return s;
}

} // namespace spin::app
