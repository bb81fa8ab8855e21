// The table of variants (spin/solver/variants.h): each variant's file defines its entry and its eigenproblem;
// this list puts them in order. A new variant: its enum value, its file, and one line here (and its file in
// core/CMakeLists.txt).

#include "eigenproblem.h"

namespace spin {

const Variant& standardVariant();
const Variant& generalizedVariant();
const Variant& spinxformVariant();

namespace {

const std::vector<const Variant*>& variants() {
  static const std::vector<const Variant*> all{&standardVariant(), &generalizedVariant(), &spinxformVariant()};
  return all;
}

} // namespace

void Eigenproblem::assemble(SpinSolver::Internals& d, const Eigen::VectorXd& rho) const {
  d.assembler->assemble(rho, scale(d), DiracProduct::AhMA, d.E);
}

const Variant& variant(EigenVariant v) {
  for (const Variant* entry : variants())
    if (entry->info.id == v) return *entry;
  return *variants().front();
}

const std::vector<VariantInfo>& variantTable() {
  static const std::vector<VariantInfo> table = [] {
    std::vector<VariantInfo> t;
    for (const Variant* entry : variants()) t.push_back(entry->info);
    return t;
  }();
  return table;
}

const VariantInfo& variantInfo(EigenVariant v) {
  return variant(v).info;
}

const char* variantName(EigenVariant v) {
  return variantInfo(v).name;
}

bool parseVariant(const std::string& name, EigenVariant& out) {
  for (const VariantInfo& v : variantTable())
    if (name == v.name) return out = v.id, true;
  return false;
}

std::string variantChoices() {
  std::string s;
  for (const VariantInfo& v : variantTable()) s += (s.empty() ? "" : "|") + std::string(v.name);
  return s;
}

std::string variantList(bool VariantInfo::*only) {
  std::vector<const char*> names;
  for (const VariantInfo& v : variantTable())
    if (!only || v.*only) names.push_back(v.name);
  std::string s;
  for (size_t k = 0; k < names.size(); ++k)
    s += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + std::string(names[k]);
  return s;
}

std::string unknownVariantMessage(const std::string& name) {
  return "unknown variant '" + name + "' (" + variantList() + ")";
}

} // namespace spin
