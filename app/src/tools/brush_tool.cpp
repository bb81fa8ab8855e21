#include "brush_tool.h"

#include "../actions.h"
#include "../keys.h"
#include "../ui_widgets.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace spin::app {

namespace {
// The radius, relative to the mesh's bounding radius: the slider, [ ], F and scripts stay within these.
constexpr double kMinRadius = 0.001, kMaxRadius = 2.0;
constexpr double kMinStrength = 1e-4; // the strength slider's range: up to 10 (rho x R per dab) or 1 (a blend)
} // namespace

BrushTool::BrushTool(EditorParts parts) : Tool(parts) {
  ActionTable& a = parts_.actions;
  a.define("brush.toggle", {"Brush",
                            nullptr,
                            [this] { enabled_ = !enabled_; },
                            "",
                            {{GLFW_KEY_B, false, false, "B"}},
                            "brush on / off (left-drag paints rho)"});
  a.define("brush.smaller", {"Brush smaller",
                             nullptr,
                             [this] { brush_.radius = std::max(kMinRadius, brush_.radius / 1.2); },
                             "",
                             {{GLFW_KEY_LEFT_BRACKET, false, false, "["}},
                             "brush radius smaller"});
  a.define("brush.larger", {"Brush larger",
                            nullptr,
                            [this] { brush_.radius = std::min(kMaxRadius, brush_.radius * 1.2); },
                            "",
                            {{GLFW_KEY_RIGHT_BRACKET, false, false, "]"}},
                            "brush radius larger"});
  // F (Shift+F in the Blender keymap): the radius (strength) follows the mouse until a click; the key again
  // keeps it.
  const auto adjust = [this](bool strength) {
    return [this, strength] {
      if (adjustingRadius_ || adjustingStrength_) {
        adjustingRadius_ = adjustingStrength_ = false;
      } else if (ImGui::GetCurrentContext()) {
        (strength ? adjustingStrength_ : adjustingRadius_) = true;
        adjustStartX_ = ImGui::GetIO().MousePos.x;
        adjustStartRadius_ = brush_.radius;
        adjustStartStrength_ = brush_.strength;
        enabled_ = true;
      }
    };
  };
  a.define("brush.adjust_radius", {"Set the brush radius with the mouse",
                                   nullptr,
                                   adjust(false),
                                   "",
                                   {{GLFW_KEY_F, false, false, "F"}},
                                   "brush radius follows the mouse; click sets it, Esc restores it"});
  // No key by default: the Blender preset binds Shift+F (keymap.cpp).
  a.define("brush.adjust_strength", {"Set the brush strength with the mouse",
                                     nullptr,
                                     adjust(true),
                                     "",
                                     {},
                                     "brush strength follows the mouse; click sets it, Esc restores it"});
}

void BrushTool::meshChanged() {
  hover_.reset();
  stroking_ = false;
  parts_.document.liveEdit = false;
}

double BrushTool::modelRadius() const {
  return parts_.document.modelRadius();
}

namespace {
bool addsRho(BrushMode m) {
  return m == BrushMode::Raise || m == BrushMode::Lower;
}
} // namespace

double BrushTool::maxStrength() const {
  return addsRho(brush_.mode) ? 10.0 : 1.0;
}

Brush BrushTool::absolute() const {
  const double r = modelRadius();
  Brush b = brush_;
  b.radius *= r;
  b.value /= r;
  return b; // the strength is made absolute per stroke (strokeBrush), once its mode is known
}

// Sessions hold the brush in the mesh's units (a session is of one mesh); the tool keeps it relative.
namespace {
const std::vector<const char*> kFalloffs = {"smooth", "linear", "constant", "sharp"};
} // namespace

void BrushTool::saveSession(nlohmann::json& section) const {
  Brush b = absolute();
  if (addsRho(b.mode)) b.strength /= modelRadius();
  section = {{"enabled", enabled_},
             {"mode", brushModeName(b.mode)},
             {"falloff", kFalloffs[static_cast<int>(b.falloff)]},
             {"radius", b.radius},
             {"strength", b.strength},
             {"value", b.value},
             {"spacing", b.spacing},
             {"mirror", {b.mirror[0], b.mirror[1], b.mirror[2]}}};
}

