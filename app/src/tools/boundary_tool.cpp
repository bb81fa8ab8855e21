#include "boundary_tool.h"

#include "../actions.h"
#include "../keys.h"
#include "../ui_widgets.h"

#include "spin/io/tangent_file.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace spin::app {

BoundaryTool::BoundaryTool(EditorParts parts) : Tool(parts) {
  ActionTable& a = parts_.actions;
  a.define("boundary.toggle_handles",
           {"Edit boundary handles",
            [this] { return hasBoundary(); },
            [this] { editing_ = !editing_; },
            "the mesh has no boundary",
            {{GLFW_KEY_H, false, false, "H"}},
            "boundary handles on / off (click the boundary to add one, drag it to turn the tangent there)"});
  a.define("boundary.delete_handle",
           {"Delete the boundary handle",
            [this] { return selected_ >= 0 && selected_ < static_cast<int>(handles().size()); },
            [this] { warnOnFailure(parts_.messages, deleteHandle(selected_)); },
            "",
            {{GLFW_KEY_DELETE, false, false, "Delete"}},
            "delete the selected boundary handle"});
}

bool BoundaryTool::hasBoundary() const {
  const Document& doc = parts_.document;
  return doc.loaded() && !doc.mesh->closed();
}

int BoundaryTool::loopOf(int vertex) const {
  const TriMesh& m = *parts_.document.mesh;
  for (std::size_t l = 0; l < m.boundaryLoops.size(); ++l)
    if (std::find(m.boundaryLoops[l].begin(), m.boundaryLoops[l].end(), vertex) != m.boundaryLoops[l].end())
      return static_cast<int>(l);
  return -1;
}

void BoundaryTool::meshChanged() {
  selected_ = hoverHandle_ = hoverVertex_ = -1;
  drag_.reset();
  liveInteraction_ = false;
}

