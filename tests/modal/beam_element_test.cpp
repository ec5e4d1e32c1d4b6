// Hermite beam element matrices (docs/formulation.md eqs. 1.2, 2.1–2.4),
// computed by Gauss quadrature, against the textbook closed forms written out
// here independently.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "modal/beam_element.hpp"

namespace railmodal::modal {
namespace {

constexpr double kH = 0.42;  // the reference beam's element length (42 m / 100)

BeamProperties reference_properties() {
  return BeamProperties{};
}

// Consistent mass ρAh/420 [...] (Przemieniecki).
Matrix4d closed_form_mass(double rho_a, double h) {
  Matrix4d m;
  m << 156, 22 * h, 54, -13 * h,              //
      22 * h, 4 * h * h, 13 * h, -3 * h * h,  //
      54, 13 * h, 156, -22 * h,               //
      -13 * h, -3 * h * h, -22 * h, 4 * h * h;
  return rho_a * h / 420.0 * m;
}

// Bending stiffness EI/h³ [...].
Matrix4d closed_form_stiffness(double ei, double h) {
  Matrix4d k;
  k << 12, 6 * h, -12, 6 * h,               //
      6 * h, 4 * h * h, -6 * h, 2 * h * h,  //
      -12, -6 * h, 12, -6 * h,              //
      6 * h, 2 * h * h, -6 * h, 4 * h * h;
  return ei / (h * h * h) * k;
}

// ∫ρA N'ᵀN' = ρA/(30h) [...]: the matrix of the geometric stiffness of a beam under unit axial force.
Matrix4d closed_form_convective_stiffness(double rho_a, double h) {
  Matrix4d a;
  a << 36, 3 * h, -36, 3 * h,            //
      3 * h, 4 * h * h, -3 * h, -h * h,  //
      -36, -3 * h, 36, -3 * h,           //
      3 * h, -h * h, -3 * h, 4 * h * h;
  return rho_a / (30.0 * h) * a;
}

// ∫ρA NᵀN' = ρA/60 [...].
Matrix4d closed_form_convective(double rho_a, double h) {
  Matrix4d g;
  g << -30, 6 * h, 30, -6 * h,   //
      -6 * h, 0, 6 * h, -h * h,  //
      -30, -6 * h, 30, 6 * h,    //
      6 * h, h * h, -6 * h, 0;
  return rho_a / 60.0 * g;
}

// Round-off of a 4-point quadrature sum of O(1) terms, relative to the matrix norm.
constexpr double kRoundOff = 1e-13;

void expect_matrix_near(const Matrix4d& computed, const Matrix4d& expected) {
  EXPECT_LE((computed - expected).norm(), kRoundOff * expected.norm()) << "computed\n"
                                                                       << computed << "\nexpected\n"
                                                                       << expected;
}

TEST(BeamElement, MassAndStiffnessMatchTextbook) {
  const BeamProperties p = reference_properties();
  const BeamElementMatrices e = beam_element_matrices(kH, p);
  expect_matrix_near(e.M, closed_form_mass(p.mass_per_length, kH));
  expect_matrix_near(e.K, closed_form_stiffness(p.bending_stiffness(), kH));
}

TEST(BeamElement, ConvectiveMatricesMatchClosedForm) {
  const BeamProperties p = reference_properties();
  const BeamElementMatrices e = beam_element_matrices(kH, p);
  expect_matrix_near(e.G, closed_form_convective(p.mass_per_length, kH));
  expect_matrix_near(e.A, closed_form_convective_stiffness(p.mass_per_length, kH));
}

TEST(BeamElement, BedMatricesScaleTheShapeIntegrals) {
  const BeamProperties p = reference_properties();
  const BeamElementMatrices e = beam_element_matrices(kH, p);
  expect_matrix_near(e.Kw, closed_form_mass(p.bed_stiffness, kH));
  expect_matrix_near(e.Cw, closed_form_mass(p.bed_damping, kH));
  expect_matrix_near(e.Kcw, -closed_form_convective(p.bed_damping, kH));
}

// G + Gᵀ = ρA [NᵀN] from 0 to h = ρA (e₃e₃ᵀ − e₁e₁ᵀ): integration by parts,
// the identity that makes the assembled cyclic G skew (eq. 2.2).
TEST(BeamElement, ConvectiveMatrixIsSkewUpToEndTerms) {
  const BeamProperties p = reference_properties();
  const Matrix4d g = beam_element_matrices(kH, p).G;
  Matrix4d end_terms = Matrix4d::Zero();
  end_terms(0, 0) = -p.mass_per_length;
  end_terms(2, 2) = p.mass_per_length;
  expect_matrix_near(g + g.transpose(), end_terms);
}

// Rigid translation (1, 0, 1, 0) and rigid rotation about the left end
// (0, 1, h, 1) are exact in the cubic basis: K annihilates both, A the first.
TEST(BeamElement, RigidModesCarryNoStrain) {
  const BeamElementMatrices e = beam_element_matrices(kH, reference_properties());
  const Eigen::Vector4d translation(1, 0, 1, 0), rotation(0, 1, kH, 1);
  EXPECT_LE((e.K * translation).norm(), kRoundOff * e.K.norm());
  EXPECT_LE((e.K * rotation).norm(), kRoundOff * e.K.norm());
  EXPECT_LE((e.A * translation).norm(), kRoundOff * e.A.norm());
}

TEST(BeamElement, RejectsNonPhysicalProperties) {
  BeamProperties p = reference_properties();
  p.young = 0.0;
  EXPECT_THROW(validate(p, "test"), InputError);
  p = reference_properties();
  p.bed_damping = -1.0;
  EXPECT_THROW(validate(p, "test"), InputError);
  EXPECT_THROW(beam_properties_from_json({{"young", 1.0}}, "test"), InputError);
}

TEST(BeamElement, PropertiesRoundTripThroughJson) {
  BeamProperties p;
  p.bed_damping = 1234.5;
  const BeamProperties q = beam_properties_from_json(to_json(p), "test");
  EXPECT_EQ(q.young, p.young);
  EXPECT_EQ(q.second_moment, p.second_moment);
  EXPECT_EQ(q.mass_per_length, p.mass_per_length);
  EXPECT_EQ(q.bed_stiffness, p.bed_stiffness);
  EXPECT_EQ(q.bed_damping, p.bed_damping);
}

}  // namespace
}  // namespace railmodal::modal
