// The lowest bending pairs of the cyclic UIC60 rail on its Winkler bed (formulation §2, §2.14) against the
// Timoshenko beam on an elastic foundation (§2.15) at the cyclic wavenumbers k = 2πn/L, with the 3D mesh's
// own section properties (A, I, κ from the 8-node section mesh it is extruded from).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "mesher/profile.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/section_mesh.hpp"
#include "mesher/section_properties.hpp"
#include "modal/eigensolver.hpp"
#include "modal/slicing_eigensolver.hpp"
#include "modal/solid_assembly.hpp"
#include "modal/timoshenko_foundation.hpp"

namespace rm = railmodal::mesher;
namespace rmod = railmodal::modal;
using std::numbers::pi;

namespace {

constexpr double kLength = 42.0;  // the cyclic period L (m)
constexpr int kMaxWave = 10;      // n = 1 .. 10: λ down to L/10

// The rigid-section motions of a cross-section whose amplitude varies along x as cos or sin kx.
enum class Family { longitudinal, lateral, vertical, torsion };

// The field of `family` (translation along x, y, z, or rotation about the x axis through `axis`) times
// cos kx (sine false) or sin kx, at the mesh nodes.
Eigen::VectorXd harmonic_field(const rm::RailMesh& mesh, Family family, double k, bool sine,
                               const rm::Point2& axis) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(mesh.dof_count());
  for (Eigen::Index n = 0; n < mesh.node_count(); ++n) {
    const double x = mesh.nodes(n, 0), a = sine ? std::sin(k * x) : std::cos(k * x);
    if (family == Family::torsion)
      u.segment<3>(3 * n) << 0.0, -a * (mesh.nodes(n, 2) - axis.y()), a * (mesh.nodes(n, 1) - axis.x());
    else
      u[3 * n + static_cast<int>(family)] = a;  // the enum's order is x, y, z
  }
  return u;
}

// A mode's family and wavenumber index: those of the harmonic rigid-section field that carries the largest
// share of its kinetic energy, Σ_{cos, sin} (fᵀMφ)² / (fᵀMf) for M-normalised φ.
struct ModeClass {
  Family family = Family::vertical;
  int n = 0;
  double share = 0;
};

class ModeClassifier {
 public:
  ModeClassifier(const rm::RailMesh& mesh, const rmod::SparseMatrix& mass, const rm::Point2& centroid,
                 int max_wave) {
    for (int n = 0; n <= max_wave; ++n)
      for (Family f : {Family::longitudinal, Family::lateral, Family::vertical, Family::torsion})
        for (bool sine : {false, true}) {
          if (n == 0 && sine) continue;
          const Eigen::VectorXd u = harmonic_field(mesh, f, 2 * pi * n / kLength, sine, centroid);
          const Eigen::VectorXd mu = mass * u;
          fields_.push_back({f, n, mu / std::sqrt(u.dot(mu))});
        }
  }

  ModeClass classify(const Eigen::VectorXd& shape) const {
    std::vector<ModeClass> shares;
    for (const Field& field : fields_) {
      const double p = field.mass_times_unit.dot(shape);
      auto same = [&](const ModeClass& c) { return c.family == field.family && c.n == field.n; };
      auto it = std::find_if(shares.begin(), shares.end(), same);
      if (it == shares.end()) it = shares.insert(shares.end(), {field.family, field.n, 0.0});
      it->share += p * p;
    }
    return *std::max_element(shares.begin(), shares.end(),
                             [](const ModeClass& a, const ModeClass& b) { return a.share < b.share; });
  }

 private:
  struct Field {
    Family family;
    int n;
    Eigen::VectorXd mass_times_unit;  // M f / √(fᵀMf)
  };
  std::vector<Field> fields_;
};

