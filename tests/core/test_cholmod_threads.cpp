// CHOLMOD's OpenMP threads: the solver bounds them on the thread that factorises (limitCholmodOpenMPThreads).
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/numerics/cholmod_threads.h"
#include "spin/solver/spin_solver.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <algorithm>
#include <memory>
#include <thread>

namespace {

using namespace spin;

struct OpenMP {
  int (*dynamic)() = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "omp_get_dynamic"));
  int (*maxThreads)() = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "omp_get_max_threads"));
};

TEST(CholmodThreads, TheSolverBoundsOpenMPOnTheThreadThatFactorises) {
  const OpenMP omp;
  if (!omp.dynamic || !omp.maxThreads) GTEST_SKIP() << "CHOLMOD was built without OpenMP here";
  const int expected = std::clamp(static_cast<int>(std::thread::hardware_concurrency()) / 2, 1, 4);
  std::thread([&] {
    EXPECT_EQ(omp.dynamic(), 0); // a fresh thread: OpenMP's defaults, CHOLMOD's num_threads(4) unbounded
    const auto mesh = test_support::cubeSphereMesh(8);
    SpinSolver solver(mesh); // the Laplacian's factorisation
    ASSERT_TRUE(solver.setupStatus().ok());
    EXPECT_EQ(omp.dynamic(), 1);
    EXPECT_EQ(omp.maxThreads(), expected);
  }).join();
  std::thread([&] {
    limitCholmodOpenMPThreads(3);
    EXPECT_EQ(omp.dynamic(), 1);
    EXPECT_EQ(omp.maxThreads(), 3);
    limitCholmodOpenMPThreads(-1); // CHOLMOD's own request again
    EXPECT_EQ(omp.dynamic(), 0);
  }).join();
}

} // namespace
