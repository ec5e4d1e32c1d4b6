#include "modal/solid_assembly.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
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
  // The pattern of the elements of every connectivity table (rows: elements, columns: their nodes).
  template <class... Tables>
  explicit NodePattern(Eigen::Index node_count, const Tables&... tables)
      : structure_(node_count, node_count) {
    std::vector<Eigen::Triplet<double>> pairs;
    pairs.reserve((static_cast<std::size_t>(tables.size()) + ...) * 20);
    auto add_pairs = [&](const auto& table) {
      for (Eigen::Index e = 0; e < table.rows(); ++e)
        for (Eigen::Index a = 0; a < table.cols(); ++a)
          for (Eigen::Index b = 0; b < table.cols(); ++b) pairs.emplace_back(table(e, a), table(e, b), 0.0);
    };
    (add_pairs(tables), ...);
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

// Sums of the element integrals on the pattern: scalar (node-level) n_n, n_nd, nd_nd and the DOF-level K;
// the centrifugal load per DOF (3 node + i).
struct Sums {
  std::vector<double> n_n, n_nd, nd_nd, K, centrifugal;
  explicit Sums(const NodePattern& p, bool with_stiffness)
      : n_n(p.start(p.nodes()), 0.0),
        n_nd(n_n),
        nd_nd(with_stiffness ? n_n : std::vector<double>{}),
        K(with_stiffness ? 9 * n_n.size() : 0, 0.0),
        centrifugal(with_stiffness ? 3 * static_cast<std::size_t>(p.nodes()) : 0, 0.0) {}
};

template <int Size, class Nodes>
void add_scalar(std::vector<double>& sum, const NodePattern& p, const Nodes& n,
                const Eigen::Matrix<double, Size, Size>& m) {
  for (int b = 0; b < Size; ++b)
    for (int a = 0; a < Size; ++a) sum[p.position(n[a], n[b])] += m(a, b);
}

template <int Nodes>
void add_element(Sums& sum, const NodePattern& p, const Eigen::Matrix<int, 1, Nodes>& n,
                 const SolidIntegrals<Nodes>& m) {
  add_scalar(sum.n_n, p, n, m.n_n);
  add_scalar(sum.n_nd, p, n, m.n_nd);
  add_scalar(sum.nd_nd, p, n, m.nd_nd);
  for (int b = 0; b < Nodes; ++b) {
    for (int a = 0; a < Nodes; ++a) {
      const Index q = p.position(n[a], n[b]);
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) sum.K[p.block_position(q, n[b], i, j)] += m.K(3 * a + i, 3 * b + j);
    }
    for (int i = 0; i < 3; ++i)
      sum.centrifugal[3 * static_cast<std::size_t>(n[b]) + i] += m.centrifugal(b, i);
  }
}

// The elements of each layer, and the layers in colours such that no two layers of one colour share a node:
// layer i touches stations i and i + 1 only, so even and odd layers alternate (a cyclic mesh with an odd
// layer count gives its last layer, which meets layer 0 at the seam, a third colour).
std::vector<std::vector<std::vector<Eigen::Index>>> layer_colours(const Eigen::VectorXi& element_layer,
                                                                  Eigen::Index layers, bool cyclic) {
  std::vector<std::vector<Eigen::Index>> by_layer(static_cast<std::size_t>(layers));
  for (Eigen::Index e = 0; e < element_layer.size(); ++e) by_layer[element_layer[e]].push_back(e);
  std::vector<std::vector<std::vector<Eigen::Index>>> colours(3);
  for (Eigen::Index i = 0; i < layers; ++i) {
    const bool seam_clash = cyclic && layers % 2 == 1 && i == layers - 1 && layers > 1;
    colours[seam_clash ? 2 : i % 2].push_back(std::move(by_layer[i]));
  }
  return colours;
}

// Sums the elements by layer colours (eq. 1.8): the layers of one colour share no node, so their elements
// are integrated and summed in parallel without races. The first error found is rethrown.
template <class Integrate>
void sum_by_layers(Sums& sum, const NodePattern& pattern, const Eigen::VectorXi& element_layer,
                   Eigen::Index layers, bool cyclic, Integrate integrate) {
  std::string error;
  for (const auto& colour : layer_colours(element_layer, layers, cyclic)) {
#pragma omp parallel for schedule(dynamic)
    for (std::size_t layer = 0; layer < colour.size(); ++layer) {
      for (const Eigen::Index e : colour[layer]) {
        try {
          integrate(sum, pattern, e);
        } catch (const std::exception& ex) {
#pragma omp critical
          if (error.empty()) error = ex.what();
        }
      }
    }
  }
  if (!error.empty()) throw NumericalError(error);
}

