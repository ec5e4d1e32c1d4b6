#include "modal/solid_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

using Index = SparseMatrix::StorageIndex;

// The node adjacency of the mesh (node pairs sharing an element) as a CSC structure, computed once; every
// matrix is summed straight into its value array (eq. 1.8) — no triplet lists, no sort. The DOF matrices
// have 3x3 blocks on the same pattern, so one position in it locates an entry of any of them.
class NodePattern {
 public:
  explicit NodePattern(const mesher::RailMesh& mesh) : structure_(mesh.node_count(), mesh.node_count()) {
    std::vector<Eigen::Triplet<double>> pairs;
    pairs.reserve(400 * static_cast<std::size_t>(mesh.element_count()));
    for (Eigen::Index e = 0; e < mesh.element_count(); ++e)
      for (int a = 0; a < 20; ++a)
        for (int b = 0; b < 20; ++b) pairs.emplace_back(mesh.elements(e, a), mesh.elements(e, b), 0.0);
    structure_.setFromTriplets(pairs.begin(), pairs.end());
  }

  Index nodes() const { return static_cast<Index>(structure_.rows()); }
  Index start(int column) const { return structure_.outerIndexPtr()[column]; }
  Index degree(int column) const { return start(column + 1) - start(column); }
  // Index of (row, column) in the scalar value array.
  Index position(int row, int column) const {
    const Index* first = structure_.innerIndexPtr() + start(column);
    return static_cast<Index>(std::lower_bound(first, first + degree(column), row) -
                              structure_.innerIndexPtr());
  }
  // Index of DOF (3 row + i, 3 column + j) in a 3x3-block matrix on the pattern: column 3n + j holds, for
  // each neighbour in order, its three DOFs.
  Index block_position(Index scalar_position, int column, int i, int j) const {
    return 9 * start(column) + j * 3 * degree(column) + 3 * (scalar_position - start(column)) + i;
  }

  // The DOF matrix with value(scalar position, i, j) at DOF (3 row + i, 3 column + j): all nine entries
  // of each block, or only i = j (M, G, A and the bed act on each component alike, eq. 1.7).
  template <class Value>
  SparseMatrix dofs(bool diagonal_blocks_only, Value value) const {
    const Index n = nodes(), per_block = diagonal_blocks_only ? 1 : 3;
    SparseMatrix m(3 * n, 3 * n);
    m.resizeNonZeros(3 * per_block * structure_.nonZeros());
    Index k = 0;
    for (int column = 0; column < n; ++column) {
      for (int j = 0; j < 3; ++j) {
        m.outerIndexPtr()[3 * column + j] = k;
        for (Index p = start(column); p < start(column + 1); ++p) {
          for (int i = 0; i < 3; ++i) {
            if (diagonal_blocks_only && i != j) continue;
            m.innerIndexPtr()[k] = 3 * structure_.innerIndexPtr()[p] + i;
            m.valuePtr()[k++] = value(p, i, j);
          }
        }
      }
    }
    m.outerIndexPtr()[3 * n] = k;
    return m;
  }

 private:
  SparseMatrix structure_;
};

// Sums of the element integrals on the pattern: scalar (node-level) n_n, n_nx, nx_nx and the DOF-level K.
struct Sums {
  std::vector<double> n_n, n_nx, nx_nx, K;
  explicit Sums(const NodePattern& p, bool with_stiffness)
      : n_n(p.start(p.nodes()), 0.0),
        n_nx(n_n),
        nx_nx(with_stiffness ? n_n : std::vector<double>{}),
        K(with_stiffness ? 9 * n_n.size() : 0, 0.0) {}
};

template <int Size, class Nodes>
void add_scalar(std::vector<double>& sum, const NodePattern& p, const Nodes& n,
                const Eigen::Matrix<double, Size, Size>& m) {
  for (int b = 0; b < Size; ++b)
    for (int a = 0; a < Size; ++a) sum[p.position(n[a], n[b])] += m(a, b);
}

