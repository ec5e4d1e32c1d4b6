// The spinning wheelset's FE model (docs/formulation.md §3, eqs. 3.9–3.15): rigid-body fields, the
// suspension's averaging coupling, the convective operators of the spin and the centrifugal load, checked
// against identities of the continuum that the discrete operators must keep (docs/validation.md,
// "Wheelset FE model").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "mesher/wheelset_description.hpp"
#include "mesher/wheelset_mesh.hpp"
#include "mesher/wheelset_mesh_io.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/mirror_symmetry.hpp"
#include "modal/solid_assembly.hpp"

namespace fs = std::filesystem;
namespace rm = railmodal::mesher;
namespace rmod = railmodal::modal;

namespace {

const fs::path kPreset = fs::path(RAILMODAL_SOURCE_DIR) / "mesher" / "profiles" / "wheelset_s1002.toml";

// The quick preset's meridian (pipelines/cases/wheelset-quick.mk) revolved through `layers` uniform
// stations: symmetric about the planes x = 0 and z = 0, so the journals' centroids lie on the axis.
rm::StoredWheelsetMesh wheelset_mesh(int layers) {
  const rm::WheelsetDescription w = rm::load_wheelset(kPreset);
  rm::WheelsetMeshOptions o;
  o.section_size = 0.06;
  o.tread_size = 0.01;
  o.tread_depth = 0.02;
  static const rm::MeridianMesh meridian = rm::mesh_meridian(w, o);
  const Eigen::VectorXd stations =
      Eigen::VectorXd::LinSpaced(layers + 1, -std::numbers::pi, std::numbers::pi);
  return {rm::revolve(meridian, stations), w.density, w.profile.taping_line_radius};
}

// The rigid-body fields of the nodes about the origin (the axle centre): translations e_i, rotations
// e_i × u (columns 0–2, 3–5); column 4 is the spin field L u = e_y × u.
Eigen::MatrixXd rigid_fields(const rmod::FeModel& fe) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(fe.dof_count(), 6);
  for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p) {
    const Eigen::Vector3d u = fe.nodes.row(p).transpose();
    for (int i = 0; i < 3; ++i) {
      r(3 * p + i, i) = 1.0;
      r.block<3, 1>(3 * p, 3 + i) = Eigen::Vector3d::Unit(i).cross(u);
    }
  }
  return r;
}

}  // namespace

TEST(WheelsetAssembly, RigidBodyFieldsAndTheSuspensionLeaveExactlyTheSpinFree) {
  const rm::StoredWheelsetMesh mesh = wheelset_mesh(12);
  const rmod::PrimarySuspension s;
  const rmod::FeModel fe =
      rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density}, s, false);
  const Eigen::MatrixXd r = rigid_fields(fe);
  // K annihilates the rigid-body fields (reproduced exactly by the quadratic elements): round-off of
  // sums of ~80 entries of size ~‖K‖.
  const double k_scale = (Eigen::MatrixXd(fe.K.cwiseAbs() * r.cwiseAbs())).norm();
  EXPECT_LT((Eigen::MatrixXd(fe.K * r)).norm(), 1e-12 * k_scale);
  // The suspension acts on the journals' mean translations (eq. 3.14): a translation e_i meets 2 k_i and
  // 2 c_i (two boxes; the averaging weights sum to one), to round-off.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.col(i).dot(fe.Kw * r.col(i)) / (2 * s.stiffness[i]), 1.0, 1e-12) << "direction " << i;
    EXPECT_NEAR(r.col(i).dot(fe.Cw * r.col(i)) / (2 * s.damping[i]), 1.0, 1e-12) << "direction " << i;
  }
  // Of the six rigid-body motions exactly one, the spin about the axle, is free: the 6 x 6 suspension
  // stiffness on the M-orthonormal rigid fields has one zero eigenvalue (round-off: the journals are
  // symmetric about the axis) and five of the order of k (the smallest: rotations about x or z against
  // the vertical springs, k_z (2 y_j)² / I, far above round-off).
  const Eigen::MatrixXd gram = r.transpose() * (fe.M * r);
  const Eigen::MatrixXd basis = r * gram.llt().matrixU().solve(Eigen::MatrixXd::Identity(6, 6));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(basis.transpose() * (fe.Kw * basis));
  const Eigen::VectorXd lambda = eig.eigenvalues();
  EXPECT_LT(std::abs(lambda[0]), 1e-12 * lambda[5]);
  EXPECT_GT(lambda[1], 1e-3 * lambda[5]);
  const Eigen::VectorXd free = basis * eig.eigenvectors().col(0);
  const double spin_share = std::abs(free.dot(fe.M * r.col(4))) / std::sqrt(r.col(4).dot(fe.M * r.col(4)));
  EXPECT_NEAR(spin_share, 1.0, 1e-12);
}

