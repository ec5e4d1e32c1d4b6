// Free-free models through the eigensolvers (docs/formulation.md §2.7, eqs. 2.7b–2.7d): a free cube of
// hexahedra and a free UIC60 rail segment (no bed, no cyclic closure) through the dense, the slicing and the
// mirror-split solvers have exactly six modes classified rigid, each with its null-vector backward error β
// and rigid-body content c within the limits, their flexible modes with relative residuals as on a bedded
// model and the same frequencies from every solver. The classifier does not take any zero mode for a rigid
// one: two unconnected cubes (twelve zero modes) give six rigid-body modes and six that are reported as a
// mechanism; zero modes without rigid-body fields to compare with (an FE model without node coordinates)
// are refused; a bed translation with c = 1 at ω > 0 is a flexible mode; a NaN passes no gate.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"
#include "mesher/profile.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/section_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/mirror_split_eigensolver.hpp"
#include "modal/reduced_model.hpp"
#include "modal/slicing_eigensolver.hpp"
#include "modal/solid_assembly.hpp"
#include "modal/static_correction.hpp"
#include "solid_fields.hpp"

namespace railmodal::modal {
namespace {

namespace rm = railmodal::mesher;
using Sparse = Eigen::SparseMatrix<double>;

const WinklerBed kNoBed{.stiffness = 0.0, .damping = 0.0};

// A free steel cube of 2 x 2 x 2 hexahedra (243 DOFs), shifted by `x0` along x; sides 0.14 x 0.10 x 0.12 m
// (x, y, z): the symmetric cube's threefold-degenerate ω would let a shift of the slicing fall on one.
FeModel cube(double x0 = 0.0) {
  rm::RailMesh mesh = testing::rectangle_bar(0.1, 0.12, 2, 2, 0.14, 2, false);
  mesh.nodes.col(0).array() += x0;
  return assemble_rail(mesh, SolidMaterial{}, kNoBed);
}

// The free UIC60 rail segment of rail_modes_test's section (30 quads, mirror-meshed), 1 m in two 0.5 m
// layers, no bed: 1176 DOFs.
const FeModel& free_rail() {
  static const FeModel fe = assemble_rail(testing::coarse_uic60_rail(1.0, 2, false), SolidMaterial{}, kNoBed);
  return fe;
}

ModeSelection lowest(Eigen::Index count) {
  ModeSelection selection;
  selection.count = count;
  return selection;
}

// Modes of `fe` by `solver`, the zero modes separated, and their quality against the rigid-body fields.
struct Solved {
  EigenPairs pairs;
  ModeQuality quality;
};
Solved solve(const FeModel& fe, const SymmetricEigensolver& solver, Eigen::Index count) {
  const Sparse stiffness = fe.K + fe.Kw;
  Solved s{solver.lowest_modes(stiffness, fe.M, lowest(count)), {}};
  const Eigen::MatrixXd fields = rigid_body_fields(fe);
  separate_rigid_modes(stiffness, fe.M, fields, s.pairs);
  s.quality = mode_quality(stiffness, fe.M, s.pairs, fields);
  return s;
}

// Exactly the first six modes rigid, within the limits of eq. 2.7d, accepted by the gate; the flexible
// modes' ρ within the bound of a bedded model (eq. 2.7a).
void expect_six_rigid_modes(const Solved& s, const std::string& what) {
  SCOPED_TRACE(what);
  const ModeQuality& q = s.quality;
  EXPECT_EQ(q.rigid_count, 6);
  double beta = 0.0, defect = 0.0, lambda = 0.0;
  for (Eigen::Index r = 0; r < s.pairs.omega.size(); ++r) {
    EXPECT_EQ(q.rigid(r), r < 6 ? 1 : 0) << "mode " << r;
    EXPECT_EQ(q.zero(r), r < 6 ? 1 : 0) << "mode " << r;
    if (r < 6) {
      beta = std::max(beta, q.zero_backward_error(r));
      defect = std::max(defect, 1.0 - q.rigid_content(r));
      lambda = std::max(lambda, s.pairs.omega(r) * s.pairs.omega(r));
    } else {
      EXPECT_LE(q.relative_residual(r), std::max(1e-8, 100 * q.round_off_floor(r))) << "mode " << r;
      EXPECT_LT(q.rigid_content(r), 1e-6) << "mode " << r;  // M-orthogonal to the rigid-body motions
    }
  }
  std::printf("%s: rigid w^2 <= %.2e (limit %.2e), beta <= %.2e, 1 - c <= %.2e; first flexible %.1f Hz\n",
              what.c_str(), lambda, q.zero_eigenvalue_limit, beta, defect,
              s.pairs.omega(6) / (2 * std::numbers::pi));
  EXPECT_LE(beta, 1e-3 * kZeroBackwardError);  // round-off: ~ε·100 (formulation §2.7)
  EXPECT_LE(defect, 1e-3 * kRigidContentDefect);
  EXPECT_LE(q.max_relative_residual, 1e-8);  // the rigid modes' 0/0 is not in it
  EXPECT_NO_THROW(require_accurate(q));
}

void expect_same_flexible_frequencies(const EigenPairs& a, const EigenPairs& b, double tolerance) {
  ASSERT_EQ(a.omega.size(), b.omega.size());
  for (Eigen::Index r = 6; r < a.omega.size(); ++r)
    EXPECT_NEAR(b.omega(r) / a.omega(r), 1.0, tolerance) << "mode " << r;
}

// ---------------------------------------------------------------- one free body

TEST(RigidModes, FreeCubeHasSixRigidModesThroughDenseAndSlicing) {
  const FeModel fe = cube();
  ASSERT_EQ(rigid_body_fields(fe).cols(), 6);
  // 40 modes in slices of ~12: the first slice's run finds the six zero modes and 12 more.
  const Solved dense = solve(fe, DenseEigensolver{}, 40);
  const Solved sliced = solve(fe, SlicingEigensolver({.modes_per_slice = 12}), 40);
  const Solved arpack =
      solve(fe, SlicingEigensolver({.modes_per_slice = 12, .lanczos = SlicingOptions::Lanczos::arpack}), 40);
  expect_six_rigid_modes(dense, "cube, dense");
  expect_six_rigid_modes(sliced, "cube, slicing (block Lanczos)");
  expect_six_rigid_modes(arpack, "cube, slicing (ARPACK)");
  expect_same_flexible_frequencies(dense.pairs, sliced.pairs, 1e-9);
  expect_same_flexible_frequencies(dense.pairs, arpack.pairs, 1e-9);
}

TEST(RigidModes, FreeRailHasSixRigidModesThroughEverySolver) {
  const FeModel& fe = free_rail();
  ASSERT_TRUE(fe.mirror.has_value());
  const DenseEigensolver dense;
  const SlicingEigensolver slicing({.modes_per_slice = 12});
  const Solved whole_dense = solve(fe, dense, 30);
  const Solved whole_sliced = solve(fe, slicing, 30);
  const Solved split_dense = solve(fe, MirrorSplitEigensolver(dense, *fe.mirror, false), 30);
  const Solved split_sliced = solve(fe, MirrorSplitEigensolver(slicing, *fe.mirror, true), 30);
  expect_six_rigid_modes(whole_dense, "rail, dense");
  expect_six_rigid_modes(whole_sliced, "rail, slicing");
  expect_six_rigid_modes(split_dense, "rail, mirror split, dense per class");
  expect_six_rigid_modes(split_sliced, "rail, mirror split, slicing per class");
  // The dense λ carry ~ε λ_max absolute, λ_max/λ₇ ~ 1e6 here: 1e-9 on ω.
  expect_same_flexible_frequencies(whole_dense.pairs, whole_sliced.pairs, 1e-9);
  expect_same_flexible_frequencies(whole_dense.pairs, split_dense.pairs, 1e-9);
  expect_same_flexible_frequencies(whole_dense.pairs, split_sliced.pairs, 1e-9);
}

// ---------------------------------------------------------------- zero modes that are not rigid

// Two cubes side by side, not connected: twelve zero modes, the six rigid-body motions of the pair and six
// relative motions (each cube rigid, the pair not): a missing connection, which the gate reports.
FeModel two_unconnected_cubes() {
  const FeModel a = cube(0.0), b = cube(0.3);
  const Eigen::Index n = a.dof_count();
  auto block_diagonal = [n](const Sparse& x, const Sparse& y) {
    std::vector<Eigen::Triplet<double>> entries;
    for (int part = 0; part < 2; ++part) {
      const Sparse& s = part == 0 ? x : y;
      for (Eigen::Index j = 0; j < s.outerSize(); ++j)
        for (Sparse::InnerIterator it(s, j); it; ++it)
          entries.emplace_back(it.row() + part * n, it.col() + part * n, it.value());
    }
    Sparse z(2 * n, 2 * n);
    z.setFromTriplets(entries.begin(), entries.end());
    return z;
  };
  FeModel fe;
  fe.model = kRail3dModel;
  fe.K = block_diagonal(a.K, b.K);
  fe.M = block_diagonal(a.M, b.M);
  fe.Kw = Sparse(2 * n, 2 * n);
  fe.nodes.resize(a.nodes.rows() + b.nodes.rows(), 3);
  fe.nodes << a.nodes, b.nodes;
  return fe;
}

TEST(RigidModes, UnconnectedBodiesGiveSixRigidModesAndAReportedMechanism) {
  const FeModel fe = two_unconnected_cubes();
  for (const bool sliced : {false, true}) {
    SCOPED_TRACE(sliced ? "slicing" : "dense");
    const Sparse stiffness = fe.K + fe.Kw;
    const std::unique_ptr<SymmetricEigensolver> solver =
        sliced ? std::unique_ptr<SymmetricEigensolver>(new SlicingEigensolver({.modes_per_slice = 10}))
               : std::unique_ptr<SymmetricEigensolver>(new DenseEigensolver);
    EigenPairs pairs = solver->lowest_modes(stiffness, fe.M, lowest(20));
    const Eigen::MatrixXd fields = rigid_body_fields(fe);
    // The solver's basis of the 12-dimensional null space mixes the two kinds; separated, six are the
    // rigid-body motions of the pair and six M-orthogonal to them.
    EXPECT_TRUE(separate_rigid_modes(stiffness, fe.M, fields, pairs));
    const ModeQuality q = mode_quality(stiffness, fe.M, pairs, fields);
    EXPECT_EQ(q.zero.head(12).sum(), 12);
    EXPECT_EQ(q.zero.tail(8).sum(), 0);
    EXPECT_EQ(q.rigid_count, 6);
    int near_one = 0, near_zero = 0;
    for (Eigen::Index r = 0; r < 12; ++r) {
      near_one += 1 - q.rigid_content(r) <= kRigidContentDefect;
      near_zero += q.rigid_content(r) <= kRigidContentDefect;
    }
    EXPECT_EQ(near_one, 6);
    EXPECT_EQ(near_zero, 6);
    EXPECT_TRUE((pairs.omega.head(19).array() <= pairs.omega.tail(19).array()).all());  // still ascending
    const Eigen::MatrixXd gram = pairs.shapes.transpose() * (fe.M * pairs.shapes);
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff(), 1e-10);
    try {
      require_accurate(q);
      ADD_FAILURE() << "six zero modes that are not rigid-body motions were accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("6 zero-frequency mode(s)"), std::string::npos) << message;
      EXPECT_NE(message.find("beside 6 rigid-body modes"), std::string::npos) << message;
      EXPECT_NE(message.find("a mechanism, or a missing connection or constraint"), std::string::npos)
          << message;
    }
  }
}

TEST(RigidModes, ZeroModesWithoutNodeCoordinatesAreRefused) {
  FeModel fe = cube();
  fe.nodes.resize(0, 3);  // an FE artifact of version 2
  EXPECT_EQ(rigid_body_fields(fe).cols(), 0);
  const Solved s = solve(fe, DenseEigensolver{}, 10);
  EXPECT_EQ(s.quality.zero.head(6).sum(), 6);
  EXPECT_EQ(s.quality.rigid_count, 0);
  EXPECT_TRUE(std::isnan(s.quality.rigid_content(0)));
  try {
    require_accurate(s.quality);
    ADD_FAILURE() << "zero modes without rigid-body fields were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no node coordinates"), std::string::npos) << e.what();
  }
}

