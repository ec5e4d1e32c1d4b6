// The 3D solid rail assembly (docs/formulation.md §1, §2, eqs. 1.5–1.8, 2.14), checked against what it was
// not derived from: linear-field patch test against the closed-form strain energy, the rigid-body null space,
// ρ·volume, the Timoshenko bending dispersion of a cyclic bar, the harmonic-field integrals of G, A and
// K_cw, and the bed totals k_i L, c_i L.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/profile.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/rail_mesh_element.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/section_mesh.hpp"
#include "mesher/section_properties.hpp"
#include "modal/solid_assembly.hpp"
#include "modal/solid_element.hpp"
#include "modal/timoshenko_foundation.hpp"
#include "solid_fields.hpp"

namespace rm = railmodal::mesher;
namespace rmod = railmodal::modal;
using railmodal::testing::nodal_field;
using railmodal::testing::rectangle_bar;
using railmodal::testing::rectangle_section;
using railmodal::testing::rigid_modes;
using std::numbers::pi;

namespace {

const rmod::SolidMaterial kSteel{};  // E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³

Eigen::MatrixXd dense(const rmod::SparseMatrix& m) {
  return Eigen::MatrixXd(m);
}

// The displacement gradient of the linear test field u = B x, and the strain energy density of u,
// λ (tr ε)² + 2μ ε:ε with ε = sym(B) (eq. 1.6), in closed form.
const Eigen::Matrix3d kGradient =
    (Eigen::Matrix3d() << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 7e-4, 3e-4, 1.5e-3).finished();

double linear_field_energy_density() {
  const Eigen::Matrix3d eps = 0.5 * (kGradient + kGradient.transpose());
  const double nu = kSteel.poisson, E = kSteel.young;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  return lambda * eps.trace() * eps.trace() + 2 * mu * eps.array().square().sum();
}

// cos kx (or sin kx) along component i.
Eigen::VectorXd harmonic(const rm::RailMesh& mesh, double k, int i, bool sine) {
  return nodal_field(mesh, [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d((sine ? std::sin(k * x.x()) : std::cos(k * x.x())) * Eigen::Vector3d::Unit(i));
  });
}

double relative_asymmetry(const rmod::SparseMatrix& m, double sign) {
  const rmod::SparseMatrix mt = m.transpose();
  return (m + sign * mt).norm() / m.norm();  // Frobenius
}

// A distorted hexahedron: the unit cube's nodes moved by up to 15 % of its side (mid-edge nodes included:
// the isoparametric map reproduces linear fields for any node positions, as long as det J > 0).
rmod::HexCoordinates distorted_hex() {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> shift(-0.15, 0.15);
  rmod::HexCoordinates x;
  for (int a = 0; a < 20; ++a)
    for (int i = 0; i < 3; ++i) x(a, i) = 0.5 * (1 + rm::kHex20Reference[a][i]) + shift(random);
  return x;
}

}  // namespace

// ---------------------------------------------------------------- element level

TEST(SolidElement, LinearFieldHasClosedFormStrainEnergy) {
  // Patch test at element level: u = B x gives the constant strain ε = sym(B), so uᵀKu must be exactly
  // V (λ (tr ε)² + 2μ ε:ε) (eq. 1.6); any error in B, D or the Jacobian breaks it.
  const rmod::HexCoordinates x = distorted_hex();
  const rmod::SolidElementMatrices e = rmod::solid_element_matrices(x, kSteel, 0);
  Eigen::Matrix<double, 60, 1> u;
  for (int a = 0; a < 20; ++a) u.segment<3>(3 * a) = kGradient * x.row(a).transpose();
  const double energy = e.volume * linear_field_energy_density();
  // 3x3x3 Gauss is not exact on a distorted element (rational integrand), but a constant strain field
  // gives a constant integrand times det J, whose integral is the volume: round-off only.
  EXPECT_NEAR(u.dot(e.K * u) / energy, 1.0, 1e-10);
  // Σ_ab ∫N_a N_b = ∫1 (the shape functions sum to one): the mass integral and the volume agree.
  EXPECT_NEAR(e.n_n.sum(), e.volume, 1e-12 * e.volume);  // Σ N_a = 1
}

