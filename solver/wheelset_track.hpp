// The coupled wheelset/two-rail model (docs/formulation.md §6.7, eqs. 6.130–6.137): the flexible rotating
// wheelset and the two moving-element rails (one rail mode base used twice, the right rail its mirror image),
// each a modal body of its own, coupled only through the two wheel/rail contact forces of the contact
// library (contact/wheel_rail_contact.hpp: incremental Hertz normal force, creep forces on the current
// Hertz ellipse), or through the contact law linearised about the quasi-static state (contact/
// linearised_contact.hpp, eq. 6.138), which makes the whole model linear. Every body moves about the
// quasi-static state (the constant loads — axle load, the suspension's seat load, gravity, the centrifugal
// load V² f_c — are balanced there, and the bodies are linear), so each starts from rest and is loaded by the
// contact forces' deviation F − F̄.
//
// Frames: the model frame of the contact library (x along the track, y to the left, z up). The wheelset's
// FE frame is it (contact DOFs: x, y, z of the node at y < 0, the right wheel, then of the node at y > 0);
// each rail's profile frame (x, y_r, z_r) turns into it by the rail's axes of the quasi-static state (the
// 1:40 cant; the right rail's axes a reflection, so the same modes are the mirrored rail).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "contact/wheel_rail_contact.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"
#include "solver/coupled_bodies.hpp"

namespace railmodal::solver {

// The tangential model of the contact law (docs/formulation.md §6.4–§6.5).
enum class CreepModel {
  fastsim,          // FASTSIM on the Hertz ellipse (steady, the default)
  linear,           // Kalker's linear theory (steady, unbounded: for checks)
  exact_nonsteady,  // Kalker's exact non-steady theory on a 20 × 20 grid, its state advanced once per step
};

// The contact law (docs/formulation.md §6.7).
enum class ContactLaw {
  hertz,  // incremental Hertz normal force and the creep model's forces (eqs. 6.111–6.121, the default)
  linearised,  // the law linearised about the quasi-static state (6.138): F = F̄ + k (n·Δu − r) d
};

struct WheelsetTrackSettings {
  double speed = 0.0;                 // V (m/s), > 0
  double friction_coefficient = 0.0;  // μ (DATA.md §1: 0.40)
  // Under the linearised law the creep model only gives the quasi-static force F̄ (6.132), a constant no body
  // sees; the exact non-steady theory is refused with it.
  CreepModel creep = CreepModel::fastsim;
  ContactLaw law = ContactLaw::hertz;
  // ψ (rad): the wheelset's yaw against the track (anticlockwise seen from above), the linearised law's
  // direction of the saturated creep force (6.141); the Hertz law's quasi-static state has no yaw.
  double attack_angle = 0.0;
};

// One modal body as the modal stage stores it: the first m modes and, optionally, their static correction
// at the run's speed (formulation §5).
struct ModalBodyData {
  modal::ReducedModel model;
  std::optional<modal::StaticCorrection> correction;
};

// A rail's 3 × 3 flexibility at its contact node (profile frame) in the model frame: T F Tᵀ, T the rail's
// axes (eq. 6.131).
MatrixXd in_rail_frame(const MatrixXd& flexibility, const Eigen::Matrix3d& axes);

// Which convective part of the material velocities at the contacts enters the creepages (eqs. 6.160–6.162):
// none (the contact nodes' relative velocity alone); the modes' (d·∇)Φ η, the smooth vibration fields (the
// default of a scenario); or the modes' and the static correction's D_c X̂ f as well. The latter is the
// strain of a point load at the loaded node: it depends on the mesh there (it grows as the mesh is refined
// around the node: a point load's strain field is singular) and is the local deformation that Kalker's
// theory already holds, so it is offered for comparison only (quick case: it doubles the rms of F₁,
// docs/validation.md).
enum class ConvectiveVelocity { none, modal, modal_and_residual };

// The three bodies: wheelset (index 0), left rail (1, y > 0), right rail (2), the rails sharing one linear
// part. Loads, in the model frame: the wheelset's six contact forces (right wheel x, y, z, then the left's),
// each rail's three; outputs: the same points' displacements (static correction included) and velocities.
class WheelsetTrackModel {
 public:
  static constexpr Index wheelset = 0, left_rail = 1, right_rail = 2;

