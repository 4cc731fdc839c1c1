# cfsim_add_plugin(<name> KIND <constitutive|contact|boundary> SOURCES <files...>)
#
# Builds one plugin as a shared module named cfplugin_<kind>_<name>.so, the file name the loader
# looks for. In the cfsim tree it lands in the build's plugin folder and installs with cfsim; out of
# tree it lands in the caller's build folder (point plugin_paths: or CFSIM_PLUGIN_PATH there) and
# installs to <prefix>/lib/cfsim/plugins.
function(cfsim_add_plugin name)
  cmake_parse_arguments(P "" "KIND" "SOURCES" ${ARGN})
  if(NOT P_KIND MATCHES "^(constitutive|contact|boundary)$")
    message(FATAL_ERROR "cfsim_add_plugin(${name}): KIND must be constitutive, contact or boundary")
  endif()
  if(NOT P_SOURCES)
    message(FATAL_ERROR "cfsim_add_plugin(${name}): no SOURCES")
  endif()
  set(target cfplugin_${P_KIND}_${name})
  add_library(${target} MODULE ${P_SOURCES})
  target_link_libraries(${target} PRIVATE cfsim::plugin_api)
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Export the two entry points and nothing else: -fvisibility=hidden does not hide the standard
  # library's template instances (they are declared with default visibility), which an unoptimised
  # build emits as weak exported symbols.
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    set(map ${CMAKE_CURRENT_BINARY_DIR}/cfsim_plugin_exports.map)
    file(CONFIGURE OUTPUT ${map} CONTENT "{\n  global: cf_plugin_abi_version; cf_register_plugins;\n  local: *;\n};\n")
    target_link_options(${target} PRIVATE "LINKER:--version-script=${map}")
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
  endif()
  if(DEFINED CFSIM_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CFSIM_PLUGIN_OUTPUT_DIR})
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION lib/cfsim/plugins)
  set_property(GLOBAL APPEND PROPERTY CFSIM_PLUGIN_TARGETS ${target})
endfunction()
