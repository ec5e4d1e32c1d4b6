#include "modal/static_correction.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/blas.hpp"
#include "modal/eigensolver.hpp"
#include "modal/sparse_lu.hpp"

namespace railmodal::modal {

namespace {

// A normwise backward error this large means the LU met a (nearly) singular K_eq, e.g. at or beyond the
// critical speed of an undamped beam; a sound solve gives ~n ε ~ 1e-16.. 1e-13.
constexpr double kMaxStaticBackwardError = 1e-11;

double required_attribute(const io::ArtifactReader& reader, const std::string& key) {
  const auto value = reader.numeric_attribute("", key);
  if (!value) throw InputError("file '" + reader.path().string() + "': missing root attribute '" + key + "'");
  return *value;
}

// K̃(V)⁻¹ of the first m modes, bordered like the physical problem where there are zero-frequency fields
// (eq. 5.5): their modal coordinates E₀ᵀη are held at zero, their inertia balances the loads' resultants.
class ModalFlexibility {
 public:
  ModalFlexibility(const ReducedModel& model, double speed, Eigen::Index zero_fields)
      : m_(model.mode_count()) {
    const Eigen::MatrixXd e0 = zero_frequency_coordinates(model, zero_fields);
    const Eigen::Index r = e0.cols();
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m_ + r, m_ + r);
    k.topLeftCorner(m_, m_) = modal_stiffness(model, speed);
    k.topRightCorner(m_, r) = e0;
    k.bottomLeftCorner(r, m_) = e0.transpose();
    lu_.compute(k);
    stiffness_ = std::move(k);
    // K̃ ≈ diag(ω²) below the critical speed, condition ~ (ω_m/ω_1)²; a reciprocal
    // condition under 1e-14 means the modal stiffness is singular to working precision.
    if (!(lu_.rcond() >= 1e-14)) {  // NaN fails too
      throw NumericalError(log::cat("static correction: the modal stiffness is singular at V = ", speed,
                                    " m/s (reciprocal condition ", lu_.rcond(), ")"));
    }
  }
  // η = K̃⁻¹ loads, m x loads.cols().
  Eigen::MatrixXd solve(const Eigen::MatrixXd& loads) const { return lu_.solve(padded(loads)).topRows(m_); }
  // η = K̃⁻ᵀ loads, by an LU of the transpose (needed once per correction).
  Eigen::MatrixXd solve_transposed(const Eigen::MatrixXd& loads) const {
    return Eigen::PartialPivLU<Eigen::MatrixXd>(stiffness_.transpose()).solve(padded(loads)).topRows(m_);
  }

