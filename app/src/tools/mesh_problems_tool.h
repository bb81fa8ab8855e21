#pragma once
// Mesh problems and their repair (tools/mesh_problems_tool.cpp). A mesh with problems that block the solve
// (degenerate faces, non-manifold edges or vertices, inconsistent orientation) opens and draws; this panel lists
// every problem with its count and first places — a click frames the place on the surface and outlines its faces
// in red — and Repair... opens a dialog of the repair's steps (core/mesh_repair.h) with checkboxes. The repair is
// made on the file as read, is one undoable step (undo gives back the mesh as it was), and sessions keep its
// options and make it again when they open. The panel also shows the parts of a mesh of several (solved part by
// part) and what the last repair did.
//
// Scripts: `repair [weld] [largest-part] [no-orient] [keep-degenerate] [weld-tolerance T] [min-part-faces N]
// [area-threshold T]`; quantities `problems` (all problems), `parts`, `solvable`.

#include "../tool.h"

#include "spin/mesh/mesh_repair.h"

#include <functional>
#include <memory>

namespace spin::app {

class MeshProblemsTool : public Tool {
public:
  using Repair = std::function<Status(const RepairOptions&, bool inBackground)>;
  MeshProblemsTool(EditorParts parts, Repair repair);

  const char* id() const override { return "mesh_problems"; }

  const char* title() const override { return "Mesh problems"; }
  void drawPanel() override;
  void decorate(render::DrawOptions& options) const override;
  void addScriptCommands(ScriptTable& table) override;
  void meshChanged() override;

  /// Frames problem `kind`'s example `example` on the surface and outlines its faces (false: no such place).
  bool show(int kind, int example);
  RepairOptions options; // what the dialog proposes

private:
  void drawRepairDialog();
  Repair repair_;
  int shownKind_ = -1, shownExample_ = -1;
  std::shared_ptr<render::LineSet> outline_;
  bool openDialog_ = false;
};

} // namespace spin::app
