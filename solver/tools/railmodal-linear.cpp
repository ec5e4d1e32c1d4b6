// railmodal-linear: the linearised wheelset/track model (docs/formulation.md §6.8).
//
// Sample runs:
//   railmodal-linear receptance -s wheelset-track.toml -o receptance.csv
//   railmodal-linear stability -s wheelset-track.toml --attack-angle 0.005 --speeds 20,40,60,83.3 -o
//   modes.csv railmodal-linear response -s wheelset-track.toml -o linear.linear_response.h5 railmodal-linear
//   receptance -s wheelset-track.toml --without-modal-damping --stiffness-damping 1e-6
//                    --frequency-step 10 -o check.csv                                          (one line)
//
// Description:
//   Reads the scenario of railmodal-wheelset-track (the wheelset's and the rail's modes and static
//   corrections, the profiles, the axle load, μ), places the wheelset on its rails (the quasi-static state),
//   linearises the two contacts there (the Hertz law's tangent k = 3/2 N̄/δ̄; the creep force saturated,
//   μ times the normal force's deviation, opposing the steady slip that the angle of attack gives) and
//   couples the three modal bodies through them. `receptance`: the point and cross receptances at the
//   contact nodes of the wheelset alone, of the track alone and of the coupled system, by the low-rank
//   formula (CSV), with the static corrections' series R + s R₁ + s² R₂ by default (eq. 5.7; the roots,
//   the response and the --check-frequencies comparison keep R alone, as the time-domain model). `stability`:
//   every coupled eigenvalue up to a frequency, with its growth rate and the bodies' energy shares, at one
//   speed or a sweep (CSV). `response`: the analytic response of the contact forces to the rails' roughness
//   (railmodal.linear_response, docs/artifacts.md).

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "modal/reduced_model.hpp"
#include "solver/linearised_wheelset_track.hpp"
#include "solver/mode_shape_placement.hpp"
#include "solver/run_size.hpp"
#include "solver/wheelset_track.hpp"
#include "solver/wheelset_track_scenario.hpp"

using namespace railmodal;
using solver::Complex;