SessionRestore BrushTool::restoreSession(SessionIn& in) {
  Brush b;
  bool enabled = false;
  in.boolean("enabled", enabled);
  std::string mode;
  in.string("mode", mode);
  if (!mode.empty() && !parseBrushMode(mode, b.mode))
    in.fail(in.name("mode"), "is \"" + mode + "\", not one of the known names");
  int falloff = static_cast<int>(b.falloff);
  in.choice("falloff", kFalloffs, falloff);
  b.falloff = static_cast<Falloff>(falloff);
  in.number("radius", b.radius, 1e-9, 1e9);
  in.number("strength", b.strength, -1e6, 1e6);
  in.number("value", b.value, -1e6, 1e6);
  in.number("spacing", b.spacing, 1e-3, 100);
  if (const nlohmann::json* m = in.find("mirror")) {
    if (!m->is_array() || m->size() != 3 || !(*m)[0].is_boolean() || !(*m)[1].is_boolean() || !(*m)[2].is_boolean())
      in.fail(in.name("mirror"), "is not an array of 3 booleans");
    else
      for (int i = 0; i < 3; ++i) b.mirror[i] = (*m)[static_cast<std::size_t>(i)].get<bool>();
  }
  // The session holds the brush in the mesh's units; the tool keeps it relative to the mesh it opens with.
  return [this, b, enabled] {
    const double r = modelRadius();
    brush_ = b;
    brush_.radius /= r;
    brush_.value *= r;
    if (addsRho(b.mode)) brush_.strength *= r;
    enabled_ = enabled;
  };
}

// === Painting

Brush BrushTool::strokeBrush() const {
  Brush b = absolute();
  if (!ImGui::GetCurrentContext()) return b;
  const ImGuiIO& io = ImGui::GetIO();
  const bool masking = b.mode == BrushMode::Mask || b.mode == BrushMode::Unmask;
  if (io.KeyShift && !masking)
    b.mode = BrushMode::Smooth;
  else if (io.KeyCtrl && b.mode == BrushMode::Raise)
    b.mode = BrushMode::Lower;
  else if (io.KeyCtrl && b.mode == BrushMode::Lower)
    b.mode = BrushMode::Raise;
  else if (io.KeyCtrl && b.mode == BrushMode::Mask)
    b.mode = BrushMode::Unmask;
  else if (io.KeyCtrl && b.mode == BrushMode::Unmask)
    b.mode = BrushMode::Mask;
  return b;
}

bool BrushTool::paintAt(float windowX, float windowY) {
  if (!parts_.document.painter) return false;
  const std::optional<SurfaceHit> hit = parts_.viewport.pick(windowX, windowY);
  if (!hit) return false;
  return strokeTo(hit->point, hit->face);
}

bool BrushTool::paintAtSurface(const Eigen::Vector3d& point) {
  const Document& doc = parts_.document;
  if (!doc.loaded() || !doc.painter || !point.allFinite()) return false;
  return strokeTo(point, -1);
}

