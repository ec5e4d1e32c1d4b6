// Coupled mode shapes drawn on the placed bodies (modal/placed_mode_shapes, solver/mode_shape_placement) on
// a coarse cyclic UIC60 rail (mesh-rail, 360 nodes) and a coarse S1002 wheelset (mesh-wheelset, 7525 nodes)
// with stand-in modes (random columns: the writer does not care whether they solve an eigenproblem), on
// the S1002/UIC60 quasi-static state. Checked against what the writer was not built from: a dense Φη of the
// whole stored shapes; the contact geometry's own points and running surface (the wheel's and the rail's
// material contact points land on the contact point, the rail's crown node on the running surface, no rail
// point above the rail-top level, the wheel's tread node on or above the rail); the mirror image of the
// left rail (the right one); the cells' corner Jacobians read back from the file; bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/wheelset_mesh_io.hpp"
#include "modal/placed_mode_shapes.hpp"
#include "modal/reduced_model.hpp"
#include "solver/mode_shape_placement.hpp"
#include "synthetic_bodies.hpp"
#include "tests/modal/mode_view_checks.hpp"

namespace railmodal::solver {
namespace {

namespace fs = std::filesystem;
using Eigen::Index;
using Eigen::Vector3d;
using railmodal::testing::vtu_array;

constexpr Index kRailModes = 70;  // three chunks of 32 columns: the block reads cross chunk boundaries
constexpr Index kWheelsetModes = 5;
const Eigen::Matrix3d kMirror = Vector3d(1.0, -1.0, 1.0).asDiagonal();  // y → −y

// A modes artifact of `modes` random columns for a mesh of `nodes` nodes: only `omega` and `shapes`, what
// the writer reads (no FE artifact recorded, so only the DOF count ties them to the mesh).
void write_stand_in_modes(const fs::path& path, Index nodes, Index modes) {
  std::srand(static_cast<unsigned>(nodes));
  io::ArtifactWriter writer(path, modal::kModesSchema, modal::kModesSchemaVersion, "placed_mode_shapes_test",
                            {}, {}, io::Overwrite::refuse);
  writer.write("omega", Eigen::VectorXd::LinSpaced(modes, 100.0, 3000.0), "rad/s");
  writer.write_compressed("shapes", Eigen::MatrixXd::Random(3 * nodes, modes), "1/sqrt(kg)");
  writer.commit();
}

Eigen::VectorXcd random_coordinates(Index modes) {
  return Eigen::VectorXcd::Random(modes);
}

class PlacedModeShapes : public railmodal::testing::ModeExportSuite {
 protected:
  static void SetUpTestSuite() {
    make_suite_dir("placed-mode-shapes");
    const std::string source = RAILMODAL_SOURCE_DIR;
    ASSERT_EQ(run("mesh-rail", "-p " + source +
                                   "/mesher/profiles/uic60.toml --section-size 0.05 --length 1 --h0 0.5 "
                                   "--graded-fraction 0 --h-outer 0.5 -o " +
                                   artifact("rail.mesh.h5"))
                  .status,
              0);
    const std::string h = std::to_string(2 * std::numbers::pi * 0.46 / 4 + 1e-6);  // 4 layers of 90°
    ASSERT_EQ(run("mesh-wheelset", "-w " + source +
                                       "/mesher/profiles/wheelset_s1002.toml --section-size 0.1 --tread-size "
                                       "0.05 --tread-depth 0.01 --h0 " +
                                       h + " --h-outer " + h + " --graded-fraction 0 -o " +
                                       artifact("wheelset.mesh.h5"))
                  .status,
              0);
    rail_ = mesher::read_rail_mesh(artifact("rail.mesh.h5"));
    wheelset_ = mesher::read_wheelset_mesh(artifact("wheelset.mesh.h5")).mesh;
    write_stand_in_modes(artifact("rail.modes.h5"), rail_.node_count(), kRailModes);
    write_stand_in_modes(artifact("wheelset.modes.h5"), wheelset_.node_count(), kWheelsetModes);
  }
  static MeshedBody rail_files() { return {artifact("rail.mesh.h5"), artifact("rail.modes.h5")}; }
  static MeshedBody wheelset_files() { return {artifact("wheelset.mesh.h5"), artifact("wheelset.modes.h5")}; }
  static std::vector<modal::PlacedBody> bodies(const contact::WheelsetQuasiStaticState& state) {
    return placed_bodies(state, wheelset_files(), rail_files(), random_coordinates(kWheelsetModes),
                         random_coordinates(kRailModes), random_coordinates(40));
  }
  static inline mesher::RailMesh rail_;
  static inline mesher::WheelsetMesh wheelset_;
};

// The .vtu read back: points, cells, arrays.
struct ReadBack {
  Eigen::MatrixXd points, real, imaginary;  // points x 3
  std::vector<double> magnitude, connectivity, offsets, types, body;
};
ReadBack read_back(const std::string& xml) {
  auto rows = [&](const std::string& key) {
    const std::vector<double> v = vtu_array(xml, key);
    return Eigen::MatrixXd(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        v.data(), v.size() / 3, 3));
  };
  return {rows("<Points>\n<DataArray"),
          rows("Name=\"displacement_real\""),
          rows("Name=\"displacement_imaginary\""),
          vtu_array(xml, "Name=\"displacement_magnitude\""),
          vtu_array(xml, "Name=\"connectivity\""),
          vtu_array(xml, "Name=\"offsets\""),
          vtu_array(xml, "Name=\"types\""),
          vtu_array(xml, "Name=\"body\"")};
}

// A String field-data array's strings (VTK's ASCII form: characters as numbers, each string ended by 0).
std::vector<std::string> strings_of(const std::string& xml, const std::string& name) {
  std::vector<std::string> strings(1);
  for (const double code : vtu_array(xml, "Name=\"" + name + "\""))
    if (code == 0)
      strings.emplace_back();
    else
      strings.back() += static_cast<char>(code);
  strings.pop_back();
  return strings;
}

TEST_F(PlacedModeShapes, WritesPhiEtaOfEveryBodyTurnedIntoTheModelFrame) {
  const contact::WheelsetQuasiStaticState state = synthetic::quasi_static_at(0.003);
  const std::vector<modal::PlacedBody> placed = bodies(state);
  const std::complex<double> s(-12.5, 2.0 * std::numbers::pi * 2100.0);
  modal::write_placed_mode_shapes(placed, s, "coupled mode near 2.1 kHz", file("mode.vtu"));
  const std::string xml = read_text(file("mode.vtu"));
  const ReadBack r = read_back(xml);

  // Point ranges body by body: the wheelset's nodes, then each rail's drawn nodes (seam copies last).
  const Index rail_points = mesher::rail_vtk_grid(rail_).points.rows();
  const std::array<Index, 3> first = {0, wheelset_.node_count(), wheelset_.node_count() + rail_points};
  ASSERT_EQ(r.points.rows(), first[2] + rail_points);
  const std::array<const mesher::RailNodes*, 3> nodes = {&wheelset_.nodes, &rail_.nodes, &rail_.nodes};
  const std::array<std::string, 3> modes = {artifact("wheelset.modes.h5"), artifact("rail.modes.h5"),
                                            artifact("rail.modes.h5")};
  for (std::size_t b = 0; b < 3; ++b) {
    // Φη from the whole stored shapes (read_matrix, not the column blocks under test).
    const Eigen::MatrixXd phi = modal::open_modes_artifact(modes[b]).read_matrix("shapes");
    const Eigen::VectorXcd u = phi.leftCols(placed[b].coordinates.size()) * placed[b].coordinates;
    const modal::BodyPlacement& p = placed[b].placement;
    // Round-off of 70-term sums and of one 3 × 3 turn (1e-15 relative), the file holding 17 digits.
    const double tolerance = 1e-12 * u.cwiseAbs().maxCoeff();
    double worst_point = 0, worst_u = 0, worst_magnitude = 0;
    for (Index i = 0; i < nodes[b]->rows(); ++i) {
      const Index at = first[b] + i;
      worst_point = std::max(worst_point,
                             (r.points.row(at).transpose() - p.point(nodes[b]->row(i).transpose())).norm());
      const Eigen::Vector3cd turned = p.axes * u.segment<3>(3 * i);
      worst_u = std::max({worst_u, (r.real.row(at).transpose() - turned.real()).norm(),
                          (r.imaginary.row(at).transpose() - turned.imag()).norm()});
      worst_magnitude = std::max(worst_magnitude, std::abs(r.magnitude[at] - turned.norm()));
    }
    EXPECT_LT(worst_point, 1e-12) << placed[b].name;  // coordinates below 1 m, 17 digits
    EXPECT_LT(worst_u, tolerance) << placed[b].name;
    EXPECT_LT(worst_magnitude, tolerance) << placed[b].name;
  }
  // Each cell's body; the eigenvalue and the names as field data.
  const Index wheelset_cells = wheelset_.hexahedra.rows() + wheelset_.wedges.rows();
  ASSERT_EQ(static_cast<Index>(r.body.size()), wheelset_cells + 2 * rail_.element_count());
  EXPECT_EQ(r.body.front(), 0.0);
  EXPECT_EQ(r.body[static_cast<std::size_t>(wheelset_cells)], 1.0);
  EXPECT_EQ(r.body.back(), 2.0);
  EXPECT_EQ(vtu_array(xml, "Name=\"eigenvalue\""), (std::vector<double>{s.real(), s.imag()}));
  EXPECT_EQ(vtu_array(xml, "Name=\"growth_rate\""), std::vector<double>{-12.5});
  EXPECT_NEAR(vtu_array(xml, "Name=\"frequency\"").at(0), 2100.0, 1e-12 * 2100.0);
  EXPECT_EQ(strings_of(xml, "body_names"), (std::vector<std::string>{"wheelset", "left rail", "right rail"}));
  EXPECT_EQ(strings_of(xml, "description"), std::vector<std::string>{"coupled mode near 2.1 kHz"});
  EXPECT_EQ(entries(), std::vector<std::string>{"mode.vtu"});  // atomic: no temporary left
}

TEST_F(PlacedModeShapes, BlockReadsGiveTheWholeProduct) {
  const Eigen::MatrixXd phi = modal::open_modes_artifact(artifact("rail.modes.h5")).read_matrix("shapes");
  const Eigen::MatrixXcd c = Eigen::MatrixXcd::Random(kRailModes, 2);
  const Eigen::MatrixXcd whole = phi * c;
  // Blocks across chunk boundaries (7), along them (32), one block of all: the same sums in another order,
  // round-off of 70 terms (1e-15 relative).
  for (const Index block : {Index{7}, Index{32}, kRailModes})
    EXPECT_LT((modal::modal_displacements(artifact("rail.modes.h5"), c, block) - whole).cwiseAbs().maxCoeff(),
              1e-13 * whole.cwiseAbs().maxCoeff())
        << block;
}

TEST_F(PlacedModeShapes, PlacesTheBodiesOnTheContactGeometry) {
  const contact::RailSurface& surface = synthetic::s1002_on_uic60().rail();
  for (const double y : {0.0, 0.003}) {
    const contact::WheelsetQuasiStaticState state = synthetic::quasi_static_at(y);
    const TrackPlacement p = track_placement(state);
    for (const auto& [q, rail] :
         {std::pair{&state.left, &p.left_rail}, std::pair{&state.right, &p.right_rail}}) {
      const double side = q->side == contact::Side::left ? 1.0 : -1.0;
      // The wheel's and the rail's material contact points land on the contact point (6.101, 6.102): the
      // geometry's solution to 1e-13 m on 0.75 m lengths.
      EXPECT_LT((p.wheelset.point(q->wheel_point) - q->point).norm(), 1e-12) << y;
      EXPECT_LT((rail->point(q->rail_point) - q->point).norm(), 1e-12) << y;
      // The rail's crown node lies on the running surface of the contact geometry (that side's track Y).
      const Vector3d crown = rail->point(rail_.nodes.row(rail_.contact_node).transpose());
      EXPECT_NEAR(crown.z(), surface.height(side * crown.y()), 1e-9) << y;
      RecordProperty("crown_to_contact_mm_y" + std::to_string(y),
                     std::to_string((crown - q->point).norm() * 1e3));
      // No rail point above the rail-top level z = 0; the highest within the crown's sag between nodes.
      double top = -1.0;
      for (Index i = 0; i < rail_.node_count(); ++i)
        top = std::max(top, rail->point(rail_.nodes.row(i).transpose()).z());
      EXPECT_LE(top, 1e-12) << y;
      EXPECT_GT(top, -1e-3) << y;
      // The wheel's tread node (the taping line) is on or above the rail, within a millimetre of it.
      const int tread = wheelset_.contact_nodes[q->side == contact::Side::left ? 1 : 0];
      const Vector3d wheel = p.wheelset.point(wheelset_.nodes.row(tread).transpose());
      const double gap = wheel.z() - surface.height(side * wheel.y());
      EXPECT_GE(gap, -1e-12) << y;
      EXPECT_LT(gap, 1e-3) << y;
      RecordProperty("tread_node_gap_um_y" + std::to_string(y), std::to_string(gap * 1e6));
    }
    EXPECT_LT(p.right_rail.axes.determinant(), 0.0);  // a reflection: the mirrored profile frame
  }
  // Centred, the right rail is the mirror image of the left, point by point (round-off of the placement).
  const TrackPlacement centred = track_placement(synthetic::quasi_static_at(0.0));
  double worst = 0;
  for (Index i = 0; i < rail_.node_count(); ++i) {
    const Vector3d x = rail_.nodes.row(i).transpose();
    worst = std::max(worst, (centred.right_rail.point(x) - kMirror * centred.left_rail.point(x)).norm());
  }
  EXPECT_LT(worst, 1e-12);
}

// det[a − o, b − o, c − o] of three edges from a corner o.
double corner_volume(const Eigen::MatrixXd& points, const double* cell, int o, int a, int b, int c) {
  auto at = [&](int k) { return Vector3d(points.row(static_cast<Index>(cell[k])).transpose()); };
  return (at(a) - at(o)).cross(at(b) - at(o)).dot(at(c) - at(o));
}

// The cells of each body written to `path` that are inside out, and the cells of each body.
struct CellOrientation {
  std::array<int, 3> inverted = {0, 0, 0}, cells = {0, 0, 0};
};
CellOrientation cell_orientation(const std::string& xml) {
  const ReadBack r = read_back(xml);
  // VTK's positive orientation: a hexahedron's three edges from each corner right-handed (vtkHexahedron:
  // the face 0–1–2–3's normal points toward 4–5–6–7), a wedge's face 0–1–2 normal pointing away from 3–4–5
  // (vtkWedge).
  constexpr int kHexCorners[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                     {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  CellOrientation o;
  std::size_t start = 0;
  for (std::size_t cell = 0; cell < r.types.size(); ++cell) {
    const double* nodes = &r.connectivity[start];
    start = static_cast<std::size_t>(r.offsets[cell]);
    const auto b = static_cast<std::size_t>(r.body[cell]);
    bool positive = true;
    if (r.types[cell] == mesher::kVtkQuadraticHexahedron) {
      for (const auto& c : kHexCorners)
        positive = positive && corner_volume(r.points, nodes, c[0], c[1], c[2], c[3]) > 0;
    } else {
      EXPECT_EQ(r.types[cell], mesher::kVtkQuadraticWedge);
      positive =
          corner_volume(r.points, nodes, 0, 1, 2, 3) < 0 && corner_volume(r.points, nodes, 3, 5, 4, 0) < 0;
    }
    o.inverted[b] += !positive;
    ++o.cells[b];
  }
  return o;
}

TEST_F(PlacedModeShapes, NoCellIsInsideOutTheReflectedRailIncluded) {
  std::vector<modal::PlacedBody> placed = bodies(synthetic::centred_state());
  modal::write_placed_mode_shapes(placed, {-1.0, 100.0}, "", file("mode.vtu"));
  CellOrientation o = cell_orientation(read_text(file("mode.vtu")));
  EXPECT_EQ(o.inverted, (std::array<int, 3>{0, 0, 0}));
  const auto wheelset_cells = static_cast<int>(wheelset_.hexahedra.rows() + wheelset_.wedges.rows());
  EXPECT_EQ(o.cells, (std::array<int, 3>{wheelset_cells, static_cast<int>(rail_.element_count()),
                                         static_cast<int>(rail_.element_count())}));
  // The whole system mirrored (y → −y): the wheelset's hexahedra and wedges and the left rail reflected,
  // the right rail's reflection undone; still none inside out.
  for (modal::PlacedBody& body : placed)
    body.placement = {kMirror * body.placement.axes, kMirror * body.placement.origin};
  modal::write_placed_mode_shapes(placed, {-1.0, 100.0}, "", file("mirrored.vtu"));
  o = cell_orientation(read_text(file("mirrored.vtu")));
  EXPECT_EQ(o.inverted, (std::array<int, 3>{0, 0, 0}));
}

TEST_F(PlacedModeShapes, RejectsBadInputsNamingTheFilesAndWritesNothing) {
  const contact::WheelsetQuasiStaticState& state = synthetic::centred_state();
  auto expect_error = [&](std::vector<modal::PlacedBody> placed, const std::vector<std::string>& named) {
    try {
      modal::write_placed_mode_shapes(placed, {0.0, 1.0}, "", file("bad.vtu"));
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      for (const std::string& name : named)
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  // The rail's modes on the wheelset's mesh: the DOF counts differ.
  std::vector<modal::PlacedBody> placed = bodies(state);
  placed[0].modes = artifact("rail.modes.h5");
  expect_error(placed, {artifact("rail.modes.h5"), artifact("wheelset.mesh.h5")});
  // More coordinates than stored modes; a NaN; none.
  placed = bodies(state);
  placed[2].coordinates = random_coordinates(kRailModes + 1);
  expect_error(placed, {artifact("rail.modes.h5"), std::to_string(kRailModes)});
  placed = bodies(state);
  placed[1].coordinates[3] = {0.0, std::nan("")};
  expect_error(placed, {"left rail", artifact("rail.modes.h5"), "coordinate 4"});
  placed = bodies(state);
  placed[0].coordinates.resize(0);
  expect_error(placed, {"wheelset", "no modal coordinates"});
  // A modes file as the mesh.
  placed = bodies(state);
  placed[1].mesh = artifact("rail.modes.h5");
  expect_error(placed, {artifact("rail.modes.h5"), "railmodal.rail_mesh"});
  EXPECT_TRUE(entries().empty());
}

}  // namespace
}  // namespace railmodal::solver
