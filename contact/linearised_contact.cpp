#include "contact/linearised_contact.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace railmodal::contact {

namespace {

// Below it the steady creepage is round-off of a centred state, not a slip direction: ξ̄₁ of a centred
// free-rolling wheelset is ~1e-17, an attack angle of a microradian gives 1e-6.
constexpr double kNoSlip = 1e-12;
// The slip (6.141) is the first order of sin ψ and 1 − cos ψ; at 0.1 rad the neglected ψ²/2 is 5 % of ψ.
constexpr double kLargestAttackAngle = 0.1;

}  // namespace

LinearisedContact linearised_contact(const QuasiStaticContact& contact,
                                     const LinearisationSettings& settings) {
  const double mu = settings.friction_coefficient, psi = settings.attack_angle;
  if (!(mu >= 0.0) || !std::isfinite(mu))
    throw InputError("friction_coefficient: must be finite and >= 0, got " + std::to_string(mu));
  if (!(std::abs(psi) < kLargestAttackAngle))
    throw InputError(
        "attack_angle: must be finite and below 0.1 rad in magnitude (small-angle kinematics), got " +
        std::to_string(psi));
  const ContactFrame& frame = contact.frame;
  LinearisedContact law;
  law.normal = frame.normal;
  law.stiffness = 1.5 * contact.normal_force / contact.patch.approach;  // (6.140): dF₃/dδ at δ̄
  if (mu > 0.0) {
    const double xi1 = contact.creepage.longitudinal;
    const double xi2 = contact.creepage.lateral - psi * frame.lateral.y();  // (6.141)
    const double slip = std::hypot(xi1, xi2);
    if (!(slip > kNoSlip))
      throw InputError(
          "friction_coefficient: μ > 0 needs a steady slip to give the creep force its direction, "
          "and this contact has none (centred, attack_angle 0): give an attack_angle");
    law.slip_opposing = -(xi1 * frame.rolling + xi2 * frame.lateral) / slip;
  }
  law.force_direction = law.normal + mu * law.slip_opposing;  // (6.142)
  return law;
}

}  // namespace railmodal::contact
