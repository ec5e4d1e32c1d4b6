#include "modal/reduced_model.hpp"

#include <Eigen/Eigenvalues>
#include <optional>
#include <string>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

Eigen::MatrixXd rows_at(const Eigen::MatrixXd& shapes, const Eigen::VectorXi& dofs) {
  return shapes(dofs, Eigen::all);
}

// Leading `m` columns of a stored (rows x stored) matrix, checking its row count.
Eigen::MatrixXd leading_columns(const io::ArtifactReader& reader, const std::string& name, Eigen::Index rows,
                                Eigen::Index m) {
  Eigen::MatrixXd columns = reader.read_columns(name, 0, m);
  if (columns.rows() != rows) {
    throw InputError("file '" + reader.path().string() + "', dataset '" + name + "': expected " +
                     std::to_string(rows) + " rows, found " + std::to_string(columns.rows()));
  }
  return columns;
}

// ω and ζ of a stored mode set are ≥ 0 (finite: the reader checks that).
void require_non_negative(const io::ArtifactReader& reader, const std::string& name,
                          const Eigen::VectorXd& v) {
  for (Eigen::Index r = 0; r < v.size(); ++r) {
    if (v(r) < 0.0)
      throw InputError("file '" + reader.path().string() + "', dataset '" + name + "': negative value " +
                       std::to_string(v(r)) + " at entry " + std::to_string(r) + ", expected >= 0");
  }
}

Eigen::MatrixXd leading_block(const io::ArtifactReader& reader, const std::string& name, Eigen::Index stored,
                              Eigen::Index m) {
  return leading_columns(reader, name, stored, m).topRows(m);
}

// The root attribute `base` (version 4); every earlier version had Kw in the base.
ModalBase read_base(const io::ArtifactReader& reader) {
  if (reader.header().schema_version < 4) return ModalBase::attached;
  const std::optional<std::string> base = reader.string_attribute("", "base");
  if (base == "attached") return ModalBase::attached;
  if (base == "free") return ModalBase::free;
  throw InputError("file '" + reader.path().string() + "': root attribute 'base' is " +
                   (base ? "'" + *base + "'" : std::string("missing")) + ", expected 'attached' or 'free'");
}

}  // namespace

ReducedModel ReducedModel::leading(Eigen::Index m) const {
  if (m < 1 || m > mode_count()) {
    throw InputError("reduced model: " + std::to_string(m) + " modes requested, " +
                     std::to_string(mode_count()) + " available");
  }
  return {
      omega.head(m),
      zeta.head(m),
      G.topLeftCorner(m, m),
      A.topLeftCorner(m, m),
      Cw.topLeftCorner(m, m),
      Kcw.topLeftCorner(m, m),
      contact_rows.leftCols(m),
      output_rows.leftCols(m),
      contact_dofs,
      output_dofs,
      centrifugal_load.size() > 0 ? Eigen::VectorXd(centrifugal_load.head(m)) : Eigen::VectorXd(),
      rigid.size() > 0 ? Eigen::VectorXi(rigid.head(m)) : Eigen::VectorXi(),
      Kw.size() > 0 ? Eigen::MatrixXd(Kw.topLeftCorner(m, m)) : Eigen::MatrixXd(),
      contact_convection.size() > 0 ? Eigen::MatrixXd(contact_convection.leftCols(m)) : Eigen::MatrixXd()};
}

const char* to_string(ModalBase base) {
  return base == ModalBase::free ? "free" : "attached";
}

SparseMatrix base_stiffness(const FeModel& fe, ModalBase base) {
  return base == ModalBase::free ? fe.K : SparseMatrix(fe.K + fe.Kw);
}

std::vector<Eigen::Index> ReducedModel::rigid_modes() const {
  std::vector<Eigen::Index> out;
  for (Eigen::Index r = 0; r < rigid.size(); ++r)
    if (rigid[r]) out.push_back(r);
  return out;
}

