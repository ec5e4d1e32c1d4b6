#include "solver/model_systems.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "solver/static_chain.hpp"

namespace railmodal::solver {
namespace {

Eigen::VectorXi concatenate(const Eigen::VectorXi& first, const Eigen::VectorXi& second) {
  Eigen::VectorXi both(first.size() + second.size());
  both << first, second;
  return both;
}

// B d, or B itself for an empty d.
MatrixXd directed(MatrixXd load, const VectorXd& load_direction) {
  if (load_direction.size() == 0) return load;
  if (load_direction.size() != load.cols())
    throw InputError("load direction: " + std::to_string(load_direction.size()) + " entries for " +
                     std::to_string(load.cols()) + " loaded DOFs");
  return load * load_direction;
}

}  // namespace

std::unique_ptr<SecondOrderSystem> physical_system(const modal::FeModel& fe, double speed,
                                                   const VectorXd& load_direction) {
  const Index n = fe.dof_count();
  MatrixXd load = directed(modal::unit_columns(n, fe.contact_dofs), load_direction);
  MatrixXd output_rows = modal::unit_columns(n, concatenate(fe.contact_dofs, fe.output_dofs)).transpose();
  return std::make_unique<SparseSecondOrderSystem>(fe.M, modal::equivalent_damping(fe, speed),
                                                   modal::equivalent_stiffness(fe, speed), std::move(load),
                                                   std::move(output_rows));
}

std::unique_ptr<SecondOrderSystem> modal_system(const modal::ReducedModel& model, double speed,
                                                const modal::StaticCorrection* correction,
                                                const VectorXd& load_direction) {
  MatrixXd output_rows(model.contact_rows.rows() + model.output_rows.rows(), model.mode_count());
  output_rows << model.contact_rows, model.output_rows;
  MatrixXd residual_flexibility;
  if (correction) {
    residual_flexibility.resize(output_rows.rows(), correction->contact.cols());
    residual_flexibility << correction->contact, correction->output;
    residual_flexibility = directed(std::move(residual_flexibility), load_direction);
  }
  // M-normalised modes: the modal mass is the identity (empty mass matrix).
  return std::make_unique<DenseSecondOrderSystem>(MatrixXd{}, modal::modal_damping(model, speed),
                                                  modal::modal_stiffness(model, speed),
                                                  directed(model.contact_rows.transpose(), load_direction),
                                                  std::move(output_rows), std::move(residual_flexibility));
}

modal::StaticCorrection correction_for(const std::filesystem::path& static_file,
                                       const std::filesystem::path& modes_file,
                                       const modal::ReducedModel& model, double speed) {
  const std::string file = static_file.string();
  require_static_of_modes(static_file, modes_file);
  const modal::StaticCorrection correction = modal::read_static_correction(static_file);
  // The correction depends on V through K_eq(V) and K~(V): it must be the scenario's speed (to the
  // digits a scenario file carries).
  if (std::abs(correction.speed - speed) > 1e-9 * std::max(1.0, std::abs(speed)))
    throw InputError(file + ": static correction computed at speed " + std::to_string(correction.speed) +
                     " m/s, the run is at " + std::to_string(speed) + " m/s");
  if (correction.contact.rows() != model.contact_dofs.size() ||
      correction.output.rows() != model.output_dofs.size())
    throw InputError(file + ": static correction is for other loaded/output DOFs than the modes artifact");
  if (correction.modes == model.mode_count()) return correction;
  return modal::truncated_correction(correction, model, speed);
}

}  // namespace railmodal::solver
