// One-line logging and progress on stderr: format, --quiet, throttling.
#include <gtest/gtest.h>

#include <thread>

#include "common/log.hpp"

namespace railmodal::log {
namespace {

using ::testing::internal::CaptureStderr;
using ::testing::internal::GetCapturedStderr;

class LogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set_program("railmodal-test");
    set_quiet(false);
  }
  void TearDown() override {
    set_program("railmodal");
    set_quiet(false);
  }
};

TEST_F(LogTest, LinesArePrefixedWithTheProgram) {
  CaptureStderr();
  info("computed ", 40, " modes in ", 1.5, " s");
  warn("mode ", 3, " is defective");
  error("file 'x.h5' does not exist");
  EXPECT_EQ(GetCapturedStderr(),
            "railmodal-test: computed 40 modes in 1.5 s\n"
            "railmodal-test: warning: mode 3 is defective\n"
            "railmodal-test: error: file 'x.h5' does not exist\n");
}

TEST_F(LogTest, QuietSuppressesInfoButNotWarningsOrErrors) {
  set_quiet(true);
  CaptureStderr();
  info("chatter");
  warn("kept");
  error("kept too");
  EXPECT_EQ(GetCapturedStderr(), "railmodal-test: warning: kept\nrailmodal-test: error: kept too\n");
}

TEST_F(LogTest, ProgressReportsEveryUpdateWithAZeroInterval) {
  CaptureStderr();
  Progress slices("slice", 8, std::chrono::steady_clock::duration::zero());
  slices.step();
  slices.update(3);
  slices.update(8);
  slices.finish();
  const std::string out = GetCapturedStderr();
  EXPECT_NE(out.find("railmodal-test: slice 1/8 (12%)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("railmodal-test: slice 3/8 (37%)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("railmodal-test: slice 8/8 (100%)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("railmodal-test: slice 8/8 done in "), std::string::npos) << out;
}

TEST_F(LogTest, ProgressIsSilentWithinTheFirstInterval) {
  CaptureStderr();
  Progress steps("time step", 1000000, std::chrono::hours(1));
  for (int i = 0; i < 1000000; ++i) steps.step();
  steps.finish();
  EXPECT_EQ(GetCapturedStderr(), "");
}

TEST_F(LogTest, ProgressIsThrottledToTheInterval) {
  // 100 updates 1 ms apart, 20 ms interval: at most one line per elapsed
  // interval (about 5), never one per update.
  const auto interval = std::chrono::milliseconds(20);
  const auto start = std::chrono::steady_clock::now();
  CaptureStderr();
  Progress steps("step", 100, interval);
  for (int i = 0; i < 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    steps.step();
  }
  const std::string out = GetCapturedStderr();
  const auto lines = std::count(out.begin(), out.end(), '\n');
  const auto intervals_elapsed = (std::chrono::steady_clock::now() - start) / interval;
  EXPECT_GE(lines, 1) << out;
  EXPECT_LE(lines, intervals_elapsed) << out;
  EXPECT_LT(lines, 100) << out;
}

TEST_F(LogTest, QuietSilencesProgress) {
  set_quiet(true);
  CaptureStderr();
  Progress steps("step", 2, std::chrono::steady_clock::duration::zero());
  steps.step();
  steps.step();
  steps.finish();
  EXPECT_EQ(GetCapturedStderr(), "");
}

}  // namespace
}  // namespace railmodal::log