bool BrushTool::strokeTo(const Eigen::Vector3d& point, int seedFace) {
  Document& doc = parts_.document;
  if (!doc.mesh->solvable()) { // painting waits for a repair (said once per mesh)
    if (warnedVersion_ != doc.meshVersion)
      parts_.messages.warning("painting waits for a repair of the mesh: Mesh problems > Repair...");
    warnedVersion_ = doc.meshVersion;
    return false;
  }
  if (doc.rho.size() != doc.mesh->nFaces()) doc.rho = Eigen::VectorXd::Zero(doc.mesh->nFaces());
  if (!stroking_) {
    stroke_ = strokeBrush(); // the modifiers at the start of a stroke hold for all of it
    if (modeOverride_) stroke_.mode = *modeOverride_;
    // rho x R per dab when the stroke adds rho (Ctrl and Shift may have changed the mode); a fraction otherwise.
    if (addsRho(stroke_.mode) && addsRho(brush_.mode)) stroke_.strength = brush_.strength / modelRadius();
    spacer_.reset();
  }
  const bool masking = stroke_.mode == BrushMode::Mask || stroke_.mode == BrushMode::Unmask;
  const double step = std::max(stroke_.spacing, 0.01) * stroke_.radius;
  const std::vector<Eigen::Vector3d> centres = spacer_.next(point, step);
  if (centres.empty()) return stroking_; // too close to the last dab: nothing to do yet
  if (!stroking_) doc.beginEdit();       // one undo step per stroke
  stroking_ = true;
  doc.liveEdit = true;
  if (masking && doc.mask.size() != doc.mesh->nFaces()) doc.mask = Eigen::VectorXd::Zero(doc.mesh->nFaces());
  Eigen::VectorXd& target = masking ? doc.mask : doc.rho; // the mask brush paints the mask
  bool changed = false;
  for (const Eigen::Vector3d& c : centres)
    changed |= !doc.painter->dabAt(c, (c - point).norm() == 0 ? seedFace : -1, stroke_, target).empty();
  if (!changed) return true;
  if (masking) {
    doc.maskChanged();
    parts_.viewport.noteMotion();
    return true;
  }
  doc.rhoChanged();
  parts_.solve.edited(true);
  parts_.viewport.noteMotion(); // a large mesh draws its stand-in while the stroke goes on
  return true;
}

void BrushTool::endStroke() {
  if (!stroking_) return;
  stroking_ = false;
  parts_.document.liveEdit = false;
  spacer_.reset();
  if (stroke_.mode != BrushMode::Mask && stroke_.mode != BrushMode::Unmask)
    parts_.solve.edited(false); // converge when the stroke ends
}

std::optional<Eigen::Vector3d> BrushTool::snapToSurface(const Eigen::Vector3d& p) const {
  const Document& doc = parts_.document;
  if (!doc.painter || !p.allFinite()) return std::nullopt;
  return doc.painter->snap(p);
}

// === Input and drawing

bool BrushTool::cancelInteraction() {
  if (!adjustingRadius_ && !adjustingStrength_) return false;
  brush_.radius = adjustStartRadius_;
  brush_.strength = adjustStartStrength_;
  adjustingRadius_ = adjustingStrength_ = false;
  return true;
}

bool BrushTool::handleSceneInput(const SceneInput& in) {
  const ImGuiIO& io = in.io;
  // F: the radius follows the mouse (right = larger) until a click; Esc or the right button restores it.
  if (adjustingRadius_ || adjustingStrength_) {
    const double factor = std::exp((io.MousePos.x - adjustStartX_) / 150.0);
    if (adjustingRadius_) brush_.radius = std::clamp(adjustStartRadius_ * factor, kMinRadius, kMaxRadius);
    if (adjustingStrength_) brush_.strength = std::clamp(adjustStartStrength_ * factor, kMinStrength, maxStrength());
    if (ImGui::IsMouseClicked(0) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      adjustingRadius_ = adjustingStrength_ = false;
    } else if (ImGui::IsMouseClicked(1) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      cancelInteraction();
    }
    return true;
  }
  // The ring follows the surface point under the cursor (the radius drag keeps it where F was pressed).
  if (enabled_ && in.overScene && !in.cameraDragging) {
    const std::optional<SurfaceHit> h = parts_.viewport.pick(io.MousePos.x, io.MousePos.y);
    hover_ = h ? std::optional<Eigen::Vector3d>(h->point) : std::nullopt;
  } else {
    hover_.reset();
  }
  // Painting: left button with the brush on (Ctrl inverts, Shift smooths; middle pans, Alt+left orbits).
  if (enabled_ && !in.cameraDragging) {
    if (in.overScene && io.MouseDown[0] && !io.KeyAlt) {
      if (ImGui::IsMouseClicked(0) || io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)
        paintAt(io.MousePos.x, io.MousePos.y);
      return true;
    }
    if (stroking_ && !io.MouseDown[0]) endStroke();
  }
  return false;
}

