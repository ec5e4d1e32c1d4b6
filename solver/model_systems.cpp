#include "solver/model_systems.hpp"

#include <cmath>

#include "common/error.hpp"

namespace railmodal::solver {
namespace {

Eigen::VectorXi concatenate(const Eigen::VectorXi& first, const Eigen::VectorXi& second) {
  Eigen::VectorXi both(first.size() + second.size());
  both << first, second;
  return both;
}

}  // namespace

std::unique_ptr<SecondOrderSystem> physical_system(const modal::FeModel& fe, double speed) {
  const Index n = fe.dof_count();
  MatrixXd load = modal::unit_columns(n, fe.contact_dofs);
  MatrixXd output_rows = modal::unit_columns(n, concatenate(fe.contact_dofs, fe.output_dofs)).transpose();
  return std::make_unique<SparseSecondOrderSystem>(fe.M, modal::equivalent_damping(fe, speed),
                                                   modal::equivalent_stiffness(fe, speed), std::move(load),
                                                   std::move(output_rows));
}

std::unique_ptr<SecondOrderSystem> modal_system(const modal::ReducedModel& model, double speed,
                                                const modal::StaticCorrection* correction) {
  MatrixXd output_rows(model.contact_rows.rows() + model.output_rows.rows(), model.mode_count());
  output_rows << model.contact_rows, model.output_rows;
  MatrixXd residual_flexibility;
  if (correction) {
    residual_flexibility.resize(output_rows.rows(), correction->contact.cols());
    residual_flexibility << correction->contact, correction->output;
  }
  // M-normalised modes: the modal mass is the identity (empty mass matrix).
  return std::make_unique<DenseSecondOrderSystem>(
      MatrixXd{}, modal::modal_damping(model, speed), modal::modal_stiffness(model, speed),
      model.contact_rows.transpose(), std::move(output_rows), std::move(residual_flexibility));
}

void check_correction_matches(const modal::StaticCorrection& correction,
                              const std::filesystem::path& static_file, const modal::ReducedModel& model,
                              double speed) {
  const std::string file = static_file.string();
  if (correction.modes != model.mode_count())
    throw InputError(file + ": static correction computed for " + std::to_string(correction.modes) +
                     " modes, the run keeps " + std::to_string(model.mode_count()));
  // The correction depends on V through K_eq(V) and K~(V): it must be the scenario's speed (to the
  // digits a scenario file carries).
  if (std::abs(correction.speed - speed) > 1e-9 * std::max(1.0, std::abs(speed)))
    throw InputError(file + ": static correction computed at speed " + std::to_string(correction.speed) +
                     " m/s, the scenario runs at " + std::to_string(speed) + " m/s");
  if (correction.contact.rows() != model.contact_dofs.size() ||
      correction.output.rows() != model.output_dofs.size())
    throw InputError(file + ": static correction is for other loaded/output DOFs than the modes artifact");
}

}  // namespace railmodal::solver
