// Every stage tool refuses what it cannot honestly compute with, before computing, in one line: a NaN or
// infinity in an artifact (the reader names file, dataset and entry), a number on the command line that is
// not finite or out of range (the option), a TOML value of the wrong type (file, key, found and expected
// type), an input of the wrong kind, an output that cannot be written. Each probe exits non-zero and
// leaves no file behind (neither the output nor a temporary). The small 1D rail's artifacts are made once
// for the suite; each test corrupts its own copy.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/artifact.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Writes `value` over entry `index` (row-major) of a real dataset, or over a root attribute.
void poke(const fs::path& file, const std::string& dataset, hsize_t index, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  ASSERT_GE(d, 0) << dataset;
  const hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank == 0) {
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), 0);
  } else {
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(dims.size()), count(dims.size(), 1);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    for (std::size_t i = dims.size(); i-- > 0;) {
      start[i] = index % dims[i];
      index /= dims[i];
    }
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    const hsize_t one = 1;
    const hid_t memory = H5Screate_simple(1, &one, nullptr);
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, &value), 0);
    H5Sclose(memory);
  }
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

void poke_attribute(const fs::path& file, const std::string& key, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  const hid_t a = H5Aopen(f, key.c_str(), H5P_DEFAULT);
  ASSERT_GE(a, 0) << key;
  EXPECT_GE(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), 0);
  H5Aclose(a);
  H5Fclose(f);
}