// M, K, G and A from the sums: M, G, A act on each component alike (eq. 1.7), K as summed.
FeModel solid_matrices(const NodePattern& pattern, const Sums& sum, double rho, const std::string& model) {
  FeModel fe;
  fe.model = model;
  fe.K = pattern.dofs(false, [](Index, int, int) { return 0.0; });
  std::copy(sum.K.begin(), sum.K.end(), fe.K.valuePtr());  // laid out by block_position, as dofs() lays out
  auto scaled = [&](const std::vector<double>& scalar) {
    return pattern.dofs(true, [&](Index p, int, int) { return rho * scalar[p]; });
  };
  fe.M = scaled(sum.n_n);
  fe.G = scaled(sum.n_nd);
  fe.A = scaled(sum.nd_nd);
  return fe;
}

// All three components of each node: DOFs 3 n + (0, 1, 2).
Eigen::VectorXi dofs_of(const Eigen::VectorXi& n) {
  Eigen::VectorXi d(3 * n.size());
  for (Eigen::Index k = 0; k < n.size(); ++k)
    d.segment<3>(3 * k) = 3 * Eigen::Vector3i::Constant(n[k]) + Eigen::Vector3i(0, 1, 2);
  return d;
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

// D_c of eq. 3.18: for each loaded DOF 3p + i, (d·∇) of component i at node p. A C⁰ field's gradient is
// one-sided at a node shared by several hexahedra; D_c takes the mean of their values (eq. 3.19): exact for
// any field the elements all represent exactly (then the values agree), otherwise the simple nodal average
// of gradient recovery, independent of the element numbering (second order, docs/validation.md).
template <class Coordinates>
SparseMatrix contact_convection_rows(const Eigen::VectorXi& contact_dofs, Eigen::Index dof_count,
                                     const mesher::Hex20Connectivity& hexahedra, Coordinates coordinates,
                                     const ConvectionDirection& d) {
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index k = 0; k < contact_dofs.size(); ++k) {
    const int node = contact_dofs[k] / 3, component = contact_dofs[k] % 3;
    std::map<int, double> row;  // node → Σ_e d·∇N of its shape function at `node`
    int elements = 0;
    for (Eigen::Index e = 0; e < hexahedra.rows(); ++e)
      for (int a = 0; a < 20; ++a) {
        if (hexahedra(e, a) != node) continue;
        const Eigen::Matrix<double, 20, 1> g = convective_gradient_at_node(coordinates(e), a, d, e);
        for (int b = 0; b < 20; ++b) row[hexahedra(e, b)] += g[b];
        ++elements;
      }
    if (elements == 0) throw InputError(log::cat("mesh: the loaded node ", node, " is in no hexahedron"));
    for (const auto& [q, sum] : row) entries.emplace_back(k, 3 * q + component, sum / elements);
  }
  SparseMatrix rows(contact_dofs.size(), dof_count);
  rows.setFromTriplets(entries.begin(), entries.end());
  return rows;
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
  const NodePattern pattern(mesh.node_count(), mesh.elements);

  // 1. Hexahedra (eqs. 1.5–1.7), summed on the pattern by layer colours.
  Sums sum(pattern, true);
  sum_by_layers(sum, pattern, mesh.element_layer, mesh.layer_count(), mesh.cyclic,
                [&](Sums& s, const NodePattern& p, Eigen::Index e) {
                  add_element<20>(s, p, mesh.elements.row(e),
                                  solid_element_matrices(mesh.element_coordinates(e), material, e));
                });
  FeModel fe = solid_matrices(pattern, sum, material.density, kRail3dModel);
  auto diagonal_blocks = [&](const std::vector<double>& scalar, const Eigen::Vector3d& factor) {
    return pattern.dofs(true, [&](Index p, int i, int) { return factor[i] * scalar[p]; });
  };

  // 2. Winkler bed on the foot-bottom faces, per unit area k/b_f, c/b_f (eq. 2.14); only the foot-bottom
  //    nodes are coupled, so the pattern's zeros are pruned.
  if (mesh.foot_faces.rows() > 0 && !(mesh.foot_width > 0.0))
    throw InputError("rail mesh: foot-bottom faces but no positive foot width b_f");
  Sums bed_sum(pattern, false);
  for (Eigen::Index f = 0; f < mesh.foot_faces.rows(); ++f) {
    const FaceIntegrals in = face_integrals(face_coordinates(mesh, f), f);
    const Eigen::Matrix<int, 1, 8> n = mesh.foot_faces.row(f);
    add_scalar(bed_sum.n_n, pattern, n, in.n_n);
    add_scalar(bed_sum.n_nd, pattern, n, in.n_nx);
  }
  const double per_area = mesh.foot_faces.rows() > 0 ? 1.0 / mesh.foot_width : 0.0;
  fe.Kw = diagonal_blocks(bed_sum.n_n, per_area * bed.stiffness_per_length()).pruned();
  fe.Cw = diagonal_blocks(bed_sum.n_n, per_area * bed.damping_per_length()).pruned();
  fe.Kcw = diagonal_blocks(bed_sum.n_nd, -per_area * bed.damping_per_length()).pruned();

  // 3. Loaded and output DOFs: all three components of the contact node and of each output node.
  fe.contact_dofs = dofs_of(Eigen::VectorXi::Constant(1, mesh.contact_node));
  fe.output_dofs = dofs_of(mesh.output_nodes);
  fe.contact_convection = contact_convection_rows(
      fe.contact_dofs, fe.dof_count(), mesh.elements,
      [&](Eigen::Index e) { return mesh.element_coordinates(e); }, ConvectionDirection{});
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

void validate(const PrimarySuspension& suspension, const std::string& source) {
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    for (const auto& [value, field] : {std::pair{suspension.stiffness[i], "suspension-stiffness"},
                                       std::pair{suspension.damping[i], "suspension-damping"}})
      if (!(value >= 0.0 && std::isfinite(value)))
        throw InputError(log::cat(source, ": ", field, " (", axes[i], ") must be non-negative, got ", value));
  }
}

