// The Timoshenko beam on a Winkler foundation (docs/formulation.md §2.15) against its limits: the
// Rayleigh (Euler–Bernoulli with rotary inertia) beam on the foundation when κGA → ∞, the bare
// Timoshenko beam's quartic when k_f = 0, the cut-offs at k = 0 and the two wave speeds as k → ∞.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "modal/timoshenko_foundation.hpp"

namespace rmod = railmodal::modal;

namespace {

// UIC60 on the reference bed, vertical (DATA.md §2; κ of the 5 mm section mesh).
rmod::TimoshenkoOnFoundation rail() {
  return {210e9, 0.3, 7850, 76.70e-4, 3038.3e-8, 0.393, 43.7e6};
}

}  // namespace

TEST(TimoshenkoOnFoundation, RigidInShearIsTheRayleighBeamOnTheFoundation) {
  // κ × 1e10: the shear compliance EI k²/κGA drops below 1e-9 of the bending one's; what is left is
  // ω² = (EI k⁴ + k_f) / (ρA + ρI k²), and for ρI k² ≪ ρA Euler–Bernoulli's (EI k⁴ + k_f) / ρA.
  rmod::TimoshenkoOnFoundation beam = rail();
  beam.shear_coefficient *= 1e10;
  const double EI = beam.young * beam.second_moment, rhoA = beam.density * beam.area,
               rhoI = beam.density * beam.second_moment;
  for (double k : {0.0, 0.15, 1.5, 15.0}) {
    const double rayleigh =
        std::sqrt((EI * std::pow(k, 4) + beam.foundation_stiffness) / (rhoA + rhoI * k * k));
    EXPECT_NEAR(rmod::timoshenko_branches(beam, k).bending / rayleigh, 1.0, 1e-9) << "k = " << k;
  }
  // k = 0.15 (n = 1 of L = 42 m): ρI k²/ρA = 9e-5, so Euler–Bernoulli is within 5e-5.
  const double k = 0.15,
               euler_bernoulli = std::sqrt((EI * std::pow(k, 4) + beam.foundation_stiffness) / rhoA);
  EXPECT_NEAR(rmod::timoshenko_branches(beam, k).bending / euler_bernoulli, 1.0, 5e-5);
}

TEST(TimoshenkoOnFoundation, WithoutFoundationIsTheBareTimoshenkoQuartic) {
  // k_f = 0: (ρ²I/κG) ω⁴ − (ρA + ρI k² + EIρ k²/κG) ω² + EI k⁴ = 0 (Timoshenko's frequency equation in
  // the textbook form), both roots.
  rmod::TimoshenkoOnFoundation beam = rail();
  beam.foundation_stiffness = 0.0;
  const double E = beam.young, G = E / (2 * (1 + beam.poisson)), rho = beam.density, A = beam.area,
               I = beam.second_moment, kappa = beam.shear_coefficient;
  for (double k : {0.15, 1.5, 15.0, 150.0}) {
    const double a = rho * rho * I / (kappa * G),
                 b = rho * A + rho * I * k * k + E * I * rho * k * k / (kappa * G),
                 c = E * I * std::pow(k, 4), root = std::sqrt(b * b - 4 * a * c);
    const rmod::TimoshenkoBranches w = rmod::timoshenko_branches(beam, k);
    // The lower root as 2c / (b + √(b² − 4ac)) (b − √(b² − 4ac) would cancel at small k); round-off.
    EXPECT_NEAR(w.bending / std::sqrt(2 * c / (b + root)), 1.0, 1e-12) << "k = " << k;
    EXPECT_NEAR(w.shear / std::sqrt((b + root) / (2 * a)), 1.0, 1e-12) << "k = " << k;
  }
}

TEST(TimoshenkoOnFoundation, CutOffsAndWaveSpeeds) {
  const rmod::TimoshenkoOnFoundation beam = rail();
  const double G = beam.young / (2 * (1 + beam.poisson)), kGA = beam.shear_coefficient * G * beam.area;
  // k = 0: K = diag(k_f, κGA), so the bed frequency √(k_f/ρA) and the shear cut-off √(κGA/ρI), exactly.
  const rmod::TimoshenkoBranches at_rest = rmod::timoshenko_branches(beam, 0.0);
  EXPECT_NEAR(at_rest.bending / std::sqrt(beam.foundation_stiffness / (beam.density * beam.area)), 1.0,
              1e-14);
  EXPECT_NEAR(at_rest.shear / std::sqrt(kGA / (beam.density * beam.second_moment)), 1.0, 1e-14);
  // k r ≫ 1 (r = √(I/A) = 63 mm, k = 1e4/m): the branches become the shear wave √(κG/ρ) k and the
  // bar wave √(E/ρ) k, with corrections O(1/(k r)²): 2e-7 (here κG < E).
  const double k = 1e4;
  const rmod::TimoshenkoBranches short_waves = rmod::timoshenko_branches(beam, k);
  EXPECT_NEAR(short_waves.bending / (k * std::sqrt(beam.shear_coefficient * G / beam.density)), 1.0, 1e-6);
  EXPECT_NEAR(short_waves.shear / (k * std::sqrt(beam.young / beam.density)), 1.0, 1e-6);
}

TEST(TimoshenkoOnFoundation, BadInputIsAnInputErrorNamingTheField) {
  rmod::TimoshenkoOnFoundation beam = rail();
  beam.shear_coefficient = 0.0;
  try {
    rmod::timoshenko_branches(beam, 1.0);
    FAIL() << "no error";
  } catch (const railmodal::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shear_coefficient"), std::string::npos) << e.what();
  }
  beam = rail();
  beam.foundation_stiffness = -1.0;
  EXPECT_THROW(rmod::timoshenko_branches(beam, 1.0), railmodal::InputError);
}
