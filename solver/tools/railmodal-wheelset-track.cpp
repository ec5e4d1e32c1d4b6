// railmodal-wheelset-track: the coupled flexible wheelset on two flexible rails (docs/formulation.md §6.7).
//
// Sample runs:
//   railmodal-wheelset-track --scenario wheelset-track.toml -o run.coupled.h5
//   railmodal-wheelset-track --scenario wheelset-track.toml --scheme newmark -o newmark.coupled.h5
//   railmodal-wheelset-track --scenario wheelset-track.toml --scheme dormand-prince --rel-tol 1e-8 -o ref.h5
//
// Description:
//   Reads the wheelset's and the rail's modes (and static corrections) named by the scenario, places the
//   wheelset on its rails (the rigid contact geometry of the two profiles, the quasi-static state of the
//   axle load: contact points, frames, mean normal forces, Hertz patches, steady creepages), and integrates
//   the three modal bodies coupled by the two contacts over the rails' roughness (incremental Hertz normal
//   force, FASTSIM, the linear theory or the exact non-steady theory for the creep forces; or the contact
//   law linearised about the quasi-static state, with an attack angle for its creep force) with the
//   decoupled exponential scheme (FOH or ZOH), Newmark or Dormand-Prince. Writes per side the contact forces
//   (normal, longitudinal, lateral), the wheel's and the rail's contact-point displacements and the run's
//   statistics (railmodal.coupled_result, docs/artifacts.md).

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/run_size.hpp"
#include "solver/tools/scheme_options.hpp"
#include "solver/wheelset_track.hpp"
#include "solver/wheelset_track_scenario.hpp"

using namespace railmodal;

namespace {

inline constexpr const char* kCoupledResultSchema = "railmodal.coupled_result";
inline constexpr int kCoupledResultVersion = 1;

}  // namespace