const Eigen::MatrixX3d& BoundaryTool::tangents() const {
  return parts_.document.boundaryTangents(parts_.solve.options().boundaryTangent);
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> BoundaryTool::targets() const {
  return parts_.document.boundaryTargets(parts_.solve.options().boundaryTangent);
}

// === Edits

Status BoundaryTool::edit(const std::function<void(BoundarySpec&)>& change, bool live) {
  Document& doc = parts_.document;
  if (!hasBoundary()) {
    const Status s = Status::invalid(doc.loaded() ? "the mesh is closed: it has no boundary to edit"
                                                  : "open a mesh with a boundary first");
    parts_.messages.error(s.message);
    return s;
  }
  if (!liveInteraction_)
    doc.beginEdit(); // one undo step per edit, or per interaction
  else
    doc.markEdited();
  liveInteraction_ = live;
  doc.liveEdit = live;
  BoundarySpec next = doc.boundary;
  next.active = true;
  change(next);
  doc.boundary = std::move(next);
  doc.boundaryChanged();
  parts_.solve.edited(live);
  return Status::success();
}

void BoundaryTool::finishInteraction() {
  if (!liveInteraction_) return;
  liveInteraction_ = false;
  parts_.document.liveEdit = false;
  parts_.solve.edited(false);
}

Status BoundaryTool::setFree() {
  return edit([](BoundarySpec& b) { b.active = false; });
}

Status BoundaryTool::keep() {
  selected_ = -1;
  return edit([](BoundarySpec& b) { b = BoundarySpec{}, b.active = true; });
}

Status BoundaryTool::twistAll(double degrees) {
  return edit([degrees](BoundarySpec& b) { b.twistAll = degrees; });
}

Status BoundaryTool::tiltAll(double degrees) {
  return edit([degrees](BoundarySpec& b) { b.tiltAll = degrees; });
}

Status BoundaryTool::flatten() {
  if (!hasBoundary()) return edit([](BoundarySpec&) {});
  auto base =
      std::make_shared<const std::vector<Eigen::Vector3d>>(flattenedTangents(*parts_.document.mesh, tangents()));
  selected_ = -1;
  return edit([&base](BoundarySpec& b) {
    b = BoundarySpec{};
    b.active = true;
    b.base = std::move(base);
    b.baseSource = "flatten";
  });
}

Status BoundaryTool::targetFromMesh(const std::string& path) {
  Document& doc = parts_.document;
  if (!hasBoundary()) return edit([](BoundarySpec&) {});
  ObjModel model;
  Status s = readMesh(path, model);
  if (s.ok() && model.positions.size() != doc.model.positions.size())
    s = Status::invalid(fileName(path) + " has " + std::to_string(model.positions.size()) + " vertices, " +
                        fileName(doc.path) + " " + std::to_string(doc.model.positions.size()) +
                        ": the target of a boundary is another shape of the same mesh (its vertices numbered alike)");
  Eigen::MatrixX3d X;
  if (s.ok()) {
    const TriMesh& m = *doc.mesh;
    X.resize(m.nVertices(), 3);
    for (int v = 0; v < m.nVertices(); ++v) X.row(v) = model.positions[m.vertexToObj[v]].transpose();
    for (const std::vector<int>& loop : m.boundaryLoops)
      for (std::size_t i = 0; i < loop.size() && s.ok(); ++i) {
        const int v = loop[i], next = loop[(i + 1) % loop.size()];
        if (!X.row(v).allFinite() || (X.row(next) - X.row(v)).norm() < 1e-12)
          s = Status::invalid(fileName(path) + ": boundary vertices " + std::to_string(m.vertexToObj[v] + 1) + " and " +
                              std::to_string(m.vertexToObj[next] + 1) + " coincide: no tangent there");
      }
  }
  if (!s.ok()) {
    parts_.messages.error(s.message);
    return s;
  }
  auto base = std::make_shared<const std::vector<Eigen::Vector3d>>(
      tangentsOf(*doc.mesh, X, parts_.solve.options().boundaryTangent == BoundaryTangent::Central));
  const std::string source = absoluteOrSame(path);
  selected_ = -1;
  parts_.messages.info("boundary targets from " + fileName(path));
  return edit([&](BoundarySpec& b) {
    b = BoundarySpec{};
    b.active = true;
    b.base = std::move(base);
    b.baseSource = source;
  });
}

Status BoundaryTool::loadTangentFile(const std::string& path) {
  if (!hasBoundary()) return edit([](BoundarySpec&) {});
  std::vector<Eigen::Vector3d> read;
  const Status s = readTangentFile(path, *parts_.document.mesh, tangents(), read);
  if (!s.ok()) {
    parts_.messages.error(s.message);
    return s;
  }
  auto base = std::make_shared<const std::vector<Eigen::Vector3d>>(std::move(read));
  const std::string source = absoluteOrSame(path);
  selected_ = -1;
  parts_.messages.info("boundary tangents from " + fileName(path));
  return edit([&](BoundarySpec& b) {
    b = BoundarySpec{};
    b.active = true;
    b.base = std::move(base);
    b.baseSource = source;
  });
}

Status BoundaryTool::exportTangents(const std::string& path) const {
  Status s = hasBoundary() ? Status::success() : Status::invalid("the mesh has no boundary: no tangents to export");
  if (s.ok()) s = writeTangentFile(path, *parts_.document.mesh, *targets());
  if (s.ok())
    parts_.messages.info("boundary tangents written to " + fileName(path));
  else
    parts_.messages.error(s.message);
  return s;
}

// === Handles

int BoundaryTool::addHandle(int vertex, bool live) {
  const Document& doc = parts_.document;
  if (!hasBoundary() || vertex < 0 || vertex >= doc.mesh->nVertices() || !doc.mesh->isBoundaryVertex[vertex]) return -1;
  const std::vector<BoundaryHandle>& hs = handles();
  for (std::size_t i = 0; i < hs.size(); ++i)
    if (hs[i].vertex == vertex) return selected_ = static_cast<int>(i);
  // The angles the blend has at the vertex now: the new handle changes nothing there.
  Eigen::VectorXd twist, tilt;
  interpolateHandles(*doc.mesh, hs, twist, tilt);
  const BoundaryHandle h{vertex, twist[vertex], tilt[vertex]};
  shownToUser(edit([&h](BoundarySpec& b) { b.handles.push_back(h); }, live));
  return selected_ = static_cast<int>(handles().size()) - 1;
}

Status BoundaryTool::setHandle(int i, double twistDegrees, double tiltDegrees, bool live) {
  if (i < 0 || i >= static_cast<int>(handles().size()))
    return Status::invalid("there is no boundary handle " + std::to_string(i + 1));
  if (!std::isfinite(twistDegrees) || !std::isfinite(tiltDegrees))
    return Status::invalid("the handle's angles must be finite numbers");
  tiltDegrees = std::clamp(tiltDegrees, -89.0, 89.0); // a tangent along N has no boundary direction
  return edit(
      [&](BoundarySpec& b) {
        b.handles[i].twistDegrees = twistDegrees;
        b.handles[i].tiltDegrees = tiltDegrees;
      },
      live);
}

Status BoundaryTool::moveHandle(int i, int vertex) {
  const Document& doc = parts_.document;
  if (i < 0 || i >= static_cast<int>(handles().size()))
    return Status::invalid("there is no boundary handle " + std::to_string(i + 1));
  if (vertex < 0 || vertex >= doc.mesh->nVertices() || !doc.mesh->isBoundaryVertex[vertex])
    return Status::invalid("a handle sits on a boundary vertex");
  for (std::size_t k = 0; k < handles().size(); ++k)
    if (handles()[k].vertex == vertex && static_cast<int>(k) != i)
      return Status::invalid("vertex " + std::to_string(doc.mesh->vertexToObj[vertex] + 1) + " has a handle already");
  return edit([&](BoundarySpec& b) { b.handles[i].vertex = vertex; });
}

Status BoundaryTool::deleteHandle(int i) {
  if (i < 0 || i >= static_cast<int>(handles().size()))
    return Status::invalid("there is no boundary handle " + std::to_string(i + 1));
  if (selected_ == i)
    selected_ = -1;
  else if (selected_ > i)
    --selected_;
  return edit([i](BoundarySpec& b) { b.handles.erase(b.handles.begin() + i); });
}

// === Measurements

std::optional<std::pair<double, double>> BoundaryTool::edgeAngles() const {
  const Document& doc = parts_.document;
  if (!hasBoundary() || !doc.hasDeformed || !doc.boundary.active) return std::nullopt;
  const std::vector<Eigen::Vector3d>& t = *targets();
  const Eigen::MatrixX3d& T = tangents();
  const BoundaryTangent kind = parts_.solve.options().boundaryTangent;
  const Eigen::MatrixX3d &V = doc.mesh->V, &X = doc.deformed;
  double worst = 0, sum = 0;
  int n = 0;
  for (const std::vector<int>& loop : doc.mesh->boundaryLoops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const Eigen::Vector3d want = boundaryEdgeTarget((V.row(b) - V.row(a)).transpose(), T.row(a).transpose(), t[a],
                                                      T.row(b).transpose(), t[b], kind);
      const Eigen::Vector3d e = (X.row(b) - X.row(a)).transpose();
      const double angle = std::atan2(e.cross(want).norm(), e.dot(want)) * 180 / M_PI;
      worst = std::max(worst, angle), sum += angle, ++n;
    }
  return std::make_pair(worst, n ? sum / n : 0.0);
}

// === Panel

void BoundaryTool::drawPanel() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh with a boundary");
    return;
  }
  if (doc.mesh->closed()) {
    ImGui::TextDisabled("a closed surface: no boundary to edit");
    return;
  }
  const BoundarySpec& b = doc.boundary;
  int nBoundary = 0;
  for (const std::vector<int>& loop : doc.mesh->boundaryLoops) nBoundary += static_cast<int>(loop.size());
  ImGui::Text("%d loop%s, %d boundary vertices", doc.mesh->nBoundaryLoops(), doc.mesh->nBoundaryLoops() == 1 ? "" : "s",
              nBoundary);
  if (ImGui::RadioButton("free", !b.active) && b.active) shownToUser(setFree());
  tooltip("the natural boundary: no condition (Sec. 4.3)");
  ImGui::SameLine();
  if (ImGui::RadioButton("prescribed tangents", b.active) && !b.active)
    shownToUser(edit([](BoundarySpec&) {})); // back to what was prescribed before
  tooltip("the new boundary's tangents follow the targets T~ (Sec. 5.7)");

  if (ImGui::Button("Keep")) shownToUser(keep());
  tooltip("T~ = T: the boundary keeps its directions (clears handles and turns)");
  ImGui::SameLine();
  if (ImGui::Button("Flatten")) shownToUser(flatten());
  tooltip("T~: the tangents projected onto each loop's best-fit plane (Figure 17)");
  ImGui::SameLine();
  if (ImGui::Button("From mesh...")) openFileDialog(false);
  tooltip("T~: the boundary tangents of another shape of this mesh, same vertices (Sec. 7.4, Figures 7 and 15)");
  if (ImGui::Button("Tangent file...")) openFileDialog(true);
  tooltip("T~ from 'vertex tx ty tz' lines (as spinpaint-cli apply --boundary reads)");
  ImGui::SameLine();
  if (ImGui::Button("Export tangents...")) {
    parts_.dialogs.open("Export boundary tangents", FileDialogMode::Save, {".txt"}, doc.besideMesh("_tangents.txt"),
                        [this](const std::string& p) { shownToUser(exportTangents(p)); });
  }
  ImGui::Text("base: %s", !b.base                     ? "T (the tangents)"
                          : b.baseSource == "flatten" ? "flattened loops"
                                                      : fileName(b.baseSource).c_str());

  // Whole-loop turns: live while dragged, converged on release.
  const auto liveField = [this](const char* label, double value, float lo, float hi,
                                const std::function<Status(double, bool)>& apply) {
    float x = static_cast<float>(value);
    if (ImGui::DragFloat(label, &x, 0.25f, lo, hi, "%.1f deg", ImGuiSliderFlags_AlwaysClamp))
      warnOnFailure(parts_.messages, apply(x, ImGui::IsItemActive()));
    if (ImGui::IsItemDeactivatedAfterEdit()) finishInteraction();
  };
  liveField("twist all", b.twistAll, -180, 180,
            [this](double x, bool live) { return edit([x](BoundarySpec& s) { s.twistAll = x; }, live); });
  tooltip("turn every target about the normal: the boundary bends within the surface");
  liveField("tilt all", b.tiltAll, -89, 89,
            [this](double x, bool live) { return edit([x](BoundarySpec& s) { s.tiltAll = x; }, live); });
  tooltip("turn every target about B = N x T: the boundary leaves the surface");

  ImGui::Separator();
  ImGui::Checkbox("show loops, T (blue) and T~ (orange)", &showLines_);
  ImGui::Checkbox("edit handles with the mouse (H)", &editing_);
  tooltip("click the boundary to add a handle, drag it to turn T~ there (Shift: twist only, Ctrl: tilt only);\n"
          "between handles the turns blend along the loop by arc length; Delete removes the selected handle");
  const std::vector<BoundaryHandle>& hs = b.handles;
  if (hs.empty()) {
    ImGui::TextDisabled("no handles: the loops turn alike");
  } else if (ImGui::BeginTable("##handles", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchSame)) {
    ImGui::TableSetupColumn("#");
    ImGui::TableSetupColumn("vertex");
    ImGui::TableSetupColumn("twist");
    ImGui::TableSetupColumn("tilt");
    ImGui::TableHeadersRow();
    for (std::size_t i = 0; i < hs.size(); ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const std::string label = std::to_string(i + 1);
      if (ImGui::Selectable(label.c_str(), selected_ == static_cast<int>(i), ImGuiSelectableFlags_SpanAllColumns))
        selected_ = static_cast<int>(i);
      ImGui::TableNextColumn();
      ImGui::Text("%d", doc.mesh->vertexToObj[hs[i].vertex] + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", hs[i].twistDegrees);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", hs[i].tiltDegrees);
    }
    ImGui::EndTable();
  }
  if (selected_ >= 0 && selected_ < static_cast<int>(hs.size())) {
    const int i = selected_;
    ImGui::Text("handle %d", i + 1);
    liveField("twist", hs[i].twistDegrees, -180, 180,
              [this, i](double x, bool live) { return setHandle(i, x, handles()[i].tiltDegrees, live); });
    liveField("tilt", hs[i].tiltDegrees, -89, 89,
              [this, i](double x, bool live) { return setHandle(i, handles()[i].twistDegrees, x, live); });
    // Along the loop: the previous or next vertex of the handle's loop.
    const int l = loopOf(hs[i].vertex);
    if (l >= 0) {
      const std::vector<int>& loop = doc.mesh->boundaryLoops[l];
      const int at = static_cast<int>(std::find(loop.begin(), loop.end(), hs[i].vertex) - loop.begin());
      const int n = static_cast<int>(loop.size());
      if (ImGui::ArrowButton("##back", ImGuiDir_Left))
        warnOnFailure(parts_.messages, moveHandle(i, loop[(at + n - 1) % n]));
      ImGui::SameLine();
      if (ImGui::ArrowButton("##on", ImGuiDir_Right)) warnOnFailure(parts_.messages, moveHandle(i, loop[(at + 1) % n]));
      ImGui::SameLine();
      ImGui::Text("along loop %d (%d of %d)", l + 1, at + 1, n);
    }
    if (ImGui::Button("Delete handle (Del)")) warnOnFailure(parts_.messages, deleteHandle(i));
  }

  ImGui::Separator();
  SpinOptions& o = parts_.solve.options();
  int tangent = o.boundaryTangent == BoundaryTangent::Central ? 0 : 1;
  if (ImGui::Combo("tangent T", &tangent, "central (previous to next)\0outgoing edge (the paper)\0")) {
    o.boundaryTangent = tangent == 0 ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
    parts_.document.boundaryChanged(); // the targets turn another T
    parts_.solve.edited(false);
  }
  int edges = !o.exactBoundaryEdges ? 0 : std::isinf(o.boundaryEdgeWeight) ? 1 : 2;
  if (ImGui::Combo("new edges", &edges, "soft (Poisson)\0exact (along T~)\0weighted\0")) {
    o.exactBoundaryEdges = edges != 0;
    o.boundaryEdgeWeight = edges == 2 ? (std::isinf(o.boundaryEdgeWeight) ? 10.0 : o.boundaryEdgeWeight) : HUGE_VAL;
    parts_.solve.edited(false);
  }
  tooltip("soft: the plain Poisson solve, most conformal; exact: every new boundary tangent along T~;\n"
          "weighted: a least-squares compromise (docs/method.md, Boundary conditions)");
  if (edges == 2) {
    float w = static_cast<float>(o.boundaryEdgeWeight);
    if (ImGui::SliderFloat("edge weight", &w, 0.01f, 1000.0f, "%.2f", ImGuiSliderFlags_Logarithmic))
      o.boundaryEdgeWeight = w;
    if (ImGui::IsItemDeactivatedAfterEdit()) parts_.solve.edited(false);
  }
  if (const auto angles = edgeAngles())
    ImGui::Text("new tangents vs T~: max %.2f, mean %.2f deg", angles->first, angles->second);
  else if (b.active)
    ImGui::TextDisabled("solve to compare the new boundary with T~");
}

void BoundaryTool::openFileDialog(bool tangentFile) {
  const Document& doc = parts_.document;
  if (tangentFile)
    parts_.dialogs.open("Boundary tangent file", FileDialogMode::Open, {".txt"}, doc.folder(),
                        [this](const std::string& p) { shownToUser(loadTangentFile(p)); });
  else
    parts_.dialogs.open("Boundary target mesh", FileDialogMode::Open, kMeshExtensions, doc.folder(),
                        [this](const std::string& p) { shownToUser(targetFromMesh(p)); });
}

} // namespace spin::app