void BrushTool::decorate(render::DrawOptions& o) const {
  if (!enabled_ || !hover_) return;
  // Green raises, purple lowers (the rho view's colours), white for the other modes; Ctrl/Shift as they paint.
  const BrushMode mode = stroking_ ? stroke_.mode : strokeBrush().mode;
  const float raise[3] = {0.16f, 0.75f, 0.35f}, lower[3] = {0.62f, 0.25f, 0.80f}, other[3] = {0.95f, 0.95f, 0.95f};
  const float mask[3] = {0.25f, 0.55f, 1.0f};
  const float* c = mode == BrushMode::Raise                               ? raise
                   : mode == BrushMode::Lower                             ? lower
                   : mode == BrushMode::Mask || mode == BrushMode::Unmask ? mask
                                                                          : other;
  if (mode == BrushMode::Set) c = brush_.value > 0 ? raise : brush_.value < 0 ? lower : other;
  render::SurfaceCircle ring; // on the original surface, with a light tint inside
  ring.radius = static_cast<float>(brush_.radius * modelRadius());
  for (int k = 0; k < 3; ++k) ring.center[k] = static_cast<float>((*hover_)[k]), ring.color[k] = c[k];
  o.circles.push_back(ring);
}

void BrushTool::drawSceneOverlay() {
  // Off the surface: a ring at the cursor, the radius at the orbit target's depth.
  const ImGuiIO& io = ImGui::GetIO();
  const Rect& scene = parts_.viewport.sceneRect();
  if (!enabled_ || !parts_.document.loaded() || hover_ || !scene.contains(io.MousePos.x, io.MousePos.y)) return;
  const float pixels = static_cast<float>(brush_.radius * modelRadius()) * parts_.viewport.pointsPerUnit();
  const ImU32 ring = brush_.mode == BrushMode::Raise   ? IM_COL32(40, 170, 80, 230)
                     : brush_.mode == BrushMode::Lower ? IM_COL32(140, 60, 180, 230)
                                                       : IM_COL32(240, 240, 240, 200);
  ImGui::GetBackgroundDrawList()->AddCircle(io.MousePos, std::max(pixels, 3.0f), ring, 48, 2.0f);
}

void BrushTool::drawPanel() {
  ImGui::Checkbox("paint with the left button (B)", &enabled_);
  // The modes in the order of the combo (the enum's order is the session's, kept stable).
  const BrushMode modes[] = {BrushMode::Raise, BrushMode::Lower, BrushMode::Smooth, BrushMode::Sharpen,
                             BrushMode::Erase, BrushMode::Set,   BrushMode::Mask};
  if (ImGui::BeginCombo("mode", brushModeName(brush_.mode))) {
    for (BrushMode m : modes)
      if (ImGui::Selectable(brushModeName(m), brush_.mode == m)) brush_.mode = m;
    ImGui::EndCombo();
  }
  tooltip("raise / lower: add or remove rho; smooth / sharpen: the low-pass / unsharp filter under the brush "
          "(diffusion radius a quarter of the brush's); erase: towards 0; set: towards a value; mask: paints the "
          "mask where filters and Reset act (Ctrl removes)");
  const char* falloffs[] = {"smooth", "linear", "constant", "sharp"};
  int falloff = static_cast<int>(brush_.falloff);
  if (ImGui::Combo("falloff", &falloff, falloffs, 4)) brush_.falloff = static_cast<Falloff>(falloff);
  // Relative sizes (x the mesh's radius R), the mesh's units beside them.
  const double r = modelRadius();
  float radius = static_cast<float>(brush_.radius), strength = static_cast<float>(brush_.strength);
  if (ImGui::SliderFloat("radius", &radius, static_cast<float>(kMinRadius), static_cast<float>(kMaxRadius), "%.3g x R",
                         ImGuiSliderFlags_Logarithmic) &&
      radius > 0)
    brush_.radius = radius;
  tooltip(("the brush's radius as a fraction of the model's bounding radius R = " + format("%.4g", r) + ":\n" +
           format("%.4g", brush_.radius * r) + " in the mesh's units")
              .c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("%.3g", brush_.radius * r);
  if (addsRho(brush_.mode)) {
    if (ImGui::SliderFloat("strength", &strength, 1e-4f, 10.0f, "%.3g", ImGuiSliderFlags_Logarithmic) && strength > 0)
      brush_.strength = strength;
    tooltip(format("rho x R added per dab at the centre (dimensionless): %.4g per unit of the mesh's length",
                   brush_.strength / r)
                .c_str());
  } else if (ImGui::SliderFloat("strength", &strength, 0.0f, 1.0f, "%.2f")) {
    brush_.strength = strength;
  }
  ImGui::Checkbox("mirror x", &brush_.mirror[0]);
  ImGui::SameLine();
  ImGui::Checkbox("y", &brush_.mirror[1]);
  ImGui::SameLine();
  ImGui::Checkbox("z", &brush_.mirror[2]);
  float spacing = static_cast<float>(brush_.spacing);
  if (ImGui::SliderFloat("spacing", &spacing, 0.02f, 2.0f, "%.2f x radius", ImGuiSliderFlags_Logarithmic))
    brush_.spacing = spacing;
  if (brush_.mode == BrushMode::Set) {
    float value = static_cast<float>(brush_.value);
    if (ImGui::SliderFloat("value", &value, -5.0f, 5.0f, "%.3g (rho x R)")) brush_.value = value;
    tooltip(format("the rho painted towards, as rho x R: %.4g per unit of the mesh", brush_.value / r).c_str());
  }
  hint("live preview while stroking, converged solve on release");
  const ActionTable& actions = parts_.actions;
  ImGui::BeginDisabled(!actions.enabled("edit.undo"));
  if (ImGui::Button("Undo (Ctrl+Z)")) actions.run("edit.undo");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!actions.enabled("edit.redo"));
  if (ImGui::Button("Redo (Ctrl+Y)")) actions.run("edit.redo");
  ImGui::EndDisabled();
}

