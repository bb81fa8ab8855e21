// The on-disk ordering cache: one file per connectivity, "SPNORD01" (the solver's ordering: nested dissection
// of the pinned vertex graph; a new ordering needs a new tag), the key, the count n, then n little-endian int32.

#include "spin/solver/ordering_cache.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace spin {

namespace fs = std::filesystem;

namespace {

constexpr char kTag[8] = {'S', 'P', 'N', 'O', 'R', 'D', '0', '1'};
constexpr std::size_t kHeader = sizeof kTag + sizeof(std::uint64_t) + sizeof(std::int32_t);

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

std::uint64_t connectivityHash(const TriMesh& mesh) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const std::int64_t counts[2] = {mesh.nVertices(), mesh.nFaces()};
  h = fnv1a(h, counts, sizeof counts);
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const std::int32_t face[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    h = fnv1a(h, face, sizeof face);
  }
  return h;
}

std::string hexKey(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

} // namespace

OrderingCache::OrderingCache(std::string folder, std::uint64_t maxBytes)
    : folder_(std::move(folder)), maxBytes_(maxBytes) {}

std::string OrderingCache::defaultFolder() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && xdg[0] == '/') return std::string(xdg) + "/spinpaint/orderings";
  const char* home = std::getenv("HOME");
  if (home && home[0] == '/') return std::string(home) + "/.cache/spinpaint/orderings";
  return "";
}

std::string OrderingCache::key(const TriMesh& mesh) {
  return hexKey(connectivityHash(mesh));
}

std::string OrderingCache::pathFor(std::uint64_t hash) const {
  return (fs::path(folder_) / (hexKey(hash) + ".order")).string();
}

bool OrderingCache::load(const TriMesh& mesh, int n, std::vector<int>& order) const {
  if (folder_.empty() || n <= 0) return false;
  const std::uint64_t hash = connectivityHash(mesh); // once per call: it reads every face
  // A regular file of the size an ordering of n entries has, at most: never a FIFO (which would block) or a device.
  std::FILE* in = nullptr;
  const std::uint64_t bytes = kHeader + sizeof(std::int32_t) * static_cast<std::uint64_t>(n);
  if (!openFileBounded(pathFor(hash), bytes, in, nullptr, "ordering").ok()) return false;
  char header[kHeader];
  std::vector<std::int32_t> values;
  bool ok = std::fread(header, 1, kHeader, in) == kHeader && std::memcmp(header, kTag, sizeof kTag) == 0;
  if (ok) {
    std::uint64_t storedHash = 0;
    std::int32_t count = 0;
    std::memcpy(&storedHash, header + sizeof kTag, sizeof storedHash);
    std::memcpy(&count, header + sizeof kTag + sizeof storedHash, sizeof count);
    ok = storedHash == hash && count == n;
  }
  if (ok) {
    values.resize(static_cast<std::size_t>(n));
    ok = std::fread(values.data(), sizeof(std::int32_t), values.size(), in) == values.size() &&
         std::fgetc(in) == EOF; // nothing after the entries
  }
  std::fclose(in);
  if (!ok) return false;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (const std::int32_t v : values) {
    if (v < 0 || v >= n || seen[static_cast<std::size_t>(v)]) return false;
    seen[static_cast<std::size_t>(v)] = 1;
  }
  order.assign(values.begin(), values.end());
  return true;
}

bool OrderingCache::store(const TriMesh& mesh, const std::vector<int>& order) const {
  if (folder_.empty() || order.empty()) return false;
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) return false;
  const std::uint64_t hash = connectivityHash(mesh);
  const auto count = static_cast<std::int32_t>(order.size());
  const std::vector<std::int32_t> values(order.begin(), order.end());
  const Status written = writeAtomically(pathFor(hash), [&](const std::string& tmp) {
    std::FILE* out = std::fopen(tmp.c_str(), "wb");
    if (!out) return false;
    const bool ok = std::fwrite(kTag, 1, sizeof kTag, out) == sizeof kTag &&
                    std::fwrite(&hash, sizeof hash, 1, out) == 1 && std::fwrite(&count, sizeof count, 1, out) == 1 &&
                    std::fwrite(values.data(), sizeof(std::int32_t), values.size(), out) == values.size();
    return std::fclose(out) == 0 && ok;
  });
  if (!written.ok()) return false;
  prune();
  return true;
}

// Oldest first until the folder's orderings fit in maxBytes (the one just stored is the newest).
void OrderingCache::prune() const {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> files;
  std::uint64_t total = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(folder_, ec)) {
    if (e.path().extension() != ".order" || !e.is_regular_file(ec)) continue;
    const std::uint64_t size = e.file_size(ec);
    if (ec) continue;
    total += size;
    files.emplace_back(e.last_write_time(ec), e.path());
  }
  std::sort(files.begin(), files.end());
  for (std::size_t i = 0; total > maxBytes_ && i + 1 < files.size(); ++i) {
    const std::uint64_t size = fs::file_size(files[i].second, ec);
    if (!ec && fs::remove(files[i].second, ec)) total -= size;
  }
}

} // namespace spin
