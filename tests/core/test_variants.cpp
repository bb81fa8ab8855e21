// The table of solver variants (spin/solver/variants.h) against what the solver does: every name parses back to
// its variant, the lists in messages and usages are the table's, and each property the table claims (boundary
// conditions, the identity for a constant rho) is what SpinSolver does.

#include "spin/solver/spin_solver.h"
#include "spin/solver/variants.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace spin {
namespace {

// The largest vertex displacement against the mesh's radius.
double relativeDifference(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const double radius = (b.rowwise() - b.colwise().mean()).rowwise().norm().maxCoeff();
  return (a - b).rowwise().norm().maxCoeff() / radius;
}

TEST(Variants, EveryNameParsesBackToItsVariant) {
  std::set<std::string> names;
  for (const VariantInfo& v : variantTable()) {
    EXPECT_TRUE(names.insert(v.name).second) << v.name << " twice";
    EigenVariant parsed = EigenVariant::SpinXForm == v.id ? EigenVariant::Standard : EigenVariant::SpinXForm;
    ASSERT_TRUE(parseVariant(v.name, parsed)) << v.name;
    EXPECT_EQ(parsed, v.id);
    EXPECT_STREQ(variantName(v.id), v.name);
    EXPECT_EQ(&variantInfo(v.id).name[0], &v.name[0]);
    EXPECT_GT(std::string(v.summary).size(), 0u);
    EXPECT_GT(std::string(v.eigenproblem).size(), 0u);
  }
  EXPECT_EQ(variantTable().front().id, SpinOptions().variant); // the first is the default
  EigenVariant untouched = EigenVariant::Generalized;
  EXPECT_FALSE(parseVariant("eq9", untouched));
  EXPECT_FALSE(parseVariant("", untouched));
  EXPECT_FALSE(parseVariant("Standard", untouched)); // names are exact
  EXPECT_EQ(untouched, EigenVariant::Generalized);
}

TEST(Variants, MessagesAndUsagesListTheTable) {
  EXPECT_EQ(variantChoices(), "standard|generalized|spinxform");
  EXPECT_EQ(variantList(), "standard, generalized or spinxform");
  EXPECT_EQ(variantList(&VariantInfo::boundaryConditions), "standard");
  EXPECT_EQ(unknownVariantMessage("eq9"), "unknown variant 'eq9' (standard, generalized or spinxform)");
  std::string joined;
  for (const VariantInfo& v : variantTable()) joined += (joined.empty() ? "" : "|") + std::string(v.name);
  EXPECT_EQ(variantChoices(), joined);
}

TEST(Variants, BoundaryConditionsAreRefusedExactlyWhereTheTableSays) {
  const auto disk = test::diskMesh(8);
  SpinSolver solver(disk);
  ASSERT_TRUE(solver.setupStatus().ok()) << solver.setupStatus().message;
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(disk->nFaces(), 0.5);
  for (const VariantInfo& v : variantTable()) {
    SCOPED_TRACE(v.name);
    SpinOptions o;
    o.variant = v.id;
    o.boundary = BoundaryCondition::Keep;
    const SpinResult r = solver.solve(rho, o);
    if (v.boundaryConditions) {
      EXPECT_TRUE(r.status.ok()) << r.status.message;
    } else {
      ASSERT_EQ(r.status.code, StatusCode::InvalidInput);
      EXPECT_EQ(r.status.message, "boundary conditions are implemented for the " +
                                      variantList(&VariantInfo::boundaryConditions) + " variant");
    }
  }
}

TEST(Variants, AConstantRhoOnAClosedMeshIsTheIdentityWhereTheTableSays) {
  const auto sphere = test::sphereMesh(6);
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(sphere->nFaces(), 1.5);
  SpinSolver solver(sphere);
  ASSERT_TRUE(solver.setupStatus().ok());
  for (const VariantInfo& v : variantTable()) {
    SCOPED_TRACE(v.name);
    SpinOptions o;
    o.variant = v.id;
    EXPECT_EQ(isIdentityRequest(*sphere, rho, o), v.constantRhoKeepsClosed);
    if (!v.constantRhoKeepsClosed) continue;
    // The shortcut is right: the solve itself gives back the sphere (up to the similarity the placement fits).
    const SpinResult r = solver.solve(rho, o);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_LT(relativeDifference(r.positions, sphere->V), 1e-6);
  }
}

} // namespace
} // namespace spin
