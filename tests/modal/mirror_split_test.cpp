// Mirror symmetry of the rail (docs/formulation.md §2.6i): the mirror map of a mirror-meshed UIC60 rail,
// the invariance of its assembled matrices, the class bases, and the modes solved by symmetry class against
// the modes of the whole model (dense solver, the same selection by count and by frequency), each of one
// parity; bad maps and non-invariant matrices rejected; a class that fails is reported from either process.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "modal/eigensolver.hpp"
#include "modal/mirror_split_eigensolver.hpp"
#include "modal/mirror_symmetry.hpp"
#include "modal/reduced_model.hpp"
#include "modal/solid_assembly.hpp"
#include "solid_fields.hpp"

namespace railmodal::modal {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// The cyclic UIC60 rail of rail_modes_test (30-quad section, mirror-meshed by the mesher, four 0.5 m
// layers: 1896 DOFs) on the reference bed.
const FeModel& rail() {
  static const FeModel fe =
      assemble_rail(testing::coarse_uic60_rail(2.0, 4, true), SolidMaterial{}, WinklerBed{});
  return fe;
}

// The first DOF of a node off the plane y = 0 (its image another node's DOF).
Eigen::Index off_plane_dof() {
  const MirrorMap& mirror = *rail().mirror;
  Eigen::Index i = 0;
  while (mirror.dof(i) == i) ++i;
  return i;
}

// R q: (R q)_i = s_i q_p(i).
Eigen::VectorXd reflected(const MirrorMap& mirror, const Eigen::VectorXd& q) {
  Eigen::VectorXd r(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) r(i) = mirror.sign(i) * q(mirror.dof(i));
  return r;
}

// The modes of the rail by class (dense per class, in two processes or one), and of the whole model.
EigenPairs split_modes(const ModeSelection& selection, bool concurrent) {
  const DenseEigensolver dense;
  return MirrorSplitEigensolver(dense, *rail().mirror, concurrent)
      .lowest_modes(rail().K + rail().Kw, rail().M, selection);
}

EigenPairs whole_modes(const ModeSelection& selection) {
  return DenseEigensolver().lowest_modes(rail().K + rail().Kw, rail().M, selection);
}

// The split and the whole solve are two dense solves of pencils equal to round-off: each λ to ~c ε λ_max
// absolute (Cholesky of M, tridiagonal QR), c ~ 10; λ_max/λ₁ ≈ 4e9 on this mesh (rail_modes_test).
void expect_same_modes(const EigenPairs& whole, const EigenPairs& split) {
  ASSERT_EQ(split.omega.size(), whole.omega.size());
  const Sparse stiffness = rail().K + rail().Kw;
  // λ_max estimated by ‖K‖₁/‖M‖₁ with a factor 10 of margin.
  const double lambda_max = 10 * one_norm(stiffness) / one_norm(rail().M);
  double worst = 0.0;
  for (Eigen::Index r = 0; r < whole.omega.size(); ++r) {
    const double lambda = whole.omega(r) * whole.omega(r);
    const double allowed = std::max(1e-10, 10 * kEpsilon * lambda_max / (2 * lambda));
    const double error = std::abs(split.omega(r) / whole.omega(r) - 1.0);
    worst = std::max(worst, error);
    EXPECT_LE(error, allowed) << "mode " << r;
  }
  std::printf("split vs whole: %ld modes, worst |d omega / omega| %.2e\n", long(whole.omega.size()), worst);
  // Each split mode is of one parity, R φ = ±φ, to round-off (the shapes are φ = T ψ exactly).
  int even = 0;
  for (Eigen::Index r = 0; r < split.omega.size(); ++r) {
    const Eigen::VectorXd phi = split.shapes.col(r), image = reflected(*rail().mirror, phi);
    const bool is_even = (image - phi).norm() < (image + phi).norm();
    even += is_even;
    EXPECT_LE(std::min((image - phi).norm(), (image + phi).norm()), 1e-12 * phi.norm()) << "mode " << r;
  }
  // Both classes present: vertical (even) and lateral (odd) bending among the lowest modes.
  EXPECT_GT(even, 0);
  EXPECT_LT(even, split.omega.size());
  // M-orthonormal across the classes: TᵀMT' = 0 for an invariant M.
  const Eigen::MatrixXd gram = split.shapes.transpose() * rail().M * split.shapes;
  EXPECT_LE((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-12);
}

// A per-class solver that fails with an InputError on the pencil of `rows` DOFs (one class) and is the
// dense solver on the other.
class FailingOn final : public SymmetricEigensolver {
 public:
  explicit FailingOn(Eigen::Index rows) : rows_(rows) {}
  EigenPairs lowest_modes(const Sparse& stiffness, const Sparse& mass,
                          const ModeSelection& selection) const override {
    if (stiffness.rows() == rows_) throw InputError("class of " + std::to_string(rows_) + " DOFs failed");
    return DenseEigensolver().lowest_modes(stiffness, mass, selection);
  }

 private:
  Eigen::Index rows_;
};

}  // namespace

TEST(MirrorMap, PairsEveryNodeOfTheMirrorMeshedRailWithItsImage) {
  const FeModel& fe = rail();
  ASSERT_TRUE(fe.mirror.has_value());
  const MirrorMap& mirror = *fe.mirror;
  EXPECT_NO_THROW(validate(mirror, fe.dof_count(), "test"));
  // The assembled matrices commute with R to round-off: the same element sums, another order.
  for (const Sparse* matrix : {&fe.K, &fe.M, &fe.Kw, &fe.G, &fe.A, &fe.Cw, &fe.Kcw}) {
    EXPECT_LE(mirror_asymmetry(*matrix, mirror), 1e-13);
  }
  // The class bases are orthonormal, complementary and of their parity.
  const Sparse even = class_basis(mirror, Parity::even), odd = class_basis(mirror, Parity::odd);
  EXPECT_EQ(even.cols() + odd.cols(), fe.dof_count());
  const Eigen::MatrixXd te(even), to(odd);
  EXPECT_LE((te.transpose() * te - Eigen::MatrixXd::Identity(te.cols(), te.cols())).norm(), 1e-13);
  EXPECT_LE((to.transpose() * to - Eigen::MatrixXd::Identity(to.cols(), to.cols())).norm(), 1e-13);
  EXPECT_LE((te.transpose() * to).norm(), 1e-13);
  for (Eigen::Index c = 0; c < te.cols(); c += 97) {
    EXPECT_LE((reflected(mirror, te.col(c)) - te.col(c)).norm(), 1e-15);
  }
  for (Eigen::Index c = 0; c < to.cols(); c += 97) {
    EXPECT_LE((reflected(mirror, to.col(c)) + to.col(c)).norm(), 1e-15);
  }
}

TEST(MirrorMap, NoneForAnAsymmetricMeshAndBadMapsRejected) {
  Eigen::MatrixX3d nodes(3, 3);
  nodes << 0.0, -0.1, 0.0,  //
      0.0, 0.1, 0.0,        //
      0.0, 0.0, 0.2;
  ASSERT_TRUE(mirror_map_of_nodes(nodes, 1e-9).has_value());
  EXPECT_EQ(mirror_map_of_nodes(nodes, 1e-9)->dof(3), 0);  // node 1's x is node 0's x
  nodes(1, 1) += 1e-6;                                     // 10 µm off on a 0.2 m mesh: no image
  EXPECT_FALSE(mirror_map_of_nodes(nodes, 1e-9).has_value());

  MirrorMap broken = *rail().mirror;
  std::swap(broken.dof(0), broken.dof(1));
  EXPECT_THROW(validate(broken, rail().dof_count(), "test"), InputError);
  MirrorMap flipped = *rail().mirror;
  const Eigen::Index i = off_plane_dof();
  flipped.sign(i) = -flipped.sign(i);  // its image keeps the other sign
  EXPECT_THROW(validate(flipped, rail().dof_count(), "test"), InputError);
}

// Eq. 2.6j: the one-pass gather of a class pencil against the products TᵀAT: the same sums in another order
// (a few ε of max |A|: 2.8e-16 measured), and exactly symmetric.
TEST(MirrorSplit, ClassMatrixByGatherEqualsTheProductOfTheBasis) {
  const Sparse stiffness = rail().K + rail().Kw;
  for (const Parity parity : {Parity::even, Parity::odd}) {
    const Sparse basis = class_basis(*rail().mirror, parity);
    for (const Sparse* a : {&stiffness, &rail().M}) {
      const Sparse product = basis.transpose() * *a * basis,
                   gathered = class_matrix(*a, *rail().mirror, parity);
      const double largest = Eigen::MatrixXd(product).cwiseAbs().maxCoeff();
      EXPECT_LE(Eigen::MatrixXd(gathered - product).cwiseAbs().maxCoeff(), 2e-15 * largest) << name(parity);
      EXPECT_EQ(Eigen::MatrixXd(gathered - Sparse(gathered.transpose())).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(MirrorSplit, ClassesGiveTheWholeModelsModesByCountAndByFrequency) {
  // 120 modes (43 Hz to 31 kHz, rail_modes_test): the count becomes a frequency limit by inertia counts.
  expect_same_modes(whole_modes({.count = 120, .max_frequency_hz = {}}),
                    split_modes({.count = 120, .max_frequency_hz = {}}, true));
  // All modes to 5 kHz, the classes one after the other.
  expect_same_modes(whole_modes({.count = {}, .max_frequency_hz = 5000.0}),
                    split_modes({.count = {}, .max_frequency_hz = 5000.0}, false));
}

TEST(MirrorSplit, ACountInsideAClusterTakesTheWholeCluster) {
  // 100 mirror pairs of DOFs (p(2i) = 2i + 1, s = +1) with K = diag(k), M = I: each k_i once in each class.
  // 30 pairs at k = 50 between 40 distinct values below and 30 above: the count jumps from 80 to 140 at 50,
  // past the window [82, 82 + 82/50 + 8] a count of 82 modes asks for; the limit closes on the cluster.
  const Eigen::Index pairs = 100;
  std::vector<double> k;
  for (int i = 1; i <= 40; ++i) k.push_back(i);
  for (int i = 0; i < 30; ++i) k.push_back(50.0);
  for (int i = 60; i < 90; ++i) k.push_back(i);
  Sparse stiffness(2 * pairs, 2 * pairs), mass(2 * pairs, 2 * pairs);
  MirrorMap mirror{Eigen::VectorXi(2 * pairs), Eigen::VectorXi::Ones(2 * pairs)};
  for (Eigen::Index i = 0; i < pairs; ++i) {
    for (int side = 0; side < 2; ++side) {
      stiffness.insert(2 * i + side, 2 * i + side) = k[i];
      mass.insert(2 * i + side, 2 * i + side) = 1.0;
      mirror.dof(2 * i + side) = static_cast<int>(2 * i + 1 - side);
    }
  }
  const DenseEigensolver dense;
  const EigenPairs split = MirrorSplitEigensolver(dense, mirror, false)
                               .lowest_modes(stiffness, mass, {.count = 82, .max_frequency_hz = {}});
  ASSERT_EQ(split.omega.size(), 82);
  EXPECT_NEAR(split.omega(79) * split.omega(79), 40.0, 1e-12);
  EXPECT_NEAR(split.omega(81) * split.omega(81), 50.0, 1e-12);
}

// Eq. 2.7e: the split's modes give reduced operators with exact zeros between the classes, where the whole
// projection has its round-off (below 1e-13 of the largest entry), and each class's block, summed over its
// representative DOFs only, equals the whole projection's to round-off (1e-13: another order of the sum).
TEST(MirrorSplit, ProjectionOnTheClassesIsExactlyBlockDiagonal) {
  const EigenPairs split = split_modes({.count = 60, .max_frequency_hz = {}}, false);
  const std::optional<Eigen::VectorXi> parity = mode_parities(*rail().mirror, split.shapes, 1e-12);
  ASSERT_TRUE(parity.has_value());
  const ReducedModel model = project(rail(), split, Eigen::VectorXd::Zero(60));
  const Eigen::MatrixXd raw_g = project_sparse(rail().G, split.shapes);
  int across = 0;
  for (Eigen::Index j = 0; j < 60; ++j)
    for (Eigen::Index i = 0; i < 60; ++i) {
      if ((*parity)(i) == (*parity)(j)) {
        EXPECT_NEAR(model.G(i, j), raw_g(i, j), 1e-13 * raw_g.cwiseAbs().maxCoeff());
        continue;
      }
      ++across;
      EXPECT_LE(std::abs(raw_g(i, j)), 1e-13 * raw_g.cwiseAbs().maxCoeff());
      for (const Eigen::MatrixXd* reduced : {&model.G, &model.A, &model.Cw, &model.Kcw})
        EXPECT_EQ((*reduced)(i, j), 0.0) << "entry " << i << ", " << j;
    }
  EXPECT_GT(across, 0);
}

// An operator that the reflection changes couples the classes: the projection says so instead of
// dropping the coupling.
TEST(MirrorSplit, ProjectionRejectsAnOperatorTheMirrorChanges) {
  const EigenPairs split = split_modes({.count = 20, .max_frequency_hz = {}}, false);
  FeModel fe = rail();
  const Eigen::Index i = off_plane_dof();
  fe.A.coeffRef(i, i) *= 2.0;  // one node convects more than its image
  EXPECT_THROW(project(fe, split, Eigen::VectorXd::Zero(20)), NumericalError);
}

TEST(MirrorSplit, RejectsAMatrixTheMirrorChanges) {
  Sparse stiffness = rail().K + rail().Kw;
  const Eigen::Index i = off_plane_dof();
  stiffness.coeffRef(i, i) *= 1.0 + 1e-9;  // one node stiffer than its image
  const DenseEigensolver dense;
  EXPECT_THROW(MirrorSplitEigensolver(dense, *rail().mirror, false)
                   .lowest_modes(stiffness, rail().M, {.count = 10, .max_frequency_hz = {}}),
               InputError);
}

TEST(MirrorSplit, AClassThatFailsIsReportedFromEitherProcess) {
  // The even class is solved in this process, the odd one in the child: each failure comes out as the
  // error it was (type and message), the other class's process waited for.
  const Eigen::Index sizes[] = {class_basis(*rail().mirror, Parity::even).cols(),
                                class_basis(*rail().mirror, Parity::odd).cols()};
  for (const Eigen::Index failing : sizes) {
    for (const bool concurrent : {true, false}) {
      const FailingOn solver(failing);
      try {
        MirrorSplitEigensolver(solver, *rail().mirror, concurrent)
            .lowest_modes(rail().K + rail().Kw, rail().M, {.count = 40, .max_frequency_hz = {}});
        ADD_FAILURE() << "no error";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "class of " + std::to_string(failing) + " DOFs failed");
      }
    }
  }
}

}  // namespace railmodal::modal
