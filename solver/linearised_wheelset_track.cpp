#include "solver/linearised_wheelset_track.hpp"

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "common/log.hpp"
#include "solver/integration_support.hpp"
#include "solver/phi_functions.hpp"
#include "solver/state_space_basis.hpp"

namespace railmodal::solver {

using Eigen::MatrixXcd;
using Eigen::VectorXcd;

// Body b's pole expansion (6.145): the simple poles (a conjugate pair as two), the outputs' and loads'
// residue factors C_p = Y v_p (displacement part), D_p = (w_p 𝔹)ᵀ, and the exact block's Y Z_q, W_b 𝔹, T.
struct LinearisedModel::BodyPoles {
  VectorXcd poles;
  MatrixXcd outputs, inputs;    // C (ny × P), D (nl × P)
  std::vector<Index> column;    // the basis' column of pole p
  std::vector<bool> conjugate;  // pole p is the conjugate of its column's eigenvalue
  MatrixXd block_matrix, block_outputs, block_inputs;
  MatrixXd correction;  // R_b (ny × nl; zero without a correction)
};

namespace {

LinearisedModel::BodyPoles body_poles(const SecondOrderSystem& body, const StateSpaceBasis& basis) {
  const Index n = body.size();
  const MatrixXd inertia_load = body.mass_inverse_load();  // the lower half of 𝔹
  const MatrixXcd shapes = basis.right().topRows(n);
  const MatrixXcd outputs = body.output_rows() * shapes;
  const MatrixXcd inputs = (basis.left().rightCols(n) * inertia_load).transpose();
  LinearisedModel::BodyPoles p;
  const Index k = basis.eigenvalues().size();
  const Index pairs = (basis.weights() > 1.5).count();
  p.poles.resize(k + pairs);
  p.outputs.resize(body.output_count(), k + pairs);
  p.inputs.resize(body.load_count(), k + pairs);
  Index at = 0;
  for (Index i = 0; i < k; ++i) {
    const bool pair = basis.weights()(i) > 1.5;
    for (int c = 0; c < (pair ? 2 : 1); ++c, ++at) {
      p.poles(at) = c ? std::conj(basis.eigenvalues()(i)) : basis.eigenvalues()(i);
      p.outputs.col(at) = c ? outputs.col(i).conjugate().eval() : outputs.col(i);
      p.inputs.col(at) = c ? inputs.col(i).conjugate().eval() : inputs.col(i);
      p.column.push_back(i);
      p.conjugate.push_back(c == 1);
    }
  }
  p.block_matrix = basis.block_matrix();
  p.block_outputs = body.output_rows() * basis.block_right().topRows(n);
  p.block_inputs = basis.block_left().rightCols(n) * inertia_load;
  p.correction = body.static_correction().size() ? body.static_correction()
                                                 : MatrixXd::Zero(body.output_count(), body.load_count());
  return p;
}

void check_contact(const CoupledBodies& bodies, const LinearContactPoint& c, Index index) {
  const auto fits = [&](Index body, Index first, bool output) {
    if (body < 0 || body >= bodies.count()) return false;
    const Index size = output ? bodies.body(body).output_count() : bodies.body(body).load_count();
    return first >= 0 && first + 3 <= size;
  };
  if (!fits(c.wheel_body, c.wheel_output, true) || !fits(c.rail_body, c.rail_output, true) ||
      !fits(c.wheel_body, c.wheel_load, false) || !fits(c.rail_body, c.rail_load, false) ||
      c.wheel_body == c.rail_body)
    throw InputError(
        log::cat("linearised model: contact ", index, " names a body or a row that does not exist"));
  if (!(c.law.stiffness > 0.0) || !std::isfinite(c.law.stiffness) || !c.law.force_direction.allFinite() ||
      !c.law.normal.allFinite())
    throw InputError(
        log::cat("linearised model: contact ", index, " has a non-finite or non-positive stiffness"));
}

}  // namespace

std::vector<LinearContactPoint> wheelset_track_contacts(const WheelsetTrackModel& model,
                                                        const contact::WheelsetQuasiStaticState& state,
                                                        const contact::LinearisationSettings& settings,
                                                        const std::vector<contact::Side>& sides) {
  const CoupledBodies& bodies = model.bodies();
  std::vector<LinearContactPoint> contacts;
  for (const contact::Side side : sides) {
    const bool left = side == contact::Side::left;
    const Index rail = left ? WheelsetTrackModel::left_rail : WheelsetTrackModel::right_rail;
    const WheelsetTrackModel::SideRows rows = model.rows(side);
    const Index wheelset = WheelsetTrackModel::wheelset;
    contacts.push_back({wheelset, rail, rows.wheel_displacement - bodies.output_offset(wheelset),
                        rows.rail_displacement - bodies.output_offset(rail),
                        rows.wheel_load - bodies.load_offset(wheelset),
                        rows.rail_load - bodies.load_offset(rail),
                        contact::linearised_contact(left ? state.left : state.right, settings)});
  }
  return contacts;
}

std::vector<ResidualSeries> wheelset_track_residual_series(const ModalBodyData& wheelset,
                                                           const ModalBodyData& rail,
                                                           const contact::WheelsetQuasiStaticState& state) {
  const auto series_of = [](const ModalBodyData& body, const char* what) -> const modal::StaticCorrection& {
    if (!body.correction)
      throw InputError(log::cat(what,
                                ": no static correction, so no residual series R1, R2 (eq. 5.7); give "
                                "one in the scenario, or --residual quasi-static"));
    if (!body.correction->has_series())
      throw InputError(log::cat(what,
                                " static correction: no residual series R1, R2 (eq. 5.7): truncated to ",
                                body.correction->modes,
                                " modes, or made by a railmodal-static before static schema version 4; "
                                "compute one for the modes kept, or give --residual quasi-static"));
    return *body.correction;
  };
  const modal::StaticCorrection& w = series_of(wheelset, "wheelset");
  const modal::StaticCorrection& r = series_of(rail, "rail");
  const auto rail_series = [&](const Eigen::Matrix3d& axes) {
    return ResidualSeries{in_rail_frame(r.first_order, axes), in_rail_frame(r.second_order, axes)};
  };
  return {
      {w.first_order, w.second_order}, rail_series(state.left.rail_axes), rail_series(state.right.rail_axes)};
}

DenseSecondOrderSystem rigid_wheel_along_normal(double mass, const Eigen::Vector3d& normal) {
  if (!(mass > 0.0) || !std::isfinite(mass))
    throw InputError(log::cat("rigid wheel: the mass must be finite and > 0, got ", mass));
  return DenseSecondOrderSystem(MatrixXd(), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1),
                                normal.transpose() / std::sqrt(mass), normal / std::sqrt(mass));
}

