railmodal_add_test(modal_test
  SOURCES beam_element_test.cpp beam_fe_test.cpp beam_modes_test.cpp beam_static_test.cpp
          moving_load_closed_form_test.cpp modal_tools_test.cpp
  LIBS railmodal_modal)
# modal_tools_test runs the stage tools through artifact files.
add_dependencies(modal_test railmodal-mesh-beam railmodal-assemble railmodal-eigs railmodal-static
  railmodal-beam-analytic)

# 3D solid rail: 20-node hexahedra, bed faces, cyclic assembly (small meshes built in the test).
railmodal_add_test(solid_assembly_test SOURCES solid_assembly_test.cpp LIBS railmodal_modal)
add_dependencies(solid_assembly_test railmodal-mesh-rail railmodal-assemble)
# Spectrum-slicing shift-invert Lanczos eigensolver against the dense solver.
railmodal_add_test(slicing_eigensolver_test SOURCES slicing_eigensolver_test.cpp LIBS railmodal_modal)
# Not a test: wall time and peak memory of the slicing eigensolver on a 50k-DOF pencil.
add_executable(slicing_benchmark slicing_benchmark.cpp)
target_link_libraries(slicing_benchmark PRIVATE railmodal_modal)
