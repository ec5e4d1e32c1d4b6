# Stage-tool and pipeline tests: the tools run as a user runs them, through artifact files.
railmodal_add_test(stages_test
  SOURCES beam1d_pipeline_test.cpp rail_pipeline_test.cpp solve_tool_test.cpp input_gates_test.cpp
  LIBS railmodal_common nlohmann_json::nlohmann_json hdf5::hdf5)
# The tools must exist before these tests run.
add_dependencies(stages_test railmodal-mesh-beam railmodal-assemble railmodal-eigs railmodal-static
  railmodal-beam-analytic railmodal-solve railmodal-mesh-rail railmodal-roughness railmodal-contact-force
  railmodal-export-modes)