// Lateral bending coupled with torsion by the bed, rigid sections (the explanation of the lateral pairs,
// docs/validation.md): DOFs (v, ψ, θ) = lateral displacement of the shear centre, bending rotation about
// z, twist about the shear centre, as v = V cos kx, ψ = Ψ sin kx, θ = Θ cos kx. Timoshenko bending
// (EI_zz, κ_z GA) and Saint-Venant torsion (GJ, no warping), the lateral bed k_y at the foot bottom z = 0
// (moving with v + z_s θ), the vertical bed spread over the foot width (k_z b_f²/12 against θ), the
// longitudinal one (k_x b_f²/12 against ψ); the centroid moves laterally with v − (z_c − z_s) θ.
// Returns the two lowest ω (rad/s).
std::array<double, 2> lateral_torsion_omegas(const rm::SectionProperties& s, const rmod::SolidMaterial& steel,
                                             const rmod::WinklerBed& bed, double foot_width, double k) {
  const double G = steel.young / (2 * (1 + steel.poisson)), kGA = s.kappa_z * G * s.area;
  const Eigen::Vector3d bed_k = bed.stiffness_per_length();
  const double z_s = s.shear_centre.y(), offset = s.centroid.y() - z_s, spread = foot_width * foot_width / 12;
  Eigen::Matrix3d K, M = Eigen::Matrix3d::Zero();
  K << kGA * k * k + bed_k[1], kGA * k, bed_k[1] * z_s,                      //
      kGA * k, steel.young * s.I_zz * k * k + kGA + bed_k[0] * spread, 0.0,  //
      bed_k[1] * z_s, 0.0, G * s.torsion_constant * k * k + bed_k[1] * z_s * z_s + bed_k[2] * spread;
  const double rhoA = steel.density * s.area;
  M(0, 0) = rhoA;
  M(0, 2) = M(2, 0) = -rhoA * offset;
  M(1, 1) = steel.density * s.I_zz;
  M(2, 2) = rhoA * offset * offset + steel.density * (s.I_yy + s.I_zz);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> eig(K, M, Eigen::EigenvaluesOnly);
  return {std::sqrt(eig.eigenvalues()[0]), std::sqrt(eig.eigenvalues()[1])};
}

}  // namespace

