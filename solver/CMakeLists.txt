# railmodal_solver: modal time integration (decoupled, Newmark, Runge-Kutta), loads, contact, roughness.
# Time integration as implemented: docs/integrators.md.
add_library(railmodal_solver
  second_order_system.cpp
  sparse_factorisations.cpp
  phi_functions.cpp
  state_space_basis.cpp
  integration_support.cpp
  decoupled.cpp
  decoupled_stepper.cpp
  coupled_bodies.cpp
  coupled_integrators.cpp
  wheel_rail_interaction.cpp
  wheelset_track.cpp
  wheelset_track_scenario.cpp
  rational_spectrum.cpp
  linearised_wheelset_track.cpp
  newmark.cpp
  dormand_prince.cpp
  discrepancy.cpp
  roughness.cpp
  uniform_series.cpp
  run_size.cpp
  mode_shape_placement.cpp
)
target_include_directories(railmodal_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_solver PUBLIC railmodal_common railmodal_contact
  PRIVATE railmodal::lapacke railmodal::suitesparse railmodal::fftw OpenMP::OpenMP_CXX)
add_subdirectory(tools)