TEST(SolidElement, RigidBodyMotionsAreInTheNullSpaceOfK) {
  const rmod::HexCoordinates x = distorted_hex();
  const rmod::SolidElementMatrices e = rmod::solid_element_matrices(x, kSteel, 0);
  for (int m = 0; m < 6; ++m) {
    Eigen::Matrix<double, 60, 1> u;
    for (int a = 0; a < 20; ++a) {
      const Eigen::Vector3d t = Eigen::Vector3d::Unit(m % 3), p = x.row(a).transpose();
      u.segment<3>(3 * a) = m < 3 ? t : Eigen::Vector3d(t.cross(p));
    }
    // Round-off: K entries ~ E h, sums of ~60 of them.
    EXPECT_LT((e.K * u).norm(), 1e-12 * e.K.norm() * u.norm()) << "rigid mode " << m;
  }
  // The element has exactly 6 zero eigenvalues: the 7th is a deformation mode, far from round-off.
  const Eigen::SelfAdjointEigenSolver<rmod::Matrix60d> eig(e.K);
  EXPECT_LT(std::abs(eig.eigenvalues()[5]), 1e-12 * eig.eigenvalues()[59]);
  EXPECT_GT(eig.eigenvalues()[6], 1e-4 * eig.eigenvalues()[59]);
}

