// Uniform cyclic beam mesh and its artifact railmodal.beam_mesh.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"

namespace railmodal::mesher {
namespace {

TEST(BeamMesh, UniformCyclicMeshStartsAtMinusHalfLengthWithContactAtZero) {
  const BeamMesh mesh = uniform_cyclic_mesh(42.0, 100);
  ASSERT_EQ(mesh.node_count(), 100);  // cyclic: node 100 would be node 0
  ASSERT_EQ(mesh.element_count(), 100);
  EXPECT_TRUE(mesh.cyclic);
  EXPECT_EQ(mesh.length, 42.0);
  EXPECT_NEAR(mesh.x(0), -21.0, 1e-14);
  EXPECT_EQ(mesh.x(mesh.contact_node), 0.0);  // exactly
  EXPECT_EQ(mesh.contact_node, 50);
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) {
    EXPECT_NEAR(mesh.element_length(e), 0.42, 1e-13) << "element " << e;
  }
  // The closing element joins the last node to node 0 across x = ±L/2.
  EXPECT_EQ(mesh.elements(99, 0), 99);
  EXPECT_EQ(mesh.elements(99, 1), 0);
}

TEST(BeamMesh, RejectsBadSizes) {
  EXPECT_THROW(uniform_cyclic_mesh(42.0, 0), InputError);
  EXPECT_THROW(uniform_cyclic_mesh(42.0, 7), InputError);  // no node at x = 0
  EXPECT_THROW(uniform_cyclic_mesh(0.0, 10), InputError);
  EXPECT_THROW(uniform_cyclic_mesh(-1.0, 10), InputError);
}

TEST(BeamMesh, OutputPositionsSnapToNearestNodes) {
  const BeamMesh mesh = uniform_cyclic_mesh(10.0, 10);  // nodes at −5, −4, ..., 4
  const Eigen::VectorXi nodes = nearest_nodes(mesh, {0.0, 1.3, -2.6, -5.0});
  ASSERT_EQ(nodes.size(), 4);
  EXPECT_EQ(mesh.x(nodes(0)), 0.0);
  EXPECT_EQ(mesh.x(nodes(1)), 1.0);
  EXPECT_EQ(mesh.x(nodes(2)), -3.0);
  EXPECT_EQ(mesh.x(nodes(3)), -5.0);
  EXPECT_THROW(nearest_nodes(mesh, {5.5}), InputError);
}

class BeamMeshArtifact : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("railmodal-mesher-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(BeamMeshArtifact, RoundTrip) {
  BeamMesh mesh = uniform_cyclic_mesh(42.0, 100);
  mesh.output_nodes = nearest_nodes(mesh, {-1.0, 2.0});
  const auto path = dir_ / "beam.mesh.h5";
  {
    io::ArtifactWriter writer(path, kBeamMeshSchema, kBeamMeshSchemaVersion, "mesh-beam", {}, {},
                              io::Overwrite::refuse);
    write_beam_mesh(mesh, writer);
    writer.commit();
  }
  const BeamMesh read = read_beam_mesh(path);
  EXPECT_EQ(read.x, mesh.x);
  EXPECT_EQ(read.elements, mesh.elements);
  EXPECT_EQ(read.contact_node, mesh.contact_node);
  EXPECT_EQ(read.output_nodes, mesh.output_nodes);
  EXPECT_EQ(read.length, mesh.length);
  EXPECT_EQ(read.cyclic, mesh.cyclic);
}

TEST_F(BeamMeshArtifact, RejectsAnotherSchema) {
  const auto path = dir_ / "other.h5";
  {
    io::ArtifactWriter writer(path, "railmodal.fe", 1, "assemble", {}, {}, io::Overwrite::refuse);
    writer.commit();
  }
  EXPECT_THROW(read_beam_mesh(path), InputError);
}

TEST_F(BeamMeshArtifact, RejectsANodeIndexOutOfRange) {
  BeamMesh mesh = uniform_cyclic_mesh(4.0, 4);
  mesh.elements(2, 1) = 9;
  const auto path = dir_ / "bad.mesh.h5";
  {
    io::ArtifactWriter writer(path, kBeamMeshSchema, kBeamMeshSchemaVersion, "mesh-beam", {}, {},
                              io::Overwrite::refuse);
    write_beam_mesh(mesh, writer);
    writer.commit();
  }
  try {
    read_beam_mesh(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("elements/second_node"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace railmodal::mesher
