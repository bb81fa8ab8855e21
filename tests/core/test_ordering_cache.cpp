// The vertex graph's ordering kept on disk (ordering_cache.h): it round-trips, is keyed by the
// connectivity alone, ignores every file that is not a permutation of the right size, stays within its size,
// and a set-up that reads it solves exactly as one that computes it.

#include "spin/solver/ordering_cache.h"

#include "spin/solver/spin_solver.h"

#include "test_util.h"

#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

namespace spin {
namespace {

namespace fs = std::filesystem;
using test::cubeSphereMesh;

std::vector<int> shuffled(int n, unsigned seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  return order;
}

std::string orderFile(const OrderingCache& cache, const TriMesh& mesh) {
  return (fs::path(cache.folder()) / (OrderingCache::key(mesh) + ".order")).string();
}

TEST(OrderingCache, RoundTripsAndIsKeyedByTheConnectivityAlone) {
  auto mesh = cubeSphereMesh(6);
  const OrderingCache cache(test::tmpDir("ordering_roundtrip") + "/orderings"); // made by store()
  const int n = mesh->nVertices() - 1;
  std::vector<int> read;
  EXPECT_FALSE(cache.load(*mesh, n, read)); // nothing stored yet
  const std::vector<int> order = shuffled(n, 1);
  ASSERT_TRUE(cache.store(*mesh, order));
  ASSERT_TRUE(cache.load(*mesh, n, read));
  EXPECT_EQ(read, order);
  EXPECT_FALSE(cache.load(*mesh, n - 1, read)); // another size

  TriMesh moved = *mesh; // the same connectivity elsewhere: the same key
  moved.V *= 2.0;
  EXPECT_EQ(OrderingCache::key(moved), OrderingCache::key(*mesh));
  EXPECT_TRUE(cache.load(moved, n, read));
  TriMesh turned = *mesh; // one face's corners turned: another key, nothing stored for it
  std::swap(turned.F(0, 0), turned.F(0, 1));
  EXPECT_NE(OrderingCache::key(turned), OrderingCache::key(*mesh));
  EXPECT_FALSE(cache.load(turned, n, read));
  EXPECT_NE(OrderingCache::key(*cubeSphereMesh(7)), OrderingCache::key(*mesh));
}

TEST(OrderingCache, IgnoresFilesThatAreNotAPermutationOfTheRightSize) {
  auto mesh = cubeSphereMesh(6);
  const OrderingCache cache(test::tmpDir("ordering_bad"));
  const int n = mesh->nVertices() - 1;
  ASSERT_TRUE(cache.store(*mesh, shuffled(n, 2)));
  const std::string path = orderFile(cache, *mesh);
  std::string good;
  {
    std::ifstream in(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(good.size(), 20 + 4 * static_cast<size_t>(n));
  const auto loadsWith = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    std::vector<int> read = {7};
    const bool ok = cache.load(*mesh, n, read);
    EXPECT_TRUE(ok || read == std::vector<int>{7}) << "a refused file left its entries";
    return ok;
  };
  EXPECT_TRUE(loadsWith(good));
  EXPECT_FALSE(loadsWith(good.substr(0, good.size() - 1))); // truncated
  EXPECT_FALSE(loadsWith(good + "x"));                      // trailing bytes
  EXPECT_FALSE(loadsWith(""));                              // empty
  std::string bytes = good;
  bytes[0] = 'X'; // another tag (another ordering method)
  EXPECT_FALSE(loadsWith(bytes));
  bytes = good;
  bytes[10] ^= 1; // another key inside
  EXPECT_FALSE(loadsWith(bytes));
  bytes = good;
  bytes.replace(20, 4, bytes.substr(24, 4)); // an entry twice
  EXPECT_FALSE(loadsWith(bytes));
  bytes = good;
  const std::int32_t outside = n;
  bytes.replace(20, 4, reinterpret_cast<const char*>(&outside), 4); // an entry out of range
  EXPECT_FALSE(loadsWith(bytes));
  const std::int32_t negative = -1;
  bytes.replace(20, 4, reinterpret_cast<const char*>(&negative), 4);
  EXPECT_FALSE(loadsWith(bytes));
}

TEST(OrderingCache, KeepsWithinItsSizeByDroppingTheOldest) {
  const std::string folder = test::tmpDir("ordering_prune");
  auto a = cubeSphereMesh(6), b = cubeSphereMesh(7), c = cubeSphereMesh(8);
  const auto bytes = [](const TriMesh& m) { return 20 + 4 * static_cast<std::uint64_t>(m.nVertices() - 1); };
  const OrderingCache cache(folder, bytes(*b) + bytes(*c)); // room for the two newest
  ASSERT_TRUE(cache.store(*a, shuffled(a->nVertices() - 1, 3)));
  fs::last_write_time(orderFile(cache, *a), fs::file_time_type::clock::now() - std::chrono::hours(2));
  ASSERT_TRUE(cache.store(*b, shuffled(b->nVertices() - 1, 4)));
  fs::last_write_time(orderFile(cache, *b), fs::file_time_type::clock::now() - std::chrono::hours(1));
  ASSERT_TRUE(cache.store(*c, shuffled(c->nVertices() - 1, 5)));
  EXPECT_FALSE(fs::exists(orderFile(cache, *a)));
  EXPECT_TRUE(fs::exists(orderFile(cache, *b)));
  EXPECT_TRUE(fs::exists(orderFile(cache, *c)));
}

TEST(OrderingCache, ASetUpThatReadsItSolvesAsOneThatComputesIt) {
  auto mesh = cubeSphereMesh(16);
  const Eigen::VectorXd rho = test::bumpRho(*mesh, {0, 0, 1}, 3.0, 0.5);
  SpinOptions o;
  o.tolerance = 1e-11;
  auto cache = std::make_shared<const OrderingCache>(test::tmpDir("ordering_solver"));
  SpinSolver first(mesh, CancelToken(), cache); // computes and stores it
  ASSERT_TRUE(first.setupStatus().ok());
  EXPECT_EQ(first.setupTimes().cachedOrderings, 0);
  std::vector<int> stored;
  ASSERT_TRUE(cache->load(*mesh, mesh->nVertices() - 1, stored));
  SpinSolver second(mesh, CancelToken(), cache); // reads it
  ASSERT_TRUE(second.setupStatus().ok());
  EXPECT_EQ(second.setupTimes().cachedOrderings, 1);
  const SpinResult a = SpinSolver(mesh).solve(rho, o), b = second.solve(rho, o);
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  EXPECT_NEAR(a.eigenvalue, b.eigenvalue, 1e-9 * std::abs(a.eigenvalue));
  EXPECT_LT((a.positions - b.positions).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(b.qMean, 1.1);

  // Any permutation is a valid order (only the fill depends on it): a stored shuffle still solves the same.
  ASSERT_TRUE(cache->store(*mesh, shuffled(mesh->nVertices() - 1, 6)));
  SpinSolver shuffledOrder(mesh, CancelToken(), cache);
  ASSERT_TRUE(shuffledOrder.setupStatus().ok());
  EXPECT_EQ(shuffledOrder.setupTimes().cachedOrderings, 1);
  const SpinResult s = shuffledOrder.solve(rho, o);
  ASSERT_TRUE(s.status.ok()) << s.status.message;
  EXPECT_LT((a.positions - s.positions).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(OrderingCache, AFolderThatCannotBeWrittenOnlyCostsTime) {
  const std::string file = test::tmpDir("ordering_unwritable") + "/a-file";
  std::ofstream(file) << "not a folder";
  auto mesh = cubeSphereMesh(8);
  auto cache = std::make_shared<const OrderingCache>(file + "/orderings"); // under a file: never made
  EXPECT_FALSE(cache->store(*mesh, shuffled(mesh->nVertices() - 1, 7)));
  SpinSolver solver(mesh, CancelToken(), cache);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  EXPECT_EQ(solver.setupTimes().cachedOrderings, 0);
  const SpinResult r = solver.solve(test::bumpRho(*mesh, {1, 0, 0}, 2.0, 0.5), SpinOptions{});
  EXPECT_TRUE(r.status.ok()) << r.status.message;
}

} // namespace
} // namespace spin
