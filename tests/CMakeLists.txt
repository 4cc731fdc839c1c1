include(GoogleTest)
get_property(cfsim_plugins GLOBAL PROPERTY CFSIM_PLUGIN_TARGETS)

# cfsim_test(<executable> LABEL <unit|verification|validation|slow> SOURCES ...)
# Every test binary knows where the cfsim program, the source tree and the plugin folder are, and
# is built after them.
function(cfsim_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE cfcore GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CFSIM_BINARY="$<TARGET_FILE:cfsim>"
    CFSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CFSIM_BUILD_DIR="${CMAKE_BINARY_DIR}"
    CFSIM_PLUGIN_DIR="${CFSIM_PLUGIN_OUTPUT_DIR}")
  add_dependencies(${name} cfsim ${cfsim_plugins})
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

# Small shared libraries that misbehave on purpose, for the loader's failure tests.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/CMakeLists.txt)
  add_subdirectory(fixtures)
endif()

file(GLOB unit_sources CONFIGURE_DEPENDS unit/*.cpp)
if(unit_sources)
  cfsim_test(unit_tests LABEL unit SOURCES ${unit_sources} support/support.cpp)
  # VTK's reader checks the files our writer produced.
  target_link_libraries(unit_tests PRIVATE ${VTK_LIBRARIES})
  if(TARGET cfsim_test_fixtures)
    add_dependencies(unit_tests cfsim_test_fixtures)
    target_compile_definitions(unit_tests PRIVATE CFSIM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
  endif()
endif()
file(GLOB verification_sources CONFIGURE_DEPENDS verification/*.cpp)
if(verification_sources)
  cfsim_test(verification_tests LABEL verification SOURCES ${verification_sources} support/support.cpp)
endif()
# The workability tests' quick scenes against the dissertation's experiments, in CI.
file(GLOB validation_sources CONFIGURE_DEPENDS validation/*.cpp)
if(validation_sources)
  cfsim_test(validation_tests LABEL validation TIMEOUT 1200 SOURCES ${validation_sources} support/support.cpp)
endif()
file(GLOB slow_sources CONFIGURE_DEPENDS slow/*.cpp)
if(slow_sources)
  cfsim_test(slow_tests LABEL slow TIMEOUT 7200 SOURCES ${slow_sources} support/support.cpp)
endif()
include(${CMAKE_SOURCE_DIR}/plugins/tests.cmake)

# The Python tools' own tests (tools/tests), with the interpreter the tools name.
find_program(CFSIM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(CFSIM_PYTHON)
  add_test(NAME tools.compare COMMAND ${CFSIM_PYTHON} -m unittest discover -s ${CMAKE_SOURCE_DIR}/tools/tests)
  set_tests_properties(tools.compare PROPERTIES LABELS unit TIMEOUT 120)
endif()
