// railmodal-mesh-rail end to end: a small mesh with its artifact and .msh, and the one-line error of a bad
// profile, after which no file is written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/artifact.hpp"
#include "mesher/rail_mesh_io.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kTool = std::string(RAILMODAL_BIN_DIR) + "/railmodal-mesh-rail";
const std::string kUic60 = std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml";

struct ToolRun {
  int status;
  std::string errors;
};

ToolRun run(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const int raw = std::system((kTool + " " + args + " 2> " + err.string()).c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

class MeshRailTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mesh_rail_tool_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(MeshRailTool, WritesArtifactAndMsh) {
  const fs::path out = dir_ / "short.mesh.h5";
  const std::string args = "-q -p " + kUic60 + " --section-size 0.03 -L 2 --h0 0.05 --h-outer 0.5 " +
                           "--output-point 0.61 0 0.172 -o " + out.string();
  const ToolRun r = run(dir_, args);
  ASSERT_EQ(r.status, 0) << r.errors;
  EXPECT_TRUE(r.errors.empty()) << r.errors;  // --quiet
  EXPECT_TRUE(fs::exists(dir_ / "short.msh"));
  const railmodal::io::ArtifactReader a(out, "railmodal.rail_mesh", 2, 2);
  EXPECT_EQ(a.header().parameters.at("section-size"), 0.03);
  ASSERT_EQ(a.header().inputs.size(), 1u);
  EXPECT_GT(*a.numeric_attribute("", "min_scaled_jacobian"), 0.0);
  const railmodal::mesher::RailMesh m = railmodal::mesher::read_rail_mesh(out);
  EXPECT_EQ(*a.numeric_attribute("", "element_count"), m.element_count());
  EXPECT_EQ(*a.numeric_attribute("", "dof_count"), m.dof_count());
  // Version 2: the shear coefficients and shear centre of the section (UIC60 at 30 mm, ν = 0.3, within the
  // spread of docs/mesher.md's table), the shear centre on the mirror axis below the centroid.
  EXPECT_EQ(*a.numeric_attribute("", "section_poisson"), 0.3);
  EXPECT_NEAR(*a.numeric_attribute("", "section_kappa_y"), 0.393, 0.005);
  EXPECT_NEAR(*a.numeric_attribute("", "section_kappa_z"), 0.542, 0.005);
  EXPECT_NEAR(*a.numeric_attribute("", "section_shear_centre_y"), 0.0, 1e-9);
  EXPECT_NEAR(*a.numeric_attribute("", "section_shear_centre_z"), 0.0479, 0.001);
  ASSERT_EQ(m.output_nodes.size(), 1);
  EXPECT_DOUBLE_EQ(m.nodes(m.output_nodes[0], 0), 0.6);  // the station nearest to x = 0.61 (0.05 + 0.55)
  EXPECT_EQ(m.nodes(m.output_nodes[0], 2), m.nodes(m.contact_node, 2));
  // An existing artifact is not replaced without --overwrite.
  EXPECT_EQ(run(dir_, args).status, 2);
  EXPECT_EQ(run(dir_, args + " --overwrite").status, 0);
}

TEST_F(MeshRailTool, BadProfileWritesNothing) {
  const fs::path profile = dir_ / "open.toml";
  std::ofstream(profile) << "format = \"railmodal.rail_profile\"\nformat_version = 1\nunits = \"mm\"\n"
                            "check_size = false\nsymmetry = \"none\"\nstart = [0, 0]\nsegments = [\n"
                            "  { type = \"line\", end = [20, 0] },\n"
                            "  { type = \"line\", end = [20, 20], corner = true },\n"
                            "  { type = \"line\", end = [0, 21], corner = true },\n]\n";
  const ToolRun r = run(dir_, "-q -p " + profile.string() + " -o " + (dir_ / "bad.mesh.h5").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.errors.find("railmodal-mesh-rail: error: "), std::string::npos) << r.errors;
  EXPECT_NE(r.errors.find(profile.string() + ": segment 3 (line): the outline is not closed"),
            std::string::npos)
      << r.errors;
  EXPECT_EQ(std::count(r.errors.begin(), r.errors.end(), '\n'), 1) << r.errors;
  EXPECT_FALSE(fs::exists(dir_ / "bad.mesh.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "bad.msh"));
}

// Each probe: one line naming the file and the problem, exit status 2, neither file written.
class MeshRailToolProbe : public MeshRailTool {
 protected:
  void expect_refused(const std::string& profile_text, const std::string& expected) {
    const fs::path profile = dir_ / "probe.toml";
    std::ofstream(profile) << profile_text;
    const ToolRun r = run(dir_, "-q -p " + profile.string() + " -o " + (dir_ / "probe.mesh.h5").string());
    EXPECT_EQ(r.status, 2) << r.errors;
    EXPECT_NE(r.errors.find("railmodal-mesh-rail: error: " + profile.string() + ": " + expected),
              std::string::npos)
        << r.errors;
    EXPECT_EQ(std::count(r.errors.begin(), r.errors.end(), '\n'), 1) << r.errors;
    EXPECT_FALSE(fs::exists(dir_ / "probe.mesh.h5"));
    EXPECT_FALSE(fs::exists(dir_ / "probe.msh"));
  }
  static std::string uic60() {
    std::ifstream in(kUic60);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
};

TEST_F(MeshRailToolProbe, MillimetresInUnitsM) {
  std::string text = uic60();
  text.replace(text.find("units = \"mm\""), 12, "units = \"m\"");
  expect_refused(text,
                 "the section is 172 m tall in units = \"m\"; its coordinates look like millimetres "
                 "(units = \"mm\")");
}

TEST_F(MeshRailToolProbe, MisspeltKey) {
  std::string text = uic60();
  text.replace(text.find("tangency_tolerance_deg"), 22, "tangency_tolerance");
  expect_refused(text,
                 "unknown key 'tangency_tolerance' at the top level (did you mean "
                 "'tangency_tolerance_deg'?)");
}
