// The wheel/rail contact linearised about the quasi-static state (docs/formulation.md §6.8, eqs.
// 6.140–6.144): the linearised model's coupling (the reference study's eqs. 37–42). The normal force is the
// Hertz law's tangent at δ̄; the tangential force is saturated, μ times the normal force, along the direction
// that opposes the steady slip (the angle of attack's lateral creepage and the quasi-static ones), so that
// its deviation is μ times the normal force's deviation along that direction.
#pragma once

#include <Eigen/Core>

#include "contact/wheel_rail_contact.hpp"

namespace railmodal::contact {

struct LinearisationSettings {
  double friction_coefficient = 0.0;  // μ ≥ 0 (DATA.md §1: 0.40); 0: normal coupling only
  double attack_angle = 0.0;  // ψ (rad): the wheelset's yaw against the track, anticlockwise seen from above
};

// One contact's linear law: with Δu = u_wheel − u_rail (model frame, deviations from the quasi-static
// state) and the roughness r under the contact (along n, positive raising the rail),
//
//     F₃ − N̄ = k (r − n·Δu),   k = (3/2) N̄/δ̄                                            (6.140)
//     F_rail − F̄_rail = −(F₃ − N̄) d,   d = n + μ e                                       (6.142)
struct LinearisedContact {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();        // n (model frame, from the rail into the wheel)
  Eigen::Vector3d slip_opposing = Eigen::Vector3d::Zero();  // e: unit, in the contact plane; 0 when μ = 0
  Eigen::Vector3d force_direction = Eigen::Vector3d::UnitZ();  // d = n + μ e
  double stiffness = 0.0;                                      // k (N/m)

  double normal_force_deviation(const Eigen::Vector3d& relative_displacement, double roughness) const {
    return stiffness * (roughness - normal.dot(relative_displacement));
  }
  Eigen::Vector3d rail_force_deviation(const Eigen::Vector3d& relative_displacement, double roughness) const {
    return -normal_force_deviation(relative_displacement, roughness) * force_direction;
  }
};

// The linear law of one quasi-static contact. The steady slip (6.141): ξ₁ = ξ̄₁, ξ₂ = ξ̄₂ − ψ t₂·e_y (the
// yawed wheel rolls along its heading, slipping by −Vψ e_y on the rail), e = −(ξ₁ t₁ + ξ₂ t₂)/|ξ|.
// InputError naming the field for μ < 0 or not finite, a non-finite ψ, |ψ| ≥ 0.1 rad (outside the small-angle
// kinematics), or μ > 0 with no steady slip to give e its direction (centred and ψ = 0).
LinearisedContact linearised_contact(const QuasiStaticContact& contact,
                                     const LinearisationSettings& settings);

}  // namespace railmodal::contact