// The cyclic beam's lowest mode on its bed is a pure translation (c = 1) at ω² = k/ρA: not a zero mode, so
// it is held to the relative residual of eq. 2.7a like any flexible mode.
TEST(RigidModes, ABedTranslationIsFlexible) {
  const BeamProperties bedded;
  const FeModel fe = assemble_beam(rm::uniform_cyclic_mesh(42.0, 100), bedded);
  const Solved s = solve(fe, DenseEigensolver{}, 5);
  EXPECT_NEAR(s.quality.rigid_content(0), 1.0, 1e-9);
  EXPECT_NEAR(s.pairs.omega(0), std::sqrt(bedded.bed_stiffness / bedded.mass_per_length),
              1e-6 * s.pairs.omega(0));
  EXPECT_EQ(s.quality.zero.sum(), 0);
  EXPECT_EQ(s.quality.rigid_count, 0);
  EXPECT_NO_THROW(require_accurate(s.quality));
}

// A free-free beam (open mesh, no bed): the 1D fields, translation and rotation, make its two zero modes
// rigid.
TEST(RigidModes, FreeBeamHasTwoRigidModes) {
  BeamProperties free;
  free.bed_stiffness = free.bed_damping = 0.0;
  rm::BeamMesh mesh;
  mesh.x = Eigen::VectorXd::LinSpaced(41, -3.0, 3.0);
  mesh.elements.resize(40, 2);
  for (int e = 0; e < 40; ++e) mesh.elements.row(e) << e, e + 1;
  mesh.contact_node = 20;
  mesh.length = 6.0;
  const FeModel fe = assemble_beam(mesh, free);
  ASSERT_EQ(rigid_body_fields(fe).cols(), 2);
  for (const bool sliced : {false, true}) {
    const Solved s = sliced ? solve(fe, SlicingEigensolver({.modes_per_slice = 6}), 10)
                            : solve(fe, DenseEigensolver{}, 10);
    EXPECT_EQ(s.quality.rigid_count, 2) << sliced;
    EXPECT_EQ(s.quality.rigid.head(2).sum(), 2) << sliced;
    EXPECT_NO_THROW(require_accurate(s.quality)) << sliced;
  }
}

