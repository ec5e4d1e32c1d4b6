// The 3D rail pipeline's make rules (make -C pipelines rail), without running the stages: what `make -n`
// plans for each case, and make's staleness tracking on artifacts stood in for by empty files.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::testing {
namespace {

class RailPipelineTest : public ScratchDirTest {
 protected:
  // `make -s -C pipelines <flags> <target>` into the scratch directory; its standard output is returned.
  std::string make(const std::string& flags, const std::string& target = "rail") const {
    const std::filesystem::path build = std::filesystem::path(RAILMODAL_BIN_DIR).parent_path();
    const ToolRun run = run_command("make -s -C " + std::string(RAILMODAL_SOURCE_DIR) + "/pipelines " +
                                        flags + " " + target + " BUILD_DIR=" + build.string() +
                                        " OUT=" + file("runs").string() + " > " + file("make.out").string(),
                                    file("make.log"));
    status_ = run.status;
    EXPECT_TRUE(run.status == 0 || flags.find("-q") != std::string::npos) << flags << "\n" << run.errors;
    return read_text(file("make.out"));
  }
  mutable int status_ = -1;
};

// Position of `text` in `plan`, failing the test if it is absent.
std::size_t position(const std::string& plan, const std::string& text) {
  const std::size_t at = plan.find(text);
  EXPECT_NE(at, std::string::npos) << text << " not in:\n" << plan;
  return at;
}

TEST_F(RailPipelineTest, PlansMeshAssembleEigsStaticSummaryForEachCase) {
  const std::string quick = make("-n");
  const std::string dir = file("runs/rail-quick-uic60").string();
  // The stages in dependency order, all in the rail-mesh target's directory.
  const std::size_t mesh = position(quick, "railmodal-mesh-rail"), fe = position(quick, "railmodal-assemble"),
                    eigs = position(quick, "railmodal-eigs"),
                    correction = position(quick, "railmodal-static"),
                    summary = position(quick, "rail_summary.py --dir " + dir);
  EXPECT_LT(mesh, fe);
  EXPECT_LT(fe, eigs);
  EXPECT_LT(eigs, correction);
  EXPECT_LT(correction, summary);
  position(quick, "--modes 200 --modal-damping 0.005 --solver slicing");
  position(quick, "--modes 200 --speed 83.333333333333 --overwrite --quiet -o " + dir + "/rail.static.h5");

  const std::string paper = make("-n CASE=paper");
  position(paper, "--modes 2000 --modal-damping 0.005");
  position(paper, file("runs/rail-paper-uic60/rail.static.h5").string());
  // Another profile: the same chain in a directory named after it.
  const std::string profile = file("worn.toml").string();
  std::filesystem::copy_file(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml", profile);
  position(make("-n PROFILE=" + profile), file("runs/rail-quick-worn/rail.static.h5").string());
}

TEST_F(RailPipelineTest, ReRunsOnlyTheStagesAChangedVariableAffects) {
  namespace fs = std::filesystem;
  make("-n");  // writes the args files
  // Stand-ins for the artifacts, each just newer than what it is made from (the tools, the profile, the
  // summary script, the args files) and older than any args file a later make rewrites.
  const std::string source = RAILMODAL_SOURCE_DIR;
  fs::file_time_type base = std::max(fs::last_write_time(source + "/mesher/profiles/uic60.toml"),
                                     fs::last_write_time(source + "/pipelines/plot/rail_summary.py"));
  for (const char* name : {"railmodal-mesh-rail", "railmodal-assemble", "railmodal-eigs", "railmodal-static"})
    base = std::max(base, fs::last_write_time(tool(name)));
  const fs::path dir = file("runs/rail-quick-uic60");
  for (const auto& args : fs::directory_iterator(dir / "args")) fs::last_write_time(args.path(), base);
  int order = 1;
  for (const char* name : {"rail.mesh.h5", "rail.fe.h5", "rail.modes.h5", "rail.static.h5", "summary.json"}) {
    write_text(dir / name, "");
    fs::last_write_time(dir / name, base + std::chrono::milliseconds(order++));  // make compares to the ns
  }
  make("-q");
  EXPECT_EQ(status_, 0) << "make -q rail: something is stale although every artifact is up to date";

  const std::string static_only = make("-n RAIL_REDUCED_MODES=100");
  position(static_only, "railmodal-static");
  position(static_only, "rail_summary.py");
  for (const char* unaffected : {"railmodal-mesh-rail", "railmodal-assemble", "railmodal-eigs"})
    EXPECT_EQ(static_only.find(unaffected), std::string::npos) << unaffected << " re-run:\n" << static_only;

  const std::string from_modes = make("-n RAIL_SLICE_MODES=50");
  position(from_modes, "railmodal-eigs");
  position(from_modes, "railmodal-static");
  for (const char* unaffected : {"railmodal-mesh-rail", "railmodal-assemble"})
    EXPECT_EQ(from_modes.find(unaffected), std::string::npos) << unaffected << " re-run:\n" << from_modes;
}

// The args files are written for the stages a goal needs, no others: `make rail` leaves no study/args/
// behind and `make beam1d` no rail directory (both used to appear as soon as the makefile was read).
TEST_F(RailPipelineTest, WritesArgsFilesOnlyForTheGoalsStages) {
  namespace fs = std::filesystem;
  make("-n", "beam1d");
  EXPECT_TRUE(fs::exists(file("runs/beam1d/args/mesh")));
  EXPECT_FALSE(fs::exists(file("runs/rail-quick-uic60"))) << "make -n beam1d created the rail's directory";
  make("-q", "rail-mesh");
  EXPECT_TRUE(fs::exists(file("runs/rail-quick-uic60/args/mesh")));
  EXPECT_FALSE(fs::exists(file("runs/rail-quick-uic60/args/fe")));
  make("-n");
  EXPECT_TRUE(fs::exists(file("runs/rail-quick-uic60/args/fe")));
  EXPECT_FALSE(fs::exists(file("runs/rail-quick-uic60/study"))) << "make -n rail created study/";
}

// make rail-study: roughness and contact force once, then one independent run per mode count and scheme
// (so make -j spreads them), the reference check at the largest m (numerically largest, not the last
// in lexical order), and the table from all of them.
TEST_F(RailPipelineTest, PlansTheStudySweep) {
  const std::string plan = make("-n STUDY_MODES=\"120 40 80\"", "rail-study");
  const std::string dir = file("runs/rail-quick-uic60/study").string();
  const std::size_t roughness =
      position(plan, "railmodal-roughness --length 42 --speed 83.333333333333 --time-step 5e-6");
  const std::size_t force = position(plan, "railmodal-contact-force");
  EXPECT_LT(position(plan, "railmodal-static"), force);
  EXPECT_LT(roughness, force);
  for (const std::string m : {"40", "80", "120"}) {
    position(plan,
             "--modes " + m + " --static " + file("runs/rail-quick-uic60").string() + "/rail.static.h5");
    for (const std::string scheme : {"decoupled-zoh", "decoupled-foh", "newmark", "ode45"})
      position(plan, dir + "/m" + m + "." + scheme + ".result.h5");
  }
  position(plan, "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1");
  position(plan, dir + "/check.toml --modes-file " + file("runs/rail-quick-uic60").string() +
                     "/rail.modes.h5 --modes 120 --static");
  const std::size_t table = position(plan, "rail_study.py --dir " + dir + " --modes 120 40 80");
  EXPECT_LT(force, table);
}

// make wheelset-track: FOH and Newmark on the scenario, FOH with the exact non-steady theory on its copy with
// `creep = "exact"`, the Dormand–Prince reference on a copy over WT_REFERENCE_DURATION (quick: the whole
// 50 ms; paper: the first 5 ms of its 1 s), then the summary from all four.
TEST_F(RailPipelineTest, PlansTheCoupledRunWithItsReferenceWindow) {
  const std::string quick = make("-n", "wheelset-track");
  const std::string dir = file("runs/wheelset-quick-wheelset_s1002-on-rail-quick-uic60").string();
  const std::size_t exact = position(quick, "-s " + dir + "/exact.toml --scheme decoupled --hold foh");
  position(quick, "-s " + dir + "/scenario.toml --scheme newmark");
  const std::size_t reference = position(quick, "-s " + dir + "/reference.toml --scheme dormand-prince");
  const std::size_t summary = position(quick, "wheelset_track_summary.py --dir " + dir);
  EXPECT_LT(exact, summary);
  EXPECT_LT(reference, summary);
  position(quick, "uic60.toml exact 0.05 5e-6 > " + dir + "/exact.toml");
  position(quick, "uic60.toml fastsim 0.05 5e-6 > " + dir + "/reference.toml");

  const std::string paper = make("-n CASE=paper", "wheelset-track");
  const std::string paper_dir = file("runs/wheelset-paper-wheelset_s1002-on-rail-paper-uic60").string();
  position(paper, "uic60.toml fastsim 0.005 5e-6 > " + paper_dir + "/reference.toml");
  position(paper, "uic60.toml exact 1.0 5e-6 > " + paper_dir + "/exact.toml");
  position(paper, "uic60.toml fastsim 1.0 5e-6 > " + paper_dir + "/scenario.toml");
}

// make wheelset-track-study: per pair of the two lists (k-th with k-th) a scenario with both mode counts and
// one independent timed run per scheme, the Dormand–Prince run at the pair with the most modes in all (here
// the first, not the last), the table from all of them; no Dormand–Prince run when turned off, as in the
// paper preset.
TEST_F(RailPipelineTest, PlansTheCoupledStudySweep) {
  const std::string plan =
      make("-n WT_STUDY_WHEELSET_MODES=\"24 12\" WT_STUDY_RAIL_MODES=\"80 40\"", "wheelset-track-study");
  const std::string dir = file("runs/wheelset-quick-wheelset_s1002-on-rail-quick-uic60/study").string();
  position(plan, "mode_count = 24\\n[rail]");
  position(plan, "mode_count = 80\\n[roughness]");
  position(plan, "mode_count = 12\\n[rail]");
  for (const std::string run : {"w24-r80", "w12-r40"})
    for (const std::string scheme : {"decoupled-foh", "newmark"})
      position(plan, "-o " + dir + "/" + run + "." + scheme + ".time");
  position(plan, "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /usr/bin/time -f '%e %M'");
  position(plan, dir + "/w24-r80.toml --scheme dormand-prince --rel-tol 1e-8 --abs-tol 1e-14");
  EXPECT_EQ(plan.find("w12-r40.dormand-prince"), std::string::npos) << plan;
  const std::size_t table = position(plan, "wheelset_track_study.py --dir " + dir +
                                               " --wheelset-modes 24 12 --rail-modes 80 40 --dormand-prince");
  EXPECT_LT(position(plan, dir + "/w12-r40.newmark.coupled.h5"), table);

  const std::string paper = make("-n CASE=paper", "wheelset-track-study");
  const std::string paper_dir = file("runs/wheelset-paper-wheelset_s1002-on-rail-paper-uic60/study").string();
  position(paper, paper_dir + "/w8-r40.decoupled-foh.coupled.h5");
  position(paper, paper_dir + "/w400-r2000.newmark.coupled.h5");
  EXPECT_EQ(paper.find("--scheme dormand-prince --rel-tol 1e-8 --abs-tol 1e-14 --overwrite --quiet -o " +
                       paper_dir),
            std::string::npos)
      << "the paper preset runs no Dormand-Prince in the sweep";
  EXPECT_EQ(paper.find("--dormand-prince"), std::string::npos);
}

}  // namespace
}  // namespace railmodal::testing
