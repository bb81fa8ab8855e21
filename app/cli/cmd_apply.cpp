// spinpaint-cli apply: the spin transformation of a mesh for a given rho, written as OBJ, PLY (with rho and Q per
// face) or glb, as the output's extension says

#include "cli.h"
#include "huge_page_heap.h"

#include "spin/solver/ordering_cache.h"
#include "spin/solver/spin_solver.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <system_error>

namespace spin::cli {

namespace {
// Per part of a mesh of several (empty for one): faces, rigid, q_mean, q_max, eigenvalue, converged.
json partsJson(const std::vector<PartStats>& parts) {
  json list = json::array();
  for (const PartStats& p : parts)
    list.push_back({{"faces", p.faces},
                    {"rigid", p.rigid},
                    {"q_mean", p.qMean},
                    {"q_max", p.qMax},
                    {"eigenvalue", p.eigenvalue},
                    {"converged", p.converged}});
  return list;
}
} // namespace

// === apply
int cmdApply(int argc, char** argv) {
  std::set<std::string> valueOptions = kSolveOptions, flags = kRepairFlags;
  valueOptions.insert({"-o", "--ordering-cache", "--ply-colors"});
  valueOptions.insert(kRepairValueOptions.begin(), kRepairValueOptions.end());
  flags.insert({"--json", "--repair", "--overwrite-input"});
  const Args a = parseArgs(argc, argv, 2, valueOptions, flags);
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1) return usageError("apply takes exactly one input mesh");
  if (!a.has("-o")) return usageError("apply needs -o OUT.obj (or OUT.ply, OUT.glb)");
  MeshWriteExtras extras;
  if (a.has("--ply-colors")) {
    const std::string c = a.get("--ply-colors");
    if (c != "rho" && c != "q") return usageError("--ply-colors is rho or q");
    extras.colorBy = c == "rho" ? MeshWriteExtras::ColorBy::Rho : MeshWriteExtras::ColorBy::Q;
  }
  const int nSources = a.has("--rho-image") + a.has("--rho-file") + a.has("--rho-const");
  if (nSources != 1) return usageError("give exactly one of --rho-image, --rho-file, --rho-const");
  SpinOptions options;
  double scale = 5.0, rhoConst = 0.0;
  const std::string usage = parseSolveOptions(a, options, scale, rhoConst);
  if (!usage.empty()) return usageError(usage);
  const bool asJson = a.flags.count("--json") > 0;
  const std::string input = a.positional[0], output = a.get("-o");
  std::vector<std::string> inputs = solveInputs(a);
  inputs.push_back(input);
  if (const std::string same = overwritesInput(a, output, inputs); !same.empty()) return refuseOverwrite(same);
  if (!isWrittenMeshPath(output))
    return usageError("-o " + output + ": a format only read; the extension says the format, one of " + kWriteFormats);

  // --repair: every repair step; --largest-part alone: only that.
  RepairOptions repair;
  if (const std::string bad = parseRepairOptions(a, repair); !bad.empty()) return usageError(bad);
  const bool repairing = a.flags.count("--repair") > 0;
  if (!repairing) {
    repair.dropDegenerate = repair.fixNonManifoldEdges = repair.orient = repair.splitNonManifoldVertices = false;
    if (a.flags.count("--weld") || a.has("--weld-tolerance") || a.has("--min-part-faces") || a.has("--area-threshold"))
      return usageError("the repair options need --repair");
  }

  Loaded l;
  Status s = loadInput(input, l, repairing || repair.keepLargestPart ? &repair : nullptr);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  s = loadRho(a, scale, rhoConst, l);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  ObjModel& model = l.model;
  const std::shared_ptr<TriMesh>& mesh = l.mesh;
  const Eigen::VectorXd& rho = l.rho;
  const double tRead = l.tRead, tBuild = l.tBuild, tRho = l.tRho;
  double t0 = 0;

  if (const std::string note = freeBoundaryNote(*mesh, options); !note.empty())
    std::cerr << "spinpaint-cli: warning: " << note
              << ": try --boundary keep (docs/method.md, \"Boundary conditions\")\n";

  // Solve (rho = 0, or a constant on a closed surface, asks for nothing: the input comes back without a set-up or
  // a factorisation; isIdentityRequest)
  const bool identity = isIdentityRequest(*mesh, rho, options);
  std::unique_ptr<SpinSolver> solver;
  SpinResult r;
  if (identity) {
    r = identityResult(*mesh, options, rho[0]);
  } else {
    // --ordering-cache FOLDER (or "default": $XDG_CACHE_HOME/spinpaint/orderings): the vertex graph's ordering
    // is read from there when a run on the same connectivity stored it (6-7 s of the set-up at 1.8M faces).
    std::shared_ptr<const OrderingCache> orderings;
    if (a.has("--ordering-cache")) {
      const std::string folder =
          a.get("--ordering-cache") == "default" ? OrderingCache::defaultFolder() : a.get("--ordering-cache");
      if (folder.empty()) return usageError("--ordering-cache default needs $XDG_CACHE_HOME or $HOME");
      std::error_code ec; // a cache that cannot be kept costs only time, but the user asked for it
      std::filesystem::create_directories(folder, ec);
      if (ec)
        std::cerr << "spinpaint-cli: warning: --ordering-cache " << folder << ": " << ec.message()
                  << "; the ordering is computed and not kept\n";
      orderings = std::make_shared<const OrderingCache>(folder);
    }
    solver = std::make_unique<SpinSolver>(mesh, CancelToken(), orderings);
    if (!solver->setupStatus().ok()) return fail(exitCodeFor(solver->setupStatus()), solver->setupStatus().message);
    s = loadBoundaryTangents(a, *mesh, *solver, options);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    r = solver->solve(rho, options);
  }
  if (!r.status.ok()) return fail(exitCodeFor(r.status), "solve failed: " + r.status.message);
  if (options.exactBoundaryEdges && r.boundaryEdgeWeight > 0 && r.boundaryEdgeWeight < options.boundaryEdgeWeight)
    std::cerr << "spinpaint-cli: warning: the boundary's targets cannot all be met without folding the rim (no "
                 "closed boundary has these tangents): a compromise of weight "
              << r.boundaryEdgeWeight << " was used (docs/method.md, \"Boundary conditions\")\n";
  // A converged solve is not a good surface when it is far from conformal: said, with where.
  const std::string quality = qualityWarning(r, *mesh);
  if (!quality.empty()) std::cerr << "spinpaint-cli: warning: " << quality << "\n";