class InputGates : public ScratchDirTest {
 protected:
  // mesh -> FE -> 40 modes -> static correction of 10 modes at 50 m/s, and a scenario, once.
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("railmodal-input-gates-" + std::to_string(getpid()));
    fs::create_directories(suite_);
    const std::string d = suite_.string() + "/";
    const auto ok = [&](const std::string& command) {
      const ToolRun r = run_command(command + " --quiet", suite_ / "stderr.txt");
      ASSERT_EQ(r.status, 0) << command << ": " << r.errors;
    };
    ok(tool("railmodal-mesh-beam") + " --length 10 --elements 20 -o " + d + "b.mesh.h5");
    ok(tool("railmodal-assemble") + " --mesh " + d + "b.mesh.h5 -o " + d + "b.fe.h5");
    ok(tool("railmodal-eigs") + " --fe " + d + "b.fe.h5 --modes 40 -o " + d + "b.modes.h5");
    ok(tool("railmodal-static") + " --fe " + d + "b.fe.h5 --modes-file " + d +
       "b.modes.h5 --modes 10 --speed 50 -o " + d + "b.static.h5");
  }
  static void TearDownTestSuite() { fs::remove_all(suite_); }

  // A copy of the suite's artifact `name` in this test's directory (the FE copy keeps its name's bytes, so
  // modes computed from the suite's FE still match it by SHA-256).
  fs::path copy(const std::string& name) const {
    fs::copy_file(suite_ / name, file(name), fs::copy_options::overwrite_existing);
    return file(name);
  }
  static std::string suite(const std::string& name) { return (suite_ / name).string(); }

  ToolRun run(const std::string& name, const std::string& arguments) const {
    return run_command(tool("railmodal-" + name) + " --quiet " + arguments, file("stderr.txt"));
  }

  // `railmodal-<name> <arguments> -o <out>` fails with exit status `status` and one error line holding
  // every fragment; nothing is left under the output's name, and no temporary in the test's directory.
  void expect_refused(const std::string& name, const std::string& arguments,
                      const std::vector<std::string>& fragments, int status = 2,
                      const std::string& out = "") const {
    const std::string output = out.empty() ? file("out.h5").string() : out;
    const std::vector<std::string> before = entries();
    const ToolRun r = run(name, arguments + " -o '" + output + "'");
    EXPECT_EQ(r.status, status) << name << " " << arguments << ": " << r.errors;
    const std::string prefix = "railmodal-" + name + ": error: ";
    EXPECT_EQ(r.errors.rfind(prefix, 0), 0u) << r.errors;
    EXPECT_EQ(r.errors.find('\n'), r.errors.size() - 1) << "not one line: " << r.errors;
    for (const std::string& fragment : fragments)
      EXPECT_NE(r.errors.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << r.errors;
    if (out.empty()) {
      EXPECT_FALSE(fs::exists(output)) << output;
    }
    std::vector<std::string> after = entries();
    std::erase(after, "stderr.txt");
    std::vector<std::string> expected = before;
    std::erase(expected, "stderr.txt");
    std::sort(after.begin(), after.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(after, expected) << "files left behind by " << name << " " << arguments;
  }

  // A railmodal.contact_force artifact: 2001 samples at 1e-5 s of 60 kN, `bad` at sample 17.
  fs::path force_series(double bad) const {
    const fs::path path = file("f.contact.h5");
    io::ArtifactWriter out(path, "railmodal.contact_force", 1, "contact-force", nlohmann::json::object(), {},
                           io::Overwrite::replace);
    out.write("time", Eigen::VectorXd(Eigen::VectorXd::LinSpaced(2001, 0.0, 0.02)), "s");
    Eigen::VectorXd force = Eigen::VectorXd::Constant(2001, 6e4);
    force(17) = bad;
    out.write("force/normal", force, "N");
    out.set_attribute("", "preload", 6e4);
    out.commit();
    return path;
  }

  void write_scenario(const std::string& name, const std::string& text) const {
    write_text(file(name), text);
  }
  static constexpr const char* kConstantScenario =
      "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\n[time]\nend = 0.002\nstep = 1e-5\n";

  // A directory no file can be created in: a read-only one (0555) unless we are root, for whom that is
  // writable; then /sys (sysfs refuses new files even to root). Empty if neither is.
  fs::path unwritable_directory() const {
    const fs::path locked = file("locked");
    fs::create_directory(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    for (const fs::path& candidate : {locked, fs::path("/sys")}) {
      const fs::path probe = candidate / ".railmodal-probe";
      if (std::FILE* f = std::fopen(probe.c_str(), "w")) {
        std::fclose(f);
        fs::remove(probe);
        continue;
      }
      return candidate;
    }
    return {};
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(file("locked"), fs::perms::owner_all, ignored);
    ScratchDirTest::TearDown();
  }

  static inline fs::path suite_;
};

// ---- item 1: non-finite values in artifacts -------------------------------------------------------------

TEST_F(InputGates, EigsNamesANaNOnTheStiffnessDiagonal) {
  const fs::path fe = copy("b.fe.h5");
  // K(3, 3) among the stored entries of column 3.
  hsize_t diagonal = 0;
  {
    // Any version (K's CSC layout is the same in all); closed before the file is written.
    const io::ArtifactReader reader(fe, "railmodal.fe", 1, std::numeric_limits<int>::max());
    const Eigen::VectorXi rows = reader.read_index_vector("matrices/K/indices");
    const Eigen::VectorXi starts = reader.read_index_vector("matrices/K/indptr");
    for (int k = starts(3); k < starts(4); ++k)
      if (rows(k) == 3) diagonal = static_cast<hsize_t>(k);
  }
  poke(fe, "matrices/K/data", diagonal, kNaN);
  expect_refused(
      "eigs", "--fe " + fe.string() + " --modes 10",
      {fe.string(), "matrices/K/data", "nan", "entry " + std::to_string(diagonal), "row 3, column 3"});
  const ToolRun r = run("eigs", "--fe " + fe.string() + " --modes 10 -o " + file("x.h5").string());
  EXPECT_EQ(r.errors.find("mass matrix"), std::string::npos) << r.errors;
}

TEST_F(InputGates, EigsNamesAnInfinityInTheBedConvection) {
  const fs::path fe = copy("b.fe.h5");
  poke(fe, "matrices/Kcw/data", 5, -kInf);
  expect_refused("eigs", "--fe " + fe.string() + " --modes 10", {fe.string(), "matrices/Kcw/data", "-inf"});
}

TEST_F(InputGates, StaticNamesANaNFrequency) {
  const fs::path modes = copy("b.modes.h5");
  poke(modes, "omega", 4, kNaN);
  expect_refused("static", "--fe " + suite("b.fe.h5") + " --modes-file " + modes.string() + " -m 10 -V 50",
                 {modes.string(), "'omega'", "nan", "entry 4"});
}

TEST_F(InputGates, StaticNamesANegativeFrequencyAndDampingRatio) {
  const fs::path modes = copy("b.modes.h5");
  poke(modes, "omega", 2, -1.0);
  expect_refused("static", "--fe " + suite("b.fe.h5") + " --modes-file " + modes.string() + " -m 10 -V 50",
                 {modes.string(), "'omega'", "negative", "entry 2"});
  copy("b.modes.h5");
  poke(modes, "reduced/zeta", 0, -0.01);
  expect_refused("static", "--fe " + suite("b.fe.h5") + " --modes-file " + modes.string() + " -m 10 -V 50",
                 {modes.string(), "'reduced/zeta'", "negative", "entry 0"});
}

TEST_F(InputGates, SolveNamesANaNInTheStaticCorrection) {
  write_scenario("s.toml", kConstantScenario);
  const fs::path correction = copy("b.static.h5");
  poke(correction, "residual_flexibility/contact", 0, kNaN);
  const std::string model = "--scenario " + file("s.toml").string() + " --modes-file " + suite("b.modes.h5") +
                            " --modes 10 --static " + correction.string();
  expect_refused("solve", model, {correction.string(), "residual_flexibility/contact", "nan"});
  copy("b.static.h5");
  poke_attribute(correction, "speed", kNaN);
  expect_refused("solve", model, {correction.string(), "attribute 'speed'", "nan"});
}

TEST_F(InputGates, SolveNamesANaNInTheForceSeries) {
  const fs::path series = force_series(kNaN);
  write_scenario("series.toml",
                 "speed = 50\n[load]\ntype = \"series\"\nfile = \"f.contact.h5\"\n"
                 "direction = [-1.0]\n[time]\nend = 0.02\nstep = 1e-5\n");
  expect_refused(
      "solve",
      "--scenario " + file("series.toml").string() + " --modes-file " + suite("b.modes.h5") + " --modes 10",
      {series.string(), "force/normal", "nan", "entry 17"});
}

// ---- item 1: numbers on the command line ------------------------------------------------------------------

TEST_F(InputGates, EveryNumericOptionIsFiniteAndInRange) {
  const std::string fe = suite("b.fe.h5"), modes = suite("b.modes.h5"), correction = suite("b.static.h5");
  write_scenario("s.toml", kConstantScenario);
  const std::string scenario = "--scenario " + file("s.toml").string() + " --modes-file " + modes;
  expect_refused("roughness", "--length 10 --dx 1e-3 --level-offset nan",
                 {"--level-offset", "nan", "finite"});
  expect_refused("roughness", "--length 10 --dx 1e-3 --contact-filter inf", {"--contact-filter", "inf"});
  expect_refused("roughness", "--length nan --dx 1e-3", {"--length", "nan"});
  expect_refused("eigs", "--fe " + fe + " --modes 10 --modal-damping inf", {"--modal-damping", "inf"});
  expect_refused("eigs", "--fe " + fe + " --modes 10 --modal-damping -0.1", {"--modal-damping", "-0.1"});
  expect_refused("eigs", "--fe " + fe + " --max-frequency nan", {"--max-frequency", "nan"});
  expect_refused("solve", scenario + " --max-condition nan", {"--max-condition", "nan"});
  expect_refused("solve", scenario + " --scheme dormand-prince --rel-tol inf", {"--rel-tol", "inf"});
  expect_refused("static", "--fe " + fe + " --modes-file " + modes + " -m 10 -V -50", {"--speed", "-50"});
  expect_refused("static", "--fe " + fe + " --modes-file " + modes + " -m 10 -V nan", {"--speed", "nan"});
  expect_refused("beam-analytic", "--fe " + fe + " --speed -1", {"--speed", "-1"});
  expect_refused("beam-analytic", "--fe " + fe + " --speed 50 --load nan", {"--load", "nan"});
  expect_refused("contact-force",
                 "--modes-file " + modes + " --static " + correction + " --roughness x.h5 --speed -50",
                 {"--speed", "-50"});
  expect_refused("contact-force", "--modes-file " + modes + " --roughness x.h5 --wheel-transverse-radius nan",
                 {"--wheel-transverse-radius", "nan"});
  expect_refused("assemble", "--mesh " + suite("b.mesh.h5") + " --young inf", {"--young", "inf"});
  expect_refused("assemble", "--mesh " + suite("b.mesh.h5") + " --bed-damping nan", {"--bed-damping", "nan"});
  expect_refused("mesh-beam", "--length inf", {"--length", "inf"});
  expect_refused("mesh-beam", "--output-x 0 nan", {"--output-x", "nan"});
  expect_refused("mesh-rail", "-p profile.toml --output-point 0 nan 0", {"--output-point", "nan"});
  expect_refused("mesh-rail", "-p profile.toml --graded-fraction 1.5", {"--graded-fraction", "1.5"});
}

TEST_F(InputGates, IntegerOptionsSayWhatTheyNeed) {
  const std::string fe = suite("b.fe.h5"), modes = suite("b.modes.h5");
  write_scenario("s.toml", kConstantScenario);
  // No numeric_limits range printed: the 300 digits of DBL_MAX began "1797693".
  const auto no_limits = [&](const std::string& name, const std::string& arguments,
                             const std::vector<std::string>& fragments) {
    expect_refused(name, arguments, fragments);
    const ToolRun r = run(name, arguments + " -o " + file("x.h5").string());
    EXPECT_EQ(r.errors.find("1797693"), std::string::npos) << r.errors;
    EXPECT_LT(r.errors.size(), 200u) << r.errors;
  };
  no_limits("eigs", "--fe " + fe + " -m -1", {"--modes", "-1", "must be a positive integer"});
  no_limits("solve", "--scenario " + file("s.toml").string() + " --modes-file " + modes + " -m -1",
            {"--modes", "-1", "must be a non-negative integer"});
  no_limits("contact-force", "--modes-file " + modes + " --roughness x.h5 -m -1",
            {"--modes", "must be a non-negative integer"});
  no_limits("static", "--fe " + fe + " --modes-file " + modes + " -m 0 -V 50",
            {"--modes", "must be a positive integer"});
  no_limits("roughness", "--length 10 --dx 1e-3 --seed -3", {"--seed", "must be a non-negative integer"});
  no_limits("mesh-beam", "--elements 2.5", {"--elements", "must be a positive integer"});
}

// ---- item 10: the output checked before computing ------------------------------------------------------

TEST_F(InputGates, SolveAndRoughnessCheckTheOutputFirst) {
  // The inputs are bad too (a missing scenario, a spacing too coarse for the spectrum): the output is
  // what is reported, so it was checked before them.
  write_text(file("taken.h5"), "mine");
  expect_refused("solve", "--scenario missing.toml --modes-file " + suite("b.modes.h5"),
                 {file("taken.h5").string(), "exists", "--overwrite"}, 2, file("taken.h5").string());
  expect_refused("roughness", "--length 10 --dx 0.1", {file("taken.h5").string(), "exists"}, 2,
                 file("taken.h5").string());
  EXPECT_EQ(read_text(file("taken.h5")), "mine");
  const std::string nowhere = file("no/such/dir/r.h5").string();
  expect_refused("solve", "--scenario missing.toml --modes-file " + suite("b.modes.h5"),
                 {nowhere, "does not exist"}, 2, nowhere);
  expect_refused("roughness", "--length 10 --dx 0.1", {nowhere, "does not exist"}, 2, nowhere);
}

TEST_F(InputGates, EmptyOutputNameIsRefusedByEveryTool) {
  for (const auto& [name, arguments] : std::vector<std::pair<std::string, std::string>>{
           {"mesh-beam", ""},
           {"roughness", "--length 10 --dx 1e-3"},
           {"eigs", "--fe " + suite("b.fe.h5") + " --modes 5"},
           {"solve", "--scenario missing.toml --fe " + suite("b.fe.h5")}}) {
    const ToolRun r = run(name, arguments + " -o ''");
    EXPECT_EQ(r.status, 2) << name << ": " << r.errors;
    EXPECT_NE(r.errors.find("output file name is empty"), std::string::npos) << name << ": " << r.errors;
  }
}

TEST_F(InputGates, AReadOnlyDirectoryIsNamedBeforeComputing) {
  const fs::path locked = unwritable_directory();
  if (locked.empty()) GTEST_SKIP() << "no unwritable directory here";
  const std::string out = (locked / "r.h5").string();
  write_scenario("s.toml", kConstantScenario);
  for (const auto& [name, arguments] : std::vector<std::pair<std::string, std::string>>{
           {"solve", "--scenario " + file("s.toml").string() + " --modes-file " + suite("b.modes.h5")},
           {"roughness", "--length 10 --dx 1e-3"},
           {"mesh-beam", ""},
           {"static", "--fe " + suite("b.fe.h5") + " --modes-file " + suite("b.modes.h5") + " -m 10 -V 50"}})
    expect_refused(name, arguments, {out, "directory '" + locked.string() + "' is not writable"}, 2, out);
  // Item 11: railmodal-export-modes says so too, not "gmsh could not write the mesh".
  const std::string msh = (locked / "modes.msh").string();
  expect_refused("export-modes", "--mesh rail.mesh.h5 --modes-file rail.modes.h5 --modes 2",
                 {msh, "is not writable"}, 2, msh);
}

// ---- item 11: messages -----------------------------------------------------------------------------------

TEST_F(InputGates, AScenarioValueOfTheWrongTypeSaysWhatWasFound) {
  const std::string model = " --modes-file " + suite("b.modes.h5");
  write_scenario("type.toml",
                 "speed = 50\n[load]\ntype = 1\nforce = [-1e4]\n[time]\nend = 0.002\nstep = 1e-5\n");
  expect_refused("solve", "--scenario " + file("type.toml").string() + model,
                 {file("type.toml").string(), "'load.type'", "must be a string", "found integer 1"});
  write_scenario("speed.toml",
                 "speed = \"fast\"\n[load]\ntype = \"constant\"\nforce = [-1e4]\n"
                 "[time]\nend = 0.002\nstep = 1e-5\n");
  expect_refused("solve", "--scenario " + file("speed.toml").string() + model,
                 {"'speed'", "number", "found string 'fast'"});
  write_scenario("end.toml",
                 "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\n"
                 "[time]\nend = true\nstep = 1e-5\n");
  expect_refused("solve", "--scenario " + file("end.toml").string() + model,
                 {"'time.end'", "must be a number", "found boolean true"});
  write_scenario("force.toml",
                 "speed = 50\n[load]\ntype = \"constant\"\nforce = [\"-1e4\"]\n"
                 "[time]\nend = 0.002\nstep = 1e-5\n");
  expect_refused("solve", "--scenario " + file("force.toml").string() + model,
                 {"entry 0 of 'load.force'", "found string '-1e4'"});
}

TEST_F(InputGates, AnArtifactOfTheWrongKindNamesTheOption) {
  expect_refused("static",
                 "--fe " + suite("b.modes.h5") + " --modes-file " + suite("b.modes.h5") + " -m 10 -V 50",
                 {"'" + suite("b.modes.h5") + "' is a railmodal.modes artifact; --fe expects railmodal.fe"});
  expect_refused("static",
                 "--fe " + suite("b.fe.h5") + " --modes-file " + suite("b.static.h5") + " -m 10 -V 50",
                 {"is a railmodal.static artifact; --modes-file expects railmodal.modes"});
  write_scenario("s.toml", kConstantScenario);
  expect_refused("solve",
                 "--scenario " + file("s.toml").string() + " --modes-file " + suite("b.modes.h5") +
                     " --static " + suite("b.fe.h5"),
                 {"is a railmodal.fe artifact; --static expects railmodal.static"});
}

}  // namespace
}  // namespace railmodal::testing
