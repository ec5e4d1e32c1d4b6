railmodal_add_test(modal_test
  SOURCES beam_element_test.cpp beam_fe_test.cpp beam_modes_test.cpp beam_static_test.cpp
          moving_load_closed_form_test.cpp modal_tools_test.cpp
  LIBS railmodal_modal)
# modal_tools_test runs the stage tools through artifact files.
add_dependencies(modal_test railmodal-mesh-beam railmodal-assemble railmodal-eigs railmodal-static
  railmodal-beam-analytic)
