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
  shifted_pencil.cpp
  solid_assembly.cpp
  solid_element.cpp
  static_correction.cpp
  timoshenko_foundation.cpp
  mode_count.cpp
)
target_include_directories(railmodal_modal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_modal PUBLIC railmodal_common railmodal_mesher
  PRIVATE railmodal::suitesparse railmodal::mumps railmodal::arpack OpenMP::OpenMP_CXX)

# Stage tools: mesh -> FE matrices -> base modes / reduced model -> static correction; closed-form reference.
foreach(tool railmodal-assemble railmodal-eigs railmodal-static railmodal-beam-analytic
    railmodal-export-modes railmodal-mode-count)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE railmodal_modal)
endforeach()