namespace {

// The averaging weights of a journal surface Γ (eq. 3.14): a_p = ∫_Γ N_p dΓ / |Γ| for each of its nodes p, so
// that the mean translation of Γ is Σ_p a_p w_p; the weights sum to one.
std::vector<std::pair<int, double>> journal_weights(const mesher::WheelsetMesh& mesh, int side) {
  const mesher::Quad8Faces& faces = mesh.journal_faces[side];
  std::map<int, double> weight;
  double area = 0.0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    FaceCoordinates x;
    for (int a = 0; a < 8; ++a) x.row(a) = mesh.nodes.row(faces(f, a));
    const FaceShapeIntegral in = face_shape_integral(x, f);
    for (int a = 0; a < 8; ++a) weight[faces(f, a)] += in.n[a];
    area += in.area;
  }
  if (!(area > 0.0))
    throw InputError(log::cat("wheelset mesh: the ", side == 0 ? "left" : "right",
                              " journal has no faces to attach the suspension to"));
  std::vector<std::pair<int, double>> out;
  for (const auto& [node, w] : weight) out.emplace_back(node, w / area);
  return out;
}

// Σ over both axle boxes and the directions i of s_i a aᵀ on the DOFs 3p + i of the journal nodes (eq. 3.14).
SparseMatrix averaging_coupling(const mesher::WheelsetMesh& mesh, const Eigen::Vector3d& per_box) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int side : {0, 1}) {
    if (per_box.isZero(0.0)) break;  // a free body (no journal faces needed)
    const auto weights = journal_weights(mesh, side);
    for (int i = 0; i < 3; ++i) {
      if (per_box[i] == 0.0) continue;
      for (const auto& [p, wp] : weights)
        for (const auto& [q, wq] : weights) entries.emplace_back(3 * p + i, 3 * q + i, per_box[i] * wp * wq);
    }
  }
  SparseMatrix m(mesh.dof_count(), mesh.dof_count());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// max |A + Aᵀ| / max |A|.
double skew_defect(const SparseMatrix& a) {
  const SparseMatrix sum = a + SparseMatrix(a.transpose());
  const double scale = a.coeffs().abs().maxCoeff();
  return scale > 0.0 ? sum.coeffs().abs().maxCoeff() / scale : 0.0;
}

// The spin field L u = e_y × u at the nodes (the rigid rotation about the axle).
Eigen::VectorXd spin_field(const FeModel& fe) {
  Eigen::VectorXd spin(fe.dof_count());
  for (Eigen::Index p = 0; p < fe.nodes.rows(); ++p)
    spin.segment<3>(3 * p) << fe.nodes(p, 2), 0.0, -fe.nodes(p, 0);
  return spin;
}

