// The boundary tool's script commands:
//   boundary free | keep | flatten
//   boundary twist DEG | tilt DEG                 (every loop, on top of the handles)
//   boundary target-mesh PATH | file PATH
//   boundary tangent central|outgoing | edges soft|exact|weighted [K]
//   boundary handles on|off                       (mouse editing)
//   boundary handle add X Y Z                     (at the boundary vertex nearest to a point of the original)
//   boundary handle set I twist DEG tilt DEG      (I counts from 1; either angle may be left out)
//   boundary handle move I X Y Z | delete I
//   boundary handle drag I [twist|tilt] SX SY SX SY ...   (a drag in window coordinates, a live preview per
//                                                 step; twist or tilt only as with Shift or Ctrl)
//   export-tangents PATH
// and the quantities boundary-edge-angle-max / -mean (degrees) and boundary-handles.

#include "boundary_tool.h"

#include <cmath>

namespace spin::app {

namespace {

bool number(const std::string& s, double& x) {
  return scriptNumber(s, x) && std::isfinite(x);
}

std::string checkNumbers(const ScriptArgs& a, std::size_t from, std::size_t count, const char* what) {
  double x = 0;
  if (a.size() != from + count) return std::string(what);
  for (std::size_t i = from; i < a.size(); ++i)
    if (!number(a[i], x)) return "not a number: '" + a[i] + "'";
  return "";
}

std::string checkHandleIndex(const ScriptArgs& a) {
  double x = 0;
  if (a.size() < 3 || !number(a[2], x) || x < 1 || x != std::floor(x))
    return "a handle is numbered 1, 2, ... (as the panel lists them)";
  return "";
}

std::string checkBoundary(const ScriptArgs& a) {
  const std::string& what = a[0];
  if (what == "free" || what == "keep" || what == "flatten")
    return a.size() == 1 ? "" : "'boundary " + what + "' takes nothing more";
  if (what == "twist" || what == "tilt") return checkNumbers(a, 1, 1, "'boundary twist|tilt' takes DEG");
  if (what == "target-mesh" || what == "file") return a.size() == 2 ? "" : "'boundary " + what + "' takes a PATH";
  if (what == "tangent")
    return a.size() == 2 && (a[1] == "central" || a[1] == "outgoing") ? ""
                                                                      : "'boundary tangent' is central or outgoing";
  if (what == "edges") {
    if (a.size() == 2 && (a[1] == "soft" || a[1] == "exact")) return "";
    double k = 0;
    if (a.size() == 3 && a[1] == "weighted" && number(a[2], k) && k > 0) return "";
    return "'boundary edges' is soft, exact or weighted K (K > 0)";
  }
  if (what == "handles") {
    bool on = false;
    return a.size() == 2 && scriptOnOff(a[1], on) ? "" : "'boundary handles' takes on or off";
  }
  if (what != "handle" || a.size() < 2)
    return "boundary takes free, keep, flatten, twist, tilt, target-mesh, file, tangent, edges, handles or handle";
  const std::string& verb = a[1];
  if (verb == "add") return checkNumbers(a, 2, 3, "'boundary handle add' takes X Y Z");
  if (const std::string bad = checkHandleIndex(a); !bad.empty()) return bad;
  if (verb == "delete") return a.size() == 3 ? "" : "'boundary handle delete' takes I";
  if (verb == "move") return checkNumbers(a, 3, 3, "'boundary handle move' takes I X Y Z");
  if (verb == "set") {
    if (a.size() != 5 && a.size() != 7) return "'boundary handle set' takes I twist DEG tilt DEG";
    double x = 0;
    for (std::size_t i = 3; i + 1 < a.size(); i += 2) {
      if (a[i] != "twist" && a[i] != "tilt") return "'boundary handle set' takes twist DEG and/or tilt DEG";
      if (!number(a[i + 1], x)) return "not a number: '" + a[i + 1] + "'";
    }
    return "";
  }
  if (verb == "drag") {
    const std::size_t first = a.size() > 3 && (a[3] == "twist" || a[3] == "tilt") ? 4 : 3;
    if (a.size() < first + 4 || (a.size() - first) % 2 != 0)
      return "'boundary handle drag' takes I, optionally twist or tilt, and at least two points X Y";
    double x = 0;
    for (std::size_t i = first; i < a.size(); ++i)
      if (!number(a[i], x)) return "not a number: '" + a[i] + "'";
    return "";
  }
  return "'boundary handle' takes add, set, move, delete or drag";
}

Eigen::Vector3d point(const ScriptArgs& a, std::size_t from) {
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) number(a[from + k], p[k]);
  return p;
}

} // namespace