namespace {

inline constexpr const char* kLinearResponseSchema = "railmodal.linear_response";
inline constexpr int kLinearResponseVersion = 1;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Options {
  std::string scenario_file, output_file, contacts = "both";
  std::string residual = "second-order";  // receptance: the static corrections' series (eq. 5.7) or R alone
  double attack_angle = 0.0;
  double friction = -1.0;  // μ; < 0: the scenario's
  // receptance
  double receptance_max = 3000.0, frequency_step = 1.0, stiffness_damping = 0.0;
  std::vector<double>
      check_frequencies;  // the low-rank formula against a direct solve of the assembled system
  bool without_modal_damping = false;
  // stability
  double band_max = 5000.0;
  double rigid_wheel_mass = 0.0;  // > 0: the P2 check, a rigid wheel on the left rail instead of the wheelset
  // mode-shape
  double near_frequency = 2100.0, least_wheelset_share = 0.0;
  std::string wheelset_mesh, rail_mesh;
  std::vector<double> speeds;
};

// The scenario's bodies at speed V: modal damping dropped or a stiffness-proportional damping β K̃(V) added
// on request (both project exactly from the FE model: the receptance check's damping, eq. 6.159).
struct Bodies {
  solver::ModalBodyData wheelset, rail;
};
Bodies bodies_at(const solver::WheelsetTrackScenario& scenario, double speed, const Options& o,
                 std::vector<std::filesystem::path>& inputs) {
  Bodies b{solver::read_modal_body(scenario.wheelset, scenario.speed, "wheelset", inputs),
           solver::read_modal_body(scenario.rail, scenario.speed, "rail", inputs)};
  for (solver::ModalBodyData* body : {&b.wheelset, &b.rail}) {
    modal::ReducedModel& m = body->model;
    if (o.without_modal_damping) m.zeta.setZero();
    if (o.stiffness_damping > 0.0) {
      m.Cw += o.stiffness_damping * modal::modal_stiffness(m, speed);
      // The discarded modes share it: the residual's series follows (eq. 5.9).
      if (body->correction && body->correction->has_series())
        body->correction = modal::with_stiffness_damping(*body->correction, o.stiffness_damping);
    }
    // A sweep speed other than the corrections' own: the residual flexibility of the scenario's speed is used
    // (the truncated modes' static flexibility, hardly speed-dependent far below the critical speed).
    if (body->correction && speed != scenario.speed) body->correction->speed = speed;
  }
  return b;
}

std::vector<contact::Side> chosen_sides(const std::string& contacts) {
  if (contacts == "both") return {contact::Side::left, contact::Side::right};
  return {contact::Side::left};
}

// One linearised model at a speed, with what it is built from.
struct Linearised {
  Bodies bodies;
  std::unique_ptr<solver::WheelsetTrackModel> track;
  std::unique_ptr<solver::LinearisedModel> model;
};
Linearised linearise(const solver::WheelsetTrackScenario& scenario,
                     const contact::WheelsetQuasiStaticState& state, double speed, const Options& o,
                     std::vector<std::filesystem::path>& inputs) {
  Linearised l{bodies_at(scenario, speed, o, inputs), nullptr, nullptr};
  l.track = std::make_unique<solver::WheelsetTrackModel>(l.bodies.wheelset, l.bodies.rail, state, speed);
  l.model = std::make_unique<solver::LinearisedModel>(
      l.track->bodies(),
      solver::wheelset_track_contacts(
          *l.track, state, {o.friction >= 0.0 ? o.friction : scenario.friction_coefficient, o.attack_angle},
          chosen_sides(o.contacts)));
  return l;
}

// The receptance columns of the CSV (docs/usage.md): name, load row, output row (stacked, model frame).
struct Column {
  std::string name;
  Eigen::Index load, output;
  bool coupled;
};
std::vector<Column> receptance_columns(const solver::LinearisedModel& m,
                                       const solver::WheelsetTrackModel& t) {
  using solver::WheelsetTrackModel;
  const auto& b = t.bodies();
  const auto left = t.rows(contact::Side::left), right = t.rows(contact::Side::right);
  // Stacked displacement rows/loads of the linearised model (no velocity rows).
  const auto wheel_out = [&](const WheelsetTrackModel::SideRows& r) {
    return m.output_offset(WheelsetTrackModel::wheelset) + r.wheel_displacement -
           b.output_offset(WheelsetTrackModel::wheelset);
  };
  const auto wheel_in = [&](const WheelsetTrackModel::SideRows& r) {
    return m.load_offset(WheelsetTrackModel::wheelset) + r.wheel_load -
           b.load_offset(WheelsetTrackModel::wheelset);
  };
  const Eigen::Index rail_out = m.output_offset(WheelsetTrackModel::left_rail),
                     rail_in = m.load_offset(WheelsetTrackModel::left_rail);
  constexpr Eigen::Index y = 1, z = 2;
  std::vector<Column> c;
  for (const bool coupled : {false, true}) {
    const std::string wheel = coupled ? "coupled.wheel." : "wheelset.",
                      rail = coupled ? "coupled.rail." : "track.";
    c.push_back({wheel + "left.zz", wheel_in(left) + z, wheel_out(left) + z, coupled});
    c.push_back({wheel + "left.yy", wheel_in(left) + y, wheel_out(left) + y, coupled});
    c.push_back({wheel + "left.yz", wheel_in(left) + z, wheel_out(left) + y, coupled});
    c.push_back({wheel + "left_right.zz", wheel_in(left) + z, wheel_out(right) + z, coupled});
    c.push_back({rail + "left.zz", rail_in + z, rail_out + z, coupled});
    c.push_back({rail + "left.yy", rail_in + y, rail_out + y, coupled});
    c.push_back({rail + "left.yz", rail_in + z, rail_out + y, coupled});
  }
  return c;
}

// (6.147) against a direct dense solve of the assembled system (6.144) at each check frequency: the largest
// entry's difference over the largest entry, logged. Both with R alone (the assembled system's feedthrough).
void check_against_assembled(const solver::LinearisedModel& model, const std::vector<double>& frequencies) {
  if (frequencies.empty()) return;
  log::Stopwatch clock;
  const solver::AssembledLinearSystem a = model.assembled();
  for (const double f : frequencies) {
    const Complex s(0.0, kTwoPi * f);
    const Eigen::MatrixXcd direct = a.receptance(s);
    const double difference =
        (model.coupled_receptance(s) - direct).cwiseAbs().maxCoeff() / direct.cwiseAbs().maxCoeff();
    log::info("check at ", f, " Hz: the low-rank formula (6.147) against a direct solve of the assembled ",
              a.mass.rows(), "-coordinate system: ", difference, " of the largest entry");
  }
  log::info("checks: ", clock.lap(), " s");
}

void run_receptance(StageTool& tool, const Options& o) {
  // 1. The scenario and the linearised model at its speed.
  io::check_destination(o.output_file, tool.overwrite());
  const auto scenario = solver::read_wheelset_track_scenario(o.scenario_file);
  std::vector<std::filesystem::path> inputs{o.scenario_file};
  const auto state = solver::scenario_quasi_static_state(scenario);
  const Linearised l = linearise(scenario, state, scenario.speed, o, inputs);
  const std::vector<Column> columns = receptance_columns(*l.model, *l.track);
  const std::vector<solver::ResidualSeries> series =
      o.residual == "second-order"
          ? solver::wheelset_track_residual_series(l.bodies.wheelset, l.bodies.rail, state)
          : std::vector<solver::ResidualSeries>();

  // 2. The receptances on the grid, from the bodies' pole expansions and the low-rank formula (6.145–6.147).
  const long count = std::lround(o.receptance_max / o.frequency_step);
  Eigen::MatrixXcd values(count, columns.size());
  log::Stopwatch clock;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < count; ++i) {
    const Complex s(0.0, kTwoPi * o.frequency_step * static_cast<double>(i + 1));
    const Eigen::MatrixXcd uncoupled =
        series.empty() ? l.model->uncoupled_receptance(s) : l.model->uncoupled_receptance(s, series);
    const Eigen::MatrixXcd coupled = l.model->coupled_receptance(uncoupled);
    for (size_t c = 0; c < columns.size(); ++c)
      values(i, static_cast<Eigen::Index>(c)) =
          (columns[c].coupled ? coupled : uncoupled)(columns[c].output, columns[c].load);
  }
  const double seconds = clock.lap();
  check_against_assembled(*l.model, o.check_frequencies);