// NaN fails every test of eq. 2.7d: a mode whose ω is NaN is not a zero mode, let alone rigid.
TEST(RigidModes, NaNIsNeverRigid) {
  const FeModel fe = cube();
  const Sparse stiffness = fe.K + fe.Kw;
  EigenPairs pairs = DenseEigensolver{}.lowest_modes(stiffness, fe.M, lowest(10));
  pairs.omega(0) = std::numeric_limits<double>::quiet_NaN();
  const ModeQuality q = mode_quality(stiffness, fe.M, pairs, rigid_body_fields(fe));
  EXPECT_EQ(q.zero(0), 0);
  EXPECT_EQ(q.rigid(0), 0);
  EXPECT_EQ(q.rigid_count, 5);
  EXPECT_TRUE(std::isnan(q.max_relative_residual));
}

// The free cube's static correction with its six rigid-body modes bordered out (inertia relief, eq. 5.5),
// against two formulations it was not derived from: (1) with every mode kept the modal flexibility is the
// whole elastic flexibility, so R vanishes (the dense eigensolver's spectral sum against the sparse
// bordered LU); (2) the elastic response to a balanced load is also K⁺-free: pin the six rigid motions at
// three nodes (3-2-1), solve K x = P b with P b = b − M Φ₀ Φ₀ᵀ b the load less what the rigid inertia
// takes, and remove x's rigid part; the bordered solution must be that x.
TEST(RigidModes, InertiaReliefCorrectionOfAFreeCubeMatchesTheSpectralSumAndThePinnedSolve) {
  const FeModel fe = cube();
  const Eigen::Index n = fe.dof_count();
  Solved all = solve(fe, DenseEigensolver{}, n);
  ReducedModel model = project(fe, all.pairs, Eigen::VectorXd::Zero(n));
  model.rigid = all.quality.rigid;
  const StaticCorrection correction = static_correction(fe, model, 0.0);
  // (1) Round-off of a spectral sum whose terms reach 1/ω₇² against a flexibility of the same size.
  EXPECT_LT(correction.contact.norm(), 1e-9 * correction.full_contact.norm());
  // (2) The pinned solve: three corners hold the six motions (a: x, y, z; b: y, z; c: z).
  const Eigen::MatrixXd zero_fields = zero_frequency_fields(fe);
  ASSERT_EQ(zero_fields.cols(), 6);
  const Eigen::MatrixXd loads = unit_columns(n, fe.contact_dofs);
  const Eigen::MatrixXd balanced = loads - fe.M * zero_fields * (zero_fields.transpose() * loads);
  Eigen::MatrixXd k = Eigen::MatrixXd(fe.K);
  // Corner a: the lowest x + y + z; b: along x from a; c: along y from a.
  Eigen::Index corner_a = 0;
  fe.nodes.rowwise().sum().minCoeff(&corner_a);
  int corner_b = -1, corner_c = -1;
  for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p) {
    const Eigen::RowVector3d d = fe.nodes.row(p) - fe.nodes.row(corner_a);
    const bool along_x = d.x() > 0.05 && std::abs(d.y()) < 1e-12 && std::abs(d.z()) < 1e-12;
    const bool along_y = d.y() > 0.05 && std::abs(d.x()) < 1e-12 && std::abs(d.z()) < 1e-12;
    if (along_x) corner_b = static_cast<int>(p);
    if (along_y) corner_c = static_cast<int>(p);
  }
  ASSERT_GE(corner_b, 0);
  ASSERT_GE(corner_c, 0);
  Eigen::MatrixXd rhs = balanced;
  const int a = static_cast<int>(corner_a);
  for (const int dof : {3 * a, 3 * a + 1, 3 * a + 2, 3 * corner_b + 1, 3 * corner_b + 2, 3 * corner_c + 2}) {
    k.row(dof).setZero();
    k.col(dof).setZero();
    k(dof, dof) = 1.0;
    rhs.row(dof).setZero();
  }
  Eigen::MatrixXd x = k.ldlt().solve(rhs);
  x -= zero_fields * (zero_fields.transpose() * (fe.M * x));
  const Eigen::MatrixXd pinned = x(fe.contact_dofs, Eigen::all);
  // Round-off of two direct solves of a stiffness with condition ~1e8.
  EXPECT_LT((pinned - correction.full_contact).norm(), 1e-8 * pinned.norm());
}