void BoundaryTool::addScriptCommands(ScriptTable& table) {
  table.add("boundary", {1, -1, checkBoundary, [this](const ScriptArgs& a, ScriptContext& ctx) {
                           const std::string& what = a[0];
                           double x = 0;
                           if (what == "free") return ctx.check(setFree());
                           if (what == "keep") return ctx.check(keep());
                           if (what == "flatten") return ctx.check(flatten());
                           if (what == "twist" || what == "tilt") {
                             number(a[1], x);
                             return ctx.check(what == "twist" ? twistAll(x) : tiltAll(x));
                           }
                           if (what == "target-mesh") return ctx.check(targetFromMesh(ctx.resolve(a[1])));
                           if (what == "file") return ctx.check(loadTangentFile(ctx.resolve(a[1])));
                           SpinOptions& o = parts_.solve.options();
                           if (what == "tangent") {
                             o.boundaryTangent =
                                 a[1] == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
                             parts_.document.boundaryChanged();
                             return true;
                           }
                           if (what == "edges") {
                             o.exactBoundaryEdges = a[1] != "soft";
                             o.boundaryEdgeWeight = HUGE_VAL;
                             if (a[1] == "weighted") number(a[2], o.boundaryEdgeWeight);
                             return true;
                           }
                           if (what == "handles") {
                             scriptOnOff(a[1], editing_);
                             return true;
                           }
                           // boundary handle ...
                           const std::string& verb = a[1];
                           if (!hasBoundary()) return ctx.fail("the mesh has no boundary");
                           if (verb == "add") {
                             const int v = nearestBoundaryVertex(*parts_.document.mesh, point(a, 2));
                             return addHandle(v) >= 0 ? true : ctx.fail("no boundary vertex found");
                           }
                           number(a[2], x);
                           const int i = static_cast<int>(x) - 1;
                           if (i >= static_cast<int>(handles().size()))
                             return ctx.fail("there is no boundary handle " + a[2] + " (there are " +
                                             std::to_string(handles().size()) + ")");
                           if (verb == "delete") return ctx.check(deleteHandle(i));
                           if (verb == "move") {
                             return ctx.check(moveHandle(i, nearestBoundaryVertex(*parts_.document.mesh, point(a, 3))));
                           }
                           if (verb == "set") {
                             double twist = handles()[i].twistDegrees, tilt = handles()[i].tiltDegrees;
                             for (std::size_t k = 3; k + 1 < a.size(); k += 2)
                               number(a[k + 1], a[k] == "twist" ? twist : tilt);
                             return ctx.check(setHandle(i, twist, tilt));
                           }
                           // drag
                           const bool only = a.size() > 3 && (a[3] == "twist" || a[3] == "tilt");
                           return scriptDrag(i, a, only ? 4 : 3, ctx, only && a[3] == "twist", only && a[3] == "tilt");
                         }});
  table.add("export-tangents", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                                  return ctx.check(exportTangents(ctx.resolve(a[0])));
                                }});
  const auto angles = [this](bool worst) {
    return [this, worst](std::string& why) -> std::optional<double> {
      const auto a = edgeAngles();
      if (!a) {
        why = hasBoundary() ? "no solution under a boundary condition to measure the boundary of"
                            : "the mesh has no boundary";
        return std::nullopt;
      }
      return worst ? a->first : a->second;
    };
  };
  table.addQuantity("boundary-edge-angle-max", angles(true));
  table.addQuantity("boundary-edge-angle-mean", angles(false));
  table.addQuantity("boundary-handles",
                    [this](std::string&) -> std::optional<double> { return static_cast<double>(handles().size()); });
  table.addQuantity("boundary-active",
                    [this](std::string&) -> std::optional<double> { return parts_.document.boundary.active ? 1 : 0; });
}

} // namespace spin::app