// u_c with (K + K_s) u_c = f_c (per unit V², eq. 3.16). K + K_s is singular by its zero-frequency fields Φ₀
// (the spin on the suspension, six on a free body); f_c does no work on the spin (f_c · L u = 0, eq. 3.12),
// and what of it the other fields' inertia takes (a free body's resultant, round-off for a symmetric mesh)
// is removed first (inertia relief, as eq. 5.5). The DOFs where Φ₀ is most independent are then held
// (eq. 5.6), which picks one exact solution of the balanced load, the held DOFs' reactions are checked to
// vanish, and the fields' part is removed (u_c M-orthogonal to Φ₀).
Eigen::VectorXd centrifugal_displacement(const FeModel& fe) {
  const Eigen::MatrixXd zero_fields = zero_frequency_fields(fe);
  const Eigen::VectorXd load =
      fe.centrifugal_load - fe.M * (zero_fields * (zero_fields.transpose() * fe.centrifugal_load));
  const std::vector<Eigen::Index> held = independent_dofs(zero_fields);
  const SparseMatrix k = without_held_couplings(fe.K + fe.Kw, held, true);
  Eigen::VectorXd held_load = load;
  for (const Eigen::Index dof : held) held_load[dof] = 0.0;
  Eigen::CholmodSupernodalLLT<SparseMatrix> llt(k);
  if (llt.info() != Eigen::Success)
    throw NumericalError(
        "centrifugal prestress: K + K_s with its zero-frequency fields held is not positive definite");
  Eigen::VectorXd u = llt.solve(held_load);
  const Eigen::VectorXd residual = (fe.K + fe.Kw) * u - load;
  double reaction = 0.0;
  for (const Eigen::Index dof : held) reaction = std::max(reaction, std::abs(residual[dof]));
  if (!(reaction <= 1e-8 * fe.centrifugal_load.norm()))
    throw NumericalError(log::cat("centrifugal prestress: the centrifugal load is not balanced (reaction ",
                                  reaction, " at the held DOFs, |f_c| = ", fe.centrifugal_load.norm(), ")"));
  u -= zero_fields * (zero_fields.transpose() * (fe.M * u));
  return u;
}

template <int Nodes, class Connectivity>
Eigen::Matrix<double, Nodes, 3> element_displacements(const Eigen::VectorXd& u, const Connectivity& nodes) {
  Eigen::Matrix<double, Nodes, 3> out;
  for (int a = 0; a < Nodes; ++a) out.row(a) = u.segment<3>(3 * nodes[a]).transpose();
  return out;
}

// K_σ of the centrifugal prestress per unit V² (eq. 3.16): the stress stiffness of σ(u_c), on the pattern.
SparseMatrix centrifugal_prestress_stiffness(const mesher::WheelsetMesh& mesh, const NodePattern& pattern,
                                             const SolidMaterial& material, const Eigen::VectorXd& u_c) {
  Sums sum(pattern, false);
  sum_by_layers(sum, pattern, mesh.hex_layer, mesh.layer_count(), true,
                [&](Sums& s, const NodePattern& p, Eigen::Index e) {
                  add_scalar(
                      s.n_n, p, mesh.hexahedra.row(e),
                      stress_stiffness(mesh.hex_coordinates(e),
                                       element_displacements<20>(u_c, mesh.hexahedra.row(e)), material, e));
                });
  for (Eigen::Index e = 0; e < mesh.wedges.rows(); ++e)
    add_scalar(sum.n_n, pattern, mesh.wedges.row(e),
               stress_stiffness(mesh.wedge_coordinates(e), element_displacements<15>(u_c, mesh.wedges.row(e)),
                                material, mesh.hexahedra.rows() + e));
  return pattern.dofs(true, [&](Index p, int, int) { return sum.n_n[p]; });
}

}  // namespace

