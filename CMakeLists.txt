cmake_minimum_required(VERSION 3.20)
project(cfsim VERSION 0.1.0 DESCRIPTION "Particle simulation of fresh concrete and mortar" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
add_compile_options(-fno-math-errno -fno-trapping-math)  # see cfsim_plugin_api below
# The instruction set (docs/benchmarks.md): the default build runs on any x86-64 and its vectors
# hold two doubles (SSE2). CFSIM_NATIVE=ON builds for this machine's CPU (AVX2 and FMA where it has
# them). Its results differ in the last bits from the portable build's (a fused multiply-add rounds
# once), so state hashes agree only between builds of the same setting on the same CPU family.
# Plugins built either way load into either engine: the ABI pins Eigen's alignment (below).
option(CFSIM_NATIVE "Build for this machine's CPU (-march=native)" OFF)
if(CFSIM_NATIVE)
  add_compile_options(-march=native)
  set(CFSIM_INSTRUCTION_SET "native (-march=native)")
else()
  set(CFSIM_INSTRUCTION_SET "portable (x86-64)")
endif()

include(GNUInstallDirs)
# Build tree mirrors the installed layout: bin/cfsim finds ../lib/cfsim/plugins in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CFSIM_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/cfsim/plugins)
set(CFSIM_PLUGIN_INSTALL_DIR lib/cfsim/plugins)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
# Debian 12's VTK needs its components named (a bare find_package(VTK) asks for Qt).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

# The plugin API: header-only, the only thing a plugin compiles against. Its usage requirements
# (C++20, Eigen's alignment setting) are what a plugin must match to share the engine's ABI.
add_library(cfsim_plugin_api INTERFACE)
add_library(cfsim::plugin_api ALIAS cfsim_plugin_api)
target_include_directories(cfsim_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/framework>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cfsim>)
target_compile_features(cfsim_plugin_api INTERFACE cxx_std_20)
target_compile_definitions(cfsim_plugin_api INTERFACE EIGEN_MAX_ALIGN_BYTES=16)
# Loops with square roots and selects (the contact laws) vectorise only when sqrt need not set errno
# and a select may evaluate both sides: no cfsim code reads errno or traps floating-point exceptions.
# Plugins get the same through cfsim::plugin_api.
target_compile_options(cfsim_plugin_api INTERFACE -fno-math-errno -fno-trapping-math)
set_target_properties(cfsim_plugin_api PROPERTIES EXPORT_NAME plugin_api)

include(cmake/cfsimPlugin.cmake)

# summary.json records the git revision of the build: regenerated at every build, not only at
# configure time.
add_custom_target(cfsim_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          "-DCFSIM_INSTRUCTION_SET=${CFSIM_INSTRUCTION_SET}"
          -DINPUT=${CMAKE_SOURCE_DIR}/framework/app/version.hpp.in -DOUTPUT=${CMAKE_BINARY_DIR}/generated/version.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.hpp
  COMMENT "git revision"
  VERBATIM)

add_subdirectory(framework)
add_subdirectory(plugins)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS cfsim_plugin_api EXPORT cfsimTargets)
install(EXPORT cfsimTargets NAMESPACE cfsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsim)
install(FILES framework/plugin/plugin_api.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cfsim/plugin)
install(FILES framework/testing/conformance.hpp framework/testing/plugin_loading.hpp framework/testing/contact_conformance.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cfsim/testing)
configure_package_config_file(cmake/cfsimConfig.cmake.in ${CMAKE_BINARY_DIR}/cfsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsim)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cfsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cfsimConfig.cmake ${CMAKE_BINARY_DIR}/cfsimConfigVersion.cmake
              cmake/cfsimPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfsim)