  // InputError when the wheelset does not have the six contact DOFs, the rail not three, or a correction
  // is for another mode count or speed. With `convective_velocity` each body also outputs the convective
  // derivative (d·∇)w of its contact points (D_c Φ η + D_c X̂ f, model frame, eqs. 6.160–6.161), for the
  // material velocities of the contact solve (6.162); InputError if a body's modes or correction lack their
  // convective rows (modal::ReducedModel::contact_convection, modal::StaticCorrection::contact_convection).
  WheelsetTrackModel(const ModalBodyData& wheelset, const ModalBodyData& rail,
                     const contact::WheelsetQuasiStaticState& state, double speed,
                     ConvectiveVelocity convective_velocity = ConvectiveVelocity::none);

  const CoupledBodies& bodies() const { return *bodies_; }
  bool convective_velocity() const { return convective_ != ConvectiveVelocity::none; }
  // The rows of body b's outputs (in the stacked layout of CoupledBodies) and loads for a side: the
  // contact point's displacement, velocity and force components x, y, z.
  struct SideRows {
    Index wheel_displacement, wheel_velocity, rail_displacement, rail_velocity;  // first of 3 outputs
    Index wheel_load, rail_load;                                                 // first of 3 loads
    // (d·∇)w of the wheel's and the rail's contact point (first of 3 outputs); −1 without the convective
    // velocity.
    Index wheel_convection = -1, rail_convection = -1;
  };
  SideRows rows(contact::Side side) const;

 private:
  ConvectiveVelocity convective_;
  std::unique_ptr<DenseSecondOrderSystem> wheelset_, left_rail_;
  std::unique_ptr<BodySystem> right_rail_;
  std::unique_ptr<CoupledBodies> bodies_;
};

// The roughness under one rail's contact against the rolled distance x = V t (m, positive raising the rail
// surface), measured from its value at x = 0 (a constant level is no excitation).
using RailRoughness = std::function<double(double rolled_distance)>;

// The two contacts as the coupled integrators' load (eq. 6.134): at each time, the forces F_left, F_right
// on the rails that satisfy the contact law with the outputs y = y_free + D f the scheme gives (the relative
// velocity that of the material, Δv = z_w − z_r − V (c_w − c_r), when the model outputs the convective
// derivatives c, eq. 6.162; that of the contact nodes otherwise), solved by
// Newton's method on the six force components (the normal part's Jacobian exact, the creep part's the
// linear theory's bound, eq. 6.135; under the linearised law the Jacobian is exact, so one Newton step
// solves it and a second evaluation confirms it). The loads the bodies see are the deviations from F̄
// (eq. 6.133).
class WheelRailContacts final : public StepLoad {
 public:
  // `step`: the fixed step of the run (the non-steady theory rolls V h per step); 0 for an adaptive scheme
  // (InputError with the exact non-steady theory, whose state cannot follow rejected steps). InputError
  // naming the field for the exact non-steady theory or an attack angle under a law that has no use for it
  // (the non-steady theory under the linearised law, ψ ≠ 0 under the Hertz law), and for the linearised
  // law's own bad settings (contact/linearised_contact.hpp).
  WheelRailContacts(const WheelsetTrackModel& model, const contact::WheelsetQuasiStaticState& state,
                    const WheelsetTrackSettings& settings, RailRoughness left, RailRoughness right,
                    double step);
  ~WheelRailContacts() override;

  void solve(double t, const VectorXd& free_outputs, const MatrixXd& feedthrough, VectorXd& forces) override;
  void accept(double t, const VectorXd& forces) override;

  // F̄ (the quasi-static force on the rail, model frame, eq. 6.132) of a side.
  const Eigen::Vector3d& quasi_static_force(contact::Side side) const;
  long newton_iterations() const { return newton_iterations_; }

 private:
  struct Side;
  std::array<std::unique_ptr<Side>, 2> sides_;  // left, right
  double speed_, step_;
  long newton_iterations_ = 0;
};

// F₃, F₁, F₂ (on the wheel, contact frame: normal, rolling, lateral) of a side from the rail's force F in
// the model frame (eq. 6.136): F = −(F₃ n + F₁ t₁ + F₂ t₂).
Eigen::Vector3d contact_frame_forces(const contact::QuasiStaticContact& contact,
                                     const Eigen::Vector3d& rail_force);

}  // namespace railmodal::solver