FeModel assemble_wheelset(const mesher::StoredWheelsetMesh& stored, const SolidMaterial& material,
                          const PrimarySuspension& suspension, bool centrifugal_prestress,
                          WheelsetAssemblyReport* report) {
  const mesher::WheelsetMesh& mesh = stored.mesh;
  const NodePattern pattern(mesh.node_count(), mesh.hexahedra, mesh.wedges);
  const ConvectionDirection spin{stored.taping_line_radius};

  // 1. Hexahedra by layer colours (they touch the stations of their layer only); the wedges share the
  //    axis nodes across all layers, so they are integrated in parallel and summed after, in order.
  Sums sum(pattern, true);
  sum_by_layers(sum, pattern, mesh.hex_layer, mesh.layer_count(), true,
                [&](Sums& s, const NodePattern& p, Eigen::Index e) {
                  add_element<20>(s, p, mesh.hexahedra.row(e),
                                  solid_element_matrices(mesh.hex_coordinates(e), material, e, spin));
                });
  std::vector<SolidIntegrals<15>> wedges(static_cast<std::size_t>(mesh.wedges.rows()));
  std::string error;
#pragma omp parallel for schedule(dynamic)
  for (Eigen::Index e = 0; e < mesh.wedges.rows(); ++e) {
    try {
      wedges[e] =
          solid_element_matrices(mesh.wedge_coordinates(e), material, mesh.hexahedra.rows() + e, spin);
    } catch (const std::exception& ex) {
#pragma omp critical
      if (error.empty()) error = ex.what();
    }
  }
  if (!error.empty()) throw NumericalError(error);
  for (Eigen::Index e = 0; e < mesh.wedges.rows(); ++e)
    add_element<15>(sum, pattern, mesh.wedges.row(e), wedges[static_cast<std::size_t>(e)]);
  FeModel fe = solid_matrices(pattern, sum, material.density, kWheelset3dModel);

  // 2. The gyroscopic operator is the skew part of ∫ρ Nᵀ(d·∇N) (eq. 3.13): what the kinetic energy gives;
  //    the symmetric rest is the surface term of a mesh that is not exactly a body of revolution.
  const double defect = skew_defect(fe.G);
  fe.G = 0.5 * (fe.G - SparseMatrix(fe.G.transpose()));
  fe.centrifugal_load =
      material.density * Eigen::Map<const Eigen::VectorXd>(sum.centrifugal.data(),
                                                           static_cast<Eigen::Index>(sum.centrifugal.size()));

  // 3. Primary suspension on the journals' mean translations (eq. 3.14), nothing convected (eq. 3.15).
  fe.Kw = averaging_coupling(mesh, suspension.stiffness);
  fe.Cw = averaging_coupling(mesh, suspension.damping);
  fe.Kcw = SparseMatrix(fe.dof_count(), fe.dof_count());

  // 4. Loaded DOFs: x, y, z of the left, then the right contact node; the mirror map y → −y.
  fe.contact_dofs = dofs_of(Eigen::Vector2i(mesh.contact_nodes[0], mesh.contact_nodes[1]));
  fe.output_dofs = Eigen::VectorXi(0);
  fe.contact_convection = contact_convection_rows(
      fe.contact_dofs, fe.dof_count(), mesh.hexahedra,
      [&](Eigen::Index e) { return mesh.hex_coordinates(e); }, spin);
  fe.mirror = mirror_map_of_nodes(mesh.nodes, 1e-9);
  fe.nodes = mesh.nodes;

  // 5. The centrifugal prestress's geometric stiffness enters eq. 3.11 with V², as A does: A ← A − K_σ
  //    (eq. 3.17). Without it the spin mode would carry the negative stiffness −Ω² of spin softening
  //    (validation, "Wheelset FE model").
  double prestress_spin_residual = 0.0;
  if (centrifugal_prestress) {
    const Eigen::VectorXd u_c = centrifugal_displacement(fe);
    const SparseMatrix k_sigma = centrifugal_prestress_stiffness(mesh, pattern, material, u_c);
    fe.A = fe.A - k_sigma;
    const Eigen::VectorXd spin = spin_field(fe);
    prestress_spin_residual = (fe.A * spin).norm() / ((fe.A.cwiseAbs() * spin.cwiseAbs()).norm());
  }
  if (report) {
    report->gyroscopic_skew_defect = defect;
    report->centrifugal_prestress = centrifugal_prestress;
    report->spin_residual = prestress_spin_residual;
    report->mass =
        material.density *
        Eigen::Map<const Eigen::VectorXd>(sum.n_n.data(), static_cast<Eigen::Index>(sum.n_n.size())).sum();
  }
  return fe;
}

void write_wheelset_parameters(const mesher::StoredWheelsetMesh& stored, const SolidMaterial& material,
                               const PrimarySuspension& suspension, const WheelsetAssemblyReport& report,
                               io::ArtifactWriter& w) {
  w.set_attribute("", "young", material.young);
  w.set_attribute("", "poisson", material.poisson);
  w.set_attribute("", "density", material.density);
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    w.set_attribute("", std::string("suspension_stiffness_") + axes[i], suspension.stiffness[i]);
    w.set_attribute("", std::string("suspension_damping_") + axes[i], suspension.damping[i]);
  }
  w.set_attribute("", "taping_line_radius", stored.taping_line_radius);
  w.set_attribute("", "mass", report.mass);
  w.set_attribute("", "gyroscopic_skew_defect", report.gyroscopic_skew_defect);
  w.set_attribute("", "centrifugal_prestress", static_cast<long long>(report.centrifugal_prestress ? 1 : 0));
  w.set_attribute("", "prestress_spin_residual", report.spin_residual);
}

}  // namespace railmodal::modal
