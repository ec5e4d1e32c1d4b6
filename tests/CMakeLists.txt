# Unit tests per directory, stage tests and pipeline smoke tests (ctest + GoogleTest).
include(GoogleTest)

# railmodal_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(railmodal_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RAILMODAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RAILMODAL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir common mesher modal contact solver stages)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The pipeline's linearised-model scripts on generated models (pipelines/plot/test_linear_scripts.py, ~10 s):
# the receptance check's direct FE solve against a dense inverse, its failures on a wrong receptance, swapped
# wheels or a reversed cant, and the plotting scripts.
add_test(NAME PipelineScripts.LinearisedModel
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/pipelines/plot/test_linear_scripts.py)