  // 3. The CSV: frequency, then magnitude and phase of each.
  io::write_text_file(o.output_file, tool.overwrite(), [&](std::ostream& out) {
    out << "frequency_hz";
    for (const Column& c : columns) out << ',' << c.name << ".magnitude," << c.name << ".phase";
    out << '\n' << std::setprecision(10);
    for (long i = 0; i < count; ++i) {
      out << o.frequency_step * static_cast<double>(i + 1);
      for (Eigen::Index c = 0; c < values.cols(); ++c)
        out << ',' << std::abs(values(i, c)) << ',' << std::arg(values(i, c));
      out << '\n';
    }
  });
  log::info("wrote ", o.output_file, ": ", count, " frequencies to ", o.receptance_max, " Hz, ",
            l.bodies.wheelset.model.mode_count(), " wheelset + 2 x ", l.bodies.rail.model.mode_count(),
            " rail modes, residual flexibility ", o.residual, "; set-up ", l.model->setup_seconds(),
            " s, receptances ", seconds, " s");
}

// The P2 check (6.158a): a rigid wheel of mass M along the left contact's normal on the left rail through the
// Hertz spring; its lowest oscillating coupled eigenvalue against the root of the mass-on-rail equation.
void report_rigid_wheel(const solver::WheelsetTrackScenario& scenario,
                        const contact::WheelsetQuasiStaticState& state, const Options& o) {
  std::vector<std::filesystem::path> ignored;
  const Linearised l = linearise(scenario, state, scenario.speed, o, ignored);
  const contact::LinearisedContact& law = l.model->contacts()[0].law;
  const solver::DenseSecondOrderSystem wheel =
      solver::rigid_wheel_along_normal(o.rigid_wheel_mass, law.normal);
  const solver::CoupledBodies bodies({wheel, l.track->bodies().body(solver::WheelsetTrackModel::left_rail)});
  const solver::LinearisedModel model(bodies, {{0, 1, 0, 0, 0, 0, law}});
  const std::vector<solver::CoupledMode> modes = model.modes(model.eigenvalues(), o.band_max);
  const solver::CoupledMode* p2 = nullptr;  // the most wheel-like oscillating mode
  for (const solver::CoupledMode& m : modes)
    if (m.eigenvalue.imag() > 0.0 && (!p2 || m.energy_share(0) > p2->energy_share(0))) p2 = &m;
  if (!p2) throw NumericalError("P2 check: no oscillating coupled mode below --frequency-max");
  const Eigen::Vector3cd n = law.normal.cast<Complex>();
  const auto rail = [&](Complex s) { return Complex(n.transpose() * model.body_receptance(1, s) * n); };
  const Complex root = solver::mass_on_rail_root(o.rigid_wheel_mass, law.stiffness, rail, p2->eigenvalue);
  log::info("P2 check: a ", o.rigid_wheel_mass, " kg rigid wheel on the left rail (k = ", law.stiffness,
            " N/m): coupled eigenvalue ", p2->frequency_hz(), " Hz (damping ratio ",
            -p2->eigenvalue.real() / std::abs(p2->eigenvalue), ", wheel share ", p2->energy_share(0),
            "); mass on the spring on the rail's receptance ", root.imag() / kTwoPi, " Hz; |difference| ",
            std::abs(root - p2->eigenvalue) / std::abs(root),
            " relative; the mass on the Hertz spring alone ",
            std::sqrt(law.stiffness / o.rigid_wheel_mass) / kTwoPi, " Hz");
}

