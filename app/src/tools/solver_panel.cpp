#include "solver_panel.h"

#include "../actions.h"
#include "../panels/panels.h"
#include "../ui_widgets.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace spin::app {

SolverPanel::SolverPanel(EditorParts parts) : Tool(parts) {}

namespace {
const std::vector<const char*> kBoundaries = {"free", "keep", "rotate"};
} // namespace

void SolverPanel::saveSession(nlohmann::json& section) const {
  const SpinOptions& o = parts_.solve.options();
  const int boundary = o.boundary == BoundaryCondition::Keep ? 1 : o.boundary == BoundaryCondition::Rotate ? 2 : 0;
  section = {{"variant", variantName(o.variant)},
             {"placement", placementName(o.placement)},
             {"tolerance", o.tolerance},
             {"max_iterations", o.maxIterations},
             {"boundary", kBoundaries[boundary]},
             {"rotate_degrees", o.rotateDegrees},
             {"boundary_tangent", boundaryTangentName(o.boundaryTangent)},
             {"boundary_edges", !o.exactBoundaryEdges              ? "soft"
                                : std::isinf(o.boundaryEdgeWeight) ? "exact"
                                                                   : "weighted"},
             {"boundary_edge_weight", std::isinf(o.boundaryEdgeWeight) ? 0.0 : o.boundaryEdgeWeight},
             {"auto_solve", parts_.solve.autoSolve()}};
}

SessionRestore SolverPanel::restoreSession(SessionIn& in) {
  SpinOptions o;
  bool autoSolve = true;
  std::string variant, placement;
  in.string("variant", variant);
  if (!variant.empty() && !parseVariant(variant, o.variant))
    in.fail(in.name("variant"), "is \"" + variant + "\", not " + variantList());
  in.string("placement", placement);
  if (!placement.empty() && !parsePlacement(placement, o.placement))
    in.fail(in.name("placement"), "is \"" + placement + "\", not a known placement");
  in.number("tolerance", o.tolerance, kMinTolerance, kMaxTolerance); // what the panel offers
  in.integer("max_iterations", o.maxIterations, 1, 1000000);
  int boundary = 0;
  in.choice("boundary", kBoundaries, boundary);
  o.boundary = boundary == 1   ? BoundaryCondition::Keep
               : boundary == 2 ? BoundaryCondition::Rotate
                               : BoundaryCondition::Free;
  in.number("rotate_degrees", o.rotateDegrees, -1e6, 1e6);
  std::string tangent, edges;
  in.string("boundary_tangent", tangent);
  if (tangent == "outgoing" || tangent == "central")
    o.boundaryTangent = tangent == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
  else if (!tangent.empty())
    in.fail(in.name("boundary_tangent"), "is \"" + tangent + "\", not central or outgoing");
  in.string("boundary_edges", edges);
  if (edges == "soft" || edges == "exact" || edges == "weighted") {
    o.exactBoundaryEdges = edges != "soft";
    double weight = 0;
    in.number("boundary_edge_weight", weight, 0, 1e12);
    o.boundaryEdgeWeight = edges == "weighted" && weight > 0 ? weight : HUGE_VAL;
  } else if (!edges.empty()) {
    in.fail(in.name("boundary_edges"), "is \"" + edges + "\", not soft, exact or weighted");
  }
  in.boolean("auto_solve", autoSolve);
  return [this, o, autoSolve] {
    parts_.solve.options() = o;
    parts_.solve.autoSolve() = autoSolve;
  };
}

