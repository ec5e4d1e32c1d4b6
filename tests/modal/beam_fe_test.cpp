// Assembled cyclic moving-frame beam (docs/formulation.md eqs. 2.1–2.5):
// structure of the convective matrices, mass, rigid translation.
#include <gtest/gtest.h>

#include "mesher/beam_mesh.hpp"
#include "modal/fe_model.hpp"

namespace railmodal::modal {
namespace {

// The reference demonstrator: 42 m of UIC60, 100 elements (DATA.md §1).
constexpr double kLength = 42.0;
constexpr int kElements = 100;

FeModel reference_fe() {
  return assemble_beam(mesher::uniform_cyclic_mesh(kLength, kElements), BeamProperties{});
}

// Vertical rigid translation: w = 1, θ = 0 at every node.
Eigen::VectorXd translation(Eigen::Index dofs) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(dofs);
  for (Eigen::Index i = 0; i < dofs; i += 2) t(i) = 1.0;
  return t;
}

// Assembly sums O(1)-relative element entries: round-off relative to the norm.
constexpr double kRoundOff = 1e-13;

TEST(BeamFe, CyclicConvectiveMatrixIsSkew) {
  const FeModel fe = reference_fe();
  const Eigen::MatrixXd g(fe.G);
  // The element end terms ρA(e₃e₃ᵀ − e₁e₁ᵀ) cancel node by node around the cycle (eq. 2.2).
  EXPECT_LE((g + g.transpose()).norm(), kRoundOff * g.norm());
  const Eigen::MatrixXd kcw(fe.Kcw);
  EXPECT_LE((kcw + kcw.transpose()).norm(), kRoundOff * kcw.norm());
}

TEST(BeamFe, ConvectiveStiffnessIsSymmetricPositiveSemiDefinite) {
  const FeModel fe = reference_fe();
  const Eigen::MatrixXd a(fe.A);
  EXPECT_LE((a - a.transpose()).norm(), kRoundOff * a.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  // qᵀAq = ∫ρA (w')² ≥ 0; its null space is the rigid translation (w' = 0).
  EXPECT_GE(eig.eigenvalues()(0), -kRoundOff * eig.eigenvalues().maxCoeff());
  EXPECT_GT(eig.eigenvalues()(1), 1e-6 * eig.eigenvalues().maxCoeff());
  EXPECT_LE((a * translation(fe.dof_count())).norm(), kRoundOff * a.norm());
}

TEST(BeamFe, TotalMassIsRhoATimesLength) {
  const FeModel fe = reference_fe();
  const Eigen::VectorXd t = translation(fe.dof_count());
  const BeamProperties p;
  EXPECT_NEAR(t.dot(fe.M * t), p.mass_per_length * kLength, kRoundOff * p.mass_per_length * kLength);
  // The bed acts on the translation as k per metre over the whole length.
  EXPECT_NEAR(t.dot(fe.Kw * t), p.bed_stiffness * kLength, kRoundOff * p.bed_stiffness * kLength);
}

TEST(BeamFe, RigidTranslationIsStrainFree) {
  const FeModel fe = reference_fe();
  EXPECT_LE((fe.K * translation(fe.dof_count())).norm(), kRoundOff * Eigen::MatrixXd(fe.K).norm());
}

TEST(BeamFe, ContactAndOutputDofsAreVerticalDisplacements) {
  mesher::BeamMesh mesh = mesher::uniform_cyclic_mesh(kLength, kElements);
  mesh.output_nodes = mesher::nearest_nodes(mesh, {-1.0, 2.1});
  const FeModel fe = assemble_beam(mesh, BeamProperties{});
  EXPECT_EQ(fe.dof_count(), 2 * kElements);
  ASSERT_EQ(fe.contact_dofs.size(), 1);
  EXPECT_EQ(fe.contact_dofs(0), 2 * (kElements / 2));
  ASSERT_EQ(fe.output_dofs.size(), 2);
  EXPECT_EQ(fe.output_dofs(0), 2 * mesh.output_nodes(0));
  EXPECT_EQ(fe.output_dofs(1), 2 * mesh.output_nodes(1));
}

}  // namespace
}  // namespace railmodal::modal