 private:
  Eigen::MatrixXd padded(const Eigen::MatrixXd& loads) const {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(stiffness_.rows(), loads.cols());
    rhs.topRows(m_) = loads;
    return rhs;
  }
  Eigen::Index m_;
  Eigen::MatrixXd stiffness_;  // bordered
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

// The modal part of eq. 5.1 and R = full − modal at the contact and output rows, for the first m modes
// (Φᵀ B = Φ_cᵀ).
void subtract_modal_flexibility(const ReducedModel& model, double speed, const ModalFlexibility& modal,
                                StaticCorrection& correction) {
  const Eigen::MatrixXd eta = modal.solve(model.contact_rows.transpose());
  correction.speed = speed;
  correction.modes = model.mode_count();
  correction.modal_contact = model.contact_rows * eta;
  correction.contact = correction.full_contact - correction.modal_contact;
  correction.output = correction.full_output - model.output_rows * eta;
  // Eq. 5.11: D_c X̂ = D_c K_eq⁻¹B − (D_c Φ) K̃⁻¹ Φ_cᵀ, the modal part from the modes' own rows.
  if (correction.full_contact_convection.size() > 0 && model.contact_convection.size() > 0)
    correction.contact_convection = correction.full_contact_convection - model.contact_convection * eta;
  else
    correction.contact_convection.resize(0, 0);
  correction.identity_error =
      (correction.modal_contact + correction.contact - correction.full_contact).norm() /
      correction.full_contact.norm();
}

// Symmetric but for round-off: the paper wheelset's K + Kw − V²A differs from its transpose by 2e-21 of its
// norm (Kw's and A's assembly order), the rail's V Kcw by 6.5e-8.
bool symmetric_to_round_off(const SparseMatrix& a) {
  return SparseMatrix(a - SparseMatrix(a.transpose())).norm() <= 1e-13 * a.norm();
}

// The series of eqs. 5.7–5.8 from the residual fields X̂ = Ĝ B (right) and Ŷ = Ĝᵀ B (left), Ĝ = K_eq⁻¹ − Φ K̃⁻¹
// Φᵀ: R₁ = −Ŷᵀ C_eq X̂, R₂ = Ŷᵀ C_eq Ĝ C_eq X̂ − Ŷᵀ M X̂. `static_displacements` is K_eq⁻¹ B (all DOFs); Ŷ's
// physical part by K_eq's own LU, transposed (eq. 5.20).
void add_residual_series(const FeModel& fe, const ReducedModel& model, double speed,
                         const Eigen::MatrixXd& shapes, const StaticFlexibility& flexibility,
                         const ModalFlexibility& modal, const Eigen::MatrixXd& static_displacements,
                         StaticCorrection& correction) {
  if (shapes.rows() != fe.dof_count() || shapes.cols() != model.mode_count())
    throw InputError(log::cat("static correction: ", shapes.rows(), " x ", shapes.cols(), " mode shapes for ",
                              fe.dof_count(), " DOFs and ", model.mode_count(), " modes"));
  const Eigen::MatrixXd phi_c_t = model.contact_rows.transpose();
  // The residual fields: the physical flexibility less the modes' (eq. 5.1 at every DOF). Their
  // subtraction loses only what R₀'s does; a series in s of K_eq⁻¹ itself would lose (ω_m/ω_1)⁴. The
  // products with the n x m shapes by OpenBLAS: Eigen's product copies (packs) all of them for each (paper
  // rail, 2.5 GB: these lines took 21 s with Eigen's products, 7 s with OpenBLAS's, the solves included).
  Eigen::MatrixXd right = static_displacements;
  blas::subtract_product(right, shapes, modal.solve(phi_c_t));
  const SparseMatrix damping = equivalent_damping(fe, speed);
  const Eigen::MatrixXd damped = damping * right;
  Eigen::MatrixXd residual_of_damped = flexibility.solve(damped).displacements;
  blas::subtract_product(residual_of_damped, shapes, modal.solve(blas::transposed_product(shapes, damped)));
  const SparseMatrix k_eq = flexibility.stiffness().topLeftCorner(fe.dof_count(), fe.dof_count());
  Eigen::MatrixXd left = right;
  if (!symmetric_to_round_off(k_eq)) {
    left = flexibility.solve_transposed(unit_columns(fe.dof_count(), fe.contact_dofs)).displacements;
    blas::subtract_product(left, shapes, modal.solve_transposed(phi_c_t));
  }
  // Ĝ K_eq Ĝ = Ĝ (eq. 5.9) holds for the true left fields only: a check of them and of the subtraction.
  const Eigen::MatrixXd stiffness_form = left.transpose() * (k_eq * right);
  correction.series_identity_error = (stiffness_form - correction.contact).norm() / correction.contact.norm();
  correction.first_order = -left.transpose() * damped;
  correction.second_order =
      left.transpose() * (damping * residual_of_damped) - left.transpose() * (fe.M * right);
}

// ‖A‖∞ = ‖Aᵀ‖₁: the largest row sum of |a_ij|.
double max_row_sum(const SparseMatrix& a) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(a.rows());
  for (Eigen::Index j = 0; j < a.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) sums(it.row()) += std::abs(it.value());
  }
  return sums.size() > 0 ? sums.maxCoeff() : 0.0;
}

}  // namespace

