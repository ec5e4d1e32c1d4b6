// railmodal-wheelset-track run as a user runs it (docs/usage.md, "Coupled wheelset/track runs"): the
// synthetic bodies of synthetic_bodies.hpp written as modes artifacts, two roughness artifacts from
// railmodal-roughness, a scenario file. The tool's contact forces equal the library's run on the same
// bodies and roughness (the plumbing: files, the roughness from its start value, the layout of the result),
// under the Hertz law and the linearised one; a misspelt key, an unknown law, an attack angle under the Hertz
// law, the exact non-steady theory under the adaptive scheme or the linearised law are refused with a
// message naming them and no artifact.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../stages/tool_runner.hpp"
#include "common/artifact.hpp"
#include "modal/reduced_model.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/roughness.hpp"
#include "solver/wheelset_track.hpp"
#include "synthetic_bodies.hpp"

namespace railmodal::solver {
namespace {

namespace fs = std::filesystem;
using namespace synthetic;

const fs::path& directory() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("railmodal-wheelset-track-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}
std::string at(const std::string& name) {
  return (directory() / name).string();
}

// A modes artifact holding `model` (its shapes a stand-in: the tool reads only the reduced model).
void write_modes_artifact(const modal::ReducedModel& model, const std::string& file) {
  const Eigen::Index m = model.mode_count();
  modal::EigenPairs pairs{model.omega, Eigen::MatrixXd::Identity(model.contact_rows.rows(), m)};
  modal::ModeQuality quality;
  quality.backward_error = quality.relative_residual = quality.round_off_floor = quality.zero_backward_error =
      quality.rigid_content = Eigen::VectorXd::Zero(m);
  quality.zero = quality.rigid = model.rigid;
  quality.rigid_count = model.rigid.sum();
  io::ArtifactWriter writer(file, modal::kModesSchema, modal::kModesSchemaVersion, "wheelset_track_tool_test",
                            {}, {}, io::Overwrite::replace);
  modal::write_modes(pairs, quality, model, writer);
  writer.commit();
}

constexpr double kStep = 5e-6, kDuration = 2e-3;

class WheelsetTrackTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    write_modes_artifact(convective_wheelset().model, at("wheelset.modes.h5"));
    write_modes_artifact(convective_rail().model, at("rail.modes.h5"));
    write_modes_artifact(wheelset().model, at("plain-wheelset.modes.h5"));  // no convective rows
    for (const auto& [name, seed] : {std::pair{"left", 1}, std::pair{"right", 2}}) {
      const auto run = railmodal::testing::run_command(
          railmodal::testing::tool("railmodal-roughness") + " -q -L 42 --dx 4e-4 --seed " +
              std::to_string(seed) + " -o " + at(std::string(name) + ".roughness.h5"),
          at("roughness.log"));
      ASSERT_EQ(run.status, 0) << run.errors;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(directory()); }

  // A scenario with `extra` appended to [contact].
  static std::string scenario(const std::string& name, const std::string& creep,
                              const std::string& extra = "",
                              const std::string& wheelset_modes = "wheelset.modes.h5") {
    std::ofstream out(at(name));
    out.precision(17);  // the speed exactly as the library run has it
    const std::string profiles = std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/";
    out << "speed = " << kSpeed << "\n[wheelset]\nmodes = \"" << wheelset_modes
        << "\"\n[rail]\nmodes = \"rail.modes.h5\"\n"
        << "[roughness]\nleft = \"left.roughness.h5\"\nright = \"right.roughness.h5\"\n"
        << "[contact]\nwheel_profile = \"" << profiles << "s1002.toml\"\nrail_profile = \"" << profiles
        << "uic60.toml\"\ncreep = \"" << creep << "\"\n"
        << extra << "[time]\nend = " << kDuration << "\nstep = " << kStep << "\n";
    return at(name);
  }
  static railmodal::testing::ToolRun run(const std::string& scenario_file, const std::string& options,
                                         const std::string& out) {
    return railmodal::testing::run_command(railmodal::testing::tool("railmodal-wheelset-track") + " -q -s " +
                                               scenario_file + " " + options + " -o " + at(out),
                                           at("tool.log"));
  }
};

// The largest difference between the tool's left contact forces (contact frame, samples × 3) and those of the
// library's run with `settings` on the same bodies, without correction (the scenario names no static files),
// and the same roughness, with or without the convective velocity (eq. 6.162).
double difference_from_library(const Eigen::MatrixXd& left, const WheelsetTrackSettings& settings,
                               ConvectiveVelocity convective) {
  ModalBodyData w = convective_wheelset(), r = convective_rail();
  w.correction.reset();
  r.correction.reset();
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed, convective);
  const auto from_start = [](const std::string& file) {
    const UniformSeries series = read_sampled_roughness(file);
    return [series](double x) { return series.at(x) - series.at(0.0); };
  };
  WheelRailContacts contacts(model, centred_state(), settings, from_start(at("left.roughness.h5")),
                             from_start(at("right.roughness.h5")), kStep);
  const CoupledResult result = integrate_coupled_decoupled(
      model.bodies(), contacts, {.t_end = kDuration, .step = kStep, .output_interval = kStep},
      DecoupledOptions{});
  const auto rows = model.rows(contact::Side::left);
  EXPECT_EQ(left.rows(), result.time.size());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < std::min(left.rows(), result.time.size()); ++i) {
    const Eigen::Vector3d rail_force =
        contacts.quasi_static_force(contact::Side::left) + result.forces.col(i).segment<3>(rows.rail_load);
    worst = std::max(worst, (contact_frame_forces(centred_state().left, rail_force) - left.row(i).transpose())
                                .cwiseAbs()
                                .maxCoeff());
  }
  return worst;
}