TEST(WheelsetAssembly, ConvectiveOperatorsAndCentrifugalLoadKeepTheSpinIdentities) {
  // With d = (−z, 0, x)/r0 (eq. 3.10) and the spin field L u = −r0 d, linear fields are reproduced exactly
  // by the elements, so these hold to round-off with the assembly's own quadrature:
  //   (d·∇) e_i = 0: G e_i = A e_i = 0 (a translation is not convected);
  //   (d·∇)(L u) = L d = u_⊥/r0 with |u_⊥| = |L u|: (Lu)ᵀ A (Lu) = (Lu)ᵀ M (Lu) / r0² = I_polar / r0²;
  //   f_c = ∫ρ N u_⊥ / r0² (eq. 3.12): f_c · u_⊥ = I_polar / r0², f_c · (Lu) = 0 (u_⊥ ⟂ L u pointwise).
  const rm::StoredWheelsetMesh mesh = wheelset_mesh(12);
  const double r0 = mesh.taping_line_radius;
  const rmod::FeModel fe = rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density},
                                                   rmod::PrimarySuspension{}, false);
  const Eigen::MatrixXd r = rigid_fields(fe);
  Eigen::VectorXd radial = Eigen::VectorXd::Zero(fe.dof_count());
  for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p)
    radial.segment<3>(3 * p) << fe.nodes(p, 0), 0.0, fe.nodes(p, 2);
  const Eigen::VectorXd spin = r.col(4);
  const double polar = spin.dot(fe.M * spin);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((fe.G * r.col(i)).norm(), 1e-12 * rmod::one_norm(fe.G) * r.col(i).norm()) << "direction " << i;
    EXPECT_LT((fe.A * r.col(i)).norm(), 1e-12 * rmod::one_norm(fe.A) * r.col(i).norm()) << "direction " << i;
  }
  EXPECT_NEAR(spin.dot(fe.A * spin) * r0 * r0 / polar, 1.0, 1e-12);
  EXPECT_NEAR(fe.centrifugal_load.dot(radial) * r0 * r0 / polar, 1.0, 1e-12);
  EXPECT_LT(std::abs(fe.centrifugal_load.dot(spin)), 1e-12 * fe.centrifugal_load.norm() * spin.norm());
  // The polar moment of M (3 x 3 x 3 Gauss) against the exact one of the description: the chordal error of
  // 12 layers of 30° (eq. 3.6: −3.2e-4 for the mesh's own geometry, docs/validation.md) plus the quadrature
  // error of the mass integrand on curved elements; 1e-3 bounds both.
  const double polar_exact = rm::exact_mass_properties(rm::load_wheelset(kPreset)).polar_moment;
  RecordProperty("polar_ratio_minus_1", railmodal::log::cat(polar / polar_exact - 1.0));
  EXPECT_NEAR(polar / polar_exact, 1.0, 1e-3);
  // Against the exact integrals of the FE geometry (mesher's fe_mass_properties, eq. 3.6: its own 5-point
  // rules, exact for the element maps' polynomial integrands): M's mass e_xᵀ M e_x is exact too (the
  // volume integrand det J is of degree ≤ 5 per direction, within 3-point Gauss), to round-off; its polar
  // moment (L u)ᵀ M (L u) integrates (x² + z²) det J of degree 9 with 3 points: a quadrature error, measured
  // 9e-7 on these 30° elements (1e-5 bounds it).
  const rm::MassProperties geometry = rm::fe_mass_properties(mesh.mesh, mesh.density);
  const double mass = r.col(0).dot(fe.M * r.col(0));
  RecordProperty("mass_minus_fe_geometry", railmodal::log::cat(mass / geometry.mass - 1.0));
  RecordProperty("polar_minus_fe_geometry", railmodal::log::cat(polar / geometry.polar_moment - 1.0));
  std::printf(
      "FE mass %.10f kg, of the FE geometry %.10f kg (%.1e); polar %.8f, of the FE geometry %.8f (%.1e)\n",
      mass, geometry.mass, mass / geometry.mass - 1.0, polar, geometry.polar_moment,
      polar / geometry.polar_moment - 1.0);
  EXPECT_NEAR(mass / geometry.mass, 1.0, 1e-12);
  EXPECT_NEAR(polar / geometry.polar_moment, 1.0, 1e-5);
}