Complex mass_on_rail_root(double mass, double stiffness,
                          const std::function<Complex(Complex)>& rail_normal_receptance, Complex guess) {
  const auto g = [&](Complex s) {
    return 1.0 + stiffness / (mass * s * s) + stiffness * rail_normal_receptance(s);
  };
  Complex s = guess;
  for (int i = 0; i < 100; ++i) {
    const Complex h = 1e-7 * s,
                  slope = (g(s + h) - g(s - h)) / (2.0 * h);  // central difference: 1e-14 relative
    const Complex step = g(s) / slope;
    s -= step;
    if (std::abs(step) <= 1e-13 * std::abs(s)) return s;
  }
  throw NumericalError(log::cat("P2 resonance: no root of the mass-on-rail equation near ", guess));
}

LinearisedModel::~LinearisedModel() = default;

LinearisedModel::LinearisedModel(const CoupledBodies& bodies, std::vector<LinearContactPoint> contacts,
                                 const DecoupledOptions& spectral)
    : bodies_(bodies), contacts_(std::move(contacts)), bases_(bodies, spectral) {
  log::Stopwatch clock;
  const Index nc = contact_count();
  if (nc == 0) throw InputError("linearised model: no contacts");
  output_offsets_ = {0};
  load_offsets_ = {0};
  for (Index b = 0; b < bodies_.count(); ++b) {
    output_offsets_.push_back(output_offsets_.back() + bodies_.body(b).output_count());
    load_offsets_.push_back(load_offsets_.back() + bodies_.body(b).load_count());
  }
  // Q and P (6.143): s_c = n_c·(y_wheel − y_rail) − r_c; the rail is loaded by k d s, the wheel by −k d s.
  observe_ = MatrixXd::Zero(output_offsets_.back(), nc);
  drive_ = MatrixXd::Zero(load_offsets_.back(), nc);
  for (Index c = 0; c < nc; ++c) {
    const LinearContactPoint& p = contacts_[c];
    check_contact(bodies_, p, c);
    observe_.block<3, 1>(output_offset(p.wheel_body) + p.wheel_output, c) += p.law.normal;
    observe_.block<3, 1>(output_offset(p.rail_body) + p.rail_output, c) -= p.law.normal;
    drive_.block<3, 1>(load_offset(p.wheel_body) + p.wheel_load, c) -=
        p.law.stiffness * p.law.force_direction;
    drive_.block<3, 1>(load_offset(p.rail_body) + p.rail_load, c) += p.law.stiffness * p.law.force_direction;
  }
  // The pole expansion of F (6.148), body by body.
  expansion_.constant = MatrixXcd::Identity(nc, nc);
  pole_offsets_ = {0};
  for (Index b = 0; b < bodies_.count(); ++b) {
    const SecondOrderSystem& body = bodies_.body(b);
    poles_.push_back(body_poles(body, bases_.of(body)));
    const BodyPoles& p = poles_.back();
    const MatrixXd q = observe_.middleRows(output_offset(b), body.output_count());
    const MatrixXd d = drive_.middleRows(load_offset(b), body.load_count());
    expansion_.constant -= (q.transpose() * p.correction * d).cast<Complex>();
    const Index start = pole_offsets_.back();
    pole_offsets_.push_back(start + p.poles.size());
    expansion_.poles.conservativeResize(pole_offsets_.back());
    expansion_.observed.conservativeResize(nc, pole_offsets_.back());
    expansion_.driven.conservativeResize(nc, pole_offsets_.back());
    expansion_.poles.segment(start, p.poles.size()) = p.poles;
    expansion_.observed.middleCols(start, p.poles.size()) = q.transpose().cast<Complex>() * p.outputs;
    expansion_.driven.middleCols(start, p.poles.size()) = d.transpose().cast<Complex>() * p.inputs;
    if (p.block_matrix.size())
      expansion_.blocks.push_back({p.block_matrix.cast<Complex>(),
                                   (q.transpose() * p.block_outputs).cast<Complex>(),
                                   (p.block_inputs * d).cast<Complex>(), q.norm() * p.block_outputs.norm(),
                                   p.block_inputs.norm() * d.norm()});
  }
  setup_seconds_ = bases_.seconds() + clock.lap();
}