TEST_F(WheelsetTrackTool, ContactForcesAreTheLibrarysOnTheSameBodiesAndRoughness) {
  const auto tool_run = run(scenario("run.toml", "fastsim"), "", "run.coupled.h5");
  ASSERT_EQ(tool_run.status, 0) << tool_run.errors;
  const io::ArtifactReader reader(at("run.coupled.h5"), "railmodal.coupled_result", 1, 1);
  const Eigen::MatrixXd left = reader.read_matrix("left/contact_forces");
  // The same computation: round-off only.
  EXPECT_LE(difference_from_library(left, {kSpeed, 0.4, CreepModel::fastsim}, ConvectiveVelocity::modal),
            1e-9 * centred_state().left.normal_force);
  // The modes' convective velocity is on by default: without it the creep forces differ.
  EXPECT_GT(difference_from_library(left, {kSpeed, 0.4, CreepModel::fastsim}, ConvectiveVelocity::none),
            1e-3);
  // The roughness excites the contact: the force moves (by ~kN at the ISO 3095 limit).
  EXPECT_GT(left.col(0).maxCoeff() - left.col(0).minCoeff(), 100.0);
}

// The linearised law (formulation 6.138) through the scenario's law and attack_angle keys; the convective
// velocity switched off (the law does not use Δv: a plain modes artifact is then accepted).
TEST_F(WheelsetTrackTool, LinearisedLawIsTheLibrarys) {
  const auto tool_run =
      run(scenario("linear.toml", "fastsim",
                   "law = \"linearised\"\nattack_angle = 5e-3\nconvective_velocity = \"none\"\n"),
          "", "linear.coupled.h5");
  ASSERT_EQ(tool_run.status, 0) << tool_run.errors;
  const io::ArtifactReader reader(at("linear.coupled.h5"), "railmodal.coupled_result", 1, 1);
  const Eigen::MatrixXd left = reader.read_matrix("left/contact_forces");
  const WheelsetTrackSettings linear{
      .speed = kSpeed, .friction_coefficient = 0.4, .law = ContactLaw::linearised, .attack_angle = 5e-3};
  EXPECT_LE(difference_from_library(left, linear, ConvectiveVelocity::none),
            1e-9 * centred_state().left.normal_force);
  // Its creep force is μ times the normal force's deviation, along t₂ (the attack angle's slip): F₂ moves.
  EXPECT_GT(left.col(2).maxCoeff() - left.col(2).minCoeff(),
            0.3 * (left.col(0).maxCoeff() - left.col(0).minCoeff()));
}

TEST_F(WheelsetTrackTool, BadScenariosAreRefusedWithoutAnArtifact) {
  auto r = run(scenario("typo.toml", "fastsim", "frictoin = 0.3\n"), "", "typo.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("unknown key 'frictoin' in [contact] (did you mean 'friction'?)"),
            std::string::npos)
      << r.errors;
  r = run(scenario("exact.toml", "exact"), "--scheme dormand-prince", "exact.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("fixed-step"), std::string::npos) << r.errors;
  r = run(scenario("creep.toml", "fast"), "", "creep.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("'contact.creep' must be one of"), std::string::npos) << r.errors;
  r = run(scenario("law.toml", "fastsim", "law = \"linear\"\n"), "", "law.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("'contact.law' must be one of \"hertz\", \"linearised\""), std::string::npos)
      << r.errors;
  r = run(scenario("yaw.toml", "fastsim", "attack_angle = 5e-3\n"), "", "yaw.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("'contact.attack_angle' is the linearised law's"), std::string::npos) << r.errors;
  r = run(scenario("linear-exact.toml", "exact", "law = \"linearised\"\nattack_angle = 5e-3\n"), "",
          "linear-exact.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("creep 'exact'"), std::string::npos) << r.errors;
  r = run(scenario("plain.toml", "fastsim", "", "plain-wheelset.modes.h5"), "", "plain.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("plain-wheelset.modes.h5: wheelset modes without convective rows"),
            std::string::npos)
      << r.errors;
  EXPECT_NE(r.errors.find("re-run railmodal-assemble and railmodal-eigs"), std::string::npos) << r.errors;
  r = run(scenario("switch.toml", "fastsim", "convective_velocity = \"yes\"\n"), "", "switch.coupled.h5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find(
                "'contact.convective_velocity' must be one of \"modal\", \"none\", \"modal and residual\""),
            std::string::npos)
      << r.errors;
  for (const char* name :
       {"typo.coupled.h5", "exact.coupled.h5", "creep.coupled.h5", "law.coupled.h5", "yaw.coupled.h5",
        "linear-exact.coupled.h5", "plain.coupled.h5", "switch.coupled.h5"})
    EXPECT_FALSE(fs::exists(at(name))) << name;
}

}  // namespace
}  // namespace railmodal::solver
