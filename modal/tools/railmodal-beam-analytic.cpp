//          railmodal-beam-analytic: closed-form moving-load steady state
//
// Sample runs:
//   railmodal-beam-analytic --fe beam.fe.h5 --speed 83.333 --load -56.1e3 -o beam.analytic.h5
//   railmodal-beam-analytic -E 210e9 -I 3038.3e-8 --mass-per-length 60.21 -k 43.7e6 -c 12.6e3 --speed 83.333
//
// Description: the steady state of an infinite Euler–Bernoulli beam on a
// viscoelastic Winkler bed under a constant vertical force F moving at speed V
// (Frýba; docs/formulation.md eqs. 2.9–2.13), in the moving coordinate ξ
// (ξ > 0 ahead of the load): EI w'''' + ρA V² w'' − c V w' + k w = F δ(ξ),
// evaluated by residues. The reference for the 1D moving-element rail. EI,
// ρA, k, c come from an FE artifact's parameters or from the options. Writes
// railmodal.analytic (docs/artifacts.md).
#include <string>
#include <vector>

#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "modal/fe_model.hpp"
#include "modal/moving_load_closed_form.hpp"
#include "modal/tools/beam_property_options.hpp"

int main(int argc, char** argv) {
  railmodal::StageTool tool("beam-analytic",
                            "Closed-form steady state of a beam on a Winkler bed under a moving load.");

  // 1. Options: the beam (an FE artifact or explicit values), the load, the profile grid, the output file.
  std::string fe_path, out_path = "beam.analytic.h5";
  railmodal::modal::BeamProperties properties;
  double speed = 0.0, force = -56.1e3, half_width = 10.0;
  Eigen::Index points = 401;
  auto* fe_option =
      tool.app().add_option("--fe", fe_path, "take EI, rho A, k, c from this FE artifact (railmodal.fe)");
  for (CLI::Option* option : railmodal::modal::add_beam_property_options(tool.app(), properties)) {
    option->excludes(fe_option);
  }
  namespace checks = railmodal::checks;
  tool.app().add_option("-V,--speed", speed, "load speed V (m/s)")->required()->check(checks::non_negative());
  tool.app()
      .add_option("-F,--load", force, "vertical force F (N, z up: negative pushes down)")
      ->check(checks::finite());
  tool.app()
      .add_option("--half-width", half_width, "profile over xi in [-half-width, half-width] (m)")
      ->check(checks::positive());
  tool.app()
      .add_option("--points", points, "profile points (odd, so xi = 0 is one)")
      ->check(checks::positive_integer());
  tool.app().add_option("-o,--out", out_path, "analytic artifact to write (railmodal.analytic)");

  return tool.run(argc, argv, [&] {
    railmodal::io::check_destination(out_path, tool.overwrite());

    // 2. The beam's properties.
    if (fe_option->count()) {
      railmodal::io::require_schema(fe_path, railmodal::modal::kFeSchema, "--fe");
      properties = railmodal::modal::read_beam_properties(fe_path);
    }
    railmodal::modal::validate(properties, fe_option->count() ? fe_path : std::string("options"));

    // 3. Roots of D(κ) and the residue sums (eqs. 2.10, 2.11).
    const railmodal::modal::MovingLoadSteadyState steady_state(properties, speed);
    const railmodal::modal::MovingLoadProfile profile =
        railmodal::modal::moving_load_profile(steady_state, force, half_width, points);

    // 4. Write the artifact.
    const std::vector<std::filesystem::path> inputs = fe_option->count()
                                                          ? std::vector<std::filesystem::path>{fe_path}
                                                          : std::vector<std::filesystem::path>{};
    auto out = tool.create_artifact(out_path, railmodal::modal::kAnalyticSchema,
                                    railmodal::modal::kAnalyticSchemaVersion, inputs);
    railmodal::modal::write_moving_load_profile(profile, properties, speed, force, out);
    out.commit();
    railmodal::log::info("wrote ", out_path, ": w(0) = ", profile.contact_displacement, " m at ", speed,
                         " m/s (critical speed ", railmodal::modal::critical_speed(properties), " m/s)");
  });
}