TEST(SolidElement, InvertedElementIsANumericalErrorNamingIt) {
  rmod::HexCoordinates x = distorted_hex();
  x.col(0) *= -1.0;  // a mirror image: det J < 0 everywhere
  try {
    rmod::solid_element_matrices(x, kSteel, 42);
    FAIL() << "no error";
  } catch (const railmodal::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("solid element 42"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- assembled, free segment

TEST(SolidAssembly, PatchTestOnADistortedFreeBar) {
  // Interior nodes moved at random: a linear field must leave no residual K u there (the classical patch
  // test), and uᵀKu must be the closed-form strain energy of the whole bar.
  rm::RailMesh mesh = rectangle_bar(0.1, 0.2, 2, 2, 0.8, 4, false);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> shift(-0.2, 0.2);
  std::vector<bool> interior(static_cast<std::size_t>(mesh.node_count()));
  for (Eigen::Index n = 0; n < mesh.node_count(); ++n) {
    const Eigen::Vector3d p = mesh.nodes.row(n);
    interior[n] =
        std::abs(p.x()) < 0.4 - 1e-9 && std::abs(p.y()) < 0.05 - 1e-9 && p.z() > 1e-9 && p.z() < 0.2 - 1e-9;
    if (interior[n])
      mesh.nodes.row(n) +=
          Eigen::RowVector3d(0.2 * shift(random), 0.05 * shift(random), 0.05 * shift(random));
  }
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
  const Eigen::VectorXd u =
      nodal_field(mesh, [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(kGradient * x); });
  const Eigen::VectorXd f = fe.K * u;
  double interior_residual = 0.0;
  int interior_count = 0;
  for (Eigen::Index n = 0; n < mesh.node_count(); ++n)
    if (interior[n]) {
      interior_residual = std::max(interior_residual, f.segment<3>(3 * n).norm());
      ++interior_count;
    }
  EXPECT_GT(interior_count, 5);
  EXPECT_LT(interior_residual, 1e-10 * f.lpNorm<Eigen::Infinity>());
  // The volume as integrated (Σ_e ∫det J, the x-translation's mass over ρ), which the interior moves leave
  // at w h L up to the quadrature of the distorted elements.
  const Eigen::VectorXd t = rigid_modes(mesh).col(0);
  const double volume = t.dot(fe.M * t) / kSteel.density;
  EXPECT_NEAR(volume / (0.1 * 0.2 * 0.8), 1.0, 1e-6);
  EXPECT_NEAR(u.dot(f) / (volume * linear_field_energy_density()), 1.0, 1e-10);
}

TEST(SolidAssembly, FreeSegmentHasSixRigidBodyModesAndMassRhoV) {
  const rm::RailMesh mesh = rectangle_bar(0.06, 0.1, 2, 2, 0.8, 4, false);
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
  const Eigen::MatrixXd r = rigid_modes(mesh);
  for (int m = 0; m < 6; ++m)
    EXPECT_LT((fe.K * r.col(m)).norm(), 1e-12 * fe.K.norm() * r.col(m).norm()) << "rigid mode " << m;
  // Exactly six: the dense generalised spectrum has six zeros, the seventh is a bending mode.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense(fe.K), dense(fe.M));
  const Eigen::VectorXd lambda = eig.eigenvalues();
  EXPECT_LT(std::abs(lambda[5]), 1e-9 * lambda[6]);
  EXPECT_GT(lambda[6], 1.0);  // (rad/s)²: the first bending mode of a 0.8 m bar is ~10² Hz
  // Total mass, each direction: 1ᵀ M_i 1 = ρ w h L (eq. 1.7), and the translation's kinetic energy.
  const double mass = kSteel.density * 0.06 * 0.1 * 0.8;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.col(i).dot(fe.M * r.col(i)) / mass, 1.0, 1e-12);
}

// ---------------------------------------------------------------- cyclic bar: Timoshenko and G, A

namespace {

// Relative error of the computed frequency nearest to the reference.
double nearest_error(const Eigen::VectorXd& omega, double reference) {
  double best = 1e300;
  for (double w : omega) best = std::min(best, std::abs(w - reference) / reference);
  return best;
}

}  // namespace

TEST(SolidAssembly, CyclicBarBendingConvergesToTimoshenko) {
  // The cyclic bar has bending pairs at k = 2πn/L (formulation §2). A 6 cm x 10 cm steel bar, L = 1.6 m:
  // kr ≈ 0.11 for n = 1, so the Timoshenko corrections are ~1 % and the beam model itself is good to
  // O((kr)⁴) ~ 1e-4 beyond them (3D vs Timoshenko: Cowper's κ = 10(1+ν)/(12+11ν)).
  const double w = 0.06, h = 0.1, L = 1.6, area = w * h, nu = kSteel.poisson;
  const double kappa = 10 * (1 + nu) / (12 + 11 * nu);
  std::vector<double> errors;
  for (int layers : {6, 12, 24}) {
    const rm::RailMesh mesh = rectangle_bar(w, h, 2, 2, L, layers, true);
    const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense(fe.K), dense(fe.M),
                                                                        Eigen::EigenvaluesOnly);
    const Eigen::VectorXd omega = eig.eigenvalues().head(20).cwiseMax(0.0).cwiseSqrt();
    double worst = 0.0;
    for (int n : {1, 2}) {
      const double k = 2 * pi * n / L;
      for (double I : {w * h * h * h / 12, h * w * w * w / 12}) {  // vertical, lateral bending
        const rmod::TimoshenkoOnFoundation bar{kSteel.young, nu, kSteel.density, area, I, kappa, 0.0};
        const double reference = rmod::timoshenko_branches(bar, k).bending;  // free bar: no foundation
        worst = std::max(worst, nearest_error(omega, reference));
      }
    }
    errors.push_back(worst);
    std::printf("cyclic bar, %d layers (kh = %.2f for n = 2): worst error vs Timoshenko %.2e\n", layers,
                4 * pi / layers, worst);
  }
  // Quadratic elements along x: the frequency error falls faster than h² (measured: 1.4e-1, 1.6e-2,
  // 2.8e-3 for 6, 12, 24 layers) down to the floor of the comparison itself, ~1e-3: the 2x2 section's own
  // discretisation and the difference between 3D elasticity and Timoshenko's κ at kr ≈ 0.2 (n = 2).
  EXPECT_GT(errors[0] / errors[1], 4.0);
  EXPECT_GT(errors[1] / errors[2], 4.0);
  EXPECT_LT(errors[2], 4e-3);
}

TEST(SolidAssembly, CyclicGIsSkewAndAIsSymmetricPositiveSemidefinite) {
  const double w = 0.06, h = 0.1, L = 1.2;
  const rm::RailMesh mesh = rectangle_bar(w, h, 2, 2, L, 8, true);
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
  // G + Gᵀ is a boundary term (§2), which the cyclic closure removes: round-off only.
  EXPECT_LT(relative_asymmetry(fe.G, +1.0), 1e-13);
  EXPECT_LT(relative_asymmetry(fe.A, -1.0), 1e-13);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense(fe.A), Eigen::EigenvaluesOnly);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
  // Fields constant along x are the null space of both: ∂u/∂x = 0.
  const Eigen::VectorXd flat = nodal_field(mesh, [](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(x.y() * x.z(), x.z() * x.z(), 1 + x.y());
  });
  EXPECT_LT((fe.A * flat).norm(), 1e-10 * fe.A.norm() * flat.norm());
  EXPECT_LT((fe.G * flat).norm(), 1e-10 * fe.G.norm() * flat.norm());
  // Harmonic fields (k = 2π/L): vᵀGu = ρ ∫ v ∂u/∂x dV = −ρ k A L/2 for u = cos kx, v = sin kx, and
  // uᵀAu = ρ k² A L/2. Quadratic interpolation of cos with kh = 0.79: relative error O((kh)⁴/360) ~ 1e-3.
  const double k = 2 * pi / L, rhoAL2 = kSteel.density * w * h * L / 2;
  for (int i = 0; i < 3; ++i) {
    const Eigen::VectorXd u = harmonic(mesh, k, i, false), v = harmonic(mesh, k, i, true);
    EXPECT_NEAR(v.dot(fe.G * u) / (-k * rhoAL2), 1.0, 5e-3) << "component " << i;
    EXPECT_NEAR(u.dot(fe.A * u) / (k * k * rhoAL2), 1.0, 5e-3) << "component " << i;
  }
}