nlohmann::json LinearisedModel::diagnostics() const {
  return {{"contacts", contact_count()},
          {"poles", expansion_.poles.size()},
          {"exact_blocks", expansion_.blocks.size()},
          {"bases", bases_.diagnostics()},
          {"setup_seconds", setup_seconds_}};
}

MatrixXcd LinearisedModel::body_receptance(Index b, Complex s) const {
  const BodyPoles& p = poles_.at(b);
  const VectorXcd inverse = (s - p.poles.array()).inverse();
  MatrixXcd h = p.outputs * inverse.asDiagonal() * p.inputs.transpose();
  if (p.block_matrix.size()) {
    const MatrixXcd shifted = s * MatrixXcd::Identity(p.block_matrix.rows(), p.block_matrix.rows()) -
                              p.block_matrix.cast<Complex>();
    h += p.block_outputs.cast<Complex>() * shifted.partialPivLu().solve(p.block_inputs.cast<Complex>());
  }
  return h + p.correction.cast<Complex>();
}

MatrixXcd LinearisedModel::uncoupled_receptance(Complex s) const {
  MatrixXcd h = MatrixXcd::Zero(output_offsets_.back(), load_offsets_.back());
  for (Index b = 0; b < bodies_.count(); ++b)
    h.block(output_offset(b), load_offset(b), bodies_.body(b).output_count(), bodies_.body(b).load_count()) =
        body_receptance(b, s);
  return h;
}

