#pragma once
// A session's JSON, read within a bound on memory that follows from its size (session.cpp reads the fields).
//
// nlohmann's JSON tree costs 16 to 48 bytes for each byte of some texts (200 MB of `[` took 9.6 GB), so a
// session is read in two passes: one that keeps nothing refuses nesting deeper than kMaxSessionDepth; the second
// builds the tree of everything except the three arrays that grow with the mesh (rho and mask, one number per
// face, and the boundary's base tangents, [vertex, tx, ty, tz] per boundary vertex), whose numbers go straight
// into arrays of doubles (boundary.base at the top level in version 1 sessions, under "tools" since). Everything else
// may hold at most kSessionFixedValues values (the brush, the solver, the camera, up to 100000 boundary handles of
// seven values). What a session of n bytes costs is then the text, at most 8 bytes per number of the three arrays (a
// number is at least 2 bytes of text) and a fixed bound.

#include "spin/base/status.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace spin::app {

constexpr std::uint64_t kMaxSessionBytes = std::uint64_t(1) << 30; // 1 GB: about 20M faces of rho and mask
constexpr int kMaxSessionDepth = 64;                               // what a session writes nests 4 deep
constexpr std::uint64_t kSessionFixedValues = 1u << 20;

/// The numbers of one per-face array ("rho", "mask"), in order.
struct SessionNumbers {
  bool present = false;       // the key was there, holding an array
  std::vector<double> values; // NaN where an element is not a number
  long firstBad = -1;         // the first element that is not a number (a string, a container...), -1 for none
};

/// One element of "boundary"."base", as written: [vertex, tx, ty, tz].
struct SessionBaseEntry {
  double v[4] = {0, 0, 0, 0};
  int count = 0;              // elements in the array (4 when well formed)
  bool numbers = true;        // every element a number
  bool integerVertex = false; // the first an integer
};

struct SessionArrays {
  SessionNumbers rho, mask;
  bool basePresent = false; // "boundary"."base" (version 1) or "tools"."boundary"."base" held an array
  bool baseTwice = false;   // both did (or one twice): the entries are of neither
  std::vector<SessionBaseEntry> base;
  long baseFirstBad = -1; // an element of base that is not an array
};

/// Reads `text` (the session file at `path`, for messages) into `tree` and `arrays`; the arrays' elements are
/// not in the tree (their keys hold empty arrays there). Frees `text` once the tree is built.
Status parseSessionJson(const std::string& path, std::string& text, nlohmann::json& tree, SessionArrays& arrays);

} // namespace spin::app
