# railmodal_common: what every stage uses (artifact I/O, stage-tool scaffolding, logging, version, the
# strict key check of TOML inputs).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.hpp @ONLY)
add_library(railmodal_common
  artifact.cpp
  interrupt.cpp
  hdf5_util.cpp
  log.cpp
  option_checks.cpp
  resources.cpp
  stage_tool.cpp
  toml_keys.cpp
)
target_include_directories(railmodal_common PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(railmodal_common
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE hdf5::hdf5 OpenSSL::Crypto ZLIB::ZLIB OpenMP::OpenMP_CXX)
# toml_keys.hpp includes toml++: a library using it links tomlplusplus::tomlplusplus itself (mesher, solver),
# so toml++'s compile flags stay off the targets that read no TOML.
target_link_libraries(railmodal_common PRIVATE tomlplusplus::tomlplusplus)