// The stiffness and its LU (MUMPS, eq. 5.21; the stiffness is kept for the solves' residuals).
struct StaticFlexibility::Factorisation {
  SparseMatrix k_eq;
  std::unique_ptr<SparseLU> lu;
  Eigen::Index dofs = 0, fields = 0;
  double norm = 0.0, transposed_norm = 0.0;  // ‖K_eq‖₁, ‖K_eqᵀ‖₁ (bordered)
};

StaticFlexibility::StaticFlexibility(const FeModel& fe, double speed, std::optional<MumpsGroup> group)
    : factorisation_(std::make_unique<Factorisation>()), speed_(speed) {
  // With zero-frequency fields Φ₀ (the spin, a free body's rigid motions) K_eq is singular at V = 0: the
  // elastic response to loads that the fields' inertia balances (inertia relief) is the solution of the
  // bordered system with Φ₀ᵀ M X = 0 (eq. 5.5), exact and regular at every V.
  const Eigen::MatrixXd zero_fields = zero_frequency_fields(fe);
  SparseMatrix k_eq = equivalent_stiffness(fe, speed);
  if (zero_fields.cols() > 0)
    k_eq = bordered(k_eq, fe.M * zero_fields);  // M symmetric: the border's transpose
  k_eq.makeCompressed();
  Factorisation& f = *factorisation_;
  f.dofs = fe.dof_count();
  f.fields = zero_fields.cols();
  f.norm = one_norm(k_eq);
  f.transposed_norm = max_row_sum(k_eq);
  f.k_eq = std::move(k_eq);
  try {
    f.lu = group ? std::make_unique<SparseLU>(f.k_eq, std::move(*group)) : std::make_unique<SparseLU>(f.k_eq);
  } catch (const NumericalError& e) {
    throw NumericalError(log::cat("static solve at V = ", speed, " m/s: ", e.what(),
                                  " (a critical speed makes K_eq singular)"));
  }
  const SparseLU::Cost cost = f.lu->cost();
  log::info("static solve: LU of K_eq (", f.k_eq.rows(), " unknowns) in ", cost.seconds, " s, ", cost.entries,
            " factor entries, ", cost.megabytes_total, " MB (", cost.megabytes_per_rank,
            " MB on the largest rank)");
}

StaticFlexibility::~StaticFlexibility() = default;

const SparseMatrix& StaticFlexibility::stiffness() const {
  return factorisation_->k_eq;
}

StaticSolution StaticFlexibility::solve(const Eigen::MatrixXd& loads) const {
  return solve_system(loads, false);
}
StaticSolution StaticFlexibility::solve_transposed(const Eigen::MatrixXd& loads) const {
  return solve_system(loads, true);
}

