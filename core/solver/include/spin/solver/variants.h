#pragma once
// The eigen solver's variants: which eigenproblem gives lambda. One table (variantTable()) names each with its
// help text, the eigenproblem it solves and what it supports; the CLI's and the editor's usages, the solver
// panel, Python and every error message about variants read it. Each variant's eigenproblem lives in its own
// file behind one interface (core/solver/src/eigenproblem.h); docs/architecture.md, "Adding a solver variant".

#include <string>
#include <vector>

namespace spin {

enum class EigenVariant {
  Standard,    // Eq. 7: (AV)*(AV) l = gamma l, V = M_V^{-1/2} rescaled to mean 1, smallest gamma, converged
  Generalized, // Eq. 6: A*A l = gamma B*A l, the gamma of smallest |gamma|, converged
  SpinXForm    // SpinXForm v0.1: E = A^H M_F A, exactly 3 inverse iterations from lambda = 1
};

struct VariantInfo {
  EigenVariant id;
  const char* name;            // "standard": the CLI's --variant, sessions, scripts and Python
  const char* summary;         // "Eq. 7, converged": after the name in usages and the solver panel
  const char* eigenproblem;    // what it solves, for the panel's tooltip and the docs
  bool boundaryConditions;     // solves under the boundary conditions of Sec. 5.7 (else: the free boundary only)
  bool proxyPreview;           // the multiresolution proxy previews it (else: steps with the last factor)
  bool warmStart;              // starts from the last lambda (else: from lambda = 1 every time)
  bool constantRhoKeepsClosed; // a constant rho on a closed mesh gives the identity (isIdentityRequest)
};

/// Every variant, in the order usages and the panel list them (the first is the default).
const std::vector<VariantInfo>& variantTable();
/// The table's entry of v.
const VariantInfo& variantInfo(EigenVariant v);
const char* variantName(EigenVariant v);
/// false, and `out` untouched, for a name not in the table.
bool parseVariant(const std::string& name, EigenVariant& out);
/// "standard|generalized|spinxform", for usage lines.
std::string variantChoices();
/// "standard, generalized or spinxform", for messages; with `only`, the variants that have that property.
std::string variantList(bool VariantInfo::*only = nullptr);
/// The message for a variant name not in the table: "unknown variant 'x' (standard, generalized or spinxform)".
std::string unknownVariantMessage(const std::string& name);

} // namespace spin
