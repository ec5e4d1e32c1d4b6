# railmodal_contact: wheel/rail contact mechanics (docs/formulation.md §6): normal contact (Hertz), the rigid
# contact geometry of a wheelset on its rails (profiles from mesher/profiles), the tangential models, and the
# contact the solver calls at every time step (wheel_rail_contact: the coupled model's quasi-static state and
# contact law).
add_library(railmodal_contact
  hertz.cpp
  fastsim.cpp
  kalker_linear.cpp
  profile_contact_geometry.cpp
  tangential_checks.cpp
  tangential_models.cpp
  half_space_influence.cpp
  exact_contact.cpp
  wheel_rail_contact.cpp
  linearised_contact.cpp
  # shared by the railmodal-contact subcommands (CLI11 options of the contact patch)
  tools/patch_options.cpp
)
target_include_directories(railmodal_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_contact PUBLIC railmodal_common railmodal_profiles)
# FASTSIM's square roots never see a negative argument: without errno each is one instruction, with no
# error branch in the march (fastsim.cpp).
set_source_files_properties(fastsim.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

add_subdirectory(tools)