void SolverPanel::drawPanel() {
  SolveController& solve = parts_.solve;
  SpinOptions& o = solve.options();
  if (ImGui::BeginCombo("variant", variantName(o.variant))) {
    for (const VariantInfo& v : variantTable()) {
      if (ImGui::Selectable(v.name, o.variant == v.id)) o.variant = v.id;
      tooltip(v.eigenproblem);
    }
    ImGui::EndCombo();
  }
  static const std::string help = [] {
    std::string h;
    for (const VariantInfo& v : variantTable()) h += (h.empty() ? "" : "\n") + std::string(v.name) + ": " + v.summary;
    return h;
  }();
  tooltip(help.c_str());
  if (ImGui::BeginCombo("placement", placementName(o.placement))) {
    for (Placement p : {Placement::Original, Placement::Unit})
      if (ImGui::Selectable(placementName(p), o.placement == p)) o.placement = p;
    ImGui::EndCombo();
  }
  // The tolerance by its decade, 1e-2 ... 1e-14: a slider over the exponent (a logarithmic slider over the value
  // with a "%.0e" format rounds its steps to whole units and jumped to 10 on a click).
  int exponent = static_cast<int>(std::lround(-std::log10(std::clamp(o.tolerance, kMinTolerance, kMaxTolerance))));
  if (ImGui::SliderInt("tolerance", &exponent, 2, 14, "1e-%d", ImGuiSliderFlags_AlwaysClamp))
    o.tolerance = std::pow(10.0, -std::clamp(exponent, 2, 14));
  tooltip(("the relative residual at which the eigen solve stops: " + format("%.3g", o.tolerance)).c_str());
  ImGui::SliderInt("max solves", &o.maxIterations, 1, 1000, "%d", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("auto-solve on changes", &solve.autoSolve());

  const ActionTable& actions = parts_.actions;
  ImGui::BeginDisabled(!actions.enabled("solve.run"));
  if (ImGui::Button("Solve (Space)", ImVec2(140, 0))) actions.run("solve.run");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!solve.solving());
  if (ImGui::Button("Cancel (Esc)")) solve.cancel();
  ImGui::EndDisabled();

  if (solve.solving()) {
    const char* spinner = "|/-\\";
    const int tick = static_cast<int>(ImGui::GetTime() * 8.0) % 4;
    ImGui::Text("%c %s", spinner[tick], progressText(solve.progress()).c_str());
  } else if (!solve.lastError().empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
    ImGui::TextWrapped("Solve failed: %s", solve.lastError().c_str());
    ImGui::PopStyleColor();
    if (solve.last().valid) ImGui::TextDisabled("showing the last good solution");
  } else if (!solve.last().valid) {
    ImGui::TextDisabled(parts_.document.loaded() ? "not solved yet" : "open a mesh (File > Open, or drop an .obj)");
  }
  if (solve.last().valid) drawSolveSummary(solve.last(), false);
  if (parts_.document.loaded()) {
    const std::string note = freeBoundaryNote(*parts_.document.mesh, o);
    if (!note.empty()) hint((note + ": the Boundary panel's Keep prescribes the tangents there").c_str());
  }
}

void SolverPanel::addScriptCommands(ScriptTable& table) {
  SolveController& solve = parts_.solve;
  table.add("variant", {1, 1, nullptr, [&solve](const ScriptArgs& a, ScriptContext& ctx) {
                          EigenVariant v;
                          if (!parseVariant(a[0], v)) return ctx.fail("the variant is " + variantList());
                          solve.options().variant = v;
                          return true;
                        }});
  table.add("tolerance", {1, 1,
                          [](const ScriptArgs& a) {
                            double x = 0;
                            return scriptNumber(a[0], x) && x >= kMinTolerance && x <= kMaxTolerance
                                       ? ""
                                       : "the tolerance is a number from 1e-14 to 1e-2";
                          },
                          [&solve](const ScriptArgs& a, ScriptContext&) {
                            scriptNumber(a[0], solve.options().tolerance);
                            return true;
                          }});
  table.add("auto-solve", {1, 1,
                           [](const ScriptArgs& a) {
                             bool flag = false;
                             return scriptOnOff(a[0], flag) ? "" : "auto-solve takes on or off";
                           },
                           [&solve](const ScriptArgs& a, ScriptContext&) {
                             scriptOnOff(a[0], solve.autoSolve());
                             return true;
                           }});
  // The last solve's numbers.
  const auto solved = [&solve](const char* key, std::string& why, double value) -> std::optional<double> {
    if (solve.last().valid) return value;
    why = std::string("nothing solved yet to expect ") + key + " of";
    return std::nullopt;
  };
  table.addQuantity("qmean",
                    [&solve, solved](std::string& why) { return solved("qmean", why, solve.last().result.qMean); });
  table.addQuantity("qmax",
                    [&solve, solved](std::string& why) { return solved("qmax", why, solve.last().result.qMax); });
  table.addQuantity("residual", [&solve, solved](std::string& why) {
    return solved("residual", why, solve.last().result.eigenResidual);
  });
  table.addQuantity("iterations", [&solve, solved](std::string& why) {
    return solved("iterations", why, solve.last().result.iterations);
  });
  table.addQuantity("previews", [&solve](std::string&) -> std::optional<double> { return solve.previewsShown(); });
  table.addQuantity("solved",
                    [this](std::string&) -> std::optional<double> { return parts_.document.hasDeformed ? 1 : 0; });
  table.addQuantity("converged", [&solve](std::string&) -> std::optional<double> {
    return solve.last().valid && solve.last().result.converged ? 1 : 0;
  });
}

} // namespace spin::app
