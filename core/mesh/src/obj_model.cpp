#include "spin/mesh/obj_model.h"

#include <algorithm>

namespace spin {

bool ObjModel::hasTexcoords() const {
  if (cornerVT.empty()) return false;
  return std::all_of(cornerVT.begin(), cornerVT.end(), [](int i) { return i >= 0; });
}

} // namespace spin