TEST(WheelsetAssembly, GyroscopicSkewDefectAndCentrifugalFormsConvergeUnderCircumferentialRefinement) {
  // Two forms that agree for an exact body of revolution (integration by parts along θ, eq. 3.13): the
  // gyroscopic integral is skew, and the kinetic energy's centrifugal term equals the body-force form,
  // −G d_nodes = f_c with G the skew part (G d = ∫ρ N (d·∇)d = −∫ρ N u_⊥/r0² for the unskewed integral).
  // The FE surface is a chain of parabolas through points of circles, so the defects are geometric and
  // must fall as the circumference is refined: the test asks for at least a factor 4 per halving of Δθ
  // (measured in docs/validation.md).
  std::vector<double> load_defect;
  for (int layers : {12, 24}) {
    const rm::StoredWheelsetMesh mesh = wheelset_mesh(layers);
    const rmod::FeModel fe = rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density},
                                                     rmod::PrimarySuspension{}, false);
    Eigen::VectorXd d(fe.dof_count());
    for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p)
      d.segment<3>(3 * p) << -fe.nodes(p, 2) / mesh.taping_line_radius, 0.0,
          fe.nodes(p, 0) / mesh.taping_line_radius;
    load_defect.push_back((fe.G * d + fe.centrifugal_load).norm() / fe.centrifugal_load.norm());
  }
  RecordProperty("load_defect_12", railmodal::log::cat(load_defect[0]));
  RecordProperty("load_defect_24", railmodal::log::cat(load_defect[1]));
  EXPECT_LT(load_defect[1], 0.25 * load_defect[0]);
}

TEST(WheelsetAssembly, CentrifugalPrestressCancelsTheSpinSofteningOfTheSpinMode) {
  // Eq. 3.17: in the continuum K_σ (L u) = A (L u) (both ∫ρ N L u / r0², by equilibrium and by parts), so the
  // spin stays a zero mode at every V. Discretely the quadratic form vanishes to round-off: by the virial
  // of the discrete equilibrium (test fields x e_x, z e_z are FE fields), (Lu)ᵀ K_σ (Lu) = ∫(σ_xx + σ_zz)
  // = f_c · u_⊥ = (Lu)ᵀ A (Lu); the residual vector (A − K_σ) L u is a discretisation error that must
  // fall under circumferential refinement. Without K_σ the spin mode has the stiffness −V² (Lu)ᵀA(Lu) =
  // −Ω² per unit modal mass: a divergence at the spin rate.
  std::vector<double> residual;
  for (int layers : {6, 12}) {
    const rm::StoredWheelsetMesh mesh = wheelset_mesh(layers);
    rmod::WheelsetAssemblyReport report;
    const rmod::FeModel fe = rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density},
                                                     rmod::PrimarySuspension{}, true, &report);
    const Eigen::VectorXd spin = rigid_fields(fe).col(4);
    const double polar = spin.dot(fe.M * spin), r0 = mesh.taping_line_radius;
    // Round-off of ∫(σ_xx + σ_zz) against ∫ρ|u_⊥|²/r0²: sums over all elements of stresses ~ ρ Ω² r0².
    EXPECT_LT(std::abs(spin.dot(fe.A * spin)) * r0 * r0 / polar, 1e-9) << layers << " layers";
    residual.push_back(report.spin_residual);
  }
  RecordProperty("spin_residual_6", railmodal::log::cat(residual[0]));
  RecordProperty("spin_residual_12", railmodal::log::cat(residual[1]));
  EXPECT_LT(residual[1], 0.5 * residual[0]);
}