void add_element(Sums& sum, const NodePattern& p, const Eigen::Matrix<int, 1, 20>& n,
                 const SolidElementMatrices& m) {
  add_scalar(sum.n_n, p, n, m.n_n);
  add_scalar(sum.n_nx, p, n, m.n_nx);
  add_scalar(sum.nx_nx, p, n, m.nx_nx);
  for (int b = 0; b < 20; ++b)
    for (int a = 0; a < 20; ++a) {
      const Index q = p.position(n[a], n[b]);
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) sum.K[p.block_position(q, n[b], i, j)] += m.K(3 * a + i, 3 * b + j);
    }
}

// The elements of each layer, and the layers in colours such that no two layers of one colour share a node:
// layer i touches stations i and i + 1 only, so even and odd layers alternate (a cyclic mesh with an odd
// layer count gives its last layer, which meets layer 0 at the seam, a third colour).
std::vector<std::vector<std::vector<Eigen::Index>>> layer_colours(const mesher::RailMesh& mesh) {
  const Eigen::Index layers = mesh.layer_count();
  std::vector<std::vector<Eigen::Index>> by_layer(static_cast<std::size_t>(layers));
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) by_layer[mesh.element_layer[e]].push_back(e);
  std::vector<std::vector<std::vector<Eigen::Index>>> colours(3);
  for (Eigen::Index i = 0; i < layers; ++i) {
    const bool seam_clash = mesh.cyclic && layers % 2 == 1 && i == layers - 1 && layers > 1;
    colours[seam_clash ? 2 : i % 2].push_back(std::move(by_layer[i]));
  }
  return colours;
}

// The face's nodes in the parent hexahedron's unwrapped coordinates (a cyclic closing layer's end face
// lies at +L/2 although its nodes are stored at −L/2).
FaceCoordinates face_coordinates(const mesher::RailMesh& mesh, Eigen::Index face) {
  const Eigen::Index element = mesh.foot_face_elements[face];
  const HexCoordinates parent = mesh.element_coordinates(element);
  FaceCoordinates x;
  for (int a = 0; a < 8; ++a) {
    int local = 0;
    while (local < 20 && mesh.elements(element, local) != mesh.foot_faces(face, a)) ++local;
    if (local == 20)
      throw InputError(log::cat("rail mesh: foot face ", face, " node ", mesh.foot_faces(face, a),
                                " is not a node of its element ", element));
    x.row(a) = parent.row(local);
  }
  return x;
}

}  // namespace

void validate(const WinklerBed& bed, const std::string& source) {
  auto require = [&](double value, const char* field) {
    if (!(value >= 0.0 && std::isfinite(value)))
      throw InputError(log::cat(source, ": ", field, " must be non-negative, got ", value));
  };
  require(bed.stiffness, "bed-stiffness");
  require(bed.damping, "bed-damping");
  require(bed.longitudinal_fraction, "bed-longitudinal-fraction");
  require(bed.lateral_fraction, "bed-lateral-fraction");
}

