// StageTool: option echo, parameters JSON, exit status and the one-line
// error for every kind of failure, --overwrite/--quiet, artifacts it creates.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/stage_tool.hpp"
#include "scratch_dir.hpp"

namespace railmodal {
namespace {

using ::testing::internal::CaptureStderr;
using ::testing::internal::CaptureStdout;
using ::testing::internal::GetCapturedStderr;
using ::testing::internal::GetCapturedStdout;

// argv as main() receives it, owning its strings.
class Arguments {
 public:
  Arguments(std::initializer_list<std::string> arguments) : strings_(arguments) {
    strings_.insert(strings_.begin(), "railmodal-test");
    for (std::string& s : strings_) pointers_.push_back(s.data());
    pointers_.push_back(nullptr);
  }
  int argc() const { return static_cast<int>(strings_.size()); }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<std::string> strings_;
  std::vector<char*> pointers_;
};

// A tool with one option of each kind a stage uses.
struct TestTool {
  StageTool tool{"test", "A stage tool under test."};
  std::string input = "beam.fe.h5";
  int modes = 40;
  double speed = 83.5;
  std::vector<double> offsets{0.0, 1.5};
  bool cyclic = false;

  TestTool() {
    tool.app().add_option("-i,--input", input, "input artifact");
    tool.app().add_option("-m,--modes", modes, "number of modes");
    tool.app().add_option("-v,--speed", speed, "speed (m/s)");
    tool.app().add_option("--offsets", offsets, "output offsets (m)");
    tool.app().add_flag("--cyclic", cyclic, "close the mesh cyclically");
  }

