// Coupled mode shapes: the bodies' fields Φ_b η_b placed in the model frame, one .vtu
// (placed_mode_shapes.hpp).
#include "modal/placed_mode_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/wheelset_mesh_io.hpp"
#include "modal/mode_export.hpp"
#include "modal/reduced_model.hpp"

namespace railmodal::modal {

namespace {

using Eigen::Index;

void require_stored(const std::filesystem::path& modes_path, Index wanted, Index stored) {
  if (wanted > stored)
    throw InputError(log::cat("file '", modes_path.string(), "': coordinates of ", wanted,
                              " modes given, the file holds ", stored));
}

// A body's mesh as its .vtu draws it, and the mesh's node count (3 DOFs each).
struct BodyGrid {
  mesher::VtkGrid grid;
  Index nodes = 0;
};

BodyGrid read_body_grid(const PlacedBody& body) {
  const std::string schema = require_mesh_schema(body.mesh, "the mesh of body '" + body.name + "'");
  if (schema == mesher::kRailMeshSchema) {
    const mesher::RailMesh mesh = mesher::read_rail_mesh(body.mesh);
    return {mesher::rail_vtk_grid(mesh), mesh.node_count()};
  }
  const mesher::WheelsetMesh mesh = mesher::read_wheelset_mesh(body.mesh).mesh;
  return {mesher::wheelset_vtk_grid(mesh), mesh.node_count()};
}

// The checks that need no shapes, so a bad body fails before any long read: its placement and coordinates.
void require_body(const PlacedBody& body) {
  const BodyPlacement& p = body.placement;
  // Orthonormal to round-off of axes built from cosines and sines (a few ulp per entry).
  if (!p.axes.allFinite() || !p.origin.allFinite() ||
      !((p.axes.transpose() * p.axes - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-12))
    throw std::invalid_argument("write_placed_mode_shapes: body '" + body.name +
                                "': the placement is not a finite orthonormal frame");
  const std::string what = log::cat("body '", body.name, "' (modes '", body.modes.string(), "')");
  if (body.coordinates.size() == 0) throw InputError(what + ": no modal coordinates");
  for (Index k = 0; k < body.coordinates.size(); ++k)
    if (!std::isfinite(body.coordinates[k].real()) || !std::isfinite(body.coordinates[k].imag()))
      throw InputError(log::cat(what, ": modal coordinate ", k + 1, " is not finite"));
  require_stored(body.modes, body.coordinates.size(), stored_mode_count(body.modes));
}

// The bodies' grids, each pair of mesh and modes files read and checked once (both rails share theirs:
// the check hashes the FE artifact, 0.76 GB for the paper rail).
std::vector<std::shared_ptr<const BodyGrid>> checked_grids(const std::vector<PlacedBody>& bodies) {
  std::map<std::pair<std::filesystem::path, std::filesystem::path>, std::shared_ptr<const BodyGrid>> read;
  std::vector<std::shared_ptr<const BodyGrid>> grids;
  for (const PlacedBody& body : bodies) {
    std::shared_ptr<const BodyGrid>& grid =
        read[{std::filesystem::weakly_canonical(body.mesh), std::filesystem::weakly_canonical(body.modes)}];
    if (!grid) {
      grid = std::make_shared<const BodyGrid>(read_body_grid(body));
      if (!require_modes_on_mesh(body.modes, body.mesh, grid->nodes))
        log::warn("the FE artifact recorded in ", body.modes.string(),
                  " was not found unchanged: only the DOF count ties the modes to ", body.mesh.string());
    }
    require_body(body);
    grids.push_back(grid);
  }
  return grids;
}

// The bodies' displacements in their own frames, (3 · nodes) × 1 each; bodies of one modes file together.
std::vector<Eigen::VectorXcd> body_displacements(const std::vector<PlacedBody>& bodies) {
  std::map<std::filesystem::path, std::vector<std::size_t>> by_file;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    by_file[std::filesystem::weakly_canonical(bodies[b].modes)].push_back(b);
  std::vector<Eigen::VectorXcd> u(bodies.size());
  for (const auto& [file, members] : by_file) {
    Index modes = 0;
    for (const std::size_t b : members) modes = std::max(modes, bodies[b].coordinates.size());
    Eigen::MatrixXcd c = Eigen::MatrixXcd::Zero(modes, static_cast<Index>(members.size()));
    for (std::size_t j = 0; j < members.size(); ++j)
      c.col(static_cast<Index>(j)).head(bodies[members[j]].coordinates.size()) =
          bodies[members[j]].coordinates;
    const Eigen::MatrixXcd shared = modal_displacements(bodies[members.front()].modes, c);
    for (std::size_t j = 0; j < members.size(); ++j) u[members[j]] = shared.col(static_cast<Index>(j));
  }
  return u;
}

// The grid of all bodies, placed: points, cells (a mirrored body's reversed) and each cell's body.
struct PlacedGrid {
  mesher::RailNodes points;
  Eigen::VectorXi source;  // into the bodies' nodes, body after body
  std::vector<mesher::VtkCells> cells;
  Eigen::VectorXi cell_body;
};

PlacedGrid placed_grid(const std::vector<PlacedBody>& bodies,
                       const std::vector<std::shared_ptr<const BodyGrid>>& grids) {
  PlacedGrid placed;
  Index points = 0, cells = 0;
  for (const auto& g : grids) {
    points += g->grid.points.rows();
    for (const mesher::VtkCells& block : g->grid.cells) cells += block.points.rows();
  }
  placed.points.resize(points, 3);
  placed.source.resize(points);
  placed.cell_body.resize(cells);
  Index point = 0, node = 0, cell = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const mesher::VtkGrid& g = grids[b]->grid;
    const BodyPlacement& p = bodies[b].placement;
    for (Index i = 0; i < g.points.rows(); ++i)
      placed.points.row(point + i) = p.point(g.points.row(i).transpose()).transpose();
    placed.source.segment(point, g.source.size()) = g.source.array() + static_cast<int>(node);
    const bool mirrored = p.axes.determinant() < 0.0;
    for (const mesher::VtkCells& block : g.cells) {
      mesher::VtkCells shifted = mirrored ? mesher::reversed_orientation(block) : block;
      shifted.points.array() += static_cast<int>(point);
      placed.cell_body.segment(cell, block.points.rows()).setConstant(static_cast<int>(b));
      cell += block.points.rows();
      placed.cells.push_back(std::move(shifted));
    }
    point += g.points.rows();
    node += grids[b]->nodes;
  }
  return placed;
}

}  // namespace

Eigen::MatrixXcd modal_displacements(const std::filesystem::path& modes_path,
                                     const Eigen::MatrixXcd& coordinates, Index block_columns) {
  if (block_columns < 1) throw std::invalid_argument("modal_displacements: block_columns must be >= 1");
  const io::ArtifactReader reader = open_modes_artifact(modes_path);
  const Index modes = coordinates.rows();
  require_stored(modes_path, modes, reader.read_vector("omega").size());
  const Index dofs = reader.read_columns("shapes", 0, 0).rows();
  // Real and imaginary parts apart: Φ is real, so each block is one real product per part.
  Eigen::MatrixXd real = Eigen::MatrixXd::Zero(dofs, coordinates.cols()), imaginary = real;
  for (Index first = 0; first < modes; first += block_columns) {
    const Index count = std::min(block_columns, modes - first);
    const Eigen::MatrixXd shapes = reader.read_columns("shapes", first, count);
    real.noalias() += shapes * coordinates.middleRows(first, count).real();
    imaginary.noalias() += shapes * coordinates.middleRows(first, count).imag();
  }
  Eigen::MatrixXcd u(dofs, coordinates.cols());
  u.real() = real;
  u.imag() = imaginary;
  return u;
}

void write_placed_mode_shapes(const std::vector<PlacedBody>& bodies, std::complex<double> eigenvalue,
                              const std::string& description, const std::filesystem::path& path) {
  if (bodies.empty()) throw std::invalid_argument("write_placed_mode_shapes: no bodies");
  if (!std::isfinite(eigenvalue.real()) || !std::isfinite(eigenvalue.imag()))
    throw std::invalid_argument("write_placed_mode_shapes: the eigenvalue is not finite");
  const std::vector<std::shared_ptr<const BodyGrid>> grids = checked_grids(bodies);
  const std::vector<Eigen::VectorXcd> u = body_displacements(bodies);

  // The fields at the bodies' nodes, body after body, turned into the model frame: u = A u_b.
  Index nodes = 0;
  for (const auto& g : grids) nodes += g->nodes;
  mesher::NodalVectorFields fields;
  fields.values.resize(3 * nodes, 2);
  fields.names = {"displacement_real", "displacement_imaginary"};
  Eigen::VectorXd magnitude(nodes);
  Index node = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (Index i = 0; i < grids[b]->nodes; ++i, ++node) {
      const Eigen::Vector3cd turned = bodies[b].placement.axes * u[b].segment<3>(3 * i);
      fields.values.block<3, 1>(3 * node, 0) = turned.real();
      fields.values.block<3, 1>(3 * node, 1) = turned.imag();
      magnitude[node] = turned.norm();
    }

  PlacedGrid placed = placed_grid(bodies, grids);
  mesher::VtuArrays arrays;
  arrays.node_scalars = {{"displacement_magnitude", std::move(magnitude)}};
  arrays.cell_integers = {{"body", std::move(placed.cell_body)}};
  arrays.field_numbers = {
      {"eigenvalue", Eigen::Vector2d(eigenvalue.real(), eigenvalue.imag())},
      {"growth_rate", Eigen::VectorXd::Constant(1, eigenvalue.real())},
      {"frequency", Eigen::VectorXd::Constant(1, eigenvalue.imag() / (2.0 * std::numbers::pi))}};
  std::vector<std::string> names;
  for (const PlacedBody& body : bodies) names.push_back(body.name);
  arrays.field_strings = {{"description", {description}}, {"body_names", std::move(names)}};
  mesher::write_vtu(path, placed.points, placed.source, placed.cells, fields, arrays);
}

}  // namespace railmodal::modal
