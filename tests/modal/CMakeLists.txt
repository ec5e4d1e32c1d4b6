railmodal_add_test(modal_test
  SOURCES beam_element_test.cpp beam_fe_test.cpp beam_modes_test.cpp beam_static_test.cpp
          moving_load_closed_form_test.cpp modal_tools_test.cpp timoshenko_foundation_test.cpp
          quality_gates_test.cpp
  LIBS railmodal_modal)
# modal_tools_test runs the stage tools through artifact files.
add_dependencies(modal_test railmodal-mesh-beam railmodal-assemble railmodal-eigs railmodal-static
  railmodal-beam-analytic)

# 3D solid rail: 20-node hexahedra, bed faces, cyclic assembly (small meshes built in the test).
railmodal_add_test(solid_assembly_test SOURCES solid_assembly_test.cpp LIBS railmodal_modal)
add_dependencies(solid_assembly_test railmodal-mesh-rail railmodal-assemble)
# The 3D rail's modal stage through the tools: static-correction identity, reduced-model round trip,
# sliced vs dense vs single-shift modes, free segment's rigid-body modes.
railmodal_add_test(rail_modes_test SOURCES rail_modes_test.cpp LIBS railmodal_modal)
add_dependencies(rail_modes_test railmodal-mesh-rail railmodal-assemble railmodal-eigs railmodal-static)
# Spectrum-slicing shift-invert Lanczos eigensolver against the dense solver.
railmodal_add_test(slicing_eigensolver_test SOURCES slicing_eigensolver_test.cpp LIBS railmodal_modal)
# Modes by mirror-symmetry class against the whole model's, the mirror map and class bases of a UIC60 rail.
railmodal_add_test(mirror_split_test SOURCES mirror_split_test.cpp LIBS railmodal_modal)
# Block shift-invert Lanczos on a pencil with exactly repeated eigenvalues against the dense solver.
railmodal_add_test(block_lanczos_test SOURCES block_lanczos_test.cpp LIBS railmodal_modal)
# Not a test: wall time and peak memory of the slicing eigensolver on a 50k-DOF pencil.
add_executable(slicing_benchmark slicing_benchmark.cpp)
target_link_libraries(slicing_benchmark PRIVATE railmodal_modal)
# The cyclic UIC60 rail on its bed: lowest vertical and lateral bending pairs against the Timoshenko beam
# on an elastic foundation with the mesh's own section properties.
railmodal_add_test(rail_bending_pairs_test SOURCES rail_bending_pairs_test.cpp LIBS railmodal_modal)
# railmodal-export-modes on a small rail: the .msh reopened with gmsh, the .vtu node order, bad inputs.
railmodal_add_test(mode_export_test SOURCES mode_export_test.cpp LIBS railmodal_modal railmodal::gmsh)
add_dependencies(mode_export_test railmodal-mesh-rail railmodal-assemble railmodal-eigs railmodal-export-modes)
# Free-free models (a cube, a UIC60 segment, a beam) through the dense, slicing and mirror-split solvers:
# rigid-body modes classified as such, zero modes that are not rigid-body motions reported (eq. 2.7d).
railmodal_add_test(rigid_modes_test SOURCES rigid_modes_test.cpp LIBS railmodal_modal)
# The spinning wheelset's FE model: rigid-body fields, the suspension's averaging coupling, the spin's
# convective operators and centrifugal load against identities of the continuum (small meshes in the test).
railmodal_add_test(wheelset_assembly_test SOURCES wheelset_assembly_test.cpp LIBS railmodal_modal)
# railmodal-export-modes on a coarse wheelset: the .msh's hexahedra, wedges and view, the .vtu's VTK node
# orders (hexahedra and wedges, on the geometry) and point data, modes of another mesh refused.
railmodal_add_test(wheelset_export_test SOURCES wheelset_export_test.cpp LIBS railmodal_modal railmodal::gmsh)
add_dependencies(wheelset_export_test railmodal-mesh-wheelset railmodal-assemble railmodal-export-modes)
# Issue 13's rotation check on a thin ring: fixed-frame (Eulerian) against rotating-frame (Lagrangian)
# eigenvalues shifted by kΩ under circumferential refinement, and Bryan's factor.
railmodal_add_test(rotation_check_test SOURCES rotation_check_test.cpp LIBS railmodal_modal)
# The modal stage on MPI: mpirun -np 2 and -np 1 of bin/mpi/railmodal-eigs against bin/railmodal-eigs (same ω
# and subspaces), and a failing job's status. Only with MPI and the MPI MUMPS (cmake/Dependencies.cmake).
if(RAILMODAL_WITH_MPI)
  railmodal_add_test(mpi_eigs_test SOURCES mpi_eigs_test.cpp LIBS railmodal_modal)
  target_compile_definitions(mpi_eigs_test PRIVATE RAILMODAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_eigs_test railmodal-mesh-rail railmodal-assemble railmodal-eigs railmodal-eigs-mpi)
  # The group option (--ranks-per-slice 2, distributed MUMPS per slice, eq. 2.6o): -np 2 and -np 4 against the
  # serial tool, -np 3 refused.
  railmodal_add_test(mpi_group_test SOURCES mpi_group_test.cpp LIBS railmodal_modal)
  target_compile_definitions(mpi_group_test PRIVATE RAILMODAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_group_test railmodal-mesh-rail railmodal-assemble railmodal-eigs railmodal-eigs-mpi)
  # The static stage on MPI (K_eq's LU over the ranks, eq. 5.21): -np 1, 2 and 3 against the serial tool, and
  # a failure on rank 0 while the others wait.
  railmodal_add_test(mpi_static_test SOURCES mpi_static_test.cpp LIBS railmodal_modal)
  target_compile_definitions(mpi_static_test PRIVATE RAILMODAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_static_test railmodal-mesh-rail railmodal-assemble railmodal-eigs railmodal-static
    railmodal-static-mpi)
else()
  message(STATUS "railmodal: mpi_eigs_test, mpi_group_test and mpi_static_test skipped (no MPI or no MPI MUMPS)")
endif()