TEST(WheelsetAssembly, ASuspensionWithoutJournalFacesIsAnInputError) {
  // The averaging weights divide by the journal's area: a mesh without journal faces cannot carry the
  // suspension (it would give NaN weights), but a free body needs none.
  rm::StoredWheelsetMesh mesh = wheelset_mesh(6);
  mesh.mesh.journal_faces[0].resize(0, 8);
  mesh.mesh.journal_face_elements[0].resize(0);
  const rmod::SolidMaterial steel{210e9, 0.3, mesh.density};
  EXPECT_THROW(rmod::assemble_wheelset(mesh, steel, rmod::PrimarySuspension{}, false), railmodal::InputError);
  const rmod::PrimarySuspension none{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  EXPECT_NO_THROW(rmod::assemble_wheelset(mesh, steel, none, false));
}

// The convective rows D_c at the two contact nodes (eqs. 3.18–3.19), d = (−z, 0, x)/r0 the spin field of G
// (eq. 3.9): exact to round-off on linear fields a + B u (the isoparametric elements represent them on any
// geometry: (d·∇)(B u) = B d, at the contact nodes B e_x — the spin L u gives −e_z); on the quadratic
// x z e_x, (d·∇)(x z) = (x² − z²)/r0 = −r0 at (0, ±y_t, −r0), which the revolved elements (parabolas
// through points of circles) approach as the stations are refined.
TEST(WheelsetAssembly, ConvectiveRowsAreTheCircumferentialDerivative) {
  std::vector<double> quadratic_error;
  for (int layers : {12, 24}) {
    const rm::StoredWheelsetMesh mesh = wheelset_mesh(layers);
    const rmod::FeModel fe = rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density},
                                                     rmod::PrimarySuspension{}, false);
    ASSERT_EQ(fe.contact_convection.rows(), 6);
    const double r0 = mesh.taping_line_radius;
    const Eigen::Matrix3d b = (Eigen::Matrix3d() << 1, -2, 3, 0.5, 4, -1, -3, 2, 0.25).finished();
    const Eigen::Vector3d a(0.1, -0.2, 0.3);
    Eigen::VectorXd linear(fe.dof_count()), quadratic = Eigen::VectorXd::Zero(fe.dof_count());
    for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p) {
      const Eigen::Vector3d u = fe.nodes.row(p).transpose();
      linear.segment<3>(3 * p) = a + b * u;
      quadratic(3 * p) = u.x() * u.z();
    }
    const Eigen::VectorXd got = fe.contact_convection * linear;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d u = fe.nodes.row(fe.contact_dofs(3 * side) / 3).transpose();
      const Eigen::Vector3d d(-u.z() / r0, 0.0, u.x() / r0);
      // Round-off of J⁻¹ on 1 cm tread elements against |B| ~ 4.
      EXPECT_LT((got.segment<3>(3 * side) - b * d).cwiseAbs().maxCoeff(), 1e-11) << layers << " layers";
      EXPECT_LT((d - Eigen::Vector3d::UnitX()).norm(), 1e-12);  // the contact node is at (0, ±y_t, −r0)
      const double spin = (fe.contact_convection.row(3 * side + 2) * rigid_fields(fe).col(4)).value();
      EXPECT_NEAR(spin, -1.0, 1e-11);
    }
    quadratic_error.push_back(std::abs((fe.contact_convection * quadratic)(0) + r0) / r0);
    std::printf("[measured] %d layers: (d·∇)(x z) at the contact node, relative error %.3e\n", layers,
                quadratic_error.back());
  }
  // The revolved elements' interpolation error, second order in Δθ: a factor 4 per halving asymptotically,
  // 3.6 measured from 30° to 15° stations (pre-asymptotic); at least 3 asked.
  EXPECT_LT(quadratic_error[1], quadratic_error[0] / 3);
}

// The reflection y → −y of the revolved wheelset (eq. 2.6i) commutes with K and M to the mirror split's gate
// and with the projected operators to the class projection's (eq. 2.7f). With the centrifugal prestress (as
// railmodal-assemble makes it) A − K_σ carries the prestress solve's residual, so its defect is far above
// K's: 1.8e-10 on the quick pipeline's wheelset, which a 1e-12 gate refused.
TEST(WheelsetAssembly, TheReflectionCommutesWithEveryOperatorWithinItsGate) {
  // The quick pipeline's mesh (pipelines/cases/wheelset-quick.mk): graded angular stations.
  const rm::WheelsetDescription w = rm::load_wheelset(kPreset);
  rm::WheelsetMeshOptions o;
  o.section_size = 0.06;
  o.tread_size = 0.01;
  o.tread_depth = 0.02;
  const double r0 = w.profile.taping_line_radius;
  const Eigen::VectorXd stations = rm::angular_stations(
      {.length = 2.0 * std::numbers::pi * r0, .h0 = 0.03, .graded_fraction = 0.5, .h_outer = 0.6}, r0);
  const rm::StoredWheelsetMesh mesh{rm::revolve(rm::mesh_meridian(w, o), stations), w.density, r0};
  const rmod::FeModel fe = rmod::assemble_wheelset(mesh, rmod::SolidMaterial{210e9, 0.3, mesh.density},
                                                   rmod::PrimarySuspension{}, true);
  ASSERT_TRUE(fe.mirror.has_value());
  // The premise: the prestressed A's defect is above the split's 1e-12 (else this test would not test).
  EXPECT_GT(rmod::mirror_asymmetry(fe.A, *fe.mirror), rmod::kMirrorInvariance);
  for (const auto& [matrix, name] : {std::pair{&fe.K, "K"}, std::pair{&fe.M, "M"}}) {
    const double defect = rmod::mirror_asymmetry(*matrix, *fe.mirror);
    std::printf("[measured] max |RXR - X| / max |X| of %s: %.2e\n", name, defect);
    EXPECT_LE(defect, rmod::kMirrorInvariance) << name;
  }
  for (const auto& [matrix, name] :
       {std::pair{&fe.G, "G"}, std::pair{&fe.A, "A"}, std::pair{&fe.Cw, "Cw"}, std::pair{&fe.Kw, "Kw"}}) {
    const double defect = rmod::mirror_asymmetry(*matrix, *fe.mirror);
    std::printf("[measured] max |RXR - X| / max |X| of %s: %.2e\n", name, defect);
    EXPECT_LE(defect, rmod::kProjectedMirrorInvariance) << name;
  }
}