FeModel assemble_rail(const mesher::RailMesh& mesh, const SolidMaterial& material, const WinklerBed& bed) {
  const NodePattern pattern(mesh);

  // 1. Hexahedra (eqs. 1.5–1.7), summed on the pattern; the layers of one colour share no node, so
  //    their elements are summed in parallel without races. The first error found is rethrown.
  Sums sum(pattern, true);
  std::string error;
  for (const auto& colour : layer_colours(mesh)) {
#pragma omp parallel for schedule(dynamic)
    for (std::size_t layer = 0; layer < colour.size(); ++layer) {
      for (const Eigen::Index e : colour[layer]) {
        try {
          add_element(sum, pattern, mesh.elements.row(e),
                      solid_element_matrices(mesh.element_coordinates(e), material, e));
        } catch (const std::exception& ex) {
#pragma omp critical
          if (error.empty()) error = ex.what();
        }
      }
    }
  }
  if (!error.empty()) throw NumericalError(error);
  FeModel fe;
  fe.model = kRail3dModel;
  fe.K = pattern.dofs(false, [](Index, int, int) { return 0.0; });
  std::copy(sum.K.begin(), sum.K.end(), fe.K.valuePtr());  // laid out by block_position, as dofs() lays out
  const double rho = material.density;
  auto diagonal_blocks = [&](const std::vector<double>& scalar, const Eigen::Vector3d& factor) {
    return pattern.dofs(true, [&](Index p, int i, int) { return factor[i] * scalar[p]; });
  };
  fe.M = diagonal_blocks(sum.n_n, Eigen::Vector3d::Constant(rho));
  fe.G = diagonal_blocks(sum.n_nx, Eigen::Vector3d::Constant(rho));
  fe.A = diagonal_blocks(sum.nx_nx, Eigen::Vector3d::Constant(rho));

  // 2. Winkler bed on the foot-bottom faces, per unit area k/b_f, c/b_f (eq. 2.14); only the foot-bottom
  //    nodes are coupled, so the pattern's zeros are pruned.
  if (mesh.foot_faces.rows() > 0 && !(mesh.foot_width > 0.0))
    throw InputError("rail mesh: foot-bottom faces but no positive foot width b_f");
  Sums bed_sum(pattern, false);
  for (Eigen::Index f = 0; f < mesh.foot_faces.rows(); ++f) {
    const FaceIntegrals in = face_integrals(face_coordinates(mesh, f), f);
    const Eigen::Matrix<int, 1, 8> n = mesh.foot_faces.row(f);
    add_scalar(bed_sum.n_n, pattern, n, in.n_n);
    add_scalar(bed_sum.n_nx, pattern, n, in.n_nx);
  }
  const double per_area = mesh.foot_faces.rows() > 0 ? 1.0 / mesh.foot_width : 0.0;
  fe.Kw = diagonal_blocks(bed_sum.n_n, per_area * bed.stiffness_per_length()).pruned();
  fe.Cw = diagonal_blocks(bed_sum.n_n, per_area * bed.damping_per_length()).pruned();
  fe.Kcw = diagonal_blocks(bed_sum.n_nx, -per_area * bed.damping_per_length()).pruned();

  // 3. Loaded and output DOFs: all three components of the contact node and of each output node.
  auto dofs_of = [](const Eigen::VectorXi& n) {
    Eigen::VectorXi d(3 * n.size());
    for (Eigen::Index k = 0; k < n.size(); ++k)
      d.segment<3>(3 * k) = 3 * Eigen::Vector3i::Constant(n[k]) + Eigen::Vector3i(0, 1, 2);
    return d;
  };
  fe.contact_dofs = dofs_of(Eigen::VectorXi::Constant(1, mesh.contact_node));
  fe.output_dofs = dofs_of(mesh.output_nodes);
  // 4. The mirror map when the nodes are symmetric about y = 0 (a mirror-meshed section, eq. 2.6i): to
  //    1e-9 of the mesh's extent, where the mesher's images agree to round-off.
  fe.mirror = mirror_map_of_nodes(mesh.nodes, 1e-9);
  fe.nodes = mesh.nodes;  // the rigid-body fields' support (eq. 2.7c)
  return fe;
}

void write_rail_parameters(const mesher::RailMesh& mesh, const SolidMaterial& material, const WinklerBed& bed,
                           const FeModel& fe, io::ArtifactWriter& w) {
  w.set_attribute("", "young", material.young);
  w.set_attribute("", "poisson", material.poisson);
  w.set_attribute("", "density", material.density);
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    w.set_attribute("", std::string("bed_stiffness_") + axes[i], bed.stiffness_per_length()[i]);
    w.set_attribute("", std::string("bed_damping_") + axes[i], bed.damping_per_length()[i]);
  }
  w.set_attribute("", "foot_width", mesh.foot_width);
  w.set_attribute("", "length", mesh.length);
  w.set_attribute("", "cyclic", static_cast<long long>(mesh.cyclic ? 1 : 0));
  // Total mass 1ᵀ M_x 1 (the x-block of M sums to ρ·volume).
  double mass = 0.0;
  for (Eigen::Index col = 0; col < fe.M.outerSize(); col += 3)
    for (SparseMatrix::InnerIterator it(fe.M, col); it; ++it) mass += it.value();
  w.set_attribute("", "mass", mass);
}

}  // namespace railmodal::modal