MatrixXcd LinearisedModel::uncoupled_receptance(Complex s, const std::vector<ResidualSeries>& series) const {
  if (static_cast<Index>(series.size()) != bodies_.count())
    throw InputError(
        log::cat("linearised model: ", series.size(), " residual series for ", bodies_.count(), " bodies"));
  MatrixXcd h = uncoupled_receptance(s);
  for (Index b = 0; b < bodies_.count(); ++b) {
    const ResidualSeries& r = series[b];
    if (r.first_order.size() == 0) continue;
    h.block(output_offset(b), load_offset(b), r.first_order.rows(), r.first_order.cols()) +=
        s * r.first_order + s * s * r.second_order;
  }
  return h;
}

MatrixXcd LinearisedModel::characteristic(Complex s) const {
  return MatrixXcd::Identity(contact_count(), contact_count()) -
         observe_.transpose().cast<Complex>() * uncoupled_receptance(s) * drive_.cast<Complex>();
}

MatrixXcd LinearisedModel::coupled_receptance(Complex s) const {
  return coupled_receptance(uncoupled_receptance(s));
}

MatrixXcd LinearisedModel::coupled_receptance(const MatrixXcd& h) const {
  const MatrixXcd hp = h * drive_.cast<Complex>(), qh = observe_.transpose().cast<Complex>() * h;
  const MatrixXcd f = MatrixXcd::Identity(contact_count(), contact_count()) - observe_.transpose() * hp;
  return h + hp * f.partialPivLu().solve(qh);  // (6.147)
}

RationalRoots LinearisedModel::eigenvalues(const RationalRootOptions& options) const {
  return coupled_roots(expansion_, options);
}