StaticSolution StaticFlexibility::solve_system(const Eigen::MatrixXd& loads, bool transposed) const {
  const Factorisation& f = *factorisation_;
  StaticSolution solution;
  // No load (an undamped body's X₁ = K⁻¹ C X₀): no displacement, exactly (NaN loads are not zero).
  if (loads.norm() == 0.0) {
    solution.displacements = Eigen::MatrixXd::Zero(f.dofs, loads.cols());
    return solution;
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(f.dofs + f.fields, loads.cols());
  rhs.topRows(f.dofs) = loads;
  Eigen::MatrixXd x = rhs;
  f.lu->solve(x.data(), x.cols(), transposed);
  solution.displacements = x.topRows(f.dofs);
  const Eigen::MatrixXd product =
      transposed ? Eigen::MatrixXd(f.k_eq.transpose() * x) : Eigen::MatrixXd(f.k_eq * x);
  const double residual = (product - rhs).norm();
  solution.relative_residual = residual / loads.norm();
  // The gate is the normwise backward error: steel on soft springs (the wheelset on its suspension) has
  // displacements ~1e5 times those of the rail per newton, so ‖K_eq X − B‖ / ‖B‖ alone sits at its round-off
  // floor ε ‖|K_eq| |X|‖ / ‖B‖ ~ 1e-9 there although the solve is sound.
  const double backward = residual / ((transposed ? f.transposed_norm : f.norm) * x.norm() + rhs.norm());
  if (!(backward <= kMaxStaticBackwardError)) {
    throw NumericalError(log::cat("static solve: backward error ", backward, " (relative residual ",
                                  solution.relative_residual, ") at V = ", speed_,
                                  " m/s (K_eq nearly singular)"));
  }
  return solution;
}

StaticSolution static_displacements(const FeModel& fe, double speed, const Eigen::MatrixXd& loads) {
  return StaticFlexibility(fe, speed).solve(loads);
}

StaticCorrection static_correction(const FeModel& fe, const ReducedModel& model, double speed,
                                   const Eigen::MatrixXd* shapes, std::optional<MumpsGroup> group) {
  if (fe.contact_dofs != model.contact_dofs || fe.output_dofs != model.output_dofs) {
    throw InputError(
        "static correction: the FE model and the modes disagree on the contact/output DOFs "
        "(modes computed from another FE artifact?)");
  }
  // The bordered physical and modal problems (eq. 5.5) hold the same zero-frequency fields: checked
  // before the physical solve, the costly part.
  const Eigen::Index fields = zero_frequency_fields(fe).cols();
  try {
    zero_frequency_coordinates(model, fields);
  } catch (const NumericalError& e) {
    throw InputError(std::string("static correction: ") + e.what());
  }
  // Physical static flexibility, eq. 5.1 first term: K_eq⁻¹ B at the contact and output rows.
  StaticCorrection correction;
  const StaticFlexibility flexibility(fe, speed, std::move(group));
  const StaticSolution solution = flexibility.solve(unit_columns(fe.dof_count(), fe.contact_dofs));
  correction.static_solve_residual = solution.relative_residual;
  correction.full_contact = solution.displacements(fe.contact_dofs, Eigen::all);
  correction.full_output = solution.displacements(fe.output_dofs, Eigen::all);
  if (fe.contact_convection.rows() > 0)
    correction.full_contact_convection = fe.contact_convection * solution.displacements;  // eq. 5.10
  // Modal static flexibility, eq. 5.1 second term; the series, eq. 5.8.
  correction.zero_fields = fields;
  const ModalFlexibility modal(model, speed, fields);
  subtract_modal_flexibility(model, speed, modal, correction);
  if (shapes)
    add_residual_series(fe, model, speed, *shapes, flexibility, modal, solution.displacements, correction);
  return correction;
}

StaticCorrection truncated_correction(const StaticCorrection& correction, const ReducedModel& model,
                                      double speed) {
  // The physical flexibility depends on V through K_eq(V): it must be the run's speed.
  if (std::abs(correction.speed - speed) > 1e-9 * std::max(1.0, std::abs(speed)))
    throw InputError(
        log::cat("static correction: computed at V = ", correction.speed, " m/s, needed at ", speed, " m/s"));
  StaticCorrection truncated = correction;
  const Eigen::Index fields = correction.zero_fields >= 0
                                  ? correction.zero_fields
                                  : static_cast<Eigen::Index>(model.rigid_modes().size());
  subtract_modal_flexibility(model, speed, ModalFlexibility(model, speed, fields), truncated);
  if (model.mode_count() != correction.modes) {
    truncated.first_order.resize(0, 0);
    truncated.second_order.resize(0, 0);
  }
  return truncated;
}

StaticCorrection with_stiffness_damping(const StaticCorrection& correction, double beta) {
  if (!correction.has_series())
    throw InputError(
        "static correction: no residual series (made by truncation or by a railmodal-static before schema "
        "version 4)");
  if (!(beta >= 0.0) || !std::isfinite(beta))
    throw InputError(log::cat("stiffness damping β = ", beta, " s: must be finite and >= 0"));
  // C_eq → C_eq + β K_eq in eq. 5.8, with Ĝ K_eq Ĝ = Ĝ (K̃ = Φᵀ K_eq Φ): R₁ − β R₀, R₂ − 2β R₁ + β² R₀
  // (eq. 5.9).
  StaticCorrection damped = correction;
  damped.first_order = correction.first_order - beta * correction.contact;
  damped.second_order =
      correction.second_order - 2.0 * beta * correction.first_order + beta * beta * correction.contact;
  return damped;
}

void write_static_correction(const StaticCorrection& correction, io::ArtifactWriter& writer) {
  writer.write("residual_flexibility/contact", correction.contact, "m/N");
  writer.write("residual_flexibility/output", correction.output, "m/N");
  writer.write("full_static/contact", correction.full_contact, "m/N");
  writer.write("full_static/output", correction.full_output, "m/N");
  writer.write("modal_static/contact", correction.modal_contact, "m/N");
  if (correction.has_convection()) {
    writer.write("residual_flexibility/contact_convection", correction.contact_convection, "1/N");
    writer.write("full_static/contact_convection", correction.full_contact_convection, "1/N");
  }
  if (correction.has_series()) {
    writer.write("residual_series/first_order", correction.first_order, "m s/N");
    writer.write("residual_series/second_order", correction.second_order, "m s^2/N");
    writer.set_attribute("residual_series", "identity_relative_error", correction.series_identity_error);
  }
  writer.set_attribute("", "speed", correction.speed);
  writer.set_attribute("", "modes", static_cast<long long>(correction.modes));
  writer.set_attribute("", "zero_frequency_fields", static_cast<long long>(correction.zero_fields));
  writer.set_attribute("", "identity_relative_error", correction.identity_error);
  writer.set_attribute("", "static_solve_residual", correction.static_solve_residual);
}

StaticCorrection read_static_correction(const std::filesystem::path& path) {
  const io::ArtifactReader reader(path, kStaticSchema, kStaticOldestReadableVersion, kStaticSchemaVersion);
  StaticCorrection correction;
  if (reader.header().schema_version >= 3) {
    const double fields = required_attribute(reader, "zero_frequency_fields");
    if (!(fields >= 0.0))
      throw InputError("file '" + path.string() + "': root attribute 'zero_frequency_fields' must be >= 0");
    correction.zero_fields = static_cast<Eigen::Index>(fields);
  }
  correction.speed = required_attribute(reader, "speed");
  correction.modes = static_cast<Eigen::Index>(required_attribute(reader, "modes"));
  correction.identity_error = required_attribute(reader, "identity_relative_error");
  correction.static_solve_residual = required_attribute(reader, "static_solve_residual");
  correction.contact = reader.read_matrix("residual_flexibility/contact");
  const Eigen::Index n_c = correction.contact.rows();
  if (correction.contact.cols() != n_c) {
    throw InputError("file '" + path.string() + "', dataset 'residual_flexibility/contact': must be square");
  }
  correction.output = reader.read_matrix("residual_flexibility/output", -1, n_c);
  correction.full_contact = reader.read_matrix("full_static/contact", n_c, n_c);
  correction.full_output = reader.read_matrix("full_static/output", correction.output.rows(), n_c);
  correction.modal_contact = reader.read_matrix("modal_static/contact", n_c, n_c);
  if (reader.has("residual_flexibility/contact_convection")) {
    correction.contact_convection = reader.read_matrix("residual_flexibility/contact_convection", n_c, n_c);
    correction.full_contact_convection = reader.read_matrix("full_static/contact_convection", n_c, n_c);
  }
  if (reader.has("residual_series/first_order")) {
    correction.first_order = reader.read_matrix("residual_series/first_order", n_c, n_c);
    correction.second_order = reader.read_matrix("residual_series/second_order", n_c, n_c);
    const auto error = reader.numeric_attribute("residual_series", "identity_relative_error");
    if (!error)
      throw InputError("file '" + path.string() +
                       "': missing attribute 'identity_relative_error' of "
                       "group 'residual_series'");
    correction.series_identity_error = *error;
  }
  return correction;
}

}  // namespace railmodal::modal