// ---------------------------------------------------------------- bed

TEST(SolidAssembly, BedTotalsAndConvectiveBedTerm) {
  const double w = 0.15, h = 0.1, L = 1.2;
  const rm::RailMesh mesh = rectangle_bar(w, h, 4, 1, L, 8, true);
  ASSERT_NEAR(mesh.foot_width, w, 1e-15);
  rmod::WinklerBed bed;  // 43.7 MN/m², 12.6 kN s/m², 10 % / 80 %
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, bed);
  // Uniform translations: 1ᵀ K_w,i 1 = k_i L, 1ᵀ C_w,i 1 = c_i L (per unit length, spread over b_f).
  const Eigen::MatrixXd r = rigid_modes(mesh);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.col(i).dot(fe.Kw * r.col(i)) / (bed.stiffness_per_length()[i] * L), 1.0, 1e-12);
    EXPECT_NEAR(r.col(i).dot(fe.Cw * r.col(i)) / (bed.damping_per_length()[i] * L), 1.0, 1e-12);
    EXPECT_LT((fe.Kcw * r.col(i)).norm(), 1e-12 * fe.Kcw.norm());  // a uniform motion has no ∂/∂x
  }
  // K_cw = −∫ Nᵀ diag(c)/b_f ∂N/∂x dΓ: skew on the cyclic bed (no end faces) and, for u = cos kx,
  // v = sin kx in direction i, vᵀ K_cw u = c_i k L/2 (interpolation error as for G above).
  EXPECT_LT(relative_asymmetry(fe.Kcw, +1.0), 1e-13);
  const double k = 2 * pi / L;
  for (int i = 0; i < 3; ++i) {
    const Eigen::VectorXd u = harmonic(mesh, k, i, false), v = harmonic(mesh, k, i, true);
    EXPECT_NEAR(v.dot(fe.Kcw * u) / (bed.damping_per_length()[i] * k * L / 2), 1.0, 5e-3)
        << "component " << i;
    // Face G analogue: for fields of x alone the hexahedra and the bed faces interpolate alike (the
    // quadratic in x through the three stations), so the face's tangential ∂/∂x and the volume's give
    // vᵀK_cw u / c_i = −(b_f/b_f) ∫ v u_x dx = −vᵀG u / (ρ w h) to round-off.
    const double bed_form = v.dot(fe.Kcw * u) / bed.damping_per_length()[i];
    EXPECT_NEAR(bed_form, -v.dot(fe.G * u) / (kSteel.density * w * h), 1e-12 * std::abs(bed_form));
  }
  // The bed acts on the foot-bottom nodes only: no entry off z = 0.
  for (Eigen::Index col = 0; col < fe.Kw.outerSize(); ++col)
    for (rmod::SparseMatrix::InnerIterator it(fe.Kw, col); it; ++it)
      if (it.value() != 0.0) {
        ASSERT_NEAR(mesh.nodes(it.row() / 3, 2), 0.0, 1e-15);
      }
}

