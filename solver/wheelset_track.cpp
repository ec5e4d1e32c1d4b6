#include "solver/wheelset_track.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>
#include <utility>

#include "common/error.hpp"
#include "common/log.hpp"
#include "contact/kalker_linear.hpp"
#include "contact/linearised_contact.hpp"

namespace railmodal::solver {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using contact::Side;

// The wheelset's contact DOFs: the node at y < 0 (the right wheel) first (modal/solid_assembly.hpp).
Index wheel_offset(Side side) {
  return side == Side::right ? 0 : 3;
}
int index_of(Side side) {
  return side == Side::left ? 0 : 1;
}

void require_correction_of(const ModalBodyData& body, double speed, const char* what) {
  if (!body.correction) return;
  const modal::StaticCorrection& r = *body.correction;
  if (r.modes != body.model.mode_count() || r.contact.rows() != body.model.contact_rows.rows())
    throw InputError(log::cat(what, ": the static correction is for ", r.modes, " modes and ",
                              r.contact.rows(), " contact DOFs, the model keeps ", body.model.mode_count(),
                              " modes and ", body.model.contact_rows.rows()));
  if (!(std::abs(r.speed - speed) <= 1e-9 * speed))
    throw InputError(
        log::cat(what, ": the static correction is at V = ", r.speed, " m/s, the run at ", speed));
}

// InputError unless the body has the convective rows of its modes and, for the residual's part too, of its
// correction.
void require_convection_of(const ModalBodyData& body, ConvectiveVelocity convective, const char* what) {
  if (body.model.contact_convection.rows() != body.model.contact_rows.rows())
    throw InputError(log::cat(what, ": the modes have no convective rows D_c Φ (eq. 3.22)"));
  if (convective == ConvectiveVelocity::modal_and_residual && body.correction &&
      !body.correction->has_convection())
    throw InputError(log::cat(what, ": the static correction has no convective rows D_c X̂ (eq. 5.10)"));
}

// A body's outputs (eq. 6.160): the contact points' displacements Φ_c η + R f and, with the convective
// velocity, their convective derivatives D_c Φ η (+ D_c X̂ f with the residual's part) below them, in the
// model frame: a rail's turned by its axes T_s (eq. 6.131), the wheelset's as they are (its FE frame is the
// model's).
struct BodyOutputs {
  MatrixXd rows, correction;  // Y (ny x m), R (ny x nl)
};
BodyOutputs body_outputs(const ModalBodyData& body, ConvectiveVelocity convective_velocity,
                         const Eigen::Matrix3d* rail_axes) {
  const bool convective = convective_velocity != ConvectiveVelocity::none;
  const auto turned = [&](const MatrixXd& rows) -> MatrixXd { return rail_axes ? *rail_axes * rows : rows; };
  const auto turned_flexibility = [&](const MatrixXd& f) -> MatrixXd {
    return rail_axes ? in_rail_frame(f, *rail_axes) : f;
  };
  const modal::ReducedModel& m = body.model;
  const Index n = m.contact_rows.rows();
  BodyOutputs out{MatrixXd(convective ? 2 * n : n, m.mode_count()), MatrixXd()};
  out.rows.topRows(n) = turned(m.contact_rows);
  if (convective) out.rows.bottomRows(n) = turned(m.contact_convection);
  if (!body.correction) return out;
  out.correction.resize(out.rows.rows(), n);
  out.correction.topRows(n) = turned_flexibility(body.correction->contact);
  if (convective_velocity == ConvectiveVelocity::modal_and_residual) {
    out.correction.bottomRows(n) = turned_flexibility(body.correction->contact_convection);
  } else if (convective) {
    out.correction.bottomRows(n).setZero();  // the modes' part alone
  }
  return out;
}

// The wheelset's modal system at V (eq. 6.130): a rigid mode's column of K̃(V) set to exactly zero — its ω
// is round-off of the eigensolve (~1e-3 rad/s) and its projected V²A and V Kcw terms discretisation error
// (−0.012 1/s² on the quick wheelset, a spurious real pair ±0.11 1/s; −1.4e-7 on the paper one), while a
// rigid rotation of the axisymmetric wheelset in its bearings meets no stiffness at any speed — so that the
// spin's zero eigenvalues are exact and its Jordan block the one the integrators step.
std::unique_ptr<DenseSecondOrderSystem> wheelset_system(const ModalBodyData& body, double speed,
                                                        ConvectiveVelocity convective) {
  modal::ReducedModel model = body.model;
  for (const Index r : model.rigid_modes()) model.omega(r) = 0.0;
  MatrixXd stiffness = modal::modal_stiffness(model, speed);
  for (const Index r : model.rigid_modes()) stiffness.col(r).setZero();
  BodyOutputs outputs = body_outputs(body, convective, nullptr);
  const MatrixXd load = outputs.rows.topRows(6).transpose();
  return std::make_unique<DenseSecondOrderSystem>(MatrixXd(), modal::modal_damping(model, speed),
                                                  std::move(stiffness), load, std::move(outputs.rows),
                                                  std::move(outputs.correction));
}

}  // namespace

