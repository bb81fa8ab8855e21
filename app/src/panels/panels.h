#pragma once
// The editor's windows besides the Tools panel: each drawn by one function from the parts it shows.

#include "../document.h"
#include "../keymap.h"
#include "../messages.h"
#include "../solve_controller.h"
#include "../viewport.h"

namespace spin::app {

class ActionTable;
class SessionController;
class RecentFiles;

/// The solve's numbers (γ, residual, Q, times); `detailed` adds the set-up and the residual floor.
void drawSolveSummary(const SolveSummary& summary, bool detailed);

/// The right-hand panel: the mesh's numbers and the solve statistics.
/// The Inspector at the right of the scene; `width` is what it takes (the user resizes it from its left edge) and
/// `collapsed` whether it is folded to its title bar (then it takes no width from the scene).
void drawInspector(const Document& doc, const SolveController& solve, float right, float y, float& width, float height,
                   bool& collapsed);

/// The bottom line: a running job's progress, else the newest message; the mesh's size and the view.
/// `job` is the text of a running job that is not a solve ("" when none).
void drawStatusBar(const Document& doc, const SolveController& solve, const Viewport& viewport,
                   const Messages& messages, const std::string& job, bool& showMessages);

/// Every message, newest last.
void drawMessagesWindow(Messages& messages, bool& open);

/// The keymap and the mouse, from the one keymap table.
void drawHelpWindow(const ActionTable& actions, bool& open);

/// Edit > Preferences: the keymap preset. @return whether the user changed it (then `keymap` holds the choice).
bool drawPreferencesWindow(KeymapPreset& keymap, bool& open);

/// Labels over the scene: side-by-side captions, "not solved yet", the running solve, the colour bar's values.
void drawSceneLabels(const Document& doc, const SolveController& solve, const Viewport& viewport,
                     float framebufferScaleX);

/// The load-error alert, the unsaved-changes prompt and the recovery offer.
void drawModals(const Document& doc, Messages& messages, SessionController& session);

} // namespace spin::app
