// The --young ... --bed-damping options of the 1D beam tools (railmodal-assemble,
// railmodal-beam-analytic); their long names are the keys that
// modal::beam_properties_from_json reads back from an FE artifact's parameters.
#pragma once

#include <CLI/CLI.hpp>
#include <vector>

#include "common/option_checks.hpp"

#include "modal/beam_element.hpp"

namespace railmodal::modal {

// Defaults: UIC60 on the reference bed (BeamProperties). Returns the options
// (so that a tool can make them exclusive with another source).
inline std::vector<CLI::Option*> add_beam_property_options(CLI::App& app, BeamProperties& p) {
  return {
      app.add_option("-E,--young", p.young, "Young's modulus E (Pa)")->check(checks::positive()),
      app.add_option("-I,--second-moment", p.second_moment, "second moment of area I (m^4)")
          ->check(checks::positive()),
      app.add_option("--mass-per-length", p.mass_per_length, "mass per unit length rho A (kg/m)")
          ->check(checks::positive()),
      app.add_option("-k,--bed-stiffness", p.bed_stiffness, "bed stiffness per unit rail length k (N/m^2)")
          ->check(checks::non_negative()),
      app.add_option("-c,--bed-damping", p.bed_damping, "bed damping per unit rail length c (N s/m^2)")
          ->check(checks::non_negative())};
}

}  // namespace railmodal::modal