// ---------------------------------------------------------------- a free base with a projected suspension

// The cube on six grounded springs at two nodes of one line along y (x, y, z at each): the rotation about
// that line is its only zero-frequency field, as the spin is the wheelset's on its suspension.
struct SuspendedCube {
  FeModel fe = cube();
};
SuspendedCube suspended_cube() {
  SuspendedCube s;
  FeModel& fe = s.fe;
  // The two nodes on the cube's centre line along y (mid-x, mid-z), at its two faces y = min, max.
  const Eigen::RowVector3d low = fe.nodes.colwise().minCoeff(), high = fe.nodes.colwise().maxCoeff();
  const Eigen::RowVector3d mid = 0.5 * (low + high);
  std::vector<Eigen::Index> line;
  for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p) {
    const Eigen::RowVector3d x = fe.nodes.row(p);
    const bool on_line = std::abs(x.x() - mid.x()) < 1e-12 && std::abs(x.z() - mid.z()) < 1e-12;
    if (on_line && (std::abs(x.y() - low.y()) < 1e-12 || std::abs(x.y() - high.y()) < 1e-12))
      line.push_back(p);
  }
  EXPECT_EQ(line.size(), 2u);
  const Eigen::Vector3d spring{7.5e6, 7.1e6, 0.81e6};  // DATA.md §1's box stiffnesses (N/m)
  std::vector<Eigen::Triplet<double>> entries;
  for (const Eigen::Index p : line)
    for (int i = 0; i < 3; ++i) entries.emplace_back(3 * p + i, 3 * p + i, spring(i));
  fe.Kw.setFromTriplets(entries.begin(), entries.end());
  return s;
}