std::vector<CoupledMode> LinearisedModel::modes(const RationalRoots& roots, double frequency_max) const {
  const double omega_max = 2.0 * std::numbers::pi * frequency_max;
  const Index body_count = bodies_.count();
  std::vector<const CoupledRoot*> chosen;
  for (const CoupledRoot& r : roots.roots)
    if (r.value.imag() >= 0.0 && r.value.imag() <= omega_max) chosen.push_back(&r);
  std::sort(chosen.begin(), chosen.end(),
            [](const CoupledRoot* a, const CoupledRoot* b) { return a->value.imag() < b->value.imag(); });
  const Index count = static_cast<Index>(chosen.size());
  std::vector<CoupledMode> modes(count);
  // σ_p = b_pᵀ z / (s − λ_p) of every root (6.154), gathered per body for one product with its shapes.
  std::vector<VectorXcd> nulls(count);
  for (Index r = 0; r < count; ++r) {
    modes[r].eigenvalue = chosen[r]->value;
    modes[r].deflated = chosen[r]->deflated_pole != -1;
    modes[r].coordinates.resize(body_count);
    if (!modes[r].deflated) nulls[r] = root_vectors(roots.reduced, chosen[r]->value).right;
  }
  for (Index b = 0; b < body_count; ++b) {
    const SecondOrderSystem& body = bodies_.body(b);
    const StateSpaceBasis& basis = bases_.of(body);
    const BodyPoles& p = poles_[b];
    const Index n = body.size(), k = basis.eigenvalues().size();
    MatrixXcd direct = MatrixXcd::Zero(k, count), conjugate = MatrixXcd::Zero(k, count);
    MatrixXcd block = MatrixXcd::Zero(p.block_matrix.rows(), count);
    for (Index r = 0; r < count; ++r) {
      const Complex s = chosen[r]->value;
      const Index pole = chosen[r]->deflated_pole;
      if (pole >= 0) {  // a body's own eigenvalue: its own eigenvector
        if (pole >= pole_offsets_[b] && pole < pole_offsets_[b + 1]) {
          const Index local = pole - pole_offsets_[b];
          (p.conjugate[local] ? conjugate : direct)(p.column[local], r) = 1.0;
        }
        continue;
      }
      if (pole <= -2) {  // an eigenvalue of a deflated block: its eigenvector, if it is this body's block
        const Index g = -2 - pole;
        Index mine = 0;
        for (Index c = 0; c < b; ++c) mine += poles_[c].block_matrix.size() ? 1 : 0;
        if (p.block_matrix.size() && g == mine) {
          const Eigen::FullPivLU<MatrixXcd> lu(p.block_matrix.cast<Complex>() -
                                               s * MatrixXcd::Identity(block.rows(), block.rows()));
          block.col(r) = lu.kernel().col(0);
        }
        continue;
      }
      const VectorXcd driven =
          expansion_.driven.middleCols(pole_offsets_[b], p.poles.size()).transpose() * nulls[r];
      for (Index local = 0; local < p.poles.size(); ++local) {
        const Complex gap =
            s - p.poles(local);  // zero only on a deflated pole, which the root does not excite
        (p.conjugate[local] ? conjugate : direct)(p.column[local], r) =
            gap != 0.0 ? driven(local) / gap : 0.0;
      }
      if (p.block_matrix.size()) {
        const MatrixXd d = drive_.middleRows(load_offset(b), body.load_count());
        const MatrixXcd shifted =
            s * MatrixXcd::Identity(block.rows(), block.rows()) - p.block_matrix.cast<Complex>();
        block.col(r) = shifted.partialPivLu().solve((p.block_inputs * d).cast<Complex>() * nulls[r]);
      }
    }
    const MatrixXcd shapes = basis.right().topRows(n);
    MatrixXcd q = shapes * direct + shapes.conjugate() * conjugate;
    if (block.rows()) q += basis.block_right().topRows(n).cast<Complex>() * block;
    for (Index r = 0; r < count; ++r) modes[r].coordinates[b] = q.col(r);
  }
  // Kinetic-energy shares (6.155): ½|s|² ‖q_b‖² in mass-normalised coordinates, the same |s| for every body.
  for (CoupledMode& m : modes) {
    m.energy_share.resize(body_count);
    for (Index b = 0; b < body_count; ++b) m.energy_share(b) = m.coordinates[b].squaredNorm();
    const double total = m.energy_share.sum();
    if (total > 0.0) m.energy_share /= total;
  }
  return modes;
}