void run_stability(StageTool& tool, const Options& o) {
  // 1. The scenario; the speeds (its own by default).
  io::check_destination(o.output_file, tool.overwrite());
  const auto scenario = solver::read_wheelset_track_scenario(o.scenario_file);
  std::vector<double> speeds = o.speeds.empty() ? std::vector<double>{scenario.speed} : o.speeds;
  const auto state = solver::scenario_quasi_static_state(scenario);
  std::vector<std::filesystem::path> inputs{o.scenario_file};
  if (o.rigid_wheel_mass > 0.0) report_rigid_wheel(scenario, state, o);

  // 2. At each speed: the model, every coupled root (6.149–6.151), the modes in the band (6.154–6.155).
  std::ostringstream table;
  table << std::setprecision(12);
  long unstable_total = 0;
  for (const double speed : speeds) {
    if (speed != scenario.speed)
      log::info("speed ", speed, " m/s: the static corrections of ", scenario.speed, " m/s are used");
    log::Stopwatch clock;
    std::vector<std::filesystem::path> ignored;
    const Linearised l = linearise(scenario, state, speed, o, inputs.size() == 1 ? inputs : ignored);
    const solver::RationalRoots roots = l.model->eigenvalues();
    const double root_seconds = clock.lap();
    const std::vector<solver::CoupledMode> modes = l.model->modes(roots, o.band_max);
    long unstable = 0, own = 0;
    double growth = -INFINITY;
    for (const solver::CoupledMode& m : modes) {
      if (!m.energy_share.allFinite())
        throw NumericalError(
            log::cat("the coupled mode at ", m.frequency_hz(), " Hz has no finite eigenvector"));
      const double f = m.frequency_hz(), sigma = m.eigenvalue.real();
      const bool grows = sigma > 0.0;
      unstable += grows;
      own += grows && m.deflated;
      growth = std::max(growth, sigma);
      const double zeta = -sigma / std::abs(m.eigenvalue);
      table << speed << ',' << sigma << ',' << f << ',' << (std::isfinite(zeta) ? zeta : 0.0) << ','
            << m.energy_share(0) << ',' << m.energy_share(1) << ',' << m.energy_share(2) << ',' << grows
            << ',' << !m.deflated << '\n';
    }
    unstable_total += unstable;
    log::info("V = ", speed, " m/s: ", roots.roots.size(), " coupled eigenvalues (", roots.sweeps,
              " Aberth sweeps, set-up ", l.model->setup_seconds(), " s, roots ",
              root_seconds - l.model->setup_seconds(), " s, modes ", clock.lap(), " s), ", modes.size(),
              " up to ", o.band_max, " Hz, ", unstable, " with a positive real part (", own,
              " of them a body's own, which the contacts do not see; largest ", growth, " 1/s)");
  }
  io::write_text_file(o.output_file, tool.overwrite(), [&](std::ostream& out) {
    out << "speed_m_s,real_per_s,frequency_hz,damping_ratio,wheelset_share,left_rail_share,right_rail_share,"
           "unstable,coupled\n"
        << table.str();
  });
  log::info("wrote ", o.output_file, ": ", speeds.size(), " speeds, ", unstable_total,
            " unstable eigenvalues");
}

