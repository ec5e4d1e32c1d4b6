// The 1D stage tools run as a user runs them (RAILMODAL_BIN_DIR), through
// artifact files: mesh-beam -> assemble -> eigs -> static, and beam-analytic.
// Each artifact is read back with the library and compared with the same
// computation in memory; each tool rejects one bad input with a one-line
// error and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "common/artifact.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/moving_load_closed_form.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"

namespace railmodal::modal {
namespace {

namespace fs = std::filesystem;

constexpr double kSpeed = 83.333;

class ModalTools : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("railmodal-modal-tools-" + std::to_string(getpid()));
    fs::create_directories(dir_);
    ASSERT_EQ(run("mesh-beam", "--length 42 --elements 100 --output-x -1 1 -o " + path("beam.mesh.h5")), 0);
    ASSERT_EQ(run("assemble", "--mesh " + path("beam.mesh.h5") + " -o " + path("beam.fe.h5")), 0);
    ASSERT_EQ(run("eigs", "--fe " + path("beam.fe.h5") + " --modes 200 -o " + path("beam.modes.h5")), 0);
    ASSERT_EQ(run("static", "--fe " + path("beam.fe.h5") + " --modes-file " + path("beam.modes.h5") +
                                " --modes 50 --speed 83.333 -o " + path("beam.static.h5")),
              0);
    ASSERT_EQ(
        run("beam-analytic", "--fe " + path("beam.fe.h5") + " --speed 83.333 --load -56.1e3 --points 41 -o " +
                                 path("beam.analytic.h5")),
        0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  // Exit status of `railmodal-<tool> --quiet <arguments>`; stderr kept in last_error().
  static int run(const std::string& tool, const std::string& arguments) {
    const std::string command = std::string(RAILMODAL_BIN_DIR) + "/railmodal-" + tool + " --quiet " +
                                arguments + " 2> " + path("stderr.txt");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string last_error() {
    std::ifstream in(path("stderr.txt"));
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // A bad input: exit status 2 (InputError), an error line naming `culprit`, no artifact.
  static void expect_rejected(const std::string& tool, const std::string& arguments,
                              const std::string& culprit) {
    fs::remove(path("rejected.h5"));
    EXPECT_EQ(run(tool, arguments + " -o " + path("rejected.h5")), 2) << tool << " " << arguments;
    const std::string error = last_error();
    EXPECT_NE(error.find("railmodal-" + tool + ": error: "), std::string::npos) << error;
    EXPECT_NE(error.find(culprit), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(path("rejected.h5")));
  }

  static fs::path dir_;
};
fs::path ModalTools::dir_;

mesher::BeamMesh expected_mesh() {
  mesher::BeamMesh mesh = mesher::uniform_cyclic_mesh(42.0, 100);
  mesh.output_nodes = mesher::nearest_nodes(mesh, {-1.0, 1.0});
  return mesh;
}

TEST_F(ModalTools, MeshAndFeArtifactsHoldTheInMemoryModel) {
  const mesher::BeamMesh mesh = mesher::read_beam_mesh(path("beam.mesh.h5"));
  const mesher::BeamMesh expected = expected_mesh();
  EXPECT_EQ(mesh.x, expected.x);
  EXPECT_EQ(mesh.elements, expected.elements);
  EXPECT_EQ(mesh.output_nodes, expected.output_nodes);

  const FeModel fe = read_fe_model(path("beam.fe.h5"));
  const FeModel in_memory = assemble_beam(expected, BeamProperties{});
  for (auto [read, made] : {std::pair{&fe.M, &in_memory.M},
                            {&fe.K, &in_memory.K},
                            {&fe.G, &in_memory.G},
                            {&fe.A, &in_memory.A},
                            {&fe.Kw, &in_memory.Kw},
                            {&fe.Cw, &in_memory.Cw},
                            {&fe.Kcw, &in_memory.Kcw}}) {
    EXPECT_EQ((*read - *made).norm(), 0.0);
  }
  EXPECT_EQ(fe.contact_dofs, in_memory.contact_dofs);
  EXPECT_EQ(fe.output_dofs, in_memory.output_dofs);
  EXPECT_EQ((fe.contact_convection - in_memory.contact_convection).norm(), 0.0);  // D_c (eq. 3.21)
  ASSERT_EQ(fe.contact_convection.nonZeros(), 1);
  const BeamProperties p = read_beam_properties(path("beam.fe.h5"));
  EXPECT_EQ(p.bending_stiffness(), BeamProperties{}.bending_stiffness());
  EXPECT_EQ(p.bed_damping, BeamProperties{}.bed_damping);
}

TEST_F(ModalTools, ModesArtifactTruncatesToTheLeadingModes) {
  ASSERT_EQ(stored_mode_count(path("beam.modes.h5")), 200);
  const ReducedModel fifty = read_reduced_model(path("beam.modes.h5"), 50);
  const ReducedModel all = read_reduced_model(path("beam.modes.h5"), 200);
  EXPECT_EQ(fifty.mode_count(), 50);
  EXPECT_EQ(modal_stiffness(fifty, kSpeed), modal_stiffness(all.leading(50), kSpeed));
  EXPECT_EQ(modal_damping(fifty, kSpeed), modal_damping(all.leading(50), kSpeed));
  EXPECT_EQ(fifty.output_rows.rows(), 2);
  // D_c Φ (eq. 3.22) truncated with the modes: the stored shapes' θ at the contact node.
  EXPECT_EQ(fifty.contact_convection, all.contact_convection.leftCols(50));
  const Eigen::MatrixXd shapes = open_modes_artifact(path("beam.modes.h5")).read_columns("shapes", 0, 50);
  EXPECT_EQ(fifty.contact_convection, shapes.row(fifty.contact_dofs(0) + 1));

  // Against an in-memory solve: ω directly; the sign-free static flexibility
  // Φ_c K̃⁻¹ Φ_cᵀ of the 50 modes (each mode's sign is arbitrary).
  const FeModel fe = assemble_beam(expected_mesh(), BeamProperties{});
  ModeSelection selection;
  selection.count = 50;
  const EigenPairs pairs = DenseEigensolver{}.lowest_modes(fe.K + fe.Kw, fe.M, selection);
  const ReducedModel in_memory = project(fe, pairs, Eigen::VectorXd::Zero(50));
  EXPECT_LE((fifty.omega - pairs.omega).norm(), 1e-12 * pairs.omega.norm());
  const auto flexibility = [](const ReducedModel& m) {
    return (m.contact_rows * modal_stiffness(m, kSpeed).lu().solve(m.contact_rows.transpose()))(0, 0);
  };
  EXPECT_NEAR(flexibility(fifty), flexibility(in_memory), 1e-10 * std::abs(flexibility(in_memory)));

  const io::ArtifactReader reader(path("beam.modes.h5"), kModesSchema, kModesSchemaVersion,
                                  kModesSchemaVersion);
  EXPECT_LE(*reader.numeric_attribute("", "max_backward_error"), 1e-12);
  EXPECT_LE(*reader.numeric_attribute("", "max_orthonormality_error"), 1e-12);
}

// --base free through the tool (eq. 2.8a): the free cyclic beam's 200 modes (one rigid translation) with the
// bed projected are a similarity transform of the bedded problem, so K̃(0) = diag(ω²) + K̃w has the attached
// base's ω²; railmodal-static corrects 50 of them on the same physical flexibility.
TEST_F(ModalTools, FreeBaseProjectsTheBed) {
  ASSERT_EQ(
      run("eigs", "--fe " + path("beam.fe.h5") + " --modes 200 --base free -o " + path("free.modes.h5")), 0)
      << last_error();
  EXPECT_EQ(stored_rigid_mode_count(path("free.modes.h5")), 1);
  const ReducedModel free = read_reduced_model(path("free.modes.h5"), 200);
  ASSERT_EQ(free.base(), ModalBase::free);
  EXPECT_EQ(read_reduced_model(path("beam.modes.h5"), 200).base(), ModalBase::attached);
  const Eigen::VectorXd attached = read_reduced_model(path("beam.modes.h5"), 200).omega.cwiseAbs2();
  const Eigen::VectorXd projected =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(modal_stiffness(free, 0.0)).eigenvalues();
  // Backward stable dense solves: each eigenvalue within ~n ε ‖K̃‖ of the exact one.
  EXPECT_LE((projected - attached).cwiseAbs().maxCoeff(), 1e-12 * attached.maxCoeff());
  ASSERT_EQ(run("static", "--fe " + path("beam.fe.h5") + " --modes-file " + path("free.modes.h5") +
                              " --modes 50 --speed 83.333 -o " + path("free.static.h5")),
            0)
      << last_error();
  const StaticCorrection corrected = read_static_correction(path("free.static.h5"));
  EXPECT_EQ(corrected.zero_fields, 0);  // the bed holds the beam: no zero-frequency field
  EXPECT_EQ(corrected.full_contact, read_static_correction(path("beam.static.h5")).full_contact);
  EXPECT_LT(corrected.identity_error, 1e-12);
}

TEST_F(ModalTools, StaticArtifactSatisfiesTheCorrectionIdentity) {
  const StaticCorrection stored = read_static_correction(path("beam.static.h5"));
  EXPECT_EQ(stored.modes, 50);
  EXPECT_EQ(stored.speed, kSpeed);
  EXPECT_LT(stored.identity_error, 1e-12);
  const StaticCorrection in_memory = static_correction(read_fe_model(path("beam.fe.h5")),
                                                       read_reduced_model(path("beam.modes.h5"), 50), kSpeed);
  EXPECT_NEAR(stored.contact(0, 0), in_memory.contact(0, 0), 1e-12 * std::abs(in_memory.full_contact(0, 0)));
  EXPECT_EQ(stored.output.rows(), 2);
  EXPECT_EQ(stored.full_contact, in_memory.full_contact);
  ASSERT_TRUE(stored.has_convection());  // D_c X̂ (eq. 5.10), as made in memory
  EXPECT_NEAR(stored.contact_convection(0, 0), in_memory.contact_convection(0, 0),
              1e-12 * std::abs(in_memory.full_contact_convection(0, 0)));
}

TEST_F(ModalTools, AnalyticArtifactHoldsTheClosedForm) {
  const io::ArtifactReader reader(path("beam.analytic.h5"), kAnalyticSchema, 1, 1);
  const MovingLoadSteadyState closed_form(BeamProperties{}, kSpeed);
  EXPECT_EQ(reader.read_scalar("contact/w"), -56.1e3 * closed_form.compliance(0.0));
  const Eigen::VectorXd xi = reader.read_vector("profile/xi", 41), w = reader.read_vector("profile/w", 41);
  EXPECT_EQ(xi(20), 0.0);
  EXPECT_EQ(w(5), -56.1e3 * closed_form.compliance(xi(5)));
  EXPECT_NEAR(*reader.numeric_attribute("", "critical_speed"), critical_speed(BeamProperties{}), 1e-9);
}

TEST_F(ModalTools, EigsSelectsByFrequency) {
  fs::remove(path("f.modes.h5"));
  ASSERT_EQ(run("eigs", "--fe " + path("beam.fe.h5") + " --max-frequency 1000 -o " + path("f.modes.h5")), 0);
  const ReducedModel all = read_reduced_model(path("beam.modes.h5"), 200);
  const Eigen::Index below = (all.omega.array() <= 2.0 * std::numbers::pi * 1000.0).count();
  EXPECT_EQ(stored_mode_count(path("f.modes.h5")), below);
}

TEST_F(ModalTools, EachToolRejectsABadInput) {
  expect_rejected("mesh-beam", "--elements 0", "--elements: 0: must be a positive integer");
  expect_rejected("mesh-beam", "--elements 3", "number of elements");
  expect_rejected("assemble", "--mesh " + path("beam.modes.h5"), path("beam.modes.h5"));  // wrong schema
  expect_rejected("eigs", "--fe " + path("beam.fe.h5") + " --modes 0",
                  "--modes: 0: must be a positive integer");
  expect_rejected("eigs", "--fe " + path("beam.fe.h5") + " --modes 1000", "1000 modes requested");
  expect_rejected(
      "static",
      "--fe " + path("beam.fe.h5") + " --modes-file " + path("beam.modes.h5") + " --modes 201 --speed 1",
      "201 modes requested");
  expect_rejected("beam-analytic", "--bed-damping 0 --speed 1000", "critical speed");
}

TEST_F(ModalTools, StaticRejectsModesOfAnotherFeModel) {
  fs::remove(path("other.fe.h5"));
  ASSERT_EQ(
      run("assemble", "--mesh " + path("beam.mesh.h5") + " --bed-damping 1e3 -o " + path("other.fe.h5")), 0);
  expect_rejected(
      "static",
      "--fe " + path("other.fe.h5") + " --modes-file " + path("beam.modes.h5") + " --modes 50 --speed 1",
      "modes not computed from the FE artifact");
}

TEST_F(ModalTools, RefusesToReplaceAnArtifactWithoutOverwrite) {
  fs::remove(path("again.mesh.h5"));
  ASSERT_EQ(run("mesh-beam", "-o " + path("again.mesh.h5")), 0);
  EXPECT_EQ(run("mesh-beam", "-o " + path("again.mesh.h5")), 2);
  EXPECT_NE(last_error().find("again.mesh.h5"), std::string::npos) << last_error();
  EXPECT_EQ(run("mesh-beam", "--overwrite -o " + path("again.mesh.h5")), 0);
}

// A beam mesh with its nodes out of order used to assemble: on a cyclic mesh an element running backwards
// wraps round to nearly L, doubling the mass. Each geometry defect is refused, naming file, node or element.
class BeamMeshGeometry : public ModalTools {
 protected:
  // A 10-element cyclic beam of 10 m after `edit`, written without checks and handed to railmodal-assemble.
  template <class Edit>
  static void expect_refused(Edit edit, const std::string& expected) {
    mesher::BeamMesh mesh = mesher::uniform_cyclic_mesh(10.0, 10);
    edit(mesh);
    {
      io::ArtifactWriter writer(path("bad.mesh.h5"), mesher::kBeamMeshSchema, mesher::kBeamMeshSchemaVersion,
                                "mesh-beam", {}, {}, io::Overwrite::replace);
      mesher::write_beam_mesh(mesh, writer);
      writer.commit();
    }
    expect_rejected("assemble", "--mesh " + path("bad.mesh.h5"),
                    "file '" + path("bad.mesh.h5") + "', " + expected);
    const std::string error = last_error();
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  }
};

TEST_F(BeamMeshGeometry, NodesOutOfOrder) {
  expect_refused([](mesher::BeamMesh& m) { std::swap(m.x(3), m.x(4)); },
                 "dataset 'nodes/x': node 4 (x = -2 m) lies before node 3 (x = -1 m); nodes must be numbered "
                 "in increasing x");
}

TEST_F(BeamMeshGeometry, CoincidentNodes) {
  expect_refused(
      [](mesher::BeamMesh& m) { m.x(4) = m.x(3) + 1e-12; },
      "dataset 'nodes/x': node 4 (x = -2 m) coincides with node 3 (x = -2 m) (within 1e-08 m = 1e-9 L)");
}

TEST_F(BeamMeshGeometry, ElementNotJoiningNeighbours) {
  expect_refused([](mesher::BeamMesh& m) { m.elements(5, 1) = 7; },
                 "datasets 'elements/first_node', 'elements/second_node': element 5 (nodes 5 -> 7) does not "
                 "join neighbouring nodes");
}

TEST_F(BeamMeshGeometry, ZeroLengthElement) {
  expect_refused([](mesher::BeamMesh& m) { m.elements(5, 1) = 5; },
                 "datasets 'elements/first_node', 'elements/second_node': element 5 (nodes 5 -> 5) has zero "
                 "length: it joins a node to itself");
}

TEST_F(BeamMeshGeometry, DoubledElementAndGap) {
  expect_refused([](mesher::BeamMesh& m) { m.elements.row(5) = m.elements.row(4); },
                 "datasets 'elements/first_node', 'elements/second_node': element 5 (nodes 4 -> 5) doubles "
                 "element 4 over the same span");
  expect_refused(
      [](mesher::BeamMesh& m) {
        mesher::ElementNodes kept(9, 2);
        kept << m.elements.topRows(5), m.elements.bottomRows(4);  // element 5 (nodes 5 -> 6) left out
        m.elements = kept;
      },
      "datasets 'elements/*': no element joins node 5 to node 6 (the beam is cut there)");
}

}  // namespace
}  // namespace railmodal::modal
