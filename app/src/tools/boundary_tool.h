#pragma once
// Boundary editing (paper Sec. 5.7 and 7.4): on an open mesh the boundary loops are drawn over the surface with
// the tangents T (blue) and the targets T~ (orange); handles on the boundary turn T~ at their vertex — a twist
// about the normal (the boundary bends within the surface) and a tilt about B = N x T (it leaves the surface) —
// blended along the loop by arc length. With handle editing on (H), a click on the boundary adds a handle (at
// the angles the blend already has there, so nothing moves) and a drag turns it: the arrow's tip follows the
// mouse, Shift twists only, Ctrl tilts only; Delete removes the selected handle. Whole-loop controls: free, keep,
// twist all, tilt all, flatten (Figure 17), the targets of another mesh (Figures 7 and 15), a tangent file.
//
// The boundary is part of the document (Document::boundary): every edit is one undo step, sessions keep it, and
// the solve controller solves under it. A drag sends live previews, the release the converged solve.
//
// boundary_tool.cpp: the edits and the panel; boundary_tool_view.cpp: the drawing, the picking and the drag;
// boundary_tool_script.cpp: the script commands; boundary_tool_session.cpp: its section of a session.

#include "../tool.h"

#include "spin/solver/boundary_edit.h"

#include <functional>
#include <memory>
#include <optional>

namespace spin::app {

/// Up to this many boundary loops are drawn with the Boundary panel closed.
inline constexpr int kFewLoops = 8;

class BoundaryTool : public Tool {
public:
  explicit BoundaryTool(EditorParts parts);

  const char* id() const override { return "boundary"; }

  const char* title() const override { return "Boundary"; }
  int inputPriority() const override { return 10; } // before the brush: a press on a handle drags the handle
  void drawPanel() override;
  bool handleSceneInput(const SceneInput& input) override;
  bool cancelInteraction() override;
  void update() override;
  void decorate(render::DrawOptions& options) const override;
  void drawSceneOverlay() override;
  void addScriptCommands(ScriptTable& table) override;
  void meshChanged() override;
  void saveSession(nlohmann::json& section) const override;
  SessionRestore restoreSession(SessionIn& in) override;

  // === Whole-loop edits (each one undo step and a converged solve). @return a failure when there is no boundary
  Status setFree();
  Status keep();
  Status twistAll(double degrees);
  Status tiltAll(double degrees);
  Status flatten();
  /// T~ from the tangents of another immersion of the mesh: an OBJ with the same vertices (numbered alike).
  Status targetFromMesh(const std::string& path);
  /// T~ from a `vertex tx ty tz` file (vertices it leaves out keep their tangent).
  Status loadTangentFile(const std::string& path);
  /// Writes T~ of every boundary vertex (the file loadTangentFile and `spinpaint-cli apply --boundary` read).
  Status exportTangents(const std::string& path) const;

  // === Handles
  /// A handle at a boundary vertex with the angles the blend has there (the targets do not change), selected.
  /// @return its index, or -1 when the vertex is not on the boundary (an existing handle's index when it has one)
  /// `live`: the first step of an interaction (a click that may go on as a drag).
  int addHandle(int vertex, bool live = false);
  /// New angles for handle i; `live`: a step of an interaction (a preview, and no undo step of its own).
  Status setHandle(int i, double twistDegrees, double tiltDegrees, bool live = false);
  /// Moves handle i to another vertex of its loop (angles kept).
  Status moveHandle(int i, int vertex);
  Status deleteHandle(int i);
  int selected() const { return selected_; }
  void select(int i) { selected_ = i; }
  const std::vector<BoundaryHandle>& handles() const { return parts_.document.boundary.handles; }

  // === A drag of a handle in window coordinates (the arrow's tip follows the mouse)
  /// `byMouse`: the left button holds it (released, it ends); else dragTo and endDrag drive it (scripts, tests).
  bool beginDrag(int handle, float windowX, float windowY, bool byMouse = false);
  void dragTo(float windowX, float windowY, bool twistOnly = false, bool tiltOnly = false);
  void endDrag();
  bool dragging() const { return drag_.has_value(); }
  /// A scripted drag of handle `handle` along window points a[first...] (2 numbers each), one per frame.
  bool scriptDrag(int handle, const ScriptArgs& a, std::size_t first, ScriptContext& ctx, bool twistOnly = false,
                  bool tiltOnly = false);

  // === What the boundary does
  bool editingHandles() const { return editing_; }
  void setEditingHandles(bool on) { editing_ = on; }
  /// The target tangents T~ now (#V, zero inside), and T (the kind the solver uses).
  std::shared_ptr<const std::vector<Eigen::Vector3d>> targets() const;
  const Eigen::MatrixX3d& tangents() const;
  /// The largest and the mean angle (degrees) between the shown surface's boundary edges and their targets
  /// (boundaryEdgeTarget: T~ for outgoing tangents, the edge turned by its ends' mean turn for central ones);
  /// nothing without a solution or a condition.
  std::optional<std::pair<double, double>> edgeAngles() const;
  /// Window coordinates of a boundary vertex on the surface under (x, y), or the nearest handle / boundary
  /// vertex within `radius` points of (x, y) on the surface laid out there.
  int handleNear(float windowX, float windowY, float radius) const;
  int boundaryVertexNear(float windowX, float windowY, float radius) const;

private:
  /// Runs an undoable boundary edit: the state before it goes into the history (unless a live interaction
  /// already saved it), `change` edits the spec, the boundary turns active, and a solve (live: a preview) goes.
  Status edit(const std::function<void(BoundarySpec&)>& change, bool live = false);
  /// Ends a live interaction (a drag, a panel field): the converged solve.
  void finishInteraction();
  bool hasBoundary() const;
  int loopOf(int vertex) const;
  /// The positions the boundary is drawn at on a surface (the original's or the solution's).
  const Eigen::MatrixX3d& positionsOn(render::Surface surface) const;
  std::shared_ptr<const render::LineSet> lines(render::Surface surface) const;
  void openFileDialog(bool tangentFile);

  bool editing_ = false;  // handle editing with the mouse (H)
  bool showLines_ = true; // the loops, arrows and handles over the surface
  int selected_ = -1;
  int hoverHandle_ = -1, hoverVertex_ = -1;
  struct Drag {
    int handle = -1;
    render::Surface surface = render::Surface::Deformed;
    float lastX = 0, lastY = 0;
    bool moved = false;
    bool byMouse = false;
    Eigen::RowVector3d anchor = Eigen::RowVector3d::Zero(); // the handle's vertex where the drag began
    std::uint64_t pinnedRevision = 0;                       // the deformed surface last pinned to it
  };
  std::optional<Drag> drag_;
  bool liveInteraction_ = false; // a drag or a panel field being dragged: its first step saved the state
  float twistField_ = 0, tiltField_ = 0;
  // Drawn lines per surface, rebuilt when what they show changes.
  struct LineCache {
    std::uint64_t key[6] = {0, 0, 0, 0, 0, 0};
    std::shared_ptr<const render::LineSet> lines;
  };
  mutable LineCache lineCache_[3];
};

} // namespace spin::app