void run_response(StageTool& tool, const Options& o) {
  // 1. The scenario, its time grid and the roughness under each contact, r(V t) from its start.
  io::check_destination(o.output_file, tool.overwrite());
  const auto scenario = solver::read_wheelset_track_scenario(o.scenario_file);
  const solver::TimeGrid& grid = scenario.grid;
  solver::require_feasible(solver::run_size(grid.t_end, grid.step, grid.output_interval, 8.0 * 8.0),
                           o.scenario_file + ": time.end / time.step", "raise time.step or shorten time.end");
  std::vector<std::filesystem::path> inputs{o.scenario_file};
  const auto state = solver::scenario_quasi_static_state(scenario);
  const Linearised l = linearise(scenario, state, scenario.speed, o, inputs);
  inputs.insert(inputs.end(), {scenario.wheel_profile, scenario.rail_profile, scenario.left_roughness,
                               scenario.right_roughness});
  const solver::RailRoughness left = solver::read_rail_roughness(scenario.left_roughness),
                              right = solver::read_rail_roughness(scenario.right_roughness);
  const double speed = scenario.speed;
  const std::vector<contact::Side> sides = chosen_sides(o.contacts);
  const auto roughness = [&](double t, Eigen::VectorXd& r) {
    for (size_t c = 0; c < sides.size(); ++c)
      r(static_cast<Eigen::Index>(c)) = (sides[c] == contact::Side::left ? left : right)(speed * t);
  };

  // 2. The coupled roots and the analytic response (6.156–6.157).
  tool.step("finding the coupled eigenvalues");
  const solver::RationalRoots roots = l.model->eigenvalues();
  tool.step("stepping the analytic response");
  const solver::LinearResponse response = solver::analytic_response(*l.model, roots, roughness, grid);
  if (!response.normal_force.allFinite()) throw NumericalError("the analytic response is not finite");
  if (!(response.partial_fraction_error <= 1e-6))
    throw NumericalError(log::cat("the coupled roots' partial fractions miss F⁻¹ by ",
                                  response.partial_fraction_error,
                                  " (relative): a root is missing or multiple"));

  // 3. Per contact: the forces on the wheel in the contact frame, F_rail = −(N̄ + ΔF₃) d (6.142).
  tool.step("writing " + o.output_file);
  nlohmann::json parameters = tool.parameters();
  parameters["scenario_content"] = solver::to_json(scenario);
  io::ArtifactWriter writer(o.output_file, kLinearResponseSchema, kLinearResponseVersion, tool.name(),
                            parameters, inputs, tool.overwrite());
  writer.write("time", response.time, "s");
  for (size_t c = 0; c < sides.size(); ++c) {
    const std::string name = sides[c] == contact::Side::left ? "left" : "right";
    const contact::QuasiStaticContact& q = sides[c] == contact::Side::left ? state.left : state.right;
    const contact::LinearisedContact& law = l.model->contacts()[c].law;
    Eigen::MatrixXd forces(response.time.size(), 3);
    for (Eigen::Index i = 0; i < response.time.size(); ++i) {
      const double f3 = q.normal_force + response.normal_force(static_cast<Eigen::Index>(c), i);
      forces.row(i) = solver::contact_frame_forces(q, -f3 * law.force_direction).transpose();
    }
    writer.write(name + "/contact_forces", forces, "N");
    writer.write(name + "/approach_deviation",
                 Eigen::VectorXd(-response.approach.row(static_cast<Eigen::Index>(c)).transpose()), "m");
    writer.set_attribute(name, "mean_normal_force", q.normal_force);
    writer.set_attribute(name, "contact_stiffness", law.stiffness);
  }
  writer.set_attribute("", "scheme", std::string("linearised-analytic"));
  writer.set_attribute("", "wheelset_modes", static_cast<long long>(l.bodies.wheelset.model.mode_count()));
  writer.set_attribute("", "rail_modes", static_cast<long long>(l.bodies.rail.model.mode_count()));
  writer.set_attribute("", "setup_seconds", response.setup_seconds);
  writer.set_attribute("", "stepping_seconds", response.stepping_seconds);
  writer.set_attribute("", "partial_fraction_error", response.partial_fraction_error);
  writer.set_attribute(
      "", "diagnostics",
      nlohmann::json{{"model", l.model->diagnostics()}, {"roots", roots.diagnostics()}}.dump());
  writer.commit();
  log::info("wrote ", o.output_file, ": ", response.time.size(), " samples; set-up (bases and roots) ",
            response.setup_seconds, " s, stepping ", response.stepping_seconds,
            " s, partial fractions within ", response.partial_fraction_error);
}

