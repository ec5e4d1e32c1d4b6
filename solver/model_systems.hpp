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

std::unique_ptr<SecondOrderSystem> physical_system(const modal::FeModel& fe, double speed);

// `correction` (may be null) must be for the model's mode count and `speed`:
// check_correction_matches() says so with the file named.
std::unique_ptr<SecondOrderSystem> modal_system(const modal::ReducedModel& model, double speed,
                                                const modal::StaticCorrection* correction);

// InputError naming `static_file` when the correction was computed for
// another number of modes, another speed or other loaded DOFs.
void check_correction_matches(const modal::StaticCorrection& correction,
                              const std::filesystem::path& static_file, const modal::ReducedModel& model,
                              double speed);

}  // namespace railmodal::solver
