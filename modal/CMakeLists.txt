# railmodal_modal: FE assembly, moving-frame operators, bedding, cyclic closure, eigensolvers,
# reduced models, static correction.
add_library(railmodal_modal
  beam_element.cpp
  blas.cpp
  critical_speed.cpp
  block_lanczos.cpp
  eigensolver.cpp
  slicing_eigensolver.cpp
  fe_model.cpp
  mirror_split_eigensolver.cpp
  mirror_symmetry.cpp
  mode_export.cpp
  placed_mode_shapes.cpp
  moving_load_closed_form.cpp
  reduced_model.cpp
  rotating_frame.cpp
  solid_assembly.cpp
  solid_element.cpp
  static_correction.cpp
  timoshenko_foundation.cpp
  mode_count.cpp
)
target_include_directories(railmodal_modal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_modal PUBLIC railmodal_common railmodal_mesher
  PRIVATE railmodal::suitesparse railmodal::arpack OpenMP::OpenMP_CXX)

# MUMPS's callers (the shifted pencils' LDLᵀ, the static stage's LU; the only sources that call MUMPS), once
# per MUMPS build: the sequential one for every executable, the MPI one (MPI_COMM_SELF per rank, or a group's
# communicator) for those whose RAILMODAL_MPI property is set.
set(RAILMODAL_MUMPS_SOURCES mumps_instance.cpp shifted_pencil.cpp sparse_lu.cpp)
add_library(railmodal_mumps ${RAILMODAL_MUMPS_SOURCES})
target_include_directories(railmodal_mumps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_mumps PUBLIC railmodal_common PRIVATE railmodal::mumps)
if(RAILMODAL_WITH_MPI)
  add_library(railmodal_mumps_mpi ${RAILMODAL_MUMPS_SOURCES})
  target_include_directories(railmodal_mumps_mpi PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(railmodal_mumps_mpi PRIVATE RAILMODAL_WITH_MPI)
  target_link_libraries(railmodal_mumps_mpi PUBLIC railmodal_common PRIVATE railmodal::mumps_mpi)
  target_link_libraries(railmodal_modal INTERFACE
    $<IF:$<BOOL:$<TARGET_PROPERTY:RAILMODAL_MPI>>,railmodal_mumps_mpi,railmodal_mumps>)
else()
  target_link_libraries(railmodal_modal INTERFACE railmodal_mumps)
endif()

# Stage tools: mesh -> FE matrices -> base modes / reduced model -> static correction; closed-form reference.
foreach(tool railmodal-assemble railmodal-eigs railmodal-static railmodal-beam-analytic
    railmodal-export-modes railmodal-mode-count)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE railmodal_modal)
endforeach()

# railmodal-eigs on MPI (modal/mpi_slicing.*): the same source and options, slices and symmetry classes over
# the ranks of `mpirun -np N build/bin/mpi/railmodal-eigs ...`.
if(RAILMODAL_WITH_MPI)
  add_executable(railmodal-eigs-mpi tools/railmodal-eigs.cpp mpi_slicing.cpp mpi_row_blocks.cpp mpi_session.cpp)
  set_target_properties(railmodal-eigs-mpi PROPERTIES OUTPUT_NAME railmodal-eigs RAILMODAL_MPI ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/mpi)
  target_compile_definitions(railmodal-eigs-mpi PRIVATE RAILMODAL_WITH_MPI)
  target_link_libraries(railmodal-eigs-mpi PRIVATE railmodal_modal MPI::MPI_CXX)
  # railmodal-static on MPI: K_eq's LU over the ranks (docs/formulation.md eq. 5.21).
  add_executable(railmodal-static-mpi tools/railmodal-static.cpp mpi_session.cpp)
  set_target_properties(railmodal-static-mpi PROPERTIES OUTPUT_NAME railmodal-static RAILMODAL_MPI ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/mpi)
  target_compile_definitions(railmodal-static-mpi PRIVATE RAILMODAL_WITH_MPI)
  target_link_libraries(railmodal-static-mpi PRIVATE railmodal_modal MPI::MPI_CXX)
endif()
