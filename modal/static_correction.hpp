// Static modal correction (residual flexibility), docs/formulation.md §5, and
// its artifact railmodal.static (docs/artifacts.md):
//
//     R = K_eq⁻¹ B − Φ K̃⁻¹ Φᵀ B        (eq. 5.1)
//
// at one speed V, K_eq = K + Kw − V² A + V Kcw (non-symmetric) and K̃ = K̃(V)
// of the first m modes. Only the rows of R at the loaded and output DOFs are
// formed, so only those rows of Φ are needed. For receptances, the residual's
// frequency dependence to second order, R(s) = R₀ + s R₁ + s² R₂ (eq. 5.7), at
// the loaded DOFs: the truncated modes' own damping and inertia, from the
// residual fields, for which the whole Φ is needed.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <memory>
#include <optional>

#include "modal/fe_model.hpp"
#include "modal/mumps_group.hpp"
#include "modal/reduced_model.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::modal {

inline constexpr const char* kStaticSchema = "railmodal.static";
// 2: full_static/output (truncation without a new solve); 3: the root attribute zero_frequency_fields (a free
// base's six rigid modes hold one zero field, eq. 5.5a); 4: residual_series/ (eq. 5.7); 5: the residual
// fields' convective rows (residual_flexibility/contact_convection, full_static/contact_convection, eqs.
// 5.10–5.11). Versions 2 to 4 are still read (2 and 3 without the series, all without the rows).
inline constexpr int kStaticSchemaVersion = 5;
inline constexpr int kStaticOldestReadableVersion = 2;

struct StaticCorrection {
  double speed = 0.0;      // V (m/s)
  Eigen::Index modes = 0;  // m
  // r, the FE model's zero-frequency fields the border holds (eq. 5.5); −1 when unknown (version 2: then
  // every rigid-body mode, as the suspension was in the base).
  Eigen::Index zero_fields = -1;
  Eigen::MatrixXd contact;        // R_cc (n_c x n_c, m/N)
  Eigen::MatrixXd output;         // R_oc (n_o x n_c, m/N)
  Eigen::MatrixXd full_contact;   // (K_eq⁻¹ B)_c: the physical static flexibility at the loaded DOFs
  Eigen::MatrixXd full_output;    // (K_eq⁻¹ B)_o: the same at the output DOFs
  Eigen::MatrixXd modal_contact;  // Φ_c K̃⁻¹ Φ_cᵀ: what the m modes alone give
  // D_c X̂ (n_c x n_c, 1/N, eq. 5.10): the convective derivative at the loaded DOFs of the residual fields
  // X̂ = K_eq⁻¹B − Φ K̃⁻¹ Φ_cᵀ, so that the residual's material velocity there is −V D_c X̂ f (eq. 3.20); and
  // D_c K_eq⁻¹B, its part that does not depend on m (truncation, eq. 5.11). Empty when the FE model or the
  // modes have no D_c (before their versions 5) or from a static artifact before version 5.
  Eigen::MatrixXd contact_convection, full_contact_convection;
  bool has_convection() const { return contact_convection.size() > 0; }
  // The residual's series in s at the loaded DOFs (eq. 5.7): R₁ (m s/N) and R₂ (m s²/N). Empty when made
  // without the mode shapes, by truncation (eq. 5.3 needs no shapes, eq. 5.8 does) or from a version 2 or 3
  // file.
  Eigen::MatrixXd first_order, second_order;
  // ‖Ŷᵀ K_eq X̂ − R_cc‖ / ‖R_cc‖ (Ĝ K_eq Ĝ = Ĝ, eq. 5.9): the left and right residual fields' check.
  double series_identity_error = 0.0;
  bool has_series() const { return first_order.size() > 0; }
  // ‖Φ_c K̃⁻¹ Φ_cᵀ + R_cc − (K_eq⁻¹B)_c‖ / ‖(K_eq⁻¹B)_c‖ (eq. 5.2, Frobenius).
  double identity_error = 0.0;
  // ‖K_eq X − B‖ / ‖B‖ of the sparse static solve (Frobenius).
  double static_solve_residual = 0.0;
};