TEST(RailBendingPairs, VerticalPairsMatchTimoshenkoOnFoundation) {
  const auto start = std::chrono::steady_clock::now();
  // UIC60 at a 50 mm section size (34 quadrilaterals) in 84 equal layers (h = L/84 = 0.5 m, kh = 0.75 at
  // n = 10): 45 360 DOFs. Convergence, measured at n = 10: 42 / 56 / 84 layers give +2.4e-2 / +8.7e-3 /
  // +2.0e-3 against the beam, an h⁴ law with a limit of +3e-4; the 40 and 25 mm sections give the same
  // errors within 1.5e-4 (docs/validation.md).
  const rm::Profile profile =
      rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  rm::SectionMeshOptions options;
  options.size = 0.05;
  const int layers = 84;
  const rm::SectionMesh section = rm::mesh_section(profile, options);
  const rmod::SolidMaterial steel{};
  const rm::SectionProperties props = rm::section_properties(section, steel.poisson);
  const rm::RailMesh mesh =
      rm::extrude(section, Eigen::VectorXd::LinSpaced(layers + 1, -0.5 * kLength, 0.5 * kLength), true);
  const rmod::WinklerBed bed;
  const rmod::FeModel fe = rmod::assemble_rail(mesh, steel, bed);
  std::printf(
      "%ld DOFs; the mesh's section: A %.3f cm2, I_yy %.1f cm4, I_zz %.1f cm4, kappa_y %.4f, kappa_z %.4f, "
      "z_c %.2f mm, z_s %.2f mm\n",
      long(mesh.dof_count()), 1e4 * props.area, 1e8 * props.I_yy, 1e8 * props.I_zz, props.kappa_y,
      props.kappa_z, 1e3 * props.centroid.y(), 1e3 * props.shear_centre.y());

  // The beams with the mesh's own section: vertical on k_z, lateral on k_y = 0.8 k_z.
  auto beam = [&](double second_moment, double kappa, double foundation) {
    return rmod::TimoshenkoOnFoundation{steel.young,   steel.poisson, steel.density, props.area,
                                        second_moment, kappa,         foundation};
  };
  const rmod::TimoshenkoOnFoundation vertical =
      beam(props.I_yy, props.kappa_y, bed.stiffness_per_length()[2]);
  const rmod::TimoshenkoOnFoundation lateral = beam(props.I_zz, props.kappa_z, bed.stiffness_per_length()[1]);
  auto wavenumber = [](int n) { return 2 * pi * n / kLength; };
  // Every mode up to 5 % above the beam's n = 10 vertical frequency (the 3D one is 0.2 % above it): 59
  // modes, longitudinal n ≤ 1, lateral n ≤ 17, vertical n ≤ 10.
  rmod::ModeSelection selection;
  selection.max_frequency_hz =
      1.05 * rmod::timoshenko_branches(vertical, wavenumber(kMaxWave)).bending / (2 * pi);
  const rmod::SlicingEigensolver slicing;
  const rmod::SymmetricEigensolver& solver = slicing;
  const rmod::EigenPairs modes = solver.lowest_modes(fe.K + fe.Kw, fe.M, selection);

  // Fields up to n = 30 classify them all (lateral waves up to n = 17 lie below that frequency).
  const ModeClassifier classifier(mesh, fe.M, props.centroid, 30);
  std::vector<ModeClass> classes;
  for (Eigen::Index m = 0; m < modes.omega.size(); ++m)
    classes.push_back(classifier.classify(modes.shapes.col(m)));
  auto pair = [&](Family family, int n) {
    std::vector<Eigen::Index> found;
    for (Eigen::Index m = 0; m < modes.omega.size(); ++m)
      if (classes[m].family == family && classes[m].n == n) found.push_back(m);
    return found;
  };

  std::printf(
      " n | vertical: ref (Hz)  3D (Hz)   error    | lateral: ref (Hz)  3D (Hz)   error    | coupled "
      "lateral-torsion (Hz) error\n");
  for (int n = 1; n <= kMaxWave; ++n) {
    const double k = wavenumber(n), w_vertical = rmod::timoshenko_branches(vertical, k).bending,
                 w_lateral = rmod::timoshenko_branches(lateral, k).bending,
                 w_coupled = lateral_torsion_omegas(props, steel, bed, mesh.foot_width, k)[0];
    const std::vector<Eigen::Index> v = pair(Family::vertical, n), l = pair(Family::lateral, n);
    // A cyclic wave n ≥ 1 is a pair (cos and sin): one vertical and one lateral pair per n.
    ASSERT_EQ(v.size(), 2u) << "vertical n = " << n;
    ASSERT_EQ(l.size(), 2u) << "lateral n = " << n;
    for (Eigen::Index m : v) {
      // The rest of a vertical pair's kinetic energy is mostly the section's rotation, (I_yy/A) k² of it:
      // 0.9 % at n = 10.
      EXPECT_GT(classes[m].share, 0.98) << "vertical n = " << n;
      // 1 %: what the beam lacks — the section's own deformation on the bed (measured −5e-4 at n = 0 to
      // 3), the longitudinal bed's restraint of the section rotation at the foot, higher-order shear
      // terms beyond κ — is ~5e-4; the rest is the mesh along x (+1.7e-3 at n = 10, kh = 0.75).
      EXPECT_NEAR(modes.omega[m] / w_vertical, 1.0, 1e-2) << "vertical n = " << n;
    }
    for (Eigen::Index m : l) {
      // Lateral motion and twist together: the lateral translation carries 68 % (n = 1) to 91 % (n = 10).
      EXPECT_GT(classes[m].share, 0.6) << "lateral n = " << n;
      // The bed at the foot, 48 mm below the shear centre, couples lateral bending and torsion: the
      // pair lies 19–57 % below the uncoupled beam, and within 3 % of the coupled rigid-section model,
      // which lacks warping stiffness and the web's bending (measured −0.6 % at n = 1 to +2.0 % at 10).
      EXPECT_NEAR(modes.omega[m] / w_coupled, 1.0, 3e-2) << "lateral n = " << n;
    }
    std::printf("%2d | %17.3f %8.3f %+.3e | %16.3f %8.3f %+.3e | %28.3f %+.3e\n", n, w_vertical / (2 * pi),
                modes.omega[v[0]] / (2 * pi), modes.omega[v[0]] / w_vertical - 1, w_lateral / (2 * pi),
                modes.omega[l[0]] / (2 * pi), modes.omega[l[0]] / w_lateral - 1, w_coupled / (2 * pi),
                modes.omega[l[0]] / w_coupled - 1);
  }
  std::printf("%ld modes, %.1f s\n", long(modes.omega.size()),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}