AssembledLinearSystem LinearisedModel::assembled() const {
  Index n = 0;
  std::vector<Index> offsets{0};
  for (Index b = 0; b < bodies_.count(); ++b) offsets.push_back(n += bodies_.body(b).size());
  const Index ny = output_offsets_.back(), nl = load_offsets_.back(), nc = contact_count();
  MatrixXd mass = MatrixXd::Zero(n, n), damping = mass, stiffness = mass, load = MatrixXd::Zero(n, nl),
           rows = MatrixXd::Zero(ny, n), correction = MatrixXd::Zero(ny, nl);
  for (Index b = 0; b < bodies_.count(); ++b) {
    const SecondOrderSystem& body = bodies_.body(b);
    const Index size = body.size();
    for (Index j = 0; j < size; ++j) {
      VectorXd unit = VectorXd::Unit(size, j), out(size);
      body.damping_times(unit, out);
      damping.block(offsets[b], offsets[b] + j, size, 1) = out;
      body.stiffness_times(unit, out);
      stiffness.block(offsets[b], offsets[b] + j, size, 1) = out;
      body.mass_solve_in_place(unit);  // M⁻¹ column; M itself from its inverse below
      mass.block(offsets[b], offsets[b] + j, size, 1) = unit;
    }
    mass.block(offsets[b], offsets[b], size, size) =
        MatrixXd(mass.block(offsets[b], offsets[b], size, size)).inverse();
    load.block(offsets[b], load_offset(b), size, body.load_count()) = body.load();
    rows.block(output_offset(b), offsets[b], body.output_count(), size) = body.output_rows();
    correction.block(output_offset(b), load_offset(b), body.output_count(), body.load_count()) =
        poles_[b].correction;
  }
  // (6.144): s = G (Qᵀ Y q + Qᵀ R p − r), G = (I − Qᵀ R P)⁻¹; the bodies are loaded by P s + p.
  const MatrixXd g = (MatrixXd::Identity(nc, nc) - observe_.transpose() * correction * drive_).inverse();
  const MatrixXd pg = drive_ * g;
  AssembledLinearSystem a;
  a.mass = mass;
  a.damping = damping;
  a.stiffness = stiffness - load * pg * observe_.transpose() * rows;
  a.external_load = load * (MatrixXd::Identity(nl, nl) + pg * observe_.transpose() * correction);
  a.roughness_load = -load * pg;
  a.output_rows = rows + correction * pg * observe_.transpose() * rows;
  a.external_feedthrough = correction * (MatrixXd::Identity(nl, nl) + pg * observe_.transpose() * correction);
  a.roughness_feedthrough = -correction * pg;
  return a;
}

MatrixXcd AssembledLinearSystem::receptance(Complex s) const {
  const MatrixXcd impedance =
      (s * s) * mass.cast<Complex>() + s * damping.cast<Complex>() + stiffness.cast<Complex>();
  return output_rows.cast<Complex>() * impedance.partialPivLu().solve(external_load.cast<Complex>()) +
         external_feedthrough.cast<Complex>();
}

namespace {

// The partial fractions' check points (6.157): across the band of a wheel/rail model, away from s = 0 where
// a deflated zero eigenvalue's absence is not a check.
constexpr double kCheckFrequencies[] = {7.0, 113.0, 997.0, 4001.0};

}  // namespace