  int run(Arguments arguments, const std::function<void()>& body) {
    return tool.run(arguments.argc(), arguments.argv(), body);
  }
};

class StageToolTest : public railmodal::testing::ScratchDirTest {
 protected:
  void TearDown() override {
    log::set_quiet(false);
    log::set_program("railmodal");
    ScratchDirTest::TearDown();
  }
};

TEST_F(StageToolTest, ParsesEchoesAndRuns) {
  TestTool t;
  bool ran = false;
  CaptureStderr();
  const int status = t.run({"-m", "12", "--speed=20", "--cyclic"}, [&] {
    ran = true;
    log::info("summary line");
  });
  const std::string err = GetCapturedStderr();
  EXPECT_EQ(status, exit_ok);
  EXPECT_TRUE(ran);
  EXPECT_EQ(t.modes, 12);
  EXPECT_EQ(t.speed, 20.0);
  EXPECT_TRUE(t.cyclic);
  EXPECT_EQ(err.rfind(io::created_by("test") + "\n", 0), 0u) << err;
  for (const char* line :
       {"   --input beam.fe.h5\n", "   --modes 12\n", "   --speed 20\n", "   --cyclic true\n",
        "   --overwrite false\n", "   --quiet false\n", "railmodal-test: summary line\n"})
    EXPECT_NE(err.find(line), std::string::npos) << "'" << line << "' not in:\n" << err;
}

TEST_F(StageToolTest, ParametersHoldEveryToolOptionTyped) {
  TestTool t;
  nlohmann::json parameters;
  CaptureStderr();
  t.run({"--modes", "12", "--offsets", "2", "4.5", "--overwrite"}, [&] { parameters = t.tool.parameters(); });
  GetCapturedStderr();
  const nlohmann::json expected = {
      {"input", "beam.fe.h5"}, {"modes", 12}, {"speed", 83.5}, {"offsets", {2, 4.5}}, {"cyclic", false}};
  EXPECT_EQ(parameters, expected);
}

// An option marked not_recorded (how the run is spread, e.g. railmodal-eigs's --ranks-per-slice) is echoed
// but not among the parameters.
TEST_F(StageToolTest, NotRecordedOptionIsEchoedButNotAParameter) {
  TestTool t;
  int ranks = 1;
  t.tool.not_recorded(t.tool.app().add_option("--ranks", ranks, "ranks per group"));
  nlohmann::json parameters;
  CaptureStderr();
  t.run({"--ranks", "4"}, [&] { parameters = t.tool.parameters(); });
  const std::string err = GetCapturedStderr();
  EXPECT_EQ(ranks, 4);
  EXPECT_NE(err.find("   --ranks 4\n"), std::string::npos) << err;
  EXPECT_FALSE(parameters.contains("ranks")) << parameters;
  EXPECT_EQ(parameters["modes"], 40);
}

TEST_F(StageToolTest, ParametersOfDefaultsKeepListsAsLists) {
  TestTool t;
  nlohmann::json parameters;
  CaptureStderr();
  t.run({}, [&] { parameters = t.tool.parameters(); });
  GetCapturedStderr();
  EXPECT_EQ(parameters["offsets"], nlohmann::json({0.0, 1.5}));
  EXPECT_EQ(parameters["modes"], 40);
}

TEST_F(StageToolTest, HelpPrintsUsageAndRunsNothing) {
  TestTool t;
  bool ran = false;
  CaptureStdout();
  const int status = t.run({"--help"}, [&] { ran = true; });
  const std::string out = GetCapturedStdout();
  EXPECT_EQ(status, exit_ok);
  EXPECT_FALSE(ran);
  EXPECT_NE(out.find("A stage tool under test."), std::string::npos) << out;
  EXPECT_NE(out.find("--overwrite"), std::string::npos) << out;
  EXPECT_NE(out.find("--modes"), std::string::npos) << out;
}

TEST_F(StageToolTest, VersionPrintsCreatedBy) {
  TestTool t;
  CaptureStdout();
  EXPECT_EQ(t.run({"--version"}, [] {}), exit_ok);
  EXPECT_NE(GetCapturedStdout().find(io::created_by("test")), std::string::npos);
}

// Runs `body` (or bad arguments) and returns the exit status and stderr.
std::pair<int, std::string> failing_run(Arguments arguments, const std::function<void()>& body) {
  TestTool t;
  CaptureStderr();
  const int status = t.run(std::move(arguments), body);
  return {status, GetCapturedStderr()};
}

TEST_F(StageToolTest, BadOptionsAreInputErrorsOnOneLine) {
  bool ran = false;
  const auto [status, err] = failing_run({"--modes", "many"}, [&] { ran = true; });
  EXPECT_EQ(status, exit_input_error);
  EXPECT_FALSE(ran);
  EXPECT_EQ(err.rfind("railmodal-test: error: ", 0), 0u) << err;
  EXPECT_NE(err.find("--modes"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  const auto [unknown_status, unknown_err] = failing_run({"--mode", "3"}, [] {});
  EXPECT_EQ(unknown_status, exit_input_error);
  EXPECT_NE(unknown_err.find("--mode"), std::string::npos) << unknown_err;
}

TEST_F(StageToolTest, ExceptionsMapToExitStatusAndOneErrorLine) {
  const auto [input, input_err] =
      failing_run({"-q"}, [] { throw InputError("file 'x.fe.h5', dataset 'matrices/K': no such dataset"); });
  EXPECT_EQ(input, exit_input_error);
  EXPECT_EQ(input_err, "railmodal-test: error: file 'x.fe.h5', dataset 'matrices/K': no such dataset\n");

  const auto [numerical, numerical_err] =
      failing_run({"-q"}, [] { throw NumericalError("12 modes missed"); });
  EXPECT_EQ(numerical, exit_numerical_error);
  EXPECT_EQ(numerical_err, "railmodal-test: error: 12 modes missed\n");

  const auto [other, other_err] = failing_run({"-q"}, [] { throw std::runtime_error("disk full"); });
  EXPECT_EQ(other, exit_failure);
  EXPECT_EQ(other_err, "railmodal-test: error: disk full\n");
}

TEST_F(StageToolTest, QuietSilencesEchoAndInfo) {
  const auto [status, err] = failing_run({"--quiet"}, [] {
    log::info("not shown");
    log::warn("shown");
  });
  EXPECT_EQ(status, exit_ok);
  EXPECT_EQ(err, "railmodal-test: warning: shown\n");
}

TEST_F(StageToolTest, CreateArtifactCarriesParametersAndHonoursForce) {
  const std::filesystem::path out = file("t.h5");
  write_text(file("in.txt"), "abc");
  const auto write_artifact = [&](TestTool& t) {
    io::ArtifactWriter writer = t.tool.create_artifact(out, "railmodal.test", 1, {file("in.txt")});
    writer.write_scalar("modes", t.modes, "1");
    writer.commit();
  };
  {
    TestTool t;
    EXPECT_EQ(t.run({"-q", "-m", "7"}, [&] { write_artifact(t); }), exit_ok);
  }
  const io::ArtifactReader first(out, "railmodal.test", 1, 1);
  EXPECT_EQ(first.header().created_by, io::created_by("test"));
  EXPECT_EQ(first.header().parameters["modes"], 7);
  EXPECT_EQ(first.header().inputs.at(0).sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  {
    TestTool t;
    CaptureStderr();
    EXPECT_EQ(t.run({"-q", "-m", "8"}, [&] { write_artifact(t); }), exit_input_error);
    EXPECT_NE(GetCapturedStderr().find("--overwrite"), std::string::npos);
  }
  EXPECT_EQ(io::ArtifactReader(out, "railmodal.test", 1, 1).read_scalar("modes"), 7.0);
  {
    TestTool t;
    EXPECT_EQ(t.run({"-q", "--overwrite", "-m", "9"}, [&] { write_artifact(t); }), exit_ok);
    EXPECT_EQ(t.tool.overwrite(), io::Overwrite::replace);
  }
  EXPECT_EQ(io::ArtifactReader(out, "railmodal.test", 1, 1).read_scalar("modes"), 9.0);
}

}  // namespace
}  // namespace railmodal