MatrixXd in_rail_frame(const MatrixXd& flexibility, const Eigen::Matrix3d& axes) {
  return axes * flexibility * axes.transpose();
}

WheelsetTrackModel::WheelsetTrackModel(const ModalBodyData& wheelset, const ModalBodyData& rail,
                                       const contact::WheelsetQuasiStaticState& state, double speed,
                                       ConvectiveVelocity convective_velocity)
    : convective_(convective_velocity) {
  if (wheelset.model.contact_rows.rows() != 6)
    throw InputError(log::cat("wheelset modes: ", wheelset.model.contact_rows.rows(),
                              " contact DOFs, expected 6 (x, y, z of both contact nodes)"));
  if (rail.model.contact_rows.rows() != 3)
    throw InputError(log::cat("rail modes: ", rail.model.contact_rows.rows(),
                              " contact DOFs, expected 3 (x, y, z of the contact node)"));
  require_correction_of(wheelset, speed, "wheelset");
  require_correction_of(rail, speed, "rail");
  if (convective_velocity != ConvectiveVelocity::none) {
    require_convection_of(wheelset, convective_velocity, "wheelset");
    require_convection_of(rail, convective_velocity, "rail");
  }
  wheelset_ = wheelset_system(wheelset, speed, convective_velocity);
  BodyOutputs left = body_outputs(rail, convective_velocity, &state.left.rail_axes);
  const MatrixXd left_load = left.rows.topRows(3).transpose();
  left_rail_ = std::make_unique<DenseSecondOrderSystem>(MatrixXd(), modal::modal_damping(rail.model, speed),
                                                        modal::modal_stiffness(rail.model, speed), left_load,
                                                        std::move(left.rows), std::move(left.correction));
  BodyOutputs right = body_outputs(rail, convective_velocity, &state.right.rail_axes);
  const MatrixXd right_load = right.rows.topRows(3).transpose();
  right_rail_ = std::make_unique<BodySystem>(*left_rail_, right_load, std::move(right.rows),
                                             std::move(right.correction));
  bodies_ = std::make_unique<CoupledBodies>(
      std::vector<std::reference_wrapper<const SecondOrderSystem>>{*wheelset_, *left_rail_, *right_rail_});
}

WheelsetTrackModel::SideRows WheelsetTrackModel::rows(Side side) const {
  const Index rail = side == Side::left ? left_rail : right_rail;
  const CoupledBodies& b = *bodies_;
  SideRows r{b.output_offset(wheelset) + wheel_offset(side),
             b.velocity_offset(wheelset) + wheel_offset(side),
             b.output_offset(rail),
             b.velocity_offset(rail),
             b.load_offset(wheelset) + wheel_offset(side),
             b.load_offset(rail)};
  if (convective_velocity()) {  // below the displacements (eq. 6.160)
    r.wheel_convection = r.wheel_displacement + 6;
    r.rail_convection = r.rail_displacement + 3;
  }
  return r;
}

