// Modal reduction of the moving-frame rail (docs/formulation.md §2, eqs. 2.6–2.8)
// and its artifact railmodal.modes (docs/artifacts.md). With q = Φ η and
// M-normalised base modes Φ:
//
//     η̈ + C̃(V) η̇ + K̃(V) η = Φ_cᵀ F_c  (+ V² Φᵀ f_c for the wheelset, eq. 3.11)
//     K̃(V) = diag(ω²) [+ K̃w] − V² Ã + V K̃cw,    C̃(V) = diag(2ζω) + C̃w − 2V G̃
//
// K̃w = ΦᵀKwΦ only for a free base (the modes of K alone, Kw left out of the eigenproblem, eq. 2.8a).
//
// Every projected matrix is stored for all computed modes; the first m modes'
// model is the leading m x m block, so truncation needs no new solve.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <vector>

#include "common/artifact.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"

namespace railmodal::modal {

inline constexpr const char* kModesSchema = "railmodal.modes";
// Version 2: `backward_error` (η) and `relative_residual` (ρ, version 1 stored η under that name) with
// `round_off_floor`; version 3: `zero_backward_error` (β), `rigid_content` (c), `rigid` and the root
// attribute `rigid_mode_count` (eqs. 2.7b–2.7d); version 4: the root attribute `base` and, for a free
// base, `reduced/Kw` (eq. 2.8a); version 5: `reduced/contact_convection` (D_c Φ, eq. 3.22) when the FE
// artifact has D_c. Versions 1 to 4 are still read (1 to 3 all with Kw in the base; before 5 without D_c Φ).
inline constexpr int kModesSchemaVersion = 5;
inline constexpr int kModesOldestReadableVersion = 1;

// What the base modes diagonalise (eq. 2.8a): K + Kw (the rail on its bed, the wheelset on its
// suspension: the default) or K alone (a free base: a free wheelset's six rigid-body modes, the suspension
// projected).
enum class ModalBase { attached, free };
const char* to_string(ModalBase base);

struct ReducedModel {
  Eigen::VectorXd omega;          // ω_r (rad/s), ascending
  Eigen::VectorXd zeta;           // modal damping ratios ζ_r
  Eigen::MatrixXd G, A, Cw, Kcw;  // ΦᵀGΦ, ΦᵀAΦ, ΦᵀCwΦ, ΦᵀKcwΦ (m x m)
  Eigen::MatrixXd contact_rows;   // Φ at the loaded DOFs (n_c x m)
  Eigen::MatrixXd output_rows;    // Φ at the output DOFs (n_o x m)
  Eigen::VectorXi contact_dofs, output_dofs;
  // Φᵀ f_c, the centrifugal load per unit V² on the modes (the wheelset, eq. 3.12); empty for the rail.
  Eigen::VectorXd centrifugal_load;
  // 1 for a zero-frequency rigid-body mode (eq. 2.7d: the wheelset's spin, a free body's six); empty when
  // unknown (a model projected in memory, a modes artifact of version 1 or 2): none.
  Eigen::VectorXi rigid;
  // ΦᵀKwΦ (m x m) when the base is free (eq. 2.8a); empty when Kw is in the base (diag(ω²) holds it).
  Eigen::MatrixXd Kw;
  // D_c Φ (n_c x m, eq. 3.22): the convective derivative (d·∇) of the modes at the loaded DOFs, the material
  // velocity there ẇ − V D_c Φ η (eq. 3.20); empty when the FE artifact had no D_c (before its version 5).
  Eigen::MatrixXd contact_convection;

  ModalBase base() const { return Kw.size() > 0 ? ModalBase::free : ModalBase::attached; }
  Eigen::Index mode_count() const { return omega.size(); }
  // Indices of the rigid-body modes among the modes.
  std::vector<Eigen::Index> rigid_modes() const;
  // The model of the first m modes (leading blocks). InputError unless 1 ≤ m ≤ mode_count().
  ReducedModel leading(Eigen::Index m) const;
};

// Projection of the FE matrices on the modes (eq. 2.7), the mirror classes exactly decoupled (eq. 2.7e);
// `zeta` one per mode; `base` what the modes diagonalise (free: Kw projected too, eq. 2.8a); `projection`
// forms each ΦᵀXΦ (none: project_sparse on this process; over MPI, modal/mpi_row_blocks.hpp).
ReducedModel project(const FeModel& fe, const EigenPairs& modes, const Eigen::VectorXd& zeta,
                     ModalBase base = ModalBase::attached, const SparseProjection& projection = {});

// The stiffness whose modes the base holds: K + Kw (attached) or K (free).
SparseMatrix base_stiffness(const FeModel& fe, ModalBase base);

// The modal coordinates E₀ (m x r) of the FE model's r zero-frequency fields Φ₀ (those of K + Kw, eq. 5.4):
// E₀ = ΦᵀMΦ₀, found from the reduced model alone as the null vectors of K̃(0) among the rigid-body modes
// (eq. 5.5a): the unit columns of the rigid modes when Kw is in the base; in a free base the null space of
// the rigid block of K̃w (the spin among the six). NumericalError when the rigid modes do not hold r null
// vectors.
Eigen::MatrixXd zero_frequency_coordinates(const ReducedModel& model, Eigen::Index fields);

// K̃(V) = diag(ω²) + K̃w − V² Ã + V K̃cw  (eqs. 2.8, 2.8a)
Eigen::MatrixXd modal_stiffness(const ReducedModel& model, double speed);
// C̃(V) = diag(2ζω) + C̃w − 2V G̃  (eq. 2.8)
// Φᵀ C_eq(V) Φ = C̃w − 2V G̃: the physical damping's projection, without the modal damping ζ (eq. 5.8)
Eigen::MatrixXd modal_equivalent_damping(const ReducedModel& model, double speed);
Eigen::MatrixXd modal_damping(const ReducedModel& model, double speed);

// Writes railmodal.modes: the modes, their quality and the reduced model.
void write_modes(const EigenPairs& modes, const ModeQuality& quality, const ReducedModel& model,
                 io::ArtifactWriter& writer);

// Reads the reduced model of the first `modes` modes of a railmodal.modes
// artifact (never the full mode shapes). InputError naming the file when it
// holds fewer modes or is inconsistent.
ReducedModel read_reduced_model(const std::filesystem::path& path, Eigen::Index modes);
// A railmodal.modes artifact opened for reading, of any version this build reads; errors name the file.
io::ArtifactReader open_modes_artifact(const std::filesystem::path& path);
// The number of modes a railmodal.modes artifact holds.
Eigen::Index stored_mode_count(const std::filesystem::path& path);
// The number of rigid-body modes among them (eq. 2.7d); 0 for an artifact of version 1 or 2, which did not
// classify them.
Eigen::Index stored_rigid_mode_count(const std::filesystem::path& path);
// InputError unless the modes artifact was computed from this FE artifact
// (its `inputs` record the FE file's SHA-256): modes of another model would
// silently give a wrong reduced model and correction.
void require_modes_of(const std::filesystem::path& modes_path, const std::filesystem::path& fe_path);

}  // namespace railmodal::modal