// Eq. 2.8a: with every mode kept, the free base and the projected springs are a similarity transform of
// the attached problem, so K̃(0) = diag(ω²) + ΦᵀKwΦ has the attached base's ω² as eigenvalues; its one null
// vector E₀ (eq. 5.5a) is the zero-frequency field; the static correction of every mode is zero, and of
// 40 modes it meets the identity (5.2) on the same physical flexibility as the attached base's.
TEST(RigidModes, AFreeBaseWithProjectedSpringsIsTheAttachedBase) {
  const SuspendedCube s = suspended_cube();
  const FeModel& fe = s.fe;
  const Eigen::Index n = fe.dof_count();
  const Eigen::MatrixXd fields = rigid_body_fields(fe);
  auto solved = [&](ModalBase base) {
    const Sparse stiffness = base_stiffness(fe, base);
    Solved r{DenseEigensolver{}.lowest_modes(stiffness, fe.M, lowest(n)), {}};
    separate_rigid_modes(stiffness, fe.M, fields, r.pairs);
    r.quality = mode_quality(stiffness, fe.M, r.pairs, fields);
    return r;
  };
  const Solved attached = solved(ModalBase::attached), free = solved(ModalBase::free);
  EXPECT_EQ(attached.quality.rigid_count, 1);
  EXPECT_EQ(free.quality.rigid_count, 6);
  ReducedModel model = project(fe, free.pairs, Eigen::VectorXd::Zero(n), ModalBase::free);
  model.rigid = free.quality.rigid;
  ASSERT_EQ(model.base(), ModalBase::free);
  const Eigen::VectorXd projected =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(modal_stiffness(model, 0.0)).eigenvalues();
  const Eigen::VectorXd direct = attached.pairs.omega.cwiseAbs2();
  // Both are backward stable dense solves: each eigenvalue within ~n ε ‖K̃‖ of the exact one.
  const double round_off = 1e-12 * direct.maxCoeff();
  double worst = 0.0;
  for (Eigen::Index r = 0; r < n; ++r) worst = std::max(worst, std::abs(projected(r) - direct(r)));
  std::printf(
      "free base + projected springs vs attached base: max |dλ| = %.2e (tolerance 1e-12 λ_max = %.2e); "
      "lowest suspended ω² %.4e vs %.4e\n",
      worst, round_off, projected(1), direct(1));
  EXPECT_LE(worst, round_off);

  // E₀ is the rotation about the spring line: Φ E₀ against the FE model's zero field, M-normalised both.
  const Eigen::MatrixXd zero_field = zero_frequency_fields(fe);
  ASSERT_EQ(zero_field.cols(), 1);
  const Eigen::MatrixXd e0 = zero_frequency_coordinates(model, 1);
  EXPECT_NEAR(std::abs((zero_field.transpose() * fe.M * free.pairs.shapes * e0)(0, 0)), 1.0, 1e-10);
  EXPECT_THROW(zero_frequency_coordinates(model, 2), NumericalError);  // only one null vector

  // Every mode kept: nothing to correct (round-off of a spectral sum, as the free cube's above).
  const StaticCorrection all = static_correction(fe, model, 0.0);
  EXPECT_LT(all.contact.norm(), 1e-9 * all.full_contact.norm());
  // 40 modes of each base: the same physical flexibility, each base's modal part plus its correction.
  const Eigen::Index m = 40;
  ReducedModel attached_model = project(fe, attached.pairs, Eigen::VectorXd::Zero(n));
  attached_model.rigid = attached.quality.rigid;
  const StaticCorrection free40 = static_correction(fe, model.leading(m), 0.0);
  const StaticCorrection attached40 = static_correction(fe, attached_model.leading(m), 0.0);
  EXPECT_LT((free40.full_contact - attached40.full_contact).norm(), 1e-12 * free40.full_contact.norm());
  EXPECT_LT(free40.identity_error, 1e-12);
  EXPECT_GT(free40.contact.norm(), 1e-6 * free40.full_contact.norm());  // truncation leaves a correction

  // The artifact keeps K̃w and the base; the leading block truncates it.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "rigid_modes_test.free.modes.h5";
  std::filesystem::remove(file);
  {
    io::ArtifactWriter writer(file, kModesSchema, kModesSchemaVersion, "rigid_modes_test", {}, {},
                              io::Overwrite::refuse);
    write_modes(free.pairs, free.quality, model, writer);
    writer.commit();
  }
  const ReducedModel read = read_reduced_model(file, m);
  EXPECT_EQ(read.base(), ModalBase::free);
  EXPECT_EQ(read.Kw, model.Kw.topLeftCorner(m, m));
  EXPECT_EQ(modal_stiffness(read, 30.0), modal_stiffness(model.leading(m), 30.0));
  std::filesystem::remove(file);
}

