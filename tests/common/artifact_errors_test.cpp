// Every way the reader refuses a file or dataset: an InputError whose one-line
// message names the file (and dataset) and the problem, with nothing of
// HDF5's own error stack on stderr.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <unistd.h>

#include <cmath>
#include <functional>
#include <limits>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "scratch_dir.hpp"

namespace railmodal::io {
namespace {

using railmodal::testing::ScratchDirTest;

class ReaderErrorTest : public ScratchDirTest {
 protected:
  std::filesystem::path artifact() const { return file("beam.fe.h5"); }

  void write_fe(int version = 1) const {
    ArtifactWriter out(artifact(), "railmodal.fe", version, "assemble", {}, {}, Overwrite::refuse);
    out.write("real", Eigen::MatrixXd::Ones(10, 9), "N/m");
    out.write("complex", Eigen::MatrixXcd::Ones(2, 2), "1");
    out.write("vector", Eigen::VectorXd::Ones(4), "m");
    out.write("ids", Eigen::VectorXi::Ones(4), "index");
    out.write("sparse", Eigen::SparseMatrix<double>(3, 3), "kg");
    out.commit();
  }
  ArtifactReader fe() const { return ArtifactReader(artifact(), "railmodal.fe", 1, 1); }

  // Runs `action`, expects an InputError whose message holds every fragment,
  // and that stderr stayed silent.
  static void expect_input_error(const std::function<void()>& action,
                                 const std::vector<std::string>& fragments) {
    ::testing::internal::CaptureStderr();
    std::string message;
    try {
      action();
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    ASSERT_FALSE(message.empty()) << "no InputError";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << message;
  }
};

TEST_F(ReaderErrorTest, MissingFile) {
  expect_input_error([&] { fe(); }, {"'" + artifact().string() + "'", "does not exist"});
}

TEST_F(ReaderErrorTest, DirectoryInsteadOfFile) {
  expect_input_error([&] { ArtifactReader(dir_, "railmodal.fe", 1, 1); }, {dir_.string(), "is a directory"});
}

TEST_F(ReaderErrorTest, NotAnHdf5File) {
  write_text(artifact(), "node,x\n0,0.0\n");
  expect_input_error([&] { fe(); }, {artifact().string(), "is not an HDF5 file"});
}

TEST_F(ReaderErrorTest, Hdf5FileWithoutSchema) {
  H5Fclose(H5Fcreate(artifact().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  expect_input_error([&] { fe(); }, {artifact().string(), "'schema'", "not a railmodal artifact"});
}

TEST_F(ReaderErrorTest, OtherSchema) {
  write_fe();
  expect_input_error(
      [&] { ArtifactReader(artifact(), "railmodal.modes", 1, 1); },
      {"file '" + artifact().string() + "' is a railmodal.fe artifact, expected railmodal.modes"});
}

TEST_F(ReaderErrorTest, VersionOutsideTheSupportedRange) {
  write_fe(3);
  expect_input_error([&] { ArtifactReader(artifact(), "railmodal.fe", 1, 2); },
                     {artifact().string(), "version 3", "versions 1 to 2"});
  expect_input_error([&] { ArtifactReader(artifact(), "railmodal.fe", 4, 4); },
                     {artifact().string(), "version 3", "supports version 4"});
  EXPECT_NO_THROW(ArtifactReader(artifact(), "railmodal.fe", 3, 3));
}

TEST_F(ReaderErrorTest, MissingDataset) {
  write_fe();
  const ArtifactReader in = fe();
  const std::string file_name = "'" + artifact().string() + "'";
  expect_input_error([&] { in.read_matrix("matrices/M"); }, {file_name, "dataset 'matrices/M'", "no such"});
  expect_input_error([&] { in.read_sparse("nothing"); }, {file_name, "dataset 'nothing'"});
  expect_input_error([&] { in.units("nothing"); }, {file_name, "dataset 'nothing'"});
}

TEST_F(ReaderErrorTest, ShapeMismatch) {
  write_fe();
  const ArtifactReader in = fe();
  expect_input_error([&] { in.read_matrix("real", 10, 10); },
                     {artifact().string(), "dataset 'real'", "expected 10 x 10, found 10 x 9"});
  expect_input_error([&] { in.read_matrix("real", 9, -1); },
                     {"dataset 'real'", "expected 9 x any, found 10 x 9"});
  expect_input_error([&] { in.read_vector("vector", 5); },
                     {"dataset 'vector'", "expected 5 entries, found 4"});
  expect_input_error([&] { in.read_index_vector("ids", 3); },
                     {"dataset 'ids'", "expected 3 entries, found 4"});
  expect_input_error([&] { in.read_sparse("sparse", 3, 4); },
                     {"dataset 'sparse'", "expected 3 x 4, found 3 x 3"});
  expect_input_error([&] { in.read_columns("real", 5, 5); },
                     {"dataset 'real'", "columns [5, 10) requested, 9 stored"});
}

TEST_F(ReaderErrorTest, RealVersusComplex) {
  write_fe();
  const ArtifactReader in = fe();
  expect_input_error([&] { in.read_complex_matrix("real"); },
                     {"dataset 'real'", "is real, expected complex"});
  expect_input_error([&] { in.read_matrix("complex"); }, {"dataset 'complex'", "is complex, expected real"});
  expect_input_error([&] { in.read_index_vector("vector"); },
                     {"dataset 'vector'", "is real, expected integer"});
}

TEST_F(ReaderErrorTest, WrongRankOrKind) {
  write_fe();
  const ArtifactReader in = fe();
  expect_input_error([&] { in.read_matrix("vector"); },
                     {"dataset 'vector'", "is a vector (rank 1), expected a matrix (rank 2)"});
  expect_input_error([&] { in.read_vector("real"); },
                     {"dataset 'real'", "is a matrix (rank 2), expected a vector"});
  expect_input_error([&] { in.read_scalar("vector"); }, {"dataset 'vector'", "expected a scalar"});
  expect_input_error([&] { in.read_matrix("sparse"); },
                     {"dataset 'sparse'", "is a group, expected a dataset"});
  expect_input_error([&] { in.read_sparse("real"); }, {"dataset 'real'", "expected a sparse matrix group"});
}

TEST_F(ReaderErrorTest, MissingUnits) {
  write_fe();  // the root group carries no units
  expect_input_error([&] { fe().units(""); }, {artifact().string(), "no 'units' attribute"});
}

// Malformed CSC groups (e.g. written by hand): each inconsistency named.
class SparseValidationTest : public ReaderErrorTest {
 protected:
  void write_csc(const Eigen::VectorXi& indices, const Eigen::VectorXi& indptr) const {
    ArtifactWriter out(artifact(), "railmodal.fe", 1, "assemble", {}, {}, Overwrite::replace);
    out.write("K/data", Eigen::VectorXd::Ones(indices.size()).eval(), "N/m");
    out.write("K/indices", indices, "index");
    out.write("K/indptr", indptr, "index");
    out.write("K/shape", (Eigen::VectorXi(2) << 3, 2).finished(), "1");
    out.commit();
  }
};

TEST_F(SparseValidationTest, RowIndexOutOfRange) {
  write_csc((Eigen::VectorXi(2) << 0, 3).finished(), (Eigen::VectorXi(3) << 0, 1, 2).finished());
  expect_input_error([&] { fe().read_sparse("K"); },
                     {"dataset 'K/indices'", "row index 3 out of range for 3 rows"});
}

TEST_F(SparseValidationTest, IndptrNotEndingAtNnz) {
  write_csc((Eigen::VectorXi(2) << 0, 1).finished(), (Eigen::VectorXi(3) << 0, 1, 1).finished());
  expect_input_error([&] { fe().read_sparse("K"); }, {"dataset 'K/indptr'", "from 0 to nnz = 2"});
}

TEST_F(SparseValidationTest, IndptrDecreasing) {
  write_csc((Eigen::VectorXi(2) << 0, 1).finished(), (Eigen::VectorXi(3) << 0, 3, 2).finished());
  expect_input_error([&] { fe().read_sparse("K"); }, {"dataset 'K/indptr'", "decreases at column 1"});
}

TEST_F(SparseValidationTest, IndptrOfWrongLength) {
  write_csc((Eigen::VectorXi(2) << 0, 1).finished(), (Eigen::VectorXi(2) << 0, 2).finished());
  expect_input_error([&] { fe().read_sparse("K"); }, {"dataset 'K/indptr'", "expected 3 entries, found 2"});
}

// Every real or complex value read is finite, else an InputError naming file, dataset and entry; a dataset
// whose schema allows an infinity is read with NonFinite::allow.
class NonFiniteTest : public ReaderErrorTest {
 protected:
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  static constexpr double inf = std::numeric_limits<double>::infinity();

  void write_bad() const {
    ArtifactWriter out(artifact(), "railmodal.fe", 1, "assemble", {}, {}, Overwrite::refuse);
    Eigen::MatrixXd dense = Eigen::MatrixXd::Ones(4, 3);
    dense(2, 1) = nan;
    out.write("dense", dense, "1");
    Eigen::MatrixXcd complex = Eigen::MatrixXcd::Ones(2, 2);
    complex(1, 0) = {1.0, -inf};
    out.write("complex", complex, "1");
    Eigen::VectorXd vector = Eigen::VectorXd::Ones(5);
    vector(3) = inf;
    out.write("vector", vector, "1");
    Eigen::SparseMatrix<double> sparse(3, 3);
    sparse.insert(0, 0) = 1.0;
    sparse.insert(2, 1) = nan;
    sparse.insert(1, 2) = 2.0;
    out.write("sparse", sparse, "1");
    out.write_scalar("scalar", -inf, "1");
    Eigen::MatrixXd shapes = Eigen::MatrixXd::Ones(6, 40);
    shapes(4, 35) = nan;
    out.write_compressed("shapes", shapes, "1");
    out.set_attribute("", "speed", nan);
    out.commit();
  }
};

TEST_F(NonFiniteTest, EveryReadNamesTheDatasetAndTheEntry) {
  write_bad();
  const ArtifactReader in = fe();
  const std::string name = "file '" + artifact().string() + "'";
  expect_input_error([&] { in.read_matrix("dense"); },
                     {name, "dataset 'dense'", "non-finite value nan at entry 7 (row 2, column 1)"});
  expect_input_error([&] { in.read_complex_matrix("complex"); },
                     {"dataset 'complex'", "-inf", "(row 1, column 0, imaginary part)"});
  expect_input_error([&] { in.read_vector("vector"); }, {"dataset 'vector'", "inf at entry 3"});
  expect_input_error([&] { in.read_sparse("sparse"); },
                     {"dataset 'sparse/data'", "nan at entry 1 (row 2, column 1)"});
  expect_input_error([&] { in.read_scalar("scalar"); }, {"dataset 'scalar'", "-inf"});
  expect_input_error([&] { in.read_columns("shapes", 32, 8); },
                     {"dataset 'shapes'", "nan", "(row 4, column 35)"});
  expect_input_error([&] { in.numeric_attribute("", "speed"); }, {name, "attribute 'speed' is nan"});
  // Only the columns read are checked: the leading 32 are sound.
  EXPECT_EQ(in.read_columns("shapes", 0, 32).sum(), 6.0 * 32);
}

TEST_F(NonFiniteTest, AllowReadsTheValuesAsStored) {
  write_bad();
  const ArtifactReader in = fe();
  EXPECT_TRUE(std::isnan(in.read_matrix("dense", -1, -1, NonFinite::allow)(2, 1)));
  EXPECT_EQ(in.read_complex_matrix("complex", -1, -1, NonFinite::allow)(1, 0).imag(), -inf);
  EXPECT_EQ(in.read_vector("vector", -1, NonFinite::allow)(3), inf);
  EXPECT_TRUE(std::isnan(in.read_sparse("sparse", -1, -1, NonFinite::allow).coeff(2, 1)));
  EXPECT_EQ(in.read_scalar("scalar", NonFinite::allow), -inf);
  EXPECT_TRUE(std::isnan(in.read_columns("shapes", 32, 8, NonFinite::allow)(4, 3)));
  EXPECT_TRUE(std::isnan(*in.numeric_attribute("", "speed", NonFinite::allow)));
}

// check_destination, which every tool calls before computing: every reason an output cannot be written.
TEST_F(ReaderErrorTest, DestinationEmptyMissingDirectoryOrNotWritable) {
  expect_input_error([&] { check_destination("", Overwrite::replace); }, {"output file name is empty"});
  expect_input_error([&] { check_destination(file("none/x.h5"), Overwrite::replace); },
                     {file("none/x.h5").string(), "does not exist"});
  expect_input_error([&] { check_destination(dir_.string() + "/", Overwrite::replace); }, {"is a directory"});
  // A read-only directory: 0555, or, for root (who may write there), /sys.
  const std::filesystem::path locked = file("locked");
  std::filesystem::create_directory(locked);
  std::filesystem::permissions(locked,
                               std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const bool root = geteuid() == 0;
  const std::filesystem::path readonly = root ? std::filesystem::path("/sys") : locked;
  if (std::filesystem::is_directory(readonly)) {
    expect_input_error(
        [&] { check_destination(readonly / "x.h5", Overwrite::replace); },
        {(readonly / "x.h5").string(), "directory '" + readonly.string() + "' is not writable"});
  }
  std::filesystem::permissions(locked, std::filesystem::perms::owner_all);
  // A writable directory: nothing is left of the probe.
  EXPECT_NO_THROW(check_destination(file("x.h5"), Overwrite::refuse));
  EXPECT_EQ(entries(), std::vector<std::string>{"locked"});
}

TEST_F(ReaderErrorTest, RequireSchemaNamesTheOption) {
  write_fe();
  expect_input_error(
      [&] { require_schema(artifact(), "railmodal.modes", "--modes-file"); },
      {"'" + artifact().string() + "' is a railmodal.fe artifact; --modes-file expects railmodal.modes"});
  EXPECT_NO_THROW(require_schema(artifact(), "railmodal.fe", "--fe"));
  expect_input_error([&] { require_schema(file("none.h5"), "railmodal.fe", "--fe"); }, {"does not exist"});
}

}  // namespace
}  // namespace railmodal::io
