// railmodal-solve as a user runs it: a small 1D rail through every stage, then the solve tool's result
// artifact and its errors on bad input (each names the file and field, exits 2, writes nothing).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>

#include "common/artifact.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::testing {
namespace {

class SolveToolTest : public ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    const std::string dir = file("").string();
    // A short cyclic beam (20 elements) keeps every stage well under a second.
    ASSERT_EQ(run(tool("railmodal-mesh-beam") + " --length 10 --elements 20 -o " + dir + "b.mesh.h5").status,
              0);
    ASSERT_EQ(
        run(tool("railmodal-assemble") + " --mesh " + dir +
            "b.mesh.h5 --young 210e9 --second-moment 3.0383e-5" +
            " --mass-per-length 60.21 --bed-stiffness 43.7e6 --bed-damping 12.6e3 -o " + dir + "b.fe.h5")
            .status,
        0);
    ASSERT_EQ(
        run(tool("railmodal-eigs") + " --fe " + dir + "b.fe.h5 --modes 40 -o " + dir + "b.modes.h5").status,
        0);
    ASSERT_EQ(run(tool("railmodal-static") + " --fe " + dir + "b.fe.h5 --modes-file " + dir +
                  "b.modes.h5 --modes 10 --speed 50 -o " + dir + "b.static.h5")
                  .status,
              0);
    write_scenario("s.toml",
                   "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\n"
                   "[time]\nend = 0.002\nstep = 1e-5\n");
  }
  ToolRun run(const std::string& command) { return run_command(command + " --quiet", file("stderr.txt")); }
  void write_scenario(const std::string& name, const std::string& text) { write_text(file(name), text); }
  std::string solve(const std::string& scenario, const std::string& model, const std::string& out) {
    return tool("railmodal-solve") + " --scenario " + file(scenario).string() + " " + model + " -o " +
           file(out).string();
  }
  std::string modes_file() const { return file("b.modes.h5").string(); }
};

TEST_F(SolveToolTest, WritesTheResultWithSamplesAndStatistics) {
  const ToolRun result =
      run(solve("s.toml", "--modes-file " + modes_file() + " --modes 10 --scheme newmark", "r.h5"));
  ASSERT_EQ(result.status, 0) << result.errors;
  io::ArtifactReader reader(file("r.h5"), "railmodal.result", 1, 1);
  // 0.002 s at 1e-5 s: 200 steps, 201 samples including t = 0.
  EXPECT_EQ(reader.read_vector("time").size(), 201);
  EXPECT_EQ(reader.read_matrix("contact/displacement").cols(), 201);
  EXPECT_EQ(reader.numeric_attribute("", "steps").value(), 200);
  EXPECT_EQ(reader.string_attribute("", "scheme").value(), "newmark");
  EXPECT_EQ(reader.header().inputs.size(), 2u);  // scenario and modes artifact
}

TEST_F(SolveToolTest, RefusesToReplaceAnExistingResult) {
  const std::string command = solve("s.toml", "--modes-file " + modes_file(), "r.h5");
  ASSERT_EQ(run(command).status, 0);
  const ToolRun again = run(command);
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.errors.find("r.h5"), std::string::npos) << again.errors;
}