// The residual's series (eq. 5.7) with a zero-frequency field: the bordered solves (eq. 5.5) hold the
// spin-like rotation out, so at V = 0 without damping R₂ is the elastic modes' tail −Σ_{r>m} φ_r φ_rᵀ / ω_r⁴
// (the spin, kept among the m, has no part in it), R₁ = 0, and both vanish with every mode kept.
TEST(RigidModes, TheResidualSeriesOfASuspendedCubeIsItsElasticTail) {
  const SuspendedCube s = suspended_cube();
  const FeModel& fe = s.fe;
  const Eigen::Index n = fe.dof_count(), m = 40;
  const Sparse stiffness = base_stiffness(fe, ModalBase::attached);
  Solved attached{DenseEigensolver{}.lowest_modes(stiffness, fe.M, lowest(n)), {}};
  separate_rigid_modes(stiffness, fe.M, rigid_body_fields(fe), attached.pairs);
  attached.quality = mode_quality(stiffness, fe.M, attached.pairs, rigid_body_fields(fe));
  ASSERT_EQ(attached.quality.rigid_count, 1);
  ReducedModel model = project(fe, attached.pairs, Eigen::VectorXd::Zero(n));
  model.rigid = attached.quality.rigid;
  const Eigen::MatrixXd shapes = attached.pairs.shapes.leftCols(m);
  const StaticCorrection truncated = static_correction(fe, model.leading(m), 0.0, &shapes);
  Eigen::MatrixXd tail = Eigen::MatrixXd::Zero(fe.contact_dofs.size(), fe.contact_dofs.size());
  for (Eigen::Index r = m; r < n; ++r) {
    const Eigen::VectorXd phi = model.contact_rows.col(r);
    tail -= phi * phi.transpose() / std::pow(attached.pairs.omega(r), 4);
  }
  std::printf("[measured] suspended cube, %ld of %ld modes: |R2 - tail| / |tail| = %.2e, |R1| = %.1e\n",
              static_cast<long>(m), static_cast<long>(n),
              (truncated.second_order - tail).norm() / tail.norm(), truncated.first_order.norm());
  // Round-off of three bordered solves (cond ~1e8) against a tail whose terms fall as ω⁻⁴.
  EXPECT_LT((truncated.second_order - tail).norm(), 1e-8 * tail.norm());
  EXPECT_EQ(truncated.first_order.norm(), 0.0);  // no damping, no V: no load for X₁, exactly
  const StaticCorrection all = static_correction(fe, model, 0.0, &attached.pairs.shapes);
  EXPECT_LT(all.second_order.norm(), 1e-8 * tail.norm());
}

}  // namespace
}  // namespace railmodal::modal