ReducedModel project(const FeModel& fe, const EigenPairs& modes, const Eigen::VectorXd& zeta, ModalBase base,
                     const SparseProjection& projection) {
  const Eigen::MatrixXd& phi = modes.shapes;
  const SparseProjection on_this_process = [&phi](const SparseMatrix& x, const std::vector<Eigen::Index>& j,
                                                  const DofQuadrature& quadrature) {
    return project_sparse(x, phi, j, quadrature);
  };
  const SparseProjection& projected_on = projection ? projection : on_this_process;
  // Eq. 2.7e: modes of the mirror classes (φ = T_c ψ is exactly even or odd) decouple G̃, Ã, C̃w, K̃cw
  // exactly: each class's block alone, over its representative DOFs (a quarter of the whole projection's
  // flops), the blocks between the classes exact zeros, so the solver sees the two blocks
  // (docs/integrators.md (4.2a)). Mixed modes of a whole-model solve are projected as they are.
  constexpr double pure_class = 1e-12;  // φ = T_c ψ: its pairs are equal or opposite to the last bit
  const std::optional<Eigen::VectorXi> parity =
      fe.mirror ? mode_parities(*fe.mirror, phi, pure_class) : std::nullopt;
  auto projected = [&](const SparseMatrix& x, const char* what) {
    return parity ? project_by_class(x, *parity, *fe.mirror, what, projected_on) : projected_on(x, {}, {});
  };
  return ReducedModel{
      modes.omega,
      zeta,
      projected(fe.G, "G"),
      projected(fe.A, "A"),
      projected(fe.Cw, "Cw"),
      projected(fe.Kcw, "Kcw"),
      rows_at(phi, fe.contact_dofs),
      rows_at(phi, fe.output_dofs),
      fe.contact_dofs,
      fe.output_dofs,
      fe.centrifugal_load.size() > 0 ? Eigen::VectorXd(phi.transpose() * fe.centrifugal_load)
                                     : Eigen::VectorXd(),
      Eigen::VectorXi(),
      base == ModalBase::free ? projected(fe.Kw, "Kw") : Eigen::MatrixXd(),
      fe.contact_convection.rows() > 0 ? Eigen::MatrixXd(fe.contact_convection * phi) : Eigen::MatrixXd()};
}

Eigen::MatrixXd modal_stiffness(const ReducedModel& model, double speed) {
  Eigen::MatrixXd k = -(speed * speed) * model.A + speed * model.Kcw;
  if (model.Kw.size() > 0) k += model.Kw;
  k.diagonal() += model.omega.cwiseAbs2();
  return k;
}

Eigen::MatrixXd zero_frequency_coordinates(const ReducedModel& model, Eigen::Index fields) {
  const std::vector<Eigen::Index> rigid = model.rigid_modes();
  const Eigen::Index m = model.mode_count(), r = static_cast<Eigen::Index>(rigid.size());
  if (r < fields) {
    throw NumericalError(log::cat("the FE model has ", fields, " zero-frequency rigid-body fields, the ", m,
                                  " modes kept have ", r,
                                  " rigid-body modes (keep at least the zero-frequency modes)"));
  }
  Eigen::MatrixXd coordinates = Eigen::MatrixXd::Zero(m, fields);
  if (fields == 0) return coordinates;
  // The rigid block of K̃(0): diag(ω²) (round-off) when Kw is in the base, K̃w's when the base is free.
  const Eigen::MatrixXd block = modal_stiffness(model, 0.0)(rigid, rigid);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (block + block.transpose()));
  const Eigen::VectorXd& values = eigen.eigenvalues();
  // Null vectors of Kw on rigid motions are exact to ~ε ‖Kw‖ (its rank-6 averaging form annihilates the
  // spin identically); the softest suspended motion (the bounce, 2 k_z/m) is ~1e-3 of the largest
  // (tests/modal/wheelset_assembly_test.cpp). 1e-8 lies between.
  constexpr double null_tolerance = 1e-8;
  const double scale = values.cwiseAbs().maxCoeff();
  if (r > fields &&
      !(values(fields - 1) <= null_tolerance * scale && values(fields) > null_tolerance * scale)) {
    throw NumericalError(log::cat("the rigid-body modes' stiffness has not ", fields,
                                  " null vectors (eigenvalues ", values.transpose(), ")"));
  }
  for (Eigen::Index j = 0; j < r; ++j) coordinates.row(rigid[j]) = eigen.eigenvectors().row(j).head(fields);
  return coordinates;
}

Eigen::MatrixXd modal_equivalent_damping(const ReducedModel& model, double speed) {
  return model.Cw - (2.0 * speed) * model.G;
}

Eigen::MatrixXd modal_damping(const ReducedModel& model, double speed) {
  Eigen::MatrixXd c = modal_equivalent_damping(model, speed);
  c.diagonal() += 2.0 * model.zeta.cwiseProduct(model.omega);
  return c;
}

