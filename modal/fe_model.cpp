#include "modal/fe_model.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "modal/eigensolver.hpp"

namespace railmodal::modal {

namespace {

using ElementMatrix = Matrix4d BeamElementMatrices::*;

std::array<int, 4> element_dofs(const mesher::BeamMesh& mesh, Eigen::Index e) {
  const int a = mesh.elements(e, 0), b = mesh.elements(e, 1);
  return {2 * a, 2 * a + 1, 2 * b, 2 * b + 1};
}

// Σ_e L_eᵀ m_e L_e (eq. 2.5). The cyclic closure needs nothing special: the
// closing element's second node is node 0.
SparseMatrix assemble(const mesher::BeamMesh& mesh, const std::vector<BeamElementMatrices>& elements,
                      ElementMatrix which) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(16 * elements.size());
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) {
    const auto dofs = element_dofs(mesh, e);
    const Matrix4d& m = elements[static_cast<std::size_t>(e)].*which;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) triplets.emplace_back(dofs[i], dofs[j], m(i, j));
    }
  }
  const Eigen::Index n = 2 * mesh.node_count();
  SparseMatrix global(n, n);
  global.setFromTriplets(triplets.begin(), triplets.end());  // sums the shared-node entries
  return global;
}

Eigen::VectorXi vertical_dofs(const Eigen::VectorXi& nodes) {
  return 2 * nodes;
}

// D_c of the beam (eq. 3.21): (∂/∂x) w at node p is its own DOF θ = 2p + 1, exactly.
SparseMatrix beam_slope_rows(const Eigen::VectorXi& contact_dofs, Eigen::Index dof_count) {
  SparseMatrix rows(contact_dofs.size(), dof_count);
  for (Eigen::Index k = 0; k < contact_dofs.size(); ++k) rows.insert(k, contact_dofs[k] + 1) = 1.0;
  rows.makeCompressed();
  return rows;
}

void check_dofs(const io::ArtifactReader& reader, const std::string& dataset, const Eigen::VectorXi& dofs,
                Eigen::Index dof_count) {
  for (Eigen::Index i = 0; i < dofs.size(); ++i) {
    if (dofs(i) < 0 || dofs(i) >= dof_count) {
      throw InputError("file '" + reader.path().string() + "', dataset '" + dataset + "': DOF " +
                       std::to_string(dofs(i)) + " out of range [0, " + std::to_string(dof_count) + ")");
    }
  }
}

}  // namespace

FeModel assemble_beam(const mesher::BeamMesh& mesh, const BeamProperties& properties) {
  std::vector<BeamElementMatrices> elements;
  elements.reserve(static_cast<std::size_t>(mesh.element_count()));
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) {
    elements.push_back(beam_element_matrices(mesh.element_length(e), properties));
  }
  FeModel fe;
  fe.M = assemble(mesh, elements, &BeamElementMatrices::M);
  fe.K = assemble(mesh, elements, &BeamElementMatrices::K);
  fe.G = assemble(mesh, elements, &BeamElementMatrices::G);
  fe.A = assemble(mesh, elements, &BeamElementMatrices::A);
  fe.Kw = assemble(mesh, elements, &BeamElementMatrices::Kw);
  fe.Cw = assemble(mesh, elements, &BeamElementMatrices::Cw);
  fe.Kcw = assemble(mesh, elements, &BeamElementMatrices::Kcw);
  fe.contact_dofs = vertical_dofs(Eigen::VectorXi::Constant(1, mesh.contact_node));
  fe.output_dofs = vertical_dofs(mesh.output_nodes);
  fe.contact_convection = beam_slope_rows(fe.contact_dofs, fe.M.rows());
  fe.nodes = Eigen::MatrixXd::Zero(mesh.node_count(), 3);
  fe.nodes.col(0) = mesh.x;
  return fe;
}

SparseMatrix equivalent_stiffness(const FeModel& fe, double speed) {
  return fe.K + fe.Kw - (speed * speed) * fe.A + speed * fe.Kcw;
}

SparseMatrix equivalent_damping(const FeModel& fe, double speed) {
  return fe.Cw - (2.0 * speed) * fe.G;
}

Eigen::MatrixXd unit_columns(Eigen::Index dof_count, const Eigen::VectorXi& dofs) {
  Eigen::MatrixXd columns = Eigen::MatrixXd::Zero(dof_count, dofs.size());
  for (Eigen::Index j = 0; j < dofs.size(); ++j) columns(dofs(j), j) = 1.0;
  return columns;
}

