# The railmodal-solve stage: scenario files, systems built from the modal artifacts, result artifacts.
target_sources(railmodal_solver PRIVATE ../scenario.cpp ../model_systems.cpp ../static_chain.cpp ../result_artifact.cpp
  ../contact_force_artifact.cpp)
target_link_libraries(railmodal_solver PUBLIC railmodal_modal PRIVATE tomlplusplus::tomlplusplus)
add_executable(railmodal-solve railmodal-solve.cpp)
target_link_libraries(railmodal-solve PRIVATE railmodal_solver)
# railmodal-roughness: a random roughness profile from a third-octave spectrum (railmodal.roughness).
add_executable(railmodal-roughness railmodal-roughness.cpp)
target_link_libraries(railmodal-roughness PRIVATE railmodal_solver)
# railmodal-contact-force: a rigid wheel on the modal rail over the roughness (railmodal.contact_force).
add_executable(railmodal-contact-force railmodal-contact-force.cpp)
target_link_libraries(railmodal-contact-force PRIVATE railmodal_solver)
# railmodal-wheelset-track: the coupled wheelset on two rails over roughness (railmodal.coupled_result).
add_executable(railmodal-wheelset-track railmodal-wheelset-track.cpp)
target_link_libraries(railmodal-wheelset-track PRIVATE railmodal_solver)
# railmodal-linear: the linearised wheelset/track model (receptances, stability, analytic response).
add_executable(railmodal-linear railmodal-linear.cpp)
target_link_libraries(railmodal-linear PRIVATE railmodal_solver OpenMP::OpenMP_CXX)
