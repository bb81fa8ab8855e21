#pragma once
// Fill-reducing orderings of meshes' vertex graphs kept on disk between runs: nested dissection of
// the vertex graph is the largest single-threaded stage of the set-up (3.3 s at 1M faces, 6.2-7.1 s at 1.8M),
// and it depends on the connectivity only, so a second set-up of the same mesh (reopened, recovered, another
// rho file through `apply`) can read it back instead. A cache: every failure to read or write one is silent,
// and a file that is not a permutation of the right size is ignored.

#include "spin/mesh/tri_mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace spin {

class OrderingCache {
public:
  /// Files in `folder` (made when the first ordering is stored); past `maxBytes` in all, the oldest go.
  explicit OrderingCache(std::string folder, std::uint64_t maxBytes = 256ull << 20);

  /// $XDG_CACHE_HOME/spinpaint/orderings, else $HOME/.cache/spinpaint/orderings; "" when neither is set.
  static std::string defaultFolder();

  /// A key of the mesh's connectivity (vertex count and faces; positions do not matter), as 16 hex digits.
  static std::string key(const TriMesh& mesh);

  /// The ordering stored for `mesh` with `n` entries, or false (none, unreadable, or not a permutation of 0..n-1).
  bool load(const TriMesh& mesh, int n, std::vector<int>& order) const;

  /// Stores `order` for `mesh` (writeAtomically: a temporary name, then renamed); false when it could not be
  /// written.
  bool store(const TriMesh& mesh, const std::vector<int>& order) const;

  const std::string& folder() const { return folder_; }

private:
  std::string pathFor(std::uint64_t hash) const;
  void prune() const;
  std::string folder_;
  std::uint64_t maxBytes_;
};

} // namespace spin
