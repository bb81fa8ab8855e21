#pragma once
// The OBJ reader's pre-scan and its checks (obj_scan.cpp), for obj_io.cpp. Not a public header.

#include "spin/base/status.h"
#include "spin/io/obj_io.h" // kMaxObjCoordinate, the bound the pre-scan checks

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace spin::objscan {

enum : unsigned char { kHasVT = 1, kHasVN = 2 };

struct ScanFace {
  int line = 0;
  int firstCorner = 0; // into Scan::cornerFlags
  int material = -1;   // into Scan::usemtlNames
  size_t offset = 0;   // start of its line in the text
};

struct Scan {
  std::vector<Eigen::Vector3d> positions;
  std::vector<int> positionLine;
  std::vector<Eigen::Vector2d> texcoords;
  int nNormals = 0;
  std::vector<ScanFace> faces;
  std::vector<unsigned char> cornerFlags;           // per corner, kHasVT | kHasVN
  std::vector<std::pair<int, std::string>> mtllibs; // line, name
  std::vector<std::string> usemtlNames;             // distinct, non-empty
  std::vector<int> usemtlLine;                      // first line of each name

  int corners(size_t f) const {
    const size_t next = f + 1 < faces.size() ? faces[f + 1].firstCorner : cornerFlags.size();
    return static_cast<int>(next) - faces[f].firstCorner;
  }
};

/// "PATH:LINE: ", the start of a message about a line.
std::string at(const std::string& path, int line);
/// The pre-scan of an OBJ's text: every `v` (numbers and line), `vt`, `vn` count, face (line, corners' fields,
/// material), `mtllib` and `usemtl`; a malformed number or index field fails with its line.
Status scanObj(const std::string& path, const std::string& text, Scan& s);
/// Field `component` (0 v, 1 vt, 2 vn) of corner `k` of the face whose line starts at `offset`, as written.
std::string rawIndex(const std::string& text, size_t offset, int k, int component);
/// "face refers to vertex 120 but the file defines 100 vertices" (relative indices explained).
std::string indexMessage(const std::string& raw, int resolved, int count, const char* what, const char* whats);
/// Where a material library's text is cut into pieces of `perPiece` materials: the offsets of every
/// perPiece-th `newmtl` line after the first piece (which also holds what comes before the first `newmtl`),
/// starting with 0.
std::vector<size_t> materialPieces(const std::string& text, int perPiece);
/// What a file that is not a UTF-8 (or ASCII) text is ("" for a text); a UTF-8 byte-order mark is blanked.
std::string checkText(std::string& text);
/// Whether any line is a face statement ("f" then a blank).
bool hasFaceStatement(const std::string& text);

} // namespace spin::objscan
