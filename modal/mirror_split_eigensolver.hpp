// Base modes of a mirror-symmetric rail by symmetry class (docs/formulation.md §2.6i): the even and the odd
// class each solved by a per-class solver on the pencil (TᵀKT, TᵀMT) of about half the size, in two
// processes at the same time (one core each), the modes merged in ascending ω as φ = T ψ.
#pragma once

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "modal/eigensolver.hpp"
#include "modal/mirror_symmetry.hpp"

namespace railmodal::modal {

class MirrorSplitEigensolver final : public SymmetricEigensolver {
 public:
  // `concurrent`: the odd class in a child process while this one solves the even class, OpenBLAS and
  // Eigen on one thread in each; otherwise one class after the other. `per_class` must outlive this solver.
  MirrorSplitEigensolver(const SymmetricEigensolver& per_class, MirrorMap mirror, bool concurrent);

  // InputError when K or M is not invariant under the mirror map (beyond round-off). A count of modes
  // becomes a frequency limit by inertia counts of the two classes (eq. 2.6i); each class then returns
  // all its modes below that limit, and the lowest `count` of their union are kept.
  EigenPairs lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass,
                          const ModeSelection& selection) const override;

 private:
  const SymmetricEigensolver& per_class_;
  MirrorMap mirror_;
  bool concurrent_;
};

// InputError when the map does not fit the pencil or K or M is not invariant under it (beyond round-off).
void require_mirror_invariant(const Eigen::SparseMatrix<double>& stiffness,
                              const Eigen::SparseMatrix<double>& mass, const MirrorMap& mirror);

// A frequency limit λ* with target ≤ N(λ*) ≤ target + target/50 + 8 and each class's count below it, N the
// sum of the classes' counts `below(λ)` (inertia, eq. 2.6b; one class or the two of eq. 2.6i).
std::pair<double, std::vector<Eigen::Index>> limit_for_count(
    const std::function<std::vector<Eigen::Index>(double)>& below, Eigen::Index target, double lambda_scale,
    Eigen::Index dof_count);

// The lowest m of the two classes' modes (each ascending) in ascending ω as φ = T_c ψ (eq. 2.6i).
EigenPairs merge_class_modes(const std::array<EigenPairs, 2>& found,
                             const Eigen::SparseMatrix<double>& even_basis,
                             const Eigen::SparseMatrix<double>& odd_basis, Eigen::Index m);

}  // namespace railmodal::modal
