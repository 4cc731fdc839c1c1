# Included at the end of tests/CMakeLists.txt, where cfsim_test() is defined.
#
# plugin_tests: every plugin's own unit tests, plugins/<kind>/<name>/test_*.cpp (a model is one
# folder with its code, its parameter schema and its tests). They load the plugins the real way,
# from the build's plugin folder.
file(GLOB cfsim_plugin_test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugins/*/*/test_*.cpp)
if(cfsim_plugin_test_sources)
  cfsim_test(plugin_tests LABEL unit SOURCES ${cfsim_plugin_test_sources})
  # The helpers the plugin tests share: #include "testing/law_testing.hpp" (plugins/testing/).
  target_include_directories(plugin_tests PRIVATE ${CMAKE_SOURCE_DIR}/plugins)
endif()

# The out-of-tree plugin test (tests/unit/test_external_plugin.cpp) configures and builds
# examples/external_plugin with the same CMake, generator and compiler as this build.
if(TARGET unit_tests)
  target_compile_definitions(unit_tests PRIVATE
    CFSIM_CMAKE_COMMAND="${CMAKE_COMMAND}"
    CFSIM_CMAKE_GENERATOR="${CMAKE_GENERATOR}"
    CFSIM_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
endif()
