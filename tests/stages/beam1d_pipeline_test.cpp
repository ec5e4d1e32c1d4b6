// The beam1d pipeline end to end (make -C pipelines beam1d): every stage through artifact files, the
// figures of merit of the 1D moving-element rail case, and make's staleness tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::testing {
namespace {

class Beam1dPipelineTest : public ScratchDirTest {
 protected:
  // make in the pipelines directory with `flags`, its standard output going to `stdout_file`.
  std::string make(const std::string& flags, const std::string& stdout_file = "make.out") const {
    const std::filesystem::path build = std::filesystem::path(RAILMODAL_BIN_DIR).parent_path();
    return "make -s -C " + std::string(RAILMODAL_SOURCE_DIR) + "/pipelines " + flags +
           " beam1d BUILD_DIR=" + build.string() + " OUT=" + file("runs").string() + " > " +
           file(stdout_file).string();
  }
};

TEST_F(Beam1dPipelineTest, ReproducesTheClosedFormAndTheStaticCorrection) {
  const ToolRun first = run_command(make("-j2"), file("make.log"));
  ASSERT_EQ(first.status, 0) << first.errors;
  std::ifstream summary_file(file("runs/beam1d/summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_TRUE(std::filesystem::exists(file("runs/beam1d/contact_displacement.png")));

  // 100 Hermite elements (beta h = 0.48) and a 42 m cyclic rail (e^(-beta L/2) ~ 1e-10) against the infinite
  // beam: the bound of 1 % leaves room for the element's discretisation error.
  EXPECT_LT(std::abs(summary["physical_vs_analytic_relative"].get<double>()), 0.01);
  // The correction restores the discarded modes' static flexibility exactly at V; what is left is their
  // (small) dynamic contribution.
  EXPECT_LT(std::abs(summary["corrected_vs_physical_relative"].get<double>()), 0.005);
  // 50 modes alone must show the truncation offset the correction removes (several times larger).
  EXPECT_GT(std::abs(summary["modal_truncation_offset_relative"].get<double>()),
            5 * std::abs(summary["corrected_vs_physical_relative"].get<double>()));
  // All 200 modes kept: the modal model is the physical one in another basis, so the two decoupled
  // solutions agree to the eigen-decompositions' round-off.
  EXPECT_LT(summary["runs"]["allmodes.decoupled-foh"]["discrepancy_vs_physical"].get<double>(), 1e-9);
  // All modes with FOH against Dormand-Prince at RelTol 1e-10: both converge to the same solution.
  EXPECT_LT(summary["discrepancy_allmodes_foh_vs_rk_tight"].get<double>(), 1e-6);
  EXPECT_LT(summary["discrepancy_corrected"].get<double>(), summary["discrepancy_modal"].get<double>());

  // A second make has nothing to do: every artifact is newer than what it was made from.
  const ToolRun again = run_command(make("-q"), file("make-q.log"));
  EXPECT_EQ(again.status, 0) << "make -q: something is stale right after a complete run";
  // Changing one case variable re-makes only what depends on it: the static correction and the runs, not
  // the mesh, the FE matrices or the modes.
  ASSERT_EQ(run_command(make("-n REDUCED_MODES=40", "plan.txt"), file("make-n.log")).status, 0);
  const std::string plan = read_text(file("plan.txt"));
  EXPECT_NE(plan.find("railmodal-static"), std::string::npos) << plan;
  EXPECT_NE(plan.find("railmodal-solve"), std::string::npos) << plan;
  for (const char* unaffected : {"railmodal-mesh-beam", "railmodal-assemble", "railmodal-eigs"})
    EXPECT_EQ(plan.find(unaffected), std::string::npos) << unaffected << " re-run:\n" << plan;
}

}  // namespace
}  // namespace railmodal::testing
