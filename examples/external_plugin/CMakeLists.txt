# Out-of-tree cfsim plugins: builds cfplugin_constitutive_herschel_bulkley.so (SPH) and
# cfplugin_contact_hertz.so (DEM) against an installed cfsim (configure with
# -DCMAKE_PREFIX_PATH=<cfsim prefix>). Nothing of the engine is linked, and none of its dependencies
# (VTK, yaml-cpp, ...) is looked for.
cmake_minimum_required(VERSION 3.20)
project(herschel_bulkley_plugin LANGUAGES CXX)

find_package(cfsim REQUIRED)
cfsim_add_plugin(herschel_bulkley KIND constitutive SOURCES herschel_bulkley.cpp)
cfsim_add_plugin(hertz KIND contact SOURCES hertz.cpp)

# Optional: the cfsim conformance kit on this plugin (needs GoogleTest): -DWITH_CONFORMANCE_TEST=ON,
# then `ctest`. Not needed to build or use the plugin.
option(WITH_CONFORMANCE_TEST "build the conformance test of the plugin (needs GoogleTest)" OFF)
if(WITH_CONFORMANCE_TEST)
  find_package(GTest REQUIRED)
  enable_testing()
  add_executable(test_herschel_bulkley test_herschel_bulkley.cpp)
  target_link_libraries(test_herschel_bulkley PRIVATE cfsim::plugin_api GTest::gtest_main ${CMAKE_DL_LIBS})
  target_compile_definitions(test_herschel_bulkley PRIVATE
    CFSIM_PLUGIN_DIR="$<TARGET_FILE_DIR:cfplugin_constitutive_herschel_bulkley>")
  add_dependencies(test_herschel_bulkley cfplugin_constitutive_herschel_bulkley)
  add_test(NAME herschel_bulkley_conformance COMMAND test_herschel_bulkley)
  add_executable(test_hertz test_hertz.cpp)
  target_link_libraries(test_hertz PRIVATE cfsim::plugin_api GTest::gtest_main ${CMAKE_DL_LIBS})
  target_compile_definitions(test_hertz PRIVATE CFSIM_PLUGIN_DIR="$<TARGET_FILE_DIR:cfplugin_contact_hertz>")
  add_dependencies(test_hertz cfplugin_contact_hertz)
  add_test(NAME hertz_conformance COMMAND test_hertz)
endif()