namespace {
// The contact law's force on the rail and its Jacobians at one evaluation.
struct LawEvaluation {
  Eigen::Vector3d rail_force;
  Eigen::Matrix3d displacement_jacobian, velocity_jacobian;  // ∂F_rail/∂Δu, ∂F_rail/∂Δv
};
}  // namespace

// One contact: its law, its roughness, where its rows are, and the last solve's kinematics.
struct WheelRailContacts::Side {
  contact::QuasiStaticContact contact;
  std::optional<contact::WheelRailContactLaw> steady;
  std::optional<contact::NonSteadyWheelRailContact> nonsteady;
  std::optional<contact::LinearisedContact> linearised;
  RailRoughness roughness;
  WheelsetTrackModel::SideRows rows;
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();  // F̄ on the rail (eq. 6.132)
  Eigen::Vector3d relative_displacement = Eigen::Vector3d::Zero(),
                  relative_velocity = Eigen::Vector3d::Zero();
  double roughness_now = 0.0;

  LawEvaluation evaluate(const Eigen::Vector3d& du, const Eigen::Vector3d& dv, double r) const;
};

namespace {

std::unique_ptr<contact::TangentialModel> steady_model(CreepModel creep) {
  if (creep == CreepModel::linear) return std::make_unique<contact::KalkerLinearTheory>();
  return nullptr;  // the law's default: FASTSIM
}

// The non-steady field rolled on at the quasi-static state until its creep forces settle (six patch
// lengths: the field's memory is one transit, eq. 6.132), so that F̄ is the state the run starts from.
void settle(contact::NonSteadyWheelRailContact& law, const contact::QuasiStaticContact& contact,
            double rolled) {
  const double transit = 2.0 * contact.patch.rolling_semi_axis;
  const auto steps = static_cast<long>(std::ceil(6.0 * transit / rolled));
  for (long k = 0; k < steps; ++k) law.advance(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, rolled);
}

// ∂F_rail/∂Δu: the law's normal part K_lin n nᵀ (6.122) and the creep forces' growth with the load they
// act under, F_t ∝ F₃^e (e = 1 saturated or spin-dominated, 2/3 in the linear range; 1 taken), through
// ∂F₃/∂Δu = −K_lin nᵀ: K_lin (F₁ t₁ + F₂ t₂)/F₃ nᵀ (eq. 6.135). Without it the creep part converges
// linearly at the rate F_t/F₃ ~ 2e-2. Not for the non-steady theory, whose creep forces are held over the
// step.
Eigen::Matrix3d displacement_jacobian(const contact::ContactResponse& r, const contact::ContactFrame& frame,
                                      bool creep_follows_load) {
  Eigen::Matrix3d j = r.rail_displacement_jacobian;
  if (creep_follows_load && r.normal_force > 0.0) {
    const Eigen::Vector3d creep =
        r.tangential.longitudinal * frame.rolling + r.tangential.lateral * frame.lateral;
    j += (r.normal_stiffness / r.normal_force) * creep * frame.normal.transpose();
  }
  return j;
}

}  // namespace

// The linearised law (6.138): F̄ + k (n·Δu − r) d, its Jacobian k d nᵀ exact, no velocity dependence; the
// Hertz law (6.111–6.121) with the Jacobians of the contact solve (6.122, 6.123, 6.135).
LawEvaluation WheelRailContacts::Side::evaluate(const Eigen::Vector3d& du, const Eigen::Vector3d& dv,
                                                double r) const {
  if (linearised)
    return {mean_force + linearised->rail_force_deviation(du, r),
            linearised->stiffness * linearised->force_direction * linearised->normal.transpose(),
            Eigen::Matrix3d::Zero()};
  const contact::ContactResponse response =
      steady ? steady->evaluate(du, dv, r) : nonsteady->evaluate(du, dv, r);
  return {response.rail_force, displacement_jacobian(response, contact.frame, steady.has_value()),
          response.rail_velocity_jacobian};
}