// ---------------------------------------------------------------- UIC60, coarse

TEST(SolidAssembly, Uic60MassIsRhoAL) {
  const rm::Profile profile =
      rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  rm::SectionMeshOptions options;
  options.size = 0.025;
  const rm::SectionMesh section = rm::mesh_section(profile, options);
  const rm::RailMesh mesh = rm::extrude(section, Eigen::VectorXd::LinSpaced(5, -1.0, 1.0), true);
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
  const double area = rm::section_properties(section).area;
  const Eigen::VectorXd ones_z =
      nodal_field(mesh, [](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 1); });
  // The mesh's area (its own quadrature), exact for the straight extrusion: round-off.
  EXPECT_NEAR(ones_z.dot(fe.M * ones_z) / (kSteel.density * area * 2.0), 1.0, 1e-12);
  EXPECT_NEAR(ones_z.dot(fe.Kw * ones_z) / (43.7e6 * 2.0), 1.0, 1e-12);
  EXPECT_LT(relative_asymmetry(fe.G, +1.0), 1e-13);
  EXPECT_EQ(fe.contact_dofs.size(), 3);
  EXPECT_EQ(fe.contact_dofs[2], 3 * mesh.contact_node + 2);
  EXPECT_EQ(fe.model, rmod::kRail3dModel);
}

// ---------------------------------------------------------------- the stage tool on a rail mesh

