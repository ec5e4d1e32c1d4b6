# Solver unit tests: integrators against closed forms, convergence orders,
# dense vs sparse systems (docs/integrators.md).
railmodal_add_test(solver_test
  SOURCES test_phi_functions.cpp test_decoupled.cpp test_newmark.cpp test_dormand_prince.cpp test_systems.cpp
  LIBS railmodal_solver)
# Own executable: it interposes malloc to count allocations.
railmodal_add_test(solver_allocation_test SOURCES test_allocation.cpp LIBS railmodal_solver)

# Per-step cost benchmark, run by hand (not a test).
add_executable(solver_bench bench_integrators.cpp)
target_link_libraries(solver_bench PRIVATE railmodal_solver)
set_target_properties(solver_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Roughness synthesis, third-octave analysis and contact filter, and the railmodal-roughness tool.
railmodal_add_test(roughness_test SOURCES roughness_test.cpp LIBS railmodal_solver)
add_dependencies(roughness_test railmodal-roughness)
# The rigid wheel on a modal rail through Hertz contact (the contact-force generator).
railmodal_add_test(contact_test SOURCES contact_test.cpp LIBS railmodal_solver)
# Coupled bodies under a state-dependent load: the three schemes (docs/integrators.md §4.8).
railmodal_add_test(coupled_stepping_test SOURCES test_coupled_stepping.cpp LIBS railmodal_solver)
# Set-up and per-step cost of the coupled schemes at the paper's size, run by hand (not a test).
add_executable(coupled_bench bench_coupled.cpp)
target_link_libraries(coupled_bench PRIVATE railmodal_solver)
railmodal_add_test(wheelset_track_test SOURCES wheelset_track_test.cpp LIBS railmodal_solver railmodal_modal)
# railmodal-wheelset-track through its files.
railmodal_add_test(wheelset_track_tool_test SOURCES wheelset_track_tool_test.cpp LIBS railmodal_solver railmodal_modal)
add_dependencies(wheelset_track_tool_test railmodal-wheelset-track railmodal-roughness)
railmodal_add_test(linearised_model_test SOURCES linearised_model_test.cpp LIBS railmodal_solver railmodal_modal)
# Coupled mode shapes on the placed wheelset and rails: Φη read back from the .vtu, the placement against the
# contact geometry, the reflected rail's cells, bad inputs.
railmodal_add_test(placed_mode_shapes_test SOURCES placed_mode_shapes_test.cpp
  LIBS railmodal_solver railmodal_modal railmodal::gmsh)
add_dependencies(placed_mode_shapes_test railmodal-mesh-rail railmodal-mesh-wheelset)
# Time and peak memory of a coupled mode shape on a large rail, run by hand (not a test).
add_executable(bench_placed_mode_shapes bench_placed_mode_shapes.cpp)
target_link_libraries(bench_placed_mode_shapes PRIVATE railmodal_solver railmodal_modal)
target_compile_definitions(bench_placed_mode_shapes PRIVATE RAILMODAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_placed_mode_shapes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The coupled model under the linearised contact law against its assembled linear system; energy and spin.
railmodal_add_test(wheelset_track_linear_test SOURCES wheelset_track_linear_test.cpp LIBS railmodal_solver railmodal_modal)