WheelRailContacts::WheelRailContacts(const WheelsetTrackModel& model,
                                     const contact::WheelsetQuasiStaticState& state,
                                     const WheelsetTrackSettings& settings, RailRoughness left,
                                     RailRoughness right, double step)
    : speed_(settings.speed), step_(step) {
  const bool linearised = settings.law == ContactLaw::linearised;
  if (settings.creep == CreepModel::exact_nonsteady && linearised)
    throw InputError(
        "contact: creep 'exact' (the non-steady theory) has no use under the linearised law, whose creep "
        "force "
        "is μ times the normal force's deviation (eq. 6.138): choose fastsim or linear (they set F̄ alone)");
  if (settings.attack_angle != 0.0 && !linearised)
    throw InputError(
        "contact: attack_angle is the linearised law's (the Hertz law's quasi-static state has no "
        "yaw), got " +
        std::to_string(settings.attack_angle) + " rad under the Hertz law");
  if (settings.creep == CreepModel::exact_nonsteady && !(step > 0.0))
    throw InputError(
        "contact: the exact non-steady theory needs a fixed-step scheme (its state advances per step)");
  const std::array<const contact::QuasiStaticContact*, 2> contacts{&state.left, &state.right};
  std::array<RailRoughness, 2> roughness{std::move(left), std::move(right)};
  for (int s = 0; s < 2; ++s) {
    auto side = std::make_unique<Side>();
    side->contact = *contacts[s];
    side->roughness = std::move(roughness[s]);
    side->rows = model.rows(contacts[s]->side);
    if (settings.creep == CreepModel::exact_nonsteady) {
      side->nonsteady.emplace(side->contact, settings.friction_coefficient, settings.speed);
      settle(*side->nonsteady, side->contact, settings.speed * step);
    } else {
      side->steady.emplace(side->contact, settings.friction_coefficient, settings.speed,
                           steady_model(settings.creep));
    }
    side->mean_force = side->evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0).rail_force;
    if (linearised) {  // F̄ stays the steady law's (6.132); the deviations are the linear law's
      side->linearised = contact::linearised_contact(
          side->contact,
          {.friction_coefficient = settings.friction_coefficient, .attack_angle = settings.attack_angle});
      side->steady.reset();
    }
    sides_[s] = std::move(side);
  }
}

WheelRailContacts::~WheelRailContacts() = default;

const Eigen::Vector3d& WheelRailContacts::quasi_static_force(contact::Side side) const {
  return sides_[index_of(side)]->mean_force;
}

