// spinpaint-cli repair: the mesh repaired so that it can be solved (mesh_repair.h), written as an OBJ that says
// in its header what was done, with a JSON report of each step's counts and the problems before and after.

#include "cli.h"

#include "spin/base/atomic_write.h"

#include <cstdio>
#include <iostream>

namespace spin::cli {

int cmdRepair(int argc, char** argv) {
  std::set<std::string> values = kRepairValueOptions;
  values.insert({"-o", "--report"});
  std::set<std::string> flags = kRepairFlags;
  flags.insert({"--json", "--overwrite-input"});
  const Args a = parseArgs(argc, argv, 2, values, flags);
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("repair takes one mesh");
  if (!a.has("-o")) return usageError("repair needs -o OUT.obj");
  RepairOptions options;
  if (const std::string bad = parseRepairOptions(a, options); !bad.empty()) return usageError(bad);
  const std::string input = a.positional[0], output = a.get("-o");
  if (const std::string same = overwritesInput(a, output, {input}); !same.empty()) return refuseOverwrite(same);
  if (const std::string same = overwritesInput(a, a.get("--report"), {input}); !same.empty())
    return refuseOverwrite(same);

  ObjModel model;
  Status s = readMesh(input, model);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  printWarnings(model);
  TriMesh before;
  s = buildTriMeshReporting(model, before);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  ObjModel fixed;
  RepairReport report;
  s = repairModel(model, options, fixed, report);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  TriMesh after;
  s = buildTriMeshReporting(fixed, after);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  json j = repairJson(report);
  j["command"] = "repair";
  j["input"] = input;
  j["output"] = output;
  j["problems_before"] = problemsJson(before.problems);
  j["problems_after"] = problemsJson(after.problems);
  j["options"] = {{"weld", options.weld},
                  {"weld_tolerance", options.weldTolerance},
                  {"area_threshold", options.areaThreshold},
                  {"largest_part", options.keepLargestPart},
                  {"min_part_faces", options.minPartFaces}};
  // The report first (nothing is written when it cannot be), then the mesh.
  if (a.has("--report")) {
    s = writeTextAtomically(a.get("--report"), j.dump(2) + "\n");
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
  }
  s = writeMesh(output, fixed, fixed.positions);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  if (a.flags.count("--json")) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s -> %s: %d faces -> %d, %d parts -> %d\n", input.c_str(), output.c_str(), report.facesBefore,
                report.facesAfter, report.partsBefore, report.partsAfter);
    for (const std::string& line : report.lines()) std::printf("  %s\n", line.c_str());
    if (!report.changedAnything()) std::printf("  nothing to repair\n");
    if (!after.problems.empty()) std::printf("  left: %s\n", after.problems.summary().c_str());
  }
  return kExitOk;
}

} // namespace spin::cli