int main(int argc, char** argv) {
  StageTool tool("wheelset-track", "The coupled flexible wheelset on two flexible rails over roughness.");
  std::string scenario_file, output_file, scheme = "decoupled", hold = "foh";
  solver::DormandPrinceOptions dormand_prince;
  auto& app = tool.app();
  app.add_option("-s,--scenario", scenario_file, "scenario (TOML): artifacts, contact, time grid")
      ->required();
  solver::add_scheme_options(app, scheme, hold, dormand_prince);
  app.add_option("-o,--out", output_file, "result artifact to write (railmodal.coupled_result)")->required();

  return tool.run(argc, argv, [&] {
    // 1. The scenario; the run's size before anything is built.
    io::check_destination(output_file, tool.overwrite());
    const solver::WheelsetTrackScenario scenario = solver::read_wheelset_track_scenario(scenario_file);
    const solver::TimeGrid& grid = scenario.grid;
    const bool adaptive = scheme == "dormand-prince";
    // displacements and velocities (and the convective derivatives' pairs, eq. 6.160), forces
    const double outputs_per_sample =
        (scenario.convective_velocity != solver::ConvectiveVelocity::none ? 48 : 24) + 12;
    solver::require_feasible(solver::run_size(grid.t_end, adaptive ? grid.output_interval : grid.step,
                                              grid.output_interval, 8.0 * (1.0 + 3.0 * outputs_per_sample)),
                             scenario_file + ": time.end / time.step", "raise time.step or shorten time.end");

    // 2. The bodies at speed V and the quasi-static state of the wheelset on its rails.
    tool.step("reading the modes");
    std::vector<std::filesystem::path> inputs{scenario_file};
    const solver::ModalBodyData wheelset =
        solver::read_modal_body(scenario.wheelset, scenario.speed, "wheelset", inputs);
    const solver::ModalBodyData rail = solver::read_modal_body(scenario.rail, scenario.speed, "rail", inputs);
    tool.step("placing the wheelset on its rails");
    const contact::WheelsetQuasiStaticState state = solver::scenario_quasi_static_state(scenario);
    inputs.insert(inputs.end(), {scenario.wheel_profile, scenario.rail_profile, scenario.left_roughness,
                                 scenario.right_roughness});
    if (scenario.convective_velocity != solver::ConvectiveVelocity::none) {
      solver::require_convective_rows(scenario.wheelset, wheelset, scenario.convective_velocity, "wheelset");
      solver::require_convective_rows(scenario.rail, rail, scenario.convective_velocity, "rail");
    }
    const solver::WheelsetTrackModel model(wheelset, rail, state, scenario.speed,
                                           scenario.convective_velocity);
    solver::WheelRailContacts contacts(model, state,
                                       {.speed = scenario.speed,
                                        .friction_coefficient = scenario.friction_coefficient,
                                        .creep = scenario.creep,
                                        .law = scenario.law,
                                        .attack_angle = scenario.attack_angle},
                                       solver::read_rail_roughness(scenario.left_roughness),
                                       solver::read_rail_roughness(scenario.right_roughness),
                                       adaptive ? 0.0 : grid.step);

    // 3. Integrate from the quasi-static state.
    tool.step("integrating with the " + scheme + " scheme");
    solver::CoupledResult result;
    std::string scheme_name = scheme;
    if (scheme == "decoupled") {
      solver::DecoupledOptions options;
      options.hold = hold == "zoh" ? solver::LoadHold::zero_order : solver::LoadHold::first_order;
      result = solver::integrate_coupled_decoupled(model.bodies(), contacts, grid, options);
      scheme_name += "-" + hold;
    } else if (scheme == "newmark") {
      result = solver::integrate_coupled_newmark(model.bodies(), contacts, grid);
    } else {
      result = solver::integrate_coupled_dormand_prince(model.bodies(), contacts, grid, dormand_prince);
    }

    // 4. Per side: forces in the contact frame, the contact points' displacements; the statistics.
    tool.step("writing " + output_file);
    nlohmann::json parameters = tool.parameters();
    parameters["scenario_content"] = solver::to_json(scenario);
    io::ArtifactWriter writer(output_file, kCoupledResultSchema, kCoupledResultVersion, tool.name(),
                              parameters, inputs, tool.overwrite());
    writer.write("time", result.time, "s");
    const Eigen::Index samples = result.time.size();
    for (const contact::Side side : {contact::Side::left, contact::Side::right}) {
      const std::string name = side == contact::Side::left ? "left" : "right";
      const contact::QuasiStaticContact& q = side == contact::Side::left ? state.left : state.right;
      const auto rows = model.rows(side);
      Eigen::MatrixXd forces(samples, 3);
      long lost = 0;
      for (Eigen::Index i = 0; i < samples; ++i) {
        const Eigen::Vector3d rail_force =
            contacts.quasi_static_force(side) + result.forces.col(i).segment<3>(rows.rail_load);
        forces.row(i) = solver::contact_frame_forces(q, rail_force).transpose();
        if (!(forces(i, 0) > 0.0)) ++lost;
      }
      writer.write(name + "/contact_forces", forces, "N");
      writer.write(name + "/wheel_displacement",
                   Eigen::MatrixXd(result.outputs.middleRows(rows.wheel_displacement, 3).transpose()), "m");
      writer.write(name + "/rail_displacement",
                   Eigen::MatrixXd(result.outputs.middleRows(rows.rail_displacement, 3).transpose()), "m");
      writer.set_attribute(name, "mean_normal_force", q.normal_force);
      writer.set_attribute(name, "static_approach", q.patch.approach);
      writer.set_attribute(name, "hertz_constant", q.hertz_constant);
      writer.set_attribute(name, "contact_angle", q.contact_angle);
      writer.set_attribute(name, "spin_creepage", q.creepage.spin);
      writer.set_attribute(name, "lost_contact_samples", static_cast<long long>(lost));
    }
    writer.set_attribute("", "scheme", scheme_name);
    writer.set_attribute("", "wheelset_modes", static_cast<long long>(wheelset.model.mode_count()));
    writer.set_attribute("", "rail_modes", static_cast<long long>(rail.model.mode_count()));
    writer.set_attribute("", "steps", static_cast<long long>(result.steps));
    writer.set_attribute("", "setup_seconds", result.setup_seconds);
    writer.set_attribute("", "stepping_seconds", result.stepping_seconds);
    writer.set_attribute("", "contact_newton_iterations",
                         static_cast<long long>(contacts.newton_iterations()));
    writer.set_attribute("", "diagnostics", result.diagnostics.dump());
    writer.commit();
    log::info("wrote ", output_file, ": ", wheelset.model.mode_count(), " wheelset + 2 x ",
              rail.model.mode_count(), " rail modes, ", scheme_name, ", ", result.steps, " steps, set-up ",
              result.setup_seconds, " s, stepping ", result.stepping_seconds, " s, ",
              contacts.newton_iterations(), " contact iterations");
  });
}