Eigen::MatrixXd rigid_body_fields(const FeModel& fe) {
  const Eigen::Index n = fe.dof_count(), nodes = fe.nodes.rows();
  if (nodes == 0) return Eigen::MatrixXd(n, 0);
  const Eigen::RowVector3d centroid = fe.nodes.colwise().mean();
  if (fe.model == kBeamModel) {  // w, θ = ∂w/∂x
    Eigen::MatrixXd fields = Eigen::MatrixXd::Zero(n, 2);
    for (Eigen::Index p = 0; p < nodes; ++p) {
      fields(2 * p, 0) = 1.0;
      fields(2 * p, 1) = fe.nodes(p, 0) - centroid(0);
      fields(2 * p + 1, 1) = 1.0;
    }
    return fields;
  }
  Eigen::MatrixXd fields = Eigen::MatrixXd::Zero(n, 6);
  for (Eigen::Index p = 0; p < nodes; ++p) {
    const Eigen::Vector3d d = (fe.nodes.row(p) - centroid).transpose();
    for (int i = 0; i < 3; ++i) {
      fields(3 * p + i, i) = 1.0;
      fields.block<3, 1>(3 * p, 3 + i) = Eigen::Vector3d::Unit(i).cross(d);
    }
  }
  return fields;
}

Eigen::MatrixXd zero_frequency_fields(const FeModel& fe) {
  const Eigen::MatrixXd r = rigid_body_fields(fe);
  if (r.cols() == 0) return r;
  const SparseMatrix stiffness = fe.K + fe.Kw;
  const Eigen::MatrixXd gram_k = r.transpose() * (stiffness * r), gram_m = r.transpose() * (fe.M * r);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram_k, gram_m);
  const double limit = kZeroEigenvalue * one_norm(stiffness) / one_norm(fe.M);
  Eigen::Index zero = 0;
  while (zero < r.cols() && std::abs(eig.eigenvalues()[zero]) <= limit) ++zero;
  return r * eig.eigenvectors().leftCols(zero);  // M-orthonormal: the eigenvectors are gram_m-orthonormal
}

// [[A, B], [Bᵀ, 0]] for a sparse A and a dense B of a few columns (eq. 5.5), its zeros dropped.
SparseMatrix without_held_couplings(const SparseMatrix& a, const std::vector<Eigen::Index>& held,
                                    bool keep_diagonal) {
  SparseMatrix out = a;
  if (held.empty()) return out;
  std::vector<bool> is_held(static_cast<std::size_t>(a.rows()), false);
  for (const Eigen::Index dof : held) is_held[dof] = true;
  out.prune([&](Eigen::Index row, Eigen::Index col, double) {
    return (!is_held[row] && !is_held[col]) || (keep_diagonal && row == col);
  });
  return out;
}

SparseMatrix bordered(const SparseMatrix& a, const Eigen::MatrixXd& b) {
  const Eigen::Index n = a.rows(), r = b.cols();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(a.nonZeros() + 2 * n * r));
  for (Eigen::Index col = 0; col < a.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) entries.emplace_back(it.row(), col, it.value());
  for (Eigen::Index j = 0; j < r; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (b(i, j) != 0.0) {
        entries.emplace_back(i, n + j, b(i, j));
        entries.emplace_back(n + j, i, b(i, j));
      }
  SparseMatrix out(n + r, n + r);
  out.setFromTriplets(entries.begin(), entries.end());
  return out;
}

std::vector<Eigen::Index> independent_dofs(const Eigen::MatrixXd& fields) {
  if (fields.cols() == 0) return {};
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(fields.transpose());
  std::vector<Eigen::Index> dofs;
  for (Eigen::Index k = 0; k < fields.cols(); ++k) dofs.push_back(qr.colsPermutation().indices()[k]);
  return dofs;
}