void WheelRailContacts::solve(double t, const VectorXd& free_outputs, const MatrixXd& feedthrough,
                              VectorXd& forces) {
  // Eq. 6.134: with f = P (F − F̄) (the wheel takes −F, the rail F), the relative kinematics of side s are
  // affine in the six unknowns F: Δu_s = a_s + J_s F, Δv_s = b_s + K_s F, J and K from D P.
  Matrix6d jd, jv;  // ∂Δu/∂F, ∂Δv/∂F
  Vector6d au, av, mean, f;
  for (int s = 0; s < 2; ++s) {
    const auto& rows = sides_[s]->rows;
    // The wheel's material velocity relative to the rail's of the outputs `at` gives (eq. 6.162): the
    // contact nodes' z_w − z_r and, for the Eulerian meshes, the convective parts −V (c_w − c_r).
    const auto material_velocity = [&](const auto& at) {
      auto v = (at(rows.wheel_velocity) - at(rows.rail_velocity)).eval();
      if (rows.wheel_convection >= 0) v -= speed_ * (at(rows.wheel_convection) - at(rows.rail_convection));
      return v;
    };
    for (int j = 0; j < 2; ++j) {
      const auto& loads = sides_[j]->rows;
      const auto dp = [&](Index out) -> Eigen::Matrix3d {
        return feedthrough.block<3, 3>(out, loads.rail_load) - feedthrough.block<3, 3>(out, loads.wheel_load);
      };
      jd.block<3, 3>(3 * s, 3 * j) = dp(rows.wheel_displacement) - dp(rows.rail_displacement);
      jv.block<3, 3>(3 * s, 3 * j) = material_velocity(dp);
    }
    const auto free = [&](Index out) -> Eigen::Vector3d { return free_outputs.segment<3>(out); };
    au.segment<3>(3 * s) = free(rows.wheel_displacement) - free(rows.rail_displacement);
    av.segment<3>(3 * s) = material_velocity(free);
    mean.segment<3>(3 * s) = sides_[s]->mean_force;
    f.segment<3>(3 * s) = mean.segment<3>(3 * s) + forces.segment<3>(rows.rail_load);  // the last forces
    sides_[s]->roughness_now = sides_[s]->roughness(speed_ * t);
  }
  au -= jd * mean;
  av -= jv * mean;
  // Newton on F − law(Δu(F), Δv(F)) = 0: quadratic for the normal part; the creep part's Jacobian is an
  // estimate (the linear theory's bound in Δv, F_t ∝ F₃ in Δu; eq. 6.135), so that part contracts linearly.
  // Under the linearised law the residual is affine and its Jacobian exact: one step, a second confirms it.
  // Converged when no component changes by more than 1e-10 of the mean normal force (round-off of F̄ ~ 1e-11
  // of it).
  const double tolerance = 1e-10 * (sides_[0]->contact.normal_force + sides_[1]->contact.normal_force);
  constexpr int max_iterations = 60;
  for (int iteration = 0;; ++iteration) {
    Vector6d residual;
    Matrix6d jacobian = Matrix6d::Identity();
    for (int s = 0; s < 2; ++s) {
      Side& side = *sides_[s];
      side.relative_displacement = au.segment<3>(3 * s) + jd.middleRows<3>(3 * s) * f;
      side.relative_velocity = av.segment<3>(3 * s) + jv.middleRows<3>(3 * s) * f;
      const LawEvaluation law =
          side.evaluate(side.relative_displacement, side.relative_velocity, side.roughness_now);
      residual.segment<3>(3 * s) = f.segment<3>(3 * s) - law.rail_force;
      jacobian.middleRows<3>(3 * s) -= law.displacement_jacobian * jd.middleRows<3>(3 * s) +
                                       law.velocity_jacobian * jv.middleRows<3>(3 * s);
    }
    ++newton_iterations_;
    const Vector6d correction = jacobian.partialPivLu().solve(residual);
    f -= correction;
    if (correction.cwiseAbs().maxCoeff() <= tolerance) break;  // NaN continues and fails below
    if (iteration == max_iterations)
      throw NumericalError(log::cat("contact: Newton's method did not converge at t = ", t,
                                    " s (last change ", correction.cwiseAbs().maxCoeff(), " N)"));
  }
  for (int s = 0; s < 2; ++s) {
    const auto& rows = sides_[s]->rows;
    const Eigen::Vector3d deviation = f.segment<3>(3 * s) - mean.segment<3>(3 * s);
    forces.segment<3>(rows.rail_load) = deviation;
    forces.segment<3>(rows.wheel_load) = -deviation;
  }
}

void WheelRailContacts::accept(double t, const VectorXd& /*forces*/) {
  if (t == 0.0) return;  // the initial state: nothing has rolled
  for (auto& side : sides_) {
    if (!side->nonsteady) continue;
    side->nonsteady->advance(side->relative_displacement, side->relative_velocity, side->roughness_now,
                             speed_ * step_);
  }
}

Eigen::Vector3d contact_frame_forces(const contact::QuasiStaticContact& contact,
                                     const Eigen::Vector3d& rail_force) {
  return {-contact.frame.normal.dot(rail_force), -contact.frame.rolling.dot(rail_force),
          -contact.frame.lateral.dot(rail_force)};
}

}  // namespace railmodal::solver
