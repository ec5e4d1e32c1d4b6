# railmodal_common: artifact I/O (also read back by h5py/scipy), stage-tool scaffolding, logging, the strict
# key check of TOML inputs.
railmodal_add_test(common_test
  SOURCES artifact_test.cpp artifact_errors_test.cpp python_interop_test.cpp stage_tool_test.cpp log_test.cpp
          option_checks_test.cpp toml_keys_test.cpp
  LIBS railmodal_common hdf5::hdf5 tomlplusplus::tomlplusplus)