LinearResponse analytic_response(const LinearisedModel& model, const RationalRoots& roots,
                                 const ContactRoughness& roughness, const TimeGrid& grid) {
  if (!(grid.step > 0.0) || !(grid.t_end >= grid.step) || !(grid.output_interval >= 0.0))
    throw InputError("analytic response: the time grid needs step > 0, end ≥ step and output interval ≥ 0");
  log::Stopwatch clock;
  const PoleExpansion& e = roots.reduced;
  const Index nc = model.contact_count();
  // The roots F⁻¹ has poles at: the non-deflated ones; a conjugate pair once, weight 2 (2 Re) (6.156).
  std::vector<Complex> values;
  std::vector<double> weights;
  std::vector<VectorXcd> outputs, gains;
  long upper = 0, lower = 0;
  const double real_tolerance = 1e-10;
  for (const CoupledRoot& r : roots.roots) {
    if (r.deflated_pole != -1) continue;
    const double scale = std::abs(r.value) + 1.0;
    if (r.value.imag() < -real_tolerance * scale) {
      ++lower;
      continue;
    }
    const bool real = r.value.imag() <= real_tolerance * scale;
    upper += !real;
    const Complex s = real ? Complex(r.value.real(), 0.0) : r.value;
    const RootVectors v = root_vectors(e, s);
    const Complex norm = v.left.transpose() * e.characteristic_derivative(s) * v.right;
    if (!std::isfinite(std::abs(norm)) || !(std::abs(norm) > 0.0) || !v.right.allFinite() ||
        !v.left.allFinite()) {
      throw NumericalError(log::cat(
          "analytic response: no residue at the coupled root ", s.real(), s.imag() < 0.0 ? " - " : " + ",
          std::abs(s.imag()), "i (wᵀF'z = ", std::abs(norm), "): a root on a pole of F or a multiple root"));
    }
    values.push_back(s);
    weights.push_back(real ? 1.0 : 2.0);
    outputs.push_back(v.right);
    gains.push_back(v.left / norm);
  }
  if (upper != lower)
    throw NumericalError(log::cat("analytic response: ", upper, " coupled roots above the real axis but ",
                                  lower, " below: the conjugate pairs are incomplete"));
  const MatrixXcd f_infinity_inverse = e.constant.inverse();
  LinearResponse result;
  for (const double f : kCheckFrequencies) {
    const Complex s(0.0, 2.0 * std::numbers::pi * f);
    MatrixXcd sum = f_infinity_inverse;
    for (size_t k = 0; k < values.size(); ++k) {
      const MatrixXcd residue = outputs[k] * gains[k].transpose();
      sum += residue / (s - values[k]);
      if (weights[k] > 1.5) sum += residue.conjugate() / (s - std::conj(values[k]));
    }
    const MatrixXcd exact = e.characteristic(s).inverse();
    const double error = (sum - exact).norm() / exact.norm();
    if (std::isnan(error) || error > result.partial_fraction_error) result.partial_fraction_error = error;
    if (std::isnan(error)) break;  // NaN stays: it fails every gate
  }

  // Exact FOH steps of ξ_k' = μ_k ξ_k + g_kᵀ r (4.8), s = −F∞⁻¹ r − Σ_k w_k Re(z_k ξ_k).
  const double h = grid.step;
  const Index m = static_cast<Index>(values.size());
  VectorXcd decay(m), now_weight(m), next_weight(m), xi = VectorXcd::Zero(m);
  MatrixXcd gain(m, nc), out(nc, m);
  for (Index k = 0; k < m; ++k) {
    const PhiValues phi = phi_functions(values[k] * h);
    decay(k) = phi.exp;
    now_weight(k) = h * (phi.phi1 - phi.phi2);
    next_weight(k) = h * phi.phi2;
    gain.row(k) = gains[k].transpose();
    out.col(k) = weights[k] * outputs[k];
  }
  const MatrixXd feedthrough = -f_infinity_inverse.real();
  const long steps = std::lround(grid.t_end / h);
  const long every = std::max(1L, std::lround(grid.output_interval / h));
  const Index samples = steps / every + 1;
  result.time.resize(samples);
  result.approach.resize(nc, samples);
  result.normal_force.resize(nc, samples);
  Eigen::VectorXd r_now = Eigen::VectorXd::Zero(nc), r_next(nc);
  roughness(0.0, r_now);
  VectorXcd g_now = gain * r_now.cast<Complex>(), g_next(m);
  const auto record = [&](Index sample, double t, const Eigen::VectorXd& r) {
    result.time(sample) = t;
    result.approach.col(sample) = feedthrough * r - (out * xi).real();
  };
  result.setup_seconds = clock.lap() + model.setup_seconds();
  record(0, 0.0, r_now);
  for (long i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) * h;
    roughness(t, r_next);
    g_next.noalias() = gain * r_next.cast<Complex>();
    xi = decay.cwiseProduct(xi) + now_weight.cwiseProduct(g_now) + next_weight.cwiseProduct(g_next);
    if (i % every == 0) record(i / every, t, r_next);
    g_now.swap(g_next);
  }
  for (Index c = 0; c < nc; ++c)
    result.normal_force.row(c) = -model.contacts()[c].law.stiffness * result.approach.row(c);
  result.stepping_seconds = clock.lap();
  return result;
}

}  // namespace railmodal::solver
