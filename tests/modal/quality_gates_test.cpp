// The modal stage's quality gates are written "fail unless within", so that a NaN fails them: the
// eigensolver's backward error, relative residual and M-orthonormality, the modal stiffness's conditioning
// in the static correction; and the dense eigensolver names a non-finite matrix rather than blaming M.
#include <gtest/gtest.h>

#include <limits>

#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"

namespace railmodal::modal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SmallBeam {
  FeModel fe = assemble_beam(mesher::uniform_cyclic_mesh(10.0, 20), BeamProperties{});
  EigenPairs modes = [this] {
    ModeSelection selection;
    selection.count = 10;
    return DenseEigensolver{}.lowest_modes(fe.K + fe.Kw, fe.M, selection);
  }();
};

TEST(QualityGates, ANaNModeFailsTheEigensolverCheck) {
  const SmallBeam beam;
  const ModeQuality sound = mode_quality(beam.fe.K + beam.fe.Kw, beam.fe.M, beam.modes);
  EXPECT_NO_THROW(require_accurate(sound));

  EigenPairs broken = beam.modes;
  broken.shapes(3, 4) = kNaN;
  const ModeQuality quality = mode_quality(beam.fe.K + beam.fe.Kw, beam.fe.M, broken);
  EXPECT_TRUE(std::isnan(quality.max_backward_error));
  EXPECT_TRUE(std::isnan(quality.orthonormality_error));
  EXPECT_THROW(require_accurate(quality), NumericalError);
}

TEST(QualityGates, EachGateFailsOnItsOwnNaN) {
  const SmallBeam beam;
  const ModeQuality sound = mode_quality(beam.fe.K + beam.fe.Kw, beam.fe.M, beam.modes);
  ModeQuality backward = sound;
  backward.backward_error(2) = kNaN;
  backward.max_backward_error = kNaN;
  EXPECT_THROW(require_accurate(backward), NumericalError);
  ModeQuality residual = sound;
  residual.relative_residual(5) = kNaN;
  EXPECT_THROW(require_accurate(residual), NumericalError);
  ModeQuality orthonormality = sound;
  orthonormality.orthonormality_error = kNaN;
  EXPECT_THROW(require_accurate(orthonormality), NumericalError);
}

TEST(QualityGates, StaticCorrectionRefusesANaNModalStiffness) {
  const SmallBeam beam;
  ReducedModel model = project(beam.fe, beam.modes, Eigen::VectorXd::Zero(10));
  EXPECT_NO_THROW(static_correction(beam.fe, model, 50.0));
  model.omega(3) = kNaN;
  EXPECT_THROW(static_correction(beam.fe, model, 50.0), NumericalError);
}

TEST(QualityGates, DenseEigensolverNamesANonFiniteStiffness) {
  const SmallBeam beam;
  Eigen::SparseMatrix<double> stiffness = beam.fe.K + beam.fe.Kw;
  stiffness.coeffRef(6, 6) = kNaN;
  ModeSelection selection;
  selection.count = 5;
  try {
    DenseEigensolver{}.lowest_modes(stiffness, beam.fe.M, selection);
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("stiffness matrix has a non-finite entry nan at (6, 6)"), std::string::npos)
        << message;
    EXPECT_EQ(message.find("mass matrix"), std::string::npos) << message;
  }
}

// ΦᵀAΦ of a matrix with no entries (a model without bed: Kw, Cw, Kcw) is exactly zero, not the
// uninitialised memory an empty GEMM left (the free rail's reduced/Kcw held NaN).
TEST(QualityGates, ProjectionOfAnEmptyMatrixIsZero) {
  const SmallBeam beam;
  const Eigen::SparseMatrix<double> empty(beam.fe.dof_count(), beam.fe.dof_count());
  for (int repeat = 0; repeat < 3; ++repeat) {
    const Eigen::MatrixXd projected = project_sparse(empty, beam.modes.shapes);
    ASSERT_EQ(projected.rows(), 10);
    EXPECT_EQ(projected.cwiseAbs().maxCoeff<Eigen::PropagateNaN>(), 0.0);
  }
}

}  // namespace
}  // namespace railmodal::modal