// The mesh a modes artifact was computed on, by default beside it: x.modes.h5 -> x.mesh.h5.
std::filesystem::path mesh_of(const std::string& given, const std::filesystem::path& modes) {
  if (!given.empty()) return given;
  std::string name = modes.filename().string();
  const std::string suffix = ".modes.h5";
  if (name.size() > suffix.size() && name.ends_with(suffix))
    name.replace(name.size() - suffix.size(), suffix.size(), ".mesh.h5");
  return modes.parent_path() / name;
}

void run_mode_shape(StageTool& tool, const Options& o) {
  // 1. The scenario, the meshes (checked against the modes before any work), the model.
  io::check_destination(o.output_file, tool.overwrite());
  if (std::filesystem::path(o.output_file).extension() != ".vtu")
    throw InputError("--out: '" + o.output_file + "': the placed mode shapes are a ParaView .vtu file");
  const auto scenario = solver::read_wheelset_track_scenario(o.scenario_file);
  const solver::MeshedBody wheelset{mesh_of(o.wheelset_mesh, scenario.wheelset.modes),
                                    scenario.wheelset.modes},
      rail{mesh_of(o.rail_mesh, scenario.rail.modes), scenario.rail.modes};
  std::vector<std::filesystem::path> inputs{o.scenario_file};
  const auto state = solver::scenario_quasi_static_state(scenario);
  const Linearised l = linearise(scenario, state, scenario.speed, o, inputs);

  // 2. The coupled mode whose frequency is nearest the one asked for (6.154).
  tool.step("finding the coupled eigenvalues");
  const std::vector<solver::CoupledMode> modes =
      l.model->modes(l.model->eigenvalues(), 2.0 * o.near_frequency + 1.0);
  const solver::CoupledMode* chosen = nullptr;
  for (const solver::CoupledMode& m : modes)
    if (m.energy_share(0) >= o.least_wheelset_share &&
        (!chosen ||
         std::abs(m.frequency_hz() - o.near_frequency) < std::abs(chosen->frequency_hz() - o.near_frequency)))
      chosen = &m;
  if (!chosen)
    throw NumericalError(
        "mode-shape: no coupled mode below twice --near-frequency with the wheelset share asked");

  // 3. The bodies' fields Φ_b q_b placed in the track (one .vtu).
  tool.step("writing " + o.output_file);
  const std::string description =
      log::cat("coupled mode at ", chosen->frequency_hz(), " Hz, growth rate ", chosen->eigenvalue.real(),
               " 1/s; energy shares wheelset ", chosen->energy_share(0), ", left rail ",
               chosen->energy_share(1), ", right rail ", chosen->energy_share(2));
  modal::write_placed_mode_shapes(solver::placed_bodies(state, wheelset, rail, chosen->coordinates[0],
                                                        chosen->coordinates[1], chosen->coordinates[2]),
                                  chosen->eigenvalue, description, o.output_file);
  log::info("wrote ", o.output_file, ": ", description);
}

}  // namespace