// === Script

namespace {

// radius, strength and value are in the mesh's units (rho per dab, rho); size, strength-relative and
// value-relative are the same relative to the mesh's bounding radius R (x R, rho x R, rho x R).
bool isNumericKey(const std::string& key) {
  return key == "radius" || key == "strength" || key == "value" || key == "spacing" || key == "size" ||
         key == "strength-relative" || key == "value-relative";
}

std::string checkBrush(const ScriptArgs& a) {
  if (a.size() % 2 != 0) return "'brush' takes KEY VALUE pairs";
  double x = 0;
  bool flag = false;
  for (std::size_t i = 0; i < a.size(); i += 2) {
    const std::string &key = a[i], &value = a[i + 1];
    if (key != "mode" && key != "falloff" && key != "mirror" && key != "enabled" && !isNumericKey(key))
      return "unknown brush setting '" + key + "'";
    if (isNumericKey(key) && !scriptNumber(value, x)) return key + " is not a number: '" + value + "'";
    if ((key == "radius" || key == "spacing" || key == "size") && !(x > 0)) return key + " must be > 0";
    if (key == "enabled" && !scriptOnOff(value, flag)) return key + " takes on or off";
    BrushMode mode;
    if (key == "mode" && !parseBrushMode(value, mode))
      return "the brush mode is raise, lower, smooth, sharpen, erase, set, mask or unmask";
    if (key == "falloff" && value != "smooth" && value != "linear" && value != "constant" && value != "sharp")
      return "the falloff is smooth, linear, constant or sharp";
    if (key == "mirror" && value != "none" && value.find_first_not_of("xyz") != std::string::npos)
      return "mirror takes none or some of x, y, z (e.g. xz)";
  }
  return "";
}

std::string checkStroke(const ScriptArgs& a) {
  const std::string& space = a[0];
  const std::size_t per = space == "surface" ? 3 : space == "screen" ? 2 : 0;
  if (per == 0) return "a stroke is 'stroke surface X Y Z ...' or 'stroke screen X Y ...'";
  if ((a.size() - 1) % per != 0) return "the points of a " + space + " stroke have " + std::to_string(per) + " numbers";
  double x = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (!scriptNumber(a[i], x)) return "a coordinate is not a number: '" + a[i] + "'";
  return "";
}

} // namespace