namespace {

// Exit status of `railmodal-<tool> --quiet <arguments>` (stderr to `log`).
int run_tool(const std::string& tool, const std::string& arguments, const std::string& log) {
  const std::string command =
      std::string(RAILMODAL_BIN_DIR) + "/railmodal-" + tool + " --quiet " + arguments + " 2> " + log;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(SolidAssembly, AssembleToolDispatchesOnTheRailMeshSchema) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("railmodal-solid-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string mesh = (dir / "rail.mesh.h5").string(), fe_path = (dir / "rail.fe.h5").string(),
                    log = (dir / "stderr.txt").string();
  ASSERT_EQ(run_tool("mesh-rail",
                     "-p " + std::string(RAILMODAL_SOURCE_DIR) +
                         "/mesher/profiles/uic60.toml --section-size 0.025 --length 2 --h0 0.1 "
                         "--graded-fraction 0 --h-outer 0.5 -o " +
                         mesh,
                     log),
            0);
  ASSERT_EQ(run_tool("assemble",
                     "--mesh " + mesh + " --poisson 0.28 --bed-lateral-fraction 0.5 -o " + fe_path, log),
            0);
  const rmod::FeModel fe = rmod::read_fe_model(fe_path);
  const rm::RailMesh rail = rm::read_rail_mesh(mesh);
  EXPECT_EQ(fe.model, rmod::kRail3dModel);
  EXPECT_EQ(fe.dof_count(), rail.dof_count());
  EXPECT_EQ(fe.contact_dofs[0], 3 * rail.contact_node);
  // The artifact is the library's assembly with the options given (ν = 0.28, lateral bed 50 %).
  rmod::SolidMaterial material;
  material.poisson = 0.28;
  rmod::WinklerBed bed;
  bed.lateral_fraction = 0.5;
  const rmod::FeModel direct = rmod::assemble_rail(rail, material, bed);
  EXPECT_EQ((fe.K - direct.K).norm(), 0.0);
  EXPECT_EQ((fe.Kw - direct.Kw).norm(), 0.0);
  // The mirror-meshed UIC60 section: the mirror map is written and read back (docs/artifacts.md).
  ASSERT_TRUE(fe.mirror.has_value() && direct.mirror.has_value());
  EXPECT_EQ(fe.mirror->dof, direct.mirror->dof);
  EXPECT_EQ(fe.mirror->sign, direct.mirror->sign);
  const railmodal::io::ArtifactReader reader(fe_path, rmod::kFeSchema, rmod::kFeSchemaVersion,
                                             rmod::kFeSchemaVersion);
  EXPECT_EQ(reader.numeric_attribute("", "poisson").value_or(0), 0.28);
  EXPECT_EQ(reader.numeric_attribute("", "bed_stiffness_y").value_or(0), 0.5 * 43.7e6);
  // Not a mesh: the error names the file and the schemas accepted.
  EXPECT_NE(run_tool("assemble", "--mesh " + fe_path + " -o " + (dir / "x.fe.h5").string(), log), 0);
  std::ifstream in(log);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("railmodal.rail_mesh"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.fe.h5"));
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- mesh geometry checks of railmodal-assemble

namespace {

// A small cyclic bar written as a rail mesh artifact after `edit`, assembled: each defect is refused on one
// line (exit status 2) naming the file, the element or node and the problem, and no FE artifact is written.
class AssembleRefusesBadGeometry : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("railmodal-geometry-" + std::string(test->name()) + "-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    mesh_ = rectangle_bar(0.1, 0.15, 2, 2, 1.0, 4, true);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void expect_refused(const std::string& expected) {
    const std::string mesh = (dir_ / "bad.mesh.h5").string(), fe = (dir_ / "bad.fe.h5").string();
    {
      railmodal::io::ArtifactWriter w(mesh, rm::kRailMeshSchema, rm::kRailMeshSchemaVersion, "mesh-rail",
                                      nlohmann::json::object(), {}, railmodal::io::Overwrite::replace);
      rm::write_rail_mesh(mesh_, {"bar", {}, {}}, w);
      w.commit();
    }
    const std::string log = (dir_ / "stderr.txt").string();
    EXPECT_EQ(run_tool("assemble", "--mesh " + mesh + " -o " + fe, log), 2);
    std::ifstream in(log);
    const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(message.find("railmodal-assemble: error: file '" + mesh + "', " + expected), std::string::npos)
        << message;
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
    EXPECT_FALSE(std::filesystem::exists(fe));
  }

  std::filesystem::path dir_;
  rm::RailMesh mesh_;
};

}  // namespace

TEST_F(AssembleRefusesBadGeometry, InvertedHexahedron) {
  // Element 5 (layer 1) with its end faces swapped: the same nodes, ζ running along −x, det J < 0.
  const Eigen::Matrix<int, 1, 20> n = mesh_.elements.row(5);
  const int swap[20] = {4, 5, 6, 7, 0, 1, 2, 3, 16, 17, 10, 18, 12, 19, 14, 15, 8, 9, 11, 13};
  for (int a = 0; a < 20; ++a) mesh_.elements(5, a) = n[swap[a]];
  expect_refused("dataset 'elements/nodes': element 5 (layer 1, section quad 1) is inverted: det J = -");
}

TEST_F(AssembleRefusesBadGeometry, FoldedHexahedron) {
  // A mid-edge node of element 0 pushed past the far corner of its edge: the element folds near it.
  const int corner = mesh_.elements(0, 1), mid = mesh_.elements(0, 8);
  mesh_.nodes.row(mid) = mesh_.nodes.row(corner) + 0.6 * (mesh_.nodes.row(corner) - mesh_.nodes.row(mid));
  expect_refused("dataset 'elements/nodes': element 0 (layer 0, section quad 0) is inverted: det J = -");
}

TEST_F(AssembleRefusesBadGeometry, ElementListingANodeTwice) {
  mesh_.elements(2, 19) = mesh_.elements(2, 0);
  expect_refused("dataset 'elements/nodes': element 2 (layer 0, section quad 2) lists node " +
                 std::to_string(mesh_.elements(2, 0)) + " twice");
}

TEST_F(AssembleRefusesBadGeometry, CoincidentNodes) {
  // An extra node on top of node 7.
  const Eigen::Index n = mesh_.nodes.rows();
  mesh_.nodes.conservativeResize(n + 1, 3);
  mesh_.nodes.row(n) = mesh_.nodes.row(7);
  expect_refused("dataset 'nodes/xyz': node " + std::to_string(n) + " coincides with node 7 at (");
}

TEST_F(AssembleRefusesBadGeometry, CoincidentNodesAcrossTheSeam) {
  // An extra node at x = +L/2 is the first-section node at −L/2 of a cyclic mesh.
  const Eigen::Index n = mesh_.nodes.rows();
  const int seam = mesh_.first_section[0];
  mesh_.nodes.conservativeResize(n + 1, 3);
  mesh_.nodes.row(n) = mesh_.nodes.row(seam) + Eigen::RowVector3d(mesh_.length, 0.0, 0.0);
  expect_refused("dataset 'nodes/xyz': node " + std::to_string(n) + " coincides with node " +
                 std::to_string(seam) + " at (");
}

TEST_F(AssembleRefusesBadGeometry, ZeroLengthLayer) {
  // Stations 1 and 2 made one, with every node of layer 1 moved onto it: layer 1 has no length.
  const double from = mesh_.stations[1], to = mesh_.stations[2];
  for (Eigen::Index i = 0; i < mesh_.nodes.rows(); ++i)
    if (mesh_.nodes(i, 0) > from + 1e-12 && mesh_.nodes(i, 0) <= to + 1e-12) mesh_.nodes(i, 0) = from;
  mesh_.stations[2] = from;
  expect_refused("dataset 'stations/x': layer 1 from x = ");
}

// The convective rows D_c at the contact node (eqs. 3.18–3.19) on the shipped UIC60 section, open 0.8 m of
// four layers: exact, to round-off, on every field whose x-derivative the hexahedra represent exactly —
// the extrusion is affine along x, so x², x·y and x·z (y, z the curved sections' own isoparametric fields)
// are element fields whatever the section's curvature.
TEST(RailConvectionRows, AreExactOnFieldsTheElementsRepresent) {
  const rm::RailMesh mesh = railmodal::testing::coarse_uic60_rail(0.8, 4, false);
  const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
  ASSERT_EQ(fe.contact_convection.rows(), 3);
  ASSERT_EQ(fe.contact_convection.cols(), fe.dof_count());
  const Eigen::Matrix<double, 3, 7> c = (Eigen::Matrix<double, 3, 7>() << 1, 2, 3, 4, -5, 6, -7,  //
                                         -2, 0.5, -1.5, 3, 2, -1, 4,                              //
                                         0.3, -4, 2.5, -6, 1, 2, 0.5)
                                            .finished();
  const Eigen::VectorXd q = nodal_field(mesh, [&](const Eigen::Vector3d& u) {
    const double x = u.x(), y = u.y(), z = u.z();
    return Eigen::Vector3d(c * (Eigen::Matrix<double, 7, 1>() << 1, x, x * x, x * y, x * z, y, z).finished());
  });
  const Eigen::Vector3d u = mesh.nodes.row(mesh.contact_node).transpose();
  const Eigen::Vector3d expected = c.col(1) + 2 * u.x() * c.col(2) + u.y() * c.col(3) + u.z() * c.col(4);
  const Eigen::Vector3d got = fe.contact_convection * q;
  // Round-off of J⁻¹ on 5 cm elements, ~1e-15 of the field's gradient (|c| ~ 5 1/m).
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-11)
      << got.transpose() << " vs " << expected.transpose();
}

// D_c q against the L2 projection of the same derivative, (M⁻¹ G q) at the contact node: equal to round-off
// when ∂w/∂x is itself an element field (w = x² + x y + x z: the projection reproduces 2x + y + z), and
// both converging to k cos kx (1 + y/h) at second order in the layer length for a harmonic field on the
// cyclic rail (an identity between a pointwise and a Galerkin derivative that share no code but the
// shape functions).
TEST(RailConvectionRows, AgreeWithTheGalerkinDerivativeOfG) {
  const auto galerkin = [](const rmod::FeModel& fe, const Eigen::VectorXd& q) {
    const Eigen::SimplicialLDLT<rmod::SparseMatrix> mass(fe.M);
    return Eigen::Vector3d(mass.solve(fe.G * q)(fe.contact_dofs));
  };
  {
    const rm::RailMesh mesh = railmodal::testing::coarse_uic60_rail(0.8, 4, false);
    const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
    const Eigen::VectorXd q = nodal_field(mesh, [](const Eigen::Vector3d& u) {
      return Eigen::Vector3d::Constant(u.x() * u.x() + u.x() * u.y() + u.x() * u.z());
    });
    const Eigen::Vector3d pointwise = fe.contact_convection * q;
    // A sparse solve of M (cond ~ 1e3) against the nodal rows: ~1e-13 of the gradient (O(1)).
    EXPECT_LT((galerkin(fe, q) - pointwise).cwiseAbs().maxCoeff(), 1e-10);
  }
  const double length = 1.6, k = 2 * std::numbers::pi / length, h = 0.1;
  std::vector<double> pointwise_error, galerkin_error;
  for (int layers : {8, 16, 32}) {
    const rm::RailMesh mesh = railmodal::testing::coarse_uic60_rail(length, layers, true);
    const rmod::FeModel fe = rmod::assemble_rail(mesh, kSteel, rmod::WinklerBed{});
    const Eigen::VectorXd q = nodal_field(mesh, [&](const Eigen::Vector3d& u) {
      return Eigen::Vector3d(std::sin(k * u.x()) * (1 + u.y() / h) * Eigen::Vector3d::UnitZ());
    });
    const Eigen::Vector3d u = mesh.nodes.row(mesh.contact_node).transpose();
    const double exact = k * std::cos(k * u.x()) * (1 + u.y() / h);
    pointwise_error.push_back(std::abs((fe.contact_convection * q)(2) - exact) / k);
    galerkin_error.push_back(std::abs(galerkin(fe, q)(2) - exact) / k);
    std::printf("[measured] %d layers: D_c q error %.3e, (M^-1 G q)_c error %.3e (of k)\n", layers,
                pointwise_error.back(), galerkin_error.back());
  }
  // Quadratic elements: the interpolant's nodal derivative and the L2 projection are O(h²) (measured
  // factors ≥ 4 per halving; 3 leaves room for the pre-asymptotic 8 layers).
  for (std::size_t i = 1; i < pointwise_error.size(); ++i) {
    EXPECT_LT(pointwise_error[i], pointwise_error[i - 1] / 3);
    EXPECT_LT(galerkin_error[i], galerkin_error[i - 1] / 3);
  }
}