void write_modes(const EigenPairs& modes, const ModeQuality& quality, const ReducedModel& model,
                 io::ArtifactWriter& writer) {
  writer.write("omega", modes.omega, "rad/s");
  writer.write_compressed("shapes", modes.shapes, "1/sqrt(kg) (m or rad)");
  writer.write("backward_error", quality.backward_error, "1");
  writer.write("relative_residual", quality.relative_residual, "1");
  writer.write("round_off_floor", quality.round_off_floor, "1");
  writer.write("zero_backward_error", quality.zero_backward_error, "1");
  writer.write("rigid_content", quality.rigid_content, "1");
  writer.write("rigid", quality.rigid, "1");
  writer.write("reduced/G", model.G, "1/m");
  writer.write("reduced/A", model.A, "1/m^2");
  writer.write("reduced/Cw", model.Cw, "1/s");
  writer.write("reduced/Kcw", model.Kcw, "1/(m s)");
  writer.write("reduced/zeta", model.zeta, "1");
  if (model.Kw.size() > 0) writer.write("reduced/Kw", model.Kw, "1/s^2");
  writer.write("reduced/contact_rows", model.contact_rows, "1/sqrt(kg)");
  writer.write("reduced/output_rows", model.output_rows, "1/sqrt(kg)");
  if (model.contact_convection.size() > 0)
    writer.write("reduced/contact_convection", model.contact_convection, "1/(m sqrt(kg))");
  if (model.centrifugal_load.size() > 0)
    writer.write("reduced/centrifugal_load", model.centrifugal_load, "N s^2/(m^2 sqrt(kg))");
  writer.write("dofs/contact", model.contact_dofs, "index");
  writer.write("dofs/output", model.output_dofs, "index");
  writer.set_attribute("", "max_backward_error", quality.max_backward_error);
  writer.set_attribute("", "max_relative_residual", quality.max_relative_residual);
  writer.set_attribute("", "max_orthonormality_error", quality.orthonormality_error);
  writer.set_attribute("", "rigid_mode_count", static_cast<long long>(quality.rigid_count));
  writer.set_attribute("", "base", to_string(model.base()));
}

io::ArtifactReader open_modes_artifact(const std::filesystem::path& path) {
  return io::ArtifactReader(path, kModesSchema, kModesOldestReadableVersion, kModesSchemaVersion);
}

Eigen::Index stored_mode_count(const std::filesystem::path& path) {
  const io::ArtifactReader reader = open_modes_artifact(path);
  return reader.read_vector("omega").size();
}

Eigen::Index stored_rigid_mode_count(const std::filesystem::path& path) {
  const io::ArtifactReader reader = open_modes_artifact(path);
  if (reader.header().schema_version < 3) return 0;
  const std::optional<double> count = reader.numeric_attribute("", "rigid_mode_count");
  if (!count || !(*count >= 0.0)) {
    throw InputError("file '" + path.string() + "': missing or negative root attribute 'rigid_mode_count'");
  }
  return static_cast<Eigen::Index>(*count);
}

void require_modes_of(const std::filesystem::path& modes_path, const std::filesystem::path& fe_path) {
  const io::ArtifactReader reader = open_modes_artifact(modes_path);
  const std::string fe_sha256 = io::sha256_of_file(fe_path);
  for (const io::InputRecord& input : reader.header().inputs) {
    if (input.sha256 == fe_sha256) return;
  }
  throw InputError("file '" + modes_path.string() + "': modes not computed from the FE artifact '" +
                   fe_path.string() + "' (no input with its SHA-256)");
}

ReducedModel read_reduced_model(const std::filesystem::path& path, Eigen::Index modes) {
  const io::ArtifactReader reader = open_modes_artifact(path);
  const Eigen::VectorXd omega = reader.read_vector("omega");
  const Eigen::Index stored = omega.size();
  if (modes < 1 || modes > stored) {
    throw InputError("file '" + path.string() + "', dataset 'omega': " + std::to_string(modes) +
                     " modes requested, the file holds " + std::to_string(stored));
  }
  require_non_negative(reader, "omega", omega);
  const Eigen::VectorXd zeta = reader.read_vector("reduced/zeta", stored);
  require_non_negative(reader, "reduced/zeta", zeta);
  ReducedModel model;
  model.omega = omega.head(modes);
  model.zeta = zeta.head(modes);
  model.G = leading_block(reader, "reduced/G", stored, modes);
  model.A = leading_block(reader, "reduced/A", stored, modes);
  model.Cw = leading_block(reader, "reduced/Cw", stored, modes);
  model.Kcw = leading_block(reader, "reduced/Kcw", stored, modes);
  model.contact_dofs = reader.read_index_vector("dofs/contact");
  model.output_dofs = reader.read_index_vector("dofs/output");
  model.contact_rows = leading_columns(reader, "reduced/contact_rows", model.contact_dofs.size(), modes);
  model.output_rows = leading_columns(reader, "reduced/output_rows", model.output_dofs.size(), modes);
  if (reader.has("reduced/contact_convection"))
    model.contact_convection =
        leading_columns(reader, "reduced/contact_convection", model.contact_dofs.size(), modes);
  if (reader.has("rigid")) model.rigid = reader.read_index_vector("rigid", stored).head(modes);
  if (reader.has("reduced/centrifugal_load"))
    model.centrifugal_load = reader.read_vector("reduced/centrifugal_load", stored).head(modes);
  if (read_base(reader) == ModalBase::free) model.Kw = leading_block(reader, "reduced/Kw", stored, modes);
  return model;
}

}  // namespace railmodal::modal
