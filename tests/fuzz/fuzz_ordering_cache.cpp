// libFuzzer: OrderingCache::load on a small mesh (a square of 4 x 4 quads, 24 entries): any bytes in its file
// give true or false, never a crash, and true only with a permutation of 0..23 (scripts/fuzz.sh). The first
// byte picks the file: 0 the bytes as they are, else a valid header (tag, key, count) before them, so the
// entries' checks are reached.

#include "fuzz_mesh.h"
#include "spin/solver/ordering_cache.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string folder = "/tmp/spin_fuzz_orderings_" + std::to_string(getpid());
  static const spin::OrderingCache cache(folder);
  const spin::TriMesh& m = fuzz::squareMesh();
  const int n = m.nVertices() - 1;
  static const std::string header = [&] { // a valid file's first 20 bytes, from store()
    std::vector<int> identity(n);
    for (int i = 0; i < n; ++i) identity[i] = i;
    if (!cache.store(m, identity)) std::abort();
    std::FILE* in = std::fopen((folder + "/" + spin::OrderingCache::key(m) + ".order").c_str(), "rb");
    std::string h(20, '\0');
    if (!in || std::fread(h.data(), 1, h.size(), in) != h.size()) std::abort();
    std::fclose(in);
    return h;
  }();
  if (size == 0) return 0;
  std::string bytes = data[0] == 0 ? std::string() : header;
  bytes.append(reinterpret_cast<const char*>(data + 1), size - 1);
  std::FILE* f = std::fopen((folder + "/" + spin::OrderingCache::key(m) + ".order").c_str(), "wb");
  if (!f) return 0;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  std::vector<int> order;
  if (cache.load(m, n, order)) {
    if (static_cast<int>(order.size()) != n) std::abort();
    std::vector<char> seen(n, 0);
    for (int v : order) {
      if (v < 0 || v >= n || seen[v]) std::abort();
      seen[v] = 1;
    }
  }
  return 0;
}