  // Write: the result in the file's vertex order; unused `v` keep their position.
  t0 = now();
  // A PLY carries rho and the quasi-conformal error Q per face (and, with --ply-colors, as vertex colours).
  extras.rho = perPolygon(model, *mesh, rho);
  if (r.qcPerFace.size() == mesh->nFaces()) extras.qc = perPolygon(model, *mesh, r.qcPerFace);
  s = writeMesh(output, model, positionsInFileOrder(model, *mesh, r.positions), extras);
  const double tWrite = now() - t0;
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  const SetupTimes st = solver ? solver->setupTimes() : SetupTimes{};
  json j = {{"command", "apply"},
            {"input", input},
            {"output", output},
            {"variant", variantName(options.variant)},
            {"placement", placementName(options.placement)},
            {"boundary", a.get("--boundary", "free")},
            {"boundary_tangent", boundaryTangentName(options.boundaryTangent)},
            {"boundary_edges", !options.exactBoundaryEdges              ? "soft"
                               : std::isinf(options.boundaryEdgeWeight) ? "exact"
                                                                        : "weighted"},
            {"tolerance", options.tolerance},
            {"eigenvalue", r.eigenvalue},
            {"eigen_residual", r.eigenResidual},
            {"residual_floor", r.residualFloor},
            {"iterations", r.iterations},
            {"converged", r.converged},
            {"repair", l.repaired ? repairJson(l.repair) : json()},
            {"shift", r.shift},
            {"poisson_residual", r.poissonResidual},
            {"integrability_residual", r.integrabilityResidual},
            {"q_mean", r.qMean},
            {"q_max", r.qMax},
            {"quality_warning", quality.empty() ? json(nullptr) : json(quality)},
            {"parts", partsJson(r.parts)},
            {"rho_min", rho.minCoeff()},
            {"rho_max", rho.maxCoeff()}};
  j["huge_page_heap"] = spin::app::hugePageHeap();
  j["boundary_edge_weight"] = std::isinf(r.boundaryEdgeWeight) ? json(nullptr) : json(r.boundaryEdgeWeight);
  j.update(meshJson(*mesh));
  const double load = tRead + tBuild + tRho;
  j["seconds"] = {{"load", {{"total", load}, {"read", tRead}, {"build", tBuild}, {"rho", tRho}}},
                  {"setup",
                   {{"total", st.total()},
                    {"pattern", st.pattern},
                    {"ordering", st.ordering},
                    {"ordering_cached", st.cachedOrderings > 0},
                    {"analysis", st.analysis},
                    {"laplacian", st.laplacian}}},
                  {"update",
                   {{"total", r.times.total()},
                    {"assembly", r.times.assembly},
                    {"factorization", r.times.factorization},
                    {"iterations", r.times.iterations},
                    {"poisson", r.times.poisson},
                    {"quality", r.times.quality}}},
                  {"write", {{"total", tWrite}}},
                  {"total", load + st.total() + r.times.total() + tWrite}};
  if (asJson) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s -> %s\n", input.c_str(), output.c_str());
    std::printf("  mesh        %d vertices, %d faces, %d boundary loops, %s%s\n", mesh->nVertices(), mesh->nFaces(),
                mesh->nBoundaryLoops(), genusText(*mesh).c_str(), mesh->hasUV ? ", texture coordinates" : "");
    std::printf("  rho         [%.4g, %.4g]\n", rho.minCoeff(), rho.maxCoeff());
    std::printf("  eigen       %s: gamma = %.10g, residual %.3g after %d solves%s\n", variantName(options.variant),
                r.eigenvalue, r.eigenResidual, r.iterations, r.converged ? " (converged)" : "");
    std::printf("  poisson     residual %.3g, integrability residual %.3g\n", r.poissonResidual,
                r.integrabilityResidual);
    std::printf("  conformal   Q_mean %.6f, Q_max %.6f (1 is ideal)\n", r.qMean, r.qMax);
    std::printf("  seconds     load %.3f, setup %.3f (pattern %.3f, ordering %.3f%s, analysis %.3f, laplacian %.3f),\n",
                load, st.total(), st.pattern, st.ordering, st.cachedOrderings > 0 ? " cached" : "", st.analysis,
                st.laplacian);
    std::printf("              update %.3f (assembly %.3f, factorization %.3f, iterations %.3f, poisson %.3f), "
                "write %.3f\n",
                r.times.total(), r.times.assembly, r.times.factorization, r.times.iterations, r.times.poisson, tWrite);
  }
  return kExitOk;
}

} // namespace spin::cli
