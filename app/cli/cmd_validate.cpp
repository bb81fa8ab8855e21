// spinpaint-cli validate: the paper's Figure 8 and Figure 12 as CSV (and PNG plots with gnuplot), and the boundary
// figures (validate_boundary.cpp)

#include "cli.h"
#include <cerrno>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "spin/base/atomic_write.h"
#include "spin/mesh/primitives.h"
#include "spin/solver/dirac_spectrum.h"
#include "spin/solver/spin_solver.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace spin::cli {

namespace {
// Runs a program found on PATH with these arguments in `folder`, its output discarded, no shell involved.
// @return its exit status (127 when it cannot be started)
int runQuietly(const std::vector<std::string>& argv, const std::string& folder) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1), ::dup2(null, 2);
    if (::chdir(folder.c_str()) != 0) ::_exit(127);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 127;
}
// The output folder, when this run made it: removed again unless the run got to the end (keep()).
class CreatedFolder {
public:
  explicit CreatedFolder(std::string dir) : dir_(std::move(dir)) {}
  ~CreatedFolder() {
    std::error_code ec;
    if (!kept_) std::filesystem::remove(dir_, ec); // only when empty: the run wrote nothing into it
  }
  void keep() { kept_ = true; }

private:
  std::string dir_;
  bool kept_ = false;
};
} // namespace

// === validate: the paper's Figure 8 (Dirac spectrum of the sphere) and Figure 12 (convergence) as CSV
int cmdValidate(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o"}, {"--json", "--boundary-only"});
  if (!a.error.empty()) return usageError(a.error);
  if (!a.positional.empty() || !a.has("-o")) return usageError("validate takes -o FOLDER");
  const std::string dir = a.get("-o");
  std::error_code ec;
  const bool existed = std::filesystem::exists(dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(kExitWriteFailed, dir + ": cannot create folder (" + ec.message() + ")");
  CreatedFolder created(existed ? std::string() : dir);
  // Every table, mesh and script or none: a figure that fails leaves the folder as it was.
  OutputGroup files;

  // The boundary figures (7, 15, 16 bottom, 17): their files, and editor scripts that check the same numbers.
  json j = {{"command", "validate"}};
  std::string boundarySummary;
  Status b = validateBoundaryFigures(dir, j, boundarySummary);
  if (!b.ok()) return fail(exitCodeFor(b), b.message);
  if (a.flags.count("--boundary-only")) {
    b = files.commit();
    if (!b.ok()) return fail(exitCodeFor(b), b.message);
    created.keep();
    if (a.flags.count("--json"))
      std::cout << j.dump(2) << "\n";
    else
      std::printf("%s: %s\n", dir.c_str(), boundarySummary.c_str());
    return kExitOk;
  }

  // Figure 8: the 120 quaternionic eigenvalues of the 8000-face icosahedral unit sphere.
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(20, V, F);
  TriMesh sphere;
  Status s = buildTriMesh(V, F, sphere);
  if (!s.ok()) return fail(kExitSolveFailed, s.message);
  const DiracSpectrum spec = diracSpectrum(sphere, 120);
  if (!spec.status.ok()) return fail(exitCodeFor(spec.status), spec.status.message);
  std::string fig8 = "index,eigenvalue,nearest_integer,relative_error,residual\n";
  for (size_t k = 0; k < spec.eigenvalues.size(); ++k) {
    const double g = spec.eigenvalues[k], n = std::round(g);
    char row[160];
    std::snprintf(row, sizeof row, "%zu,%.12g,%d,%.6g,%.3g\n", k, g, static_cast<int>(n),
                  n != 0 ? std::abs(g - n) / std::abs(n) : std::abs(g), spec.residuals[k]);
    fig8 += row;
  }
  s = writeTextAtomically(dir + "/figure8_spectrum.csv", fig8);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  // Figure 12: a smooth bump on refined spheres: Q_mean - 1 against the mean edge length, with the fitted slope.
  std::string fig12 = "subdivision,faces,mean_edge_length,q_mean_minus_1,q_max\n";
  std::vector<double> lh, lq;
  for (int n : {4, 8, 16, 32, 64}) {
    icosahedralSphere(n, V, F);
    auto mesh = std::make_shared<TriMesh>();
    s = buildTriMesh(V, F, *mesh);
    if (!s.ok()) return fail(kExitSolveFailed, s.message);
    Eigen::VectorXd rho(mesh->nFaces());
    for (int f = 0; f < mesh->nFaces(); ++f) {
      const Eigen::Vector3d c = ((V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0).transpose().normalized();
      const double angle = std::acos(std::min(1.0, c.z()));
      rho[f] = 4.0 * std::exp(-(angle / 0.6) * (angle / 0.6));
    }
    SpinSolver solver(mesh);
    const SpinResult r = solver.solve(rho, SpinOptions{});
    if (!r.status.ok()) return fail(exitCodeFor(r.status), r.status.message);
    double h = 0;
    for (int e = 0; e < mesh->nEdges(); ++e) h += (V.row(mesh->edges(e, 0)) - V.row(mesh->edges(e, 1))).norm();
    h /= mesh->nEdges();
    lh.push_back(std::log(h));
    lq.push_back(std::log(r.qMean - 1.0));
    char row[160];
    std::snprintf(row, sizeof row, "%d,%d,%.8g,%.8g,%.8g\n", n, mesh->nFaces(), h, r.qMean - 1.0, r.qMax);
    fig12 += row;
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0;
  for (size_t i = 0; i < lh.size(); ++i) mx += lh[i] / lh.size(), my += lq[i] / lq.size();
  for (size_t i = 0; i < lh.size(); ++i) sxy += (lh[i] - mx) * (lq[i] - my), sxx += (lh[i] - mx) * (lh[i] - mx);
  const double slope = sxy / sxx;
  s = writeTextAtomically(dir + "/figure12_convergence.csv", fig12);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);

  // Plots, where gnuplot is installed. The script names the files relative to the folder and gnuplot runs there
  // from an argument vector, without a shell: a folder name with quotes or ';' is only a name.
  const std::string script = "set terminal png size 900,600\nset datafile separator ','\n"
                             "set output 'figure8_spectrum.png'\nset xlabel 'index'\nset ylabel 'eigenvalue'\n"
                             "plot 'figure8_spectrum.csv' every ::1 using 1:2 with points pt 7 title 'discrete', "
                             "'' every ::1 using 1:3 with points pt 6 title 'smooth (integers)'\n"
                             "set output 'figure12_convergence.png'\nset logscale xy\nset xlabel 'mean edge length'\n"
                             "set ylabel 'Q_mean - 1'\nplot 'figure12_convergence.csv' every ::1 using 3:4 with "
                             "linespoints pt 7 title 'bump on the sphere'\n";
  s = writeTextAtomically(dir + "/plots.gnuplot", script);
  if (s.ok()) s = files.commit();
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  created.keep();
  const bool plotted = runQuietly({"gnuplot", "plots.gnuplot"}, dir) == 0; // after the tables are in place
  j.update({{"figure8", dir + "/figure8_spectrum.csv"},
            {"figure12", dir + "/figure12_convergence.csv"},
            {"figure12_slope", slope},
            {"spectrum_seconds", spec.seconds},
            {"plots", plotted}});
  if (a.flags.count("--json"))
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: Figure 8 (120 eigenvalues, %.1f s) and Figure 12 (fitted slope %.3f)%s; %s\n", dir.c_str(),
                spec.seconds, slope, plotted ? ", with PNG plots" : " (install gnuplot for PNG plots)",
                boundarySummary.c_str());
  return kExitOk;
}

} // namespace spin::cli
