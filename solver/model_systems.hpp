// The second-order systems railmodal-solve integrates, built from the modal
// stage's artifacts at the scenario's speed V (docs/formulation.md §2, §5):
//  - physical: M q'' + C_eq(V) q' + K_eq(V) q = B F_c, B = unit columns at the
//    loaded DOFs;
//  - modal: eta'' + C~(V) eta' + K~(V) eta = Phi_c^T F_c for the first m modes,
//    optionally with the static correction R added to the outputs.
// Outputs, in this order: the loaded (contact) DOFs, then the output DOFs.
#pragma once

#include <filesystem>
#include <memory>

#include "modal/fe_model.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"
#include "solver/second_order_system.hpp"

namespace railmodal::solver {

// `load_direction` d (empty: one load per loaded DOF): a load along one fixed combination of the loaded
// DOFs, so the system has the single load column B d (modal: Φ_cᵀ d, correction R d) and the
// integrators' load terms cost O(m), not O(m n_c), per step. InputError if d has the wrong size.
std::unique_ptr<SecondOrderSystem> physical_system(const modal::FeModel& fe, double speed,
                                                   const VectorXd& load_direction = {});

// `correction` (may be null) must be for the model's mode count and `speed` (correction_for()).
std::unique_ptr<SecondOrderSystem> modal_system(const modal::ReducedModel& model, double speed,
                                                const modal::StaticCorrection* correction,
                                                const VectorXd& load_direction = {});

// The static correction of `static_file` for the model's m modes (read from `modes_file`) at `speed`: as
// stored when it was made for m modes, else re-derived for m from its m-independent physical flexibility
// (eq. 5.3, no new static solve). InputError naming the file when it was computed from other modes
// (require_static_of_modes, solver/static_chain.hpp), at another speed or for other loaded/output DOFs.
modal::StaticCorrection correction_for(const std::filesystem::path& static_file,
                                       const std::filesystem::path& modes_file,
                                       const modal::ReducedModel& model, double speed);

}  // namespace railmodal::solver