struct StaticSolution {
  Eigen::MatrixXd displacements;   // X = K_eq(V)⁻¹ loads (n_dofs x loads.cols())
  double relative_residual = 0.0;  // ‖K_eq X − loads‖ / ‖loads‖ (Frobenius)
};
// K_eq(V)⁻¹ by a sparse LU (MUMPS, modal/sparse_lu.hpp) factorised once for every solve; with zero-frequency
// fields Φ₀ (the wheelset's spin, a free body) the bordered system of eq. 5.5 (inertia relief: X
// M-orthogonal to Φ₀). With `group` (the MPI build) the LU is spread over its ranks (eq. 5.21), the solves
// made on its leader. NumericalError if the matrix is singular or a solve's residual shows it nearly is.
class StaticFlexibility {
 public:
  StaticFlexibility(const FeModel& fe, double speed, std::optional<MumpsGroup> group = std::nullopt);
  ~StaticFlexibility();
  StaticFlexibility(const StaticFlexibility&) = delete;
  StaticFlexibility& operator=(const StaticFlexibility&) = delete;
  StaticSolution solve(const Eigen::MatrixXd& loads) const;
  // K_eq(V)ᵀ X = loads by the same LU (its transposed solve, eq. 5.20): the left residual fields of
  // eq. 5.8 (K_eq is non-symmetric for V Kcw ≠ 0) without a second factorisation. relative_residual is
  // ‖K_eqᵀ X − loads‖ / ‖loads‖.
  StaticSolution solve_transposed(const Eigen::MatrixXd& loads) const;
  // The factorised K_eq(V), bordered by M Φ₀ where there are zero-frequency fields (its first n rows and
  // columns K_eq itself).
  const SparseMatrix& stiffness() const;

 private:
  StaticSolution solve_system(const Eigen::MatrixXd& loads, bool transposed) const;
  struct Factorisation;
  std::unique_ptr<Factorisation> factorisation_;
  double speed_;
};
StaticSolution static_displacements(const FeModel& fe, double speed, const Eigen::MatrixXd& loads);

// R of eq. 5.1 for the modes of `model` (already truncated to m), both terms bordered by the zero-frequency
// fields where there are any (eq. 5.5); with `shapes` (the same m modes' Φ, dofs x m) its series (eqs.
// 5.7–5.8) too. The loaded DOFs are model.contact_dofs, which must be the FE model's; the rigid-body modes
// kept must be the FE model's zero-frequency fields (InputError otherwise). K_eq's LU over `group`'s ranks
// where one is given (eq. 5.21).
StaticCorrection static_correction(const FeModel& fe, const ReducedModel& model, double speed,
                                   const Eigen::MatrixXd* shapes = nullptr,
                                   std::optional<MumpsGroup> group = std::nullopt);

// R for the modes of `model` (the first m of those the correction was made with, or any other m of the
// same FE model) from the physical flexibility (K_eq⁻¹B)_c,o the correction carries, which does not
// depend on m (eq. 5.3): truncation needs no new static solve; D_c X̂ likewise (eq. 5.11) when both the
// correction and the modes have their convective rows. InputError if the speed differs. The series
// is dropped (it needs the residual fields, eq. 5.8), unless m is the correction's own.
StaticCorrection truncated_correction(const StaticCorrection& correction, const ReducedModel& model,
                                      double speed);

// The correction of the same body with a stiffness-proportional damping β K_eq(V) added to its physical
// damping (and β K̃(V) to the modes'), from the series alone (eq. 5.9): R₁ − β R₀, R₂ − 2β R₁ + β² R₀.
// InputError without the series or for β not finite or negative.
StaticCorrection with_stiffness_damping(const StaticCorrection& correction, double beta);

void write_static_correction(const StaticCorrection& correction, io::ArtifactWriter& writer);
StaticCorrection read_static_correction(const std::filesystem::path& path);

}  // namespace railmodal::modal
