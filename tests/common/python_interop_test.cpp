// The artifact layout as Python sees it: a file written here is checked by
// h5py + scipy (tests/common/h5py_interop.py check), and a file written by
// h5py + scipy is read here. Skipped where Debian's Python with h5py and
// scipy is absent. Expected values are the closed forms of the script.
#include <gtest/gtest.h>

#include <cstdlib>

#include "common/artifact.hpp"
#include "scratch_dir.hpp"

namespace railmodal::io {
namespace {

using railmodal::testing::ScratchDirTest;

const std::string kPython = "/usr/bin/python3";
const std::string kScript = std::string(RAILMODAL_SOURCE_DIR) + "/tests/common/h5py_interop.py";

bool python_with_h5py() {
  return std::system((kPython + " -c 'import h5py, scipy.sparse' >/dev/null 2>&1").c_str()) == 0;
}

int run_script(const std::string& mode, const std::filesystem::path& file) {
  return std::system((kPython + " '" + kScript + "' " + mode + " '" + file.string() + "'").c_str());
}

Eigen::MatrixXd dense() {
  Eigen::MatrixXd m(3, 4);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) m(i, j) = 10.0 * i + j;
  return m;
}

Eigen::MatrixXcd complex_matrix() {
  Eigen::MatrixXcd m(2, 3);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = std::complex<double>(i + 1, j - 1);
  return m;
}

Eigen::SparseMatrix<double> sparse() {
  Eigen::SparseMatrix<double> s(5, 4);
  s.insert(0, 0) = -2.0;
  s.insert(4, 0) = 1.5;
  s.insert(1, 1) = 3.0;
  s.insert(2, 3) = 1e-9;
  s.insert(4, 3) = 7.0;
  s.makeCompressed();
  return s;
}

Eigen::MatrixXd compressed() {
  Eigen::MatrixXd m(40, 70);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 70; ++j) m(i, j) = i - 0.5 * j;
  return m;
}

class PythonInteropTest : public ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    if (!python_with_h5py()) GTEST_SKIP() << kPython << " with h5py and scipy not available";
  }
};

TEST_F(PythonInteropTest, H5pyAndScipyReadWhatTheWriterWrote) {
  const std::filesystem::path path = file("cpp.h5");
  {
    ArtifactWriter out(path, "railmodal.test", 1, "test", {{"modes", 40}}, {}, Overwrite::refuse);
    out.write("dense", dense(), "N/m");
    out.write("complex", complex_matrix(), "1");
    out.write("sparse", sparse(), "kg");
    out.write("ids", (Eigen::VectorXi(3) << 3, -1, 7).finished(), "index");
    out.write_scalar("scalar", 2.5, "m/s");
    out.write_compressed("shapes", compressed(), "1");
    out.set_attribute("", "length", 42.0);
    out.set_attribute("", "n_dofs", 202LL);
    out.commit();
  }
  EXPECT_EQ(run_script("check", path), 0);
}

TEST_F(PythonInteropTest, ReaderReadsWhatH5pyAndScipyWrote) {
  const std::filesystem::path path = file("python.h5");
  ASSERT_EQ(run_script("write", path), 0);
  const ArtifactReader in(path, "railmodal.test", 1, 1);
  EXPECT_EQ(in.header().parameters, nlohmann::json({{"modes", 40}}));
  EXPECT_TRUE(in.header().inputs.empty());
  EXPECT_EQ(in.string_attribute("", "fixed"), "fixed-length text");
  EXPECT_EQ(in.read_matrix("dense", 3, 4), dense());
  EXPECT_EQ(in.read_complex_matrix("complex", 2, 3), complex_matrix());
  EXPECT_EQ(Eigen::MatrixXd(in.read_sparse("sparse", 5, 4)), Eigen::MatrixXd(sparse()));
  EXPECT_EQ(in.read_index_vector("ids"), (Eigen::VectorXi(3) << 3, -1, 7).finished());
  EXPECT_EQ(in.read_scalar("scalar"), 2.5);
  EXPECT_EQ(in.read_columns("shapes", 10, 20), compressed().middleCols(10, 20));
}

}  // namespace
}  // namespace railmodal::io