TEST_F(SolveToolTest, NamesTheMissingScenarioField) {
  write_scenario("bad.toml",
                 "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\n[time]\nstep = 1e-5\n");
  const ToolRun result = run(solve("bad.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.errors.find("bad.toml"), std::string::npos) << result.errors;
  EXPECT_NE(result.errors.find("time.end"), std::string::npos) << result.errors;
  EXPECT_FALSE(std::filesystem::exists(file("r.h5")));
}

TEST_F(SolveToolTest, RejectsALoadOfTheWrongSize) {
  write_scenario(
      "two.toml",
      "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4, 1]\n[time]\nend = 0.001\nstep = 1e-5\n");
  const ToolRun result = run(solve("two.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.errors.find("load.force"), std::string::npos) << result.errors;
}

TEST_F(SolveToolTest, RejectsAStaticCorrectionOfAnotherSpeed) {
  write_scenario(
      "fast.toml",
      "speed = 80\n[load]\ntype = \"constant\"\nforce = [-1e4]\n[time]\nend = 0.001\nstep = 1e-5\n");
  const std::string correction = " --static " + file("b.static.h5").string();
  const ToolRun speed =
      run(solve("fast.toml", "--modes-file " + modes_file() + " --modes 10" + correction, "r.h5"));
  EXPECT_EQ(speed.status, 2);
  EXPECT_NE(speed.errors.find("speed"), std::string::npos) << speed.errors;
  EXPECT_NE(speed.errors.find("b.static.h5"), std::string::npos) << speed.errors;
}

// A correction made for 10 modes serves a 25-mode run from its physical flexibility (eq. 5.3): the result
// equals the run with a correction computed for 25 modes, to the round-off of two K̃ solves.
TEST_F(SolveToolTest, TruncatesTheStaticCorrectionWithoutANewSolve) {
  ASSERT_EQ(run(tool("railmodal-static") + " --fe " + file("b.fe.h5").string() + " --modes-file " +
                modes_file() + " --modes 25 --speed 50 -o " + file("b25.static.h5").string())
                .status,
            0);
  const std::string model = "--modes-file " + modes_file() + " --modes 25 --static ";
  ASSERT_EQ(run(solve("s.toml", model + file("b.static.h5").string(), "from10.h5")).status, 0);
  ASSERT_EQ(run(solve("s.toml", model + file("b25.static.h5").string(), "from25.h5")).status, 0);
  const io::ArtifactReader from10(file("from10.h5"), "railmodal.result", 1, 1);
  const io::ArtifactReader from25(file("from25.h5"), "railmodal.result", 1, 1);
  const Eigen::MatrixXd u10 = from10.read_matrix("contact/displacement"),
                        u25 = from25.read_matrix("contact/displacement");
  EXPECT_LT((u10 - u25).norm(), 1e-12 * u25.norm());
}

// The study's chain on the small rail: roughness → contact force of a rigid wheel → the force prescribed
// to railmodal-solve. With the same modes, correction and FOH step, the prescribed-force solve must
// reproduce the rail displacement the interaction recorded (the same linear system under the same force,
// one solved with the contact equation, one without): to round-off.
TEST_F(SolveToolTest, PrescribedContactForceReproducesTheInteraction) {
  const std::string dir = file("").string();
  ASSERT_EQ(run(tool("railmodal-roughness") + " --length 10 --speed 50 --time-step 1e-5 --seed 3 -o " + dir +
                "b.roughness.h5")
                .status,
            0);
  const ToolRun force =
      run(tool("railmodal-contact-force") + " --modes-file " + modes_file() + " --modes 10 --static " + dir +
          "b.static.h5 --roughness " + dir +
          "b.roughness.h5 --speed 50 --time-step 1e-5 --duration 0.02 -o " + dir + "b.contact.h5");
  ASSERT_EQ(force.status, 0) << force.errors;
  const io::ArtifactReader contact(file("b.contact.h5"), "railmodal.contact_force", 1, 1);
  const Eigen::VectorXd rail = contact.read_vector("rail/displacement");
  ASSERT_EQ(rail.size(), 2001);
  EXPECT_GT(contact.numeric_attribute("", "dynamic_force_rms").value(), 100.0);  // the roughness is felt

  write_scenario("series.toml",
                 "speed = 50\n[load]\ntype = \"series\"\nfile = \"b.contact.h5\"\ndirection = [-1.0]\n"
                 "[time]\nend = 0.02\nstep = 1e-5\n");
  // The contact displacement of railmodal-solve under the series, 10 modes + correction, with `scheme`.
  const auto solve_series = [&](const std::string& scheme, const std::string& out) {
    const ToolRun solved = run(
        solve("series.toml",
              "--modes-file " + modes_file() + " --modes 10 --static " + dir + "b.static.h5 " + scheme, out));
    EXPECT_EQ(solved.status, 0) << solved.errors;
    const io::ArtifactReader result(file(out), "railmodal.result", 1, 1);
    EXPECT_EQ(result.header().inputs.size(), 4u);  // scenario, static, modes, contact force
    return Eigen::VectorXd(result.read_matrix("contact/displacement").row(0).transpose());
  };
  const Eigen::VectorXd w = solve_series("--scheme decoupled --hold foh", "foh.h5");
  EXPECT_LT((w - rail).norm(), 1e-12 * rail.norm());  // measured 2e-15

  // Newmark at the same step agrees to its (ωh)² error on the resolved modes, far from round-off.
  const Eigen::VectorXd w_newmark = solve_series("--scheme newmark", "newmark.h5");
  EXPECT_LT((w_newmark - rail).norm(), 1e-3 * rail.norm());  // measured 1.4e-4
  EXPECT_GT((w_newmark - rail).norm(), 1e-9 * rail.norm());
  // Dormand-Prince at a tight tolerance on the interpolated force converges onto the FOH solution.
  const Eigen::VectorXd w_rk =
      solve_series("--scheme dormand-prince --rel-tol 1e-9 --abs-tol 1e-15", "rk.h5");
  EXPECT_LT((w_rk - rail).norm(), 1e-6 * rail.norm());
}

// Truncation: the first 10 of 40 stored modes give the run of a 10-mode artifact (the reduced model of m
// modes is the leading block of what is stored, eq. 2.8), to round-off.
TEST_F(SolveToolTest, TruncatedModesEqualFewerComputedModes) {
  ASSERT_EQ(run(tool("railmodal-eigs") + " --fe " + file("b.fe.h5").string() + " --modes 10 -o " +
                file("b10.modes.h5").string())
                .status,
            0);
  ASSERT_EQ(run(solve("s.toml", "--modes-file " + modes_file() + " --modes 10", "of40.h5")).status, 0);
  ASSERT_EQ(run(solve("s.toml", "--modes-file " + file("b10.modes.h5").string(), "of10.h5")).status, 0);
  const Eigen::MatrixXd of40 =
      io::ArtifactReader(file("of40.h5"), "railmodal.result", 1, 1).read_matrix("contact/displacement");
  const Eigen::MatrixXd of10 =
      io::ArtifactReader(file("of10.h5"), "railmodal.result", 1, 1).read_matrix("contact/displacement");
  EXPECT_LT((of40 - of10).norm(), 1e-10 * of10.norm());
}

TEST_F(SolveToolTest, NamesTheSeriesFileAndDirection) {
  write_scenario("missing.toml",
                 "speed = 50\n[load]\ntype = \"series\"\nfile = \"none.h5\"\ndirection = [-1.0]\n"
                 "[time]\nend = 0.001\nstep = 1e-5\n");
  const ToolRun missing = run(solve("missing.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.errors.find("none.h5"), std::string::npos) << missing.errors;
  EXPECT_FALSE(std::filesystem::exists(file("r.h5")));
}

// A misspelt key would be ignored and its default used: `subtract_prelaod = false` would keep the preload
// subtracted. Every unknown key is refused on one line naming the file, the key, its table and the key meant.
TEST_F(SolveToolTest, RejectsAnUnknownScenarioKeyNamingTheKeyMeant) {
  write_scenario("typo.toml",
                 "speed = 50\n[load]\ntype = \"series\"\nfile = \"none.h5\"\ndirection = [-1.0]\n"
                 "subtract_prelaod = false\n[time]\nend = 0.001\nstep = 1e-5\n");
  const ToolRun typo = run(solve("typo.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.errors.find(file("typo.toml").string() +
                             ": unknown key 'subtract_prelaod' in [load] (did you mean 'subtract_preload'?)"),
            std::string::npos)
      << typo.errors;
  EXPECT_EQ(std::count(typo.errors.begin(), typo.errors.end(), '\n'), 1) << typo.errors;
  EXPECT_FALSE(std::filesystem::exists(file("r.h5")));

  write_scenario("top.toml",
                 "speed = 50\noutput_interval = 1e-5\n[load]\ntype = \"constant\"\nforce = [-1e4]\n"
                 "[time]\nend = 0.001\nstep = 1e-5\n");
  const ToolRun top = run(solve("top.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(top.status, 2);
  EXPECT_NE(top.errors.find("unknown key 'output_interval' at the top level ('output_interval' belongs in "
                            "[time])"),
            std::string::npos)
      << top.errors;
  EXPECT_FALSE(std::filesystem::exists(file("r.h5")));
}

// A key of the other load type would be ignored as silently: a constant load's `direction`.
TEST_F(SolveToolTest, RejectsAKeyOfTheOtherLoadType) {
  write_scenario("mixed.toml",
                 "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\ndirection = [1.0]\n"
                 "[time]\nend = 0.001\nstep = 1e-5\n");
  const ToolRun mixed = run(solve("mixed.toml", "--modes-file " + modes_file(), "r.h5"));
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.errors.find("mixed.toml: key 'load.direction' is only for type = \"series\""),
            std::string::npos)
      << mixed.errors;
  EXPECT_FALSE(std::filesystem::exists(file("r.h5")));
}

// Every scenario the pipelines ship parses under the strict key check (the study's scenario is written by
// pipelines/Makefile and run in rail_pipeline_test's plans; its keys are the series keys above).
TEST_F(SolveToolTest, ShippedScenariosParse) {
  for (const char* name : {"beam1d.toml", "beam1d-window.toml"}) {
    const std::string scenario = std::string(RAILMODAL_SOURCE_DIR) + "/pipelines/cases/" + name;
    std::filesystem::copy_file(scenario, file(name));
    // Shortened to a few steps: only the parse matters here.
    std::string text = read_text(file(name));
    text.replace(text.find("end = "), text.find('\n', text.find("end = ")) - text.find("end = "),
                 "end = 1e-4");
    write_scenario(name, text);
    const ToolRun solved =
        run(solve(name, "--modes-file " + modes_file() + " --modes 5", std::string(name) + ".result.h5"));
    EXPECT_EQ(solved.status, 0) << name << ": " << solved.errors;
  }
}

TEST_F(SolveToolTest, RejectsAModelFileOfAnotherSchema) {
  const ToolRun result = run(solve("s.toml", "--modes-file " + file("b.fe.h5").string(), "r.h5"));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.errors.find("b.fe.h5"), std::string::npos) << result.errors;
}

}  // namespace
}  // namespace railmodal::testing
