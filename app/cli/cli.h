#pragma once
// What the commands of spinpaint-cli share: exit codes, argument parsing, messages, the solve options and the
// loading of a mesh and its rho. One file per command (cmd_*.cpp); main.cpp holds the command table.
// Exit codes: 0 ok, 2 usage, 3 bad input, 4 solve failed, 5 output could not be written.

#include "spin/base/status.h"
#include "spin/io/mesh_io.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace spin::cli {

using nlohmann::json;

constexpr int kExitOk = 0, kExitUsage = 2, kExitBadInput = 3, kExitSolveFailed = 4, kExitWriteFailed = 5;

/// Seconds on a steady clock.
double now();

// === Arguments: positionals, --key value options and --flags, checked against what a command accepts.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::set<std::string> flags;
  std::set<std::string> accepted; // the flags the command takes
  std::string error;

  bool has(const std::string& k) const { return options.count(k) > 0; }
  std::string get(const std::string& k, const std::string& fallback = "") const {
    auto it = options.find(k);
    return it == options.end() ? fallback : it->second;
  }
};

Args parseArgs(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
               const std::set<std::string>& flagOptions);
bool parseNumber(const std::string& s, double& out); // finite
bool parseInt(const std::string& s, int& out);       // in (0, 2^30)

/// The usage of every command (main.cpp, from the command table).
const std::string& usageText();
/// Prints the message and the usage. @return kExitUsage
int usageError(const std::string& message);
/// Prints the message. @return code
int fail(int code, const std::string& message);
int exitCodeFor(const Status& s);

/// The mesh keys of every --json output.
json meshJson(const TriMesh& m);
void printWarnings(const ObjModel& model);

// === Shared by apply, render and flow: the solve options, loading and rho.
extern const std::set<std::string> kSolveOptions;
/// Parses the solve options. @return a usage message, or "" when they are fine
std::string parseSolveOptions(const Args& a, SpinOptions& options, double& scale, double& rhoConst);
/// With --boundary file:PATH, reads the tangent file into options.targetTangents (the rest keep their tangent).
Status loadBoundaryTangents(const Args& a, const TriMesh& mesh, SpinSolver& solver, SpinOptions& options);

struct Loaded {
  ObjModel model; // as repaired when a repair was asked for
  bool repaired = false;
  RepairReport repair;
  std::shared_ptr<TriMesh> mesh = std::make_shared<TriMesh>();
  Eigen::VectorXd rho;
  double tRead = 0, tBuild = 0, tRho = 0;
};
/// Reads and checks the mesh; with `repair`, repairs the model first (the report's lines go to stderr).
Status loadInput(const std::string& input, Loaded& l, const RepairOptions* repair = nullptr);

// === Repair options (`repair`, and `apply --repair` / `--largest-part`): flags --weld, --largest-part; values
// --weld-tolerance T, --min-part-faces N, --area-threshold T.
extern const std::set<std::string> kRepairValueOptions, kRepairFlags;
/// @return "" or what is wrong with the options
std::string parseRepairOptions(const Args& a, RepairOptions& o);

/// "" unless `output` is one of `inputs` (the same file, by any path: std::filesystem::equivalent, or
/// weakly_canonical while the output does not exist) and --overwrite-input was not given: then what to say
/// (refuseOverwrite), so a result never silently replaces its own input. Empty names are skipped.
std::string overwritesInput(const Args& a, const std::string& output, const std::vector<std::string>& inputs);
/// overwritesInput for the numbered outputs PREFIX_NNN.obj, NNN from `first` to `last` (%03d: flow's steps,
/// spectrum's spheres), without making every name: only an input named like one of them is checked.
std::string overwritesInputNumbered(const Args& a, const std::string& prefix, int first, int last,
                                    const std::vector<std::string>& inputs);
/// The files the solve options read: --rho-file, --rho-image, and the path of --boundary file:PATH or mesh:PATH.
std::vector<std::string> solveInputs(const Args& a);
/// Prints overwritesInput's message, one line (no usage text). @return kExitUsage
int refuseOverwrite(const std::string& message);
/// `problems` of info --json: [{kind, title, count, examples: [{text, line, vertices}]}]
json problemsJson(const MeshReport& report);
/// The repair's counts, as `repair --report` and apply's "repair" key write them.
json repairJson(const RepairReport& r);
/// rho from --rho-image (with the scale), --rho-file or the constant.
Status loadRho(const Args& a, double scale, double rhoConst, Loaded& l);
/// The positions of `model` with those of the mesh's vertices replaced (unused `v` keep theirs).
std::vector<Eigen::Vector3d> positionsInFileOrder(const ObjModel& model, const TriMesh& mesh,
                                                  const Eigen::MatrixX3d& positions);

/// validate's boundary figures (7, 15, 16 bottom, 17) into `dir`: their keys into `out`, a line into `summary`.
Status validateBoundaryFigures(const std::string& dir, json& out, std::string& summary);

// === The commands (argv[1] is the command's name)
int cmdApply(int argc, char** argv);
int cmdRender(int argc, char** argv);
int cmdFilter(int argc, char** argv);
int cmdSpectrum(int argc, char** argv);
int cmdProject(int argc, char** argv);
int cmdFlow(int argc, char** argv);
int cmdValidate(int argc, char** argv);
int cmdStats(int argc, char** argv);
int cmdInfo(int argc, char** argv);
int cmdRepair(int argc, char** argv);
int cmdGenerate(int argc, char** argv);

} // namespace spin::cli