int main(int argc, char** argv) {
  StageTool tool("linear", "The linearised wheelset/track model: receptances, stability, analytic response.");
  Options o;
  std::function<void(StageTool&, const Options&)> action;
  auto& app = tool.app();
  app.require_subcommand(1);

  // 1. The options every subcommand shares: the scenario, the contacts, the angle of attack, the output.
  const auto common = [&](CLI::App* sub) {
    sub->fallthrough();  // the tool's --overwrite, --quiet after the subcommand's name
    sub->add_option("-s,--scenario", o.scenario_file, "scenario (TOML) of railmodal-wheelset-track")
        ->required();
    sub->add_option("--contacts", o.contacts, "both (default) or left: a single wheel on one rail")
        ->check(CLI::IsMember({"both", "left"}));
    sub->add_option("--attack-angle", o.attack_angle, "angle of attack ψ (rad): the creep force's direction")
        ->check(checks::in_open_range(-0.1, 0.1));
    sub->add_option("--friction", o.friction, "μ of the linearised creep force (default: the scenario's)")
        ->check(checks::non_negative());
    sub->add_option("-o,--out", o.output_file, "file to write")->required();
  };
  const auto damping = [&](CLI::App* sub) {
    sub->add_flag("--without-modal-damping", o.without_modal_damping, "drop the modes' damping ratios ζ");
    sub->add_option("--stiffness-damping", o.stiffness_damping,
                    "β (s): add β K(V) to every body's damping (the FE check's damping)")
        ->check(checks::non_negative());
  };
  CLI::App* receptance =
      app.add_subcommand("receptance", "point and cross receptances at the contact nodes (CSV)");
  common(receptance);
  damping(receptance);
  receptance
      ->add_option(
          "--residual", o.residual,
          "second-order (default: R + s R1 + s^2 R2, the discarded modes' damping and inertia, eq. 5.7) "
          "or quasi-static (R alone, as the time-domain model)")
      ->check(CLI::IsMember({"second-order", "quasi-static"}));
  receptance->add_option("--frequency-max", o.receptance_max, "highest frequency (Hz)")
      ->check(checks::positive());
  receptance->add_option("--frequency-step", o.frequency_step, "frequency resolution (Hz)")
      ->check(checks::positive());
  receptance
      ->add_option("--check-frequencies", o.check_frequencies,
                   "frequencies (Hz) at which to check against a dense solve of the assembled system")
      ->delimiter(',')
      ->check(checks::positive());
  receptance->callback([&] { action = run_receptance; });
  CLI::App* stability =
      app.add_subcommand("stability", "coupled eigenvalues, growth rates, energy shares (CSV)");
  common(stability);
  damping(stability);
  stability->add_option("--frequency-max", o.band_max, "highest frequency listed (Hz)")
      ->check(checks::positive());
  stability->add_option("--speeds", o.speeds, "speeds (m/s) of a sweep; default the scenario's")
      ->delimiter(',')
      ->check(checks::positive());
  stability
      ->add_option("--rigid-wheel-mass", o.rigid_wheel_mass,
                   "M (kg): also the P2 check, a rigid wheel of mass M on the left rail")
      ->check(checks::positive());
  stability->callback([&] { action = run_stability; });
  CLI::App* response =
      app.add_subcommand("response", "analytic contact-force response to the roughness (HDF5)");
  common(response);
  response->callback([&] { action = run_response; });

  CLI::App* shape = app.add_subcommand(
      "mode-shape", "the coupled mode nearest a frequency, the bodies placed in the track (.vtu)");
  common(shape);
  shape->add_option("--near-frequency", o.near_frequency, "frequency (Hz) the mode is nearest to")
      ->check(checks::positive());
  shape
      ->add_option("--least-wheelset-share", o.least_wheelset_share,
                   "only modes with at least this share of their energy in the wheelset (0..1)")
      ->check(checks::in_range(0.0, 1.0));
  shape->add_option("--wheelset-mesh", o.wheelset_mesh, "wheelset mesh (default: beside its modes)");
  shape->add_option("--rail-mesh", o.rail_mesh, "rail mesh (default: beside its modes)");
  shape->callback([&] { action = run_mode_shape; });

  // 2. Run the chosen one.
  return tool.run(argc, argv, [&] { action(tool, o); });
}