bool BrushTool::scriptStroke(const ScriptArgs& a, std::size_t first, bool surface, std::optional<BrushMode> mode,
                             ScriptContext& ctx) {
  if (!parts_.document.loaded()) return ctx.fail("open a mesh first");
  if (ctx.start()) {
    // The path, resampled: on the surface every quarter of the dab spacing (each sample snapped to the surface,
    // so a chord between far-apart points does not cut through the mesh); on screen every 3 points.
    const std::size_t per = surface ? 3 : 2;
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = first; i + per - 1 < a.size(); i += per) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < per; ++k) scriptNumber(a[i + k], p[static_cast<int>(k)]);
      points.push_back(p);
    }
    const double step = surface ? std::max(brush_.spacing * brush_.radius * modelRadius() / 4, 1e-12) : 3.0;
    ctx.samples.push_back(points[0]);
    for (std::size_t i = 1; i < points.size(); ++i) {
      const Eigen::Vector3d d = points[i] - points[i - 1];
      const int n = std::min(100000, std::max(1, static_cast<int>(std::ceil(d.norm() / step))));
      for (int k = 1; k <= n; ++k) ctx.samples.push_back(points[i - 1] + (static_cast<double>(k) / n) * d);
    }
    if (ctx.samples.size() > 200000) return ctx.fail("the stroke is too long (more than 200000 samples)");
  }
  // One sample per frame, as a dragged cursor: the live previews run in between.
  modeOverride_ = mode;
  if (ctx.sample < ctx.samples.size()) {
    const Eigen::Vector3d& p = ctx.samples[ctx.sample++];
    if (surface) {
      const std::optional<Eigen::Vector3d> q = snapToSurface(p);
      if (q) paintAtSurface(*q);
    } else {
      paintAt(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
    if (ctx.sample < ctx.samples.size()) return false;
  }
  const bool painted = stroking_;
  endStroke();
  modeOverride_.reset();
  return painted ? true : ctx.fail("the stroke did not touch the surface");
}

void BrushTool::addScriptCommands(ScriptTable& table) {
  table.add("brush", {2, -1, checkBrush, [this](const ScriptArgs& a, ScriptContext&) {
                        double x = 0;
                        const double r = modelRadius();
                        for (std::size_t i = 0; i + 1 < a.size(); i += 2)            // the mode first: it says what a
                          if (a[i] == "mode") parseBrushMode(a[i + 1], brush_.mode); // strength means
                        for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
                          const std::string &key = a[i], &value = a[i + 1];
                          scriptNumber(value, x);
                          if (key == "radius") brush_.radius = x / r;
                          if (key == "size") brush_.radius = x;
                          if (key == "strength") brush_.strength = addsRho(brush_.mode) ? x * r : x;
                          if (key == "strength-relative") brush_.strength = x;
                          if (key == "value") brush_.value = x * r;
                          if (key == "value-relative") brush_.value = x;
                          if (key == "spacing") brush_.spacing = x;
                          if (key == "enabled") scriptOnOff(value, enabled_);
                          if (key == "falloff")
                            brush_.falloff = value == "smooth"     ? Falloff::Smooth
                                             : value == "linear"   ? Falloff::Linear
                                             : value == "constant" ? Falloff::Constant
                                                                   : Falloff::Sharp;
                          if (key == "mirror")
                            for (int axis = 0; axis < 3; ++axis)
                              brush_.mirror[axis] = value.find(static_cast<char>('x' + axis)) != std::string::npos;
                        }
                        return true;
                      }});
  table.addQuantity("brush-radius", [this](std::string&) -> std::optional<double> { return absolute().radius; });
  table.addQuantity("brush-size", [this](std::string&) -> std::optional<double> { return brush_.radius; });
  table.addQuantity("brush-strength", [this](std::string&) -> std::optional<double> {
    return addsRho(brush_.mode) ? brush_.strength / modelRadius() : brush_.strength;
  });
  table.add("stroke", {3, -1, checkStroke, [this](const ScriptArgs& a, ScriptContext& ctx) {
                         return scriptStroke(a, 1, a[0] == "surface", std::nullopt, ctx);
                       }});
}

} // namespace spin::app