void write_fe_model(const FeModel& fe, io::ArtifactWriter& writer) {
  writer.write("matrices/M", fe.M, "kg");
  writer.write("matrices/K", fe.K, "N/m");
  writer.write("matrices/G", fe.G, "kg/m");
  writer.write("matrices/A", fe.A, "kg/m^2");
  writer.write("matrices/Kw", fe.Kw, "N/m");
  writer.write("matrices/Cw", fe.Cw, "N s/m");
  writer.write("matrices/Kcw", fe.Kcw, "N s/m^2");
  writer.write("dofs/contact", fe.contact_dofs, "index");
  writer.write("dofs/output", fe.output_dofs, "index");
  if (fe.mirror) {
    writer.write("dofs/mirror", fe.mirror->dof, "index");
    writer.write("dofs/mirror_sign", fe.mirror->sign, "1");
  }
  if (fe.nodes.rows() > 0) writer.write("nodes/xyz", fe.nodes, "m");
  if (fe.centrifugal_load.size() > 0) writer.write("loads/centrifugal", fe.centrifugal_load, "N s^2/m^2");
  if (fe.contact_convection.rows() > 0) writer.write("matrices/Dc", fe.contact_convection, "1/m");
  writer.set_attribute("", "model", fe.model);
  writer.set_attribute("", "n_dofs", static_cast<long long>(fe.dof_count()));
}

io::ArtifactReader open_fe_artifact(const std::filesystem::path& path) {
  return io::ArtifactReader(path, kFeSchema, kFeOldestReadableVersion, kFeSchemaVersion);
}

FeModel read_fe_model(const std::filesystem::path& path) {
  const io::ArtifactReader reader = open_fe_artifact(path);
  FeModel fe;
  fe.model = reader.string_attribute("", "model").value_or(kBeamModel);
  fe.M = reader.read_sparse("matrices/M");
  const Eigen::Index n = fe.M.rows();
  if (fe.M.cols() != n || n == 0) {
    throw InputError("file '" + path.string() +
                     "', dataset 'matrices/M': must be square and non-empty, got " +
                     std::to_string(fe.M.rows()) + " x " + std::to_string(fe.M.cols()));
  }
  fe.K = reader.read_sparse("matrices/K", n, n);
  fe.G = reader.read_sparse("matrices/G", n, n);
  fe.A = reader.read_sparse("matrices/A", n, n);
  fe.Kw = reader.read_sparse("matrices/Kw", n, n);
  fe.Cw = reader.read_sparse("matrices/Cw", n, n);
  fe.Kcw = reader.read_sparse("matrices/Kcw", n, n);
  fe.contact_dofs = reader.read_index_vector("dofs/contact");
  fe.output_dofs = reader.read_index_vector("dofs/output");
  if (fe.contact_dofs.size() == 0)
    throw InputError("file '" + path.string() + "', dataset 'dofs/contact': no loaded DOF");
  check_dofs(reader, "dofs/contact", fe.contact_dofs, n);
  check_dofs(reader, "dofs/output", fe.output_dofs, n);
  if (reader.has("dofs/mirror")) {
    fe.mirror = MirrorMap{reader.read_index_vector("dofs/mirror", n),
                          reader.read_index_vector("dofs/mirror_sign", n)};
    validate(*fe.mirror, n, "file '" + path.string() + "', datasets 'dofs/mirror', 'dofs/mirror_sign'");
  }
  if (reader.has("nodes/xyz")) {
    const Eigen::Index per_node = fe.model == kBeamModel ? 2 : 3;
    if (n % per_node != 0) {
      throw InputError("file '" + path.string() + "': " + std::to_string(n) + " DOFs are not " +
                       std::to_string(per_node) + " per node");
    }
    fe.nodes = reader.read_matrix("nodes/xyz", n / per_node, 3);
  }
  if (reader.has("loads/centrifugal")) fe.centrifugal_load = reader.read_vector("loads/centrifugal", n);
  if (reader.has("matrices/Dc"))
    fe.contact_convection = reader.read_sparse("matrices/Dc", fe.contact_dofs.size(), n);
  return fe;
}

BeamProperties read_beam_properties(const std::filesystem::path& fe_path) {
  const io::ArtifactReader reader = open_fe_artifact(fe_path);
  const auto model = reader.string_attribute("", "model");
  if (model != kBeamModel) {
    throw InputError("file '" + fe_path.string() + "': root attribute 'model' is '" +
                     model.value_or("(missing)") + "', not the 1D beam model '" + kBeamModel + "'");
  }
  return beam_properties_from_json(reader.header().parameters,
                                   "file '" + fe_path.string() + "', attribute 'parameters'");
}

}  // namespace railmodal::modal
