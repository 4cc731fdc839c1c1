add_library(cfcore STATIC
  core/errors.cpp core/log.cpp core/units.cpp core/particle_store.cpp
  neighbors/neighbor_search.cpp
  geometry/shapes.cpp geometry/fill.cpp
  plugin/registry.cpp
  scene/yaml_cursor.cpp scene/scene.cpp scene/run_model.cpp scene/param_reader.cpp
  methods/sph/sph.cpp methods/sph/kernel.cpp methods/sph/seeding.cpp methods/sph/velocity_gradient.cpp
  methods/sph/pair_pass.cpp methods/sph/law_batches.cpp methods/sph/normal_stress.cpp methods/sph/integrator.cpp
  methods/sph/implicit_viscosity.cpp methods/sph/implicit_pressure.cpp methods/sph/pair_pattern.cpp solvers/linear_solver.cpp
  methods/dem/dem.cpp methods/dem/dem_lists.cpp methods/dem/contact_store.cpp methods/dem/dem_setup.cpp methods/dem/dem_section.cpp methods/sph/sph_section.cpp methods/registry.cpp
  probes/analytic.cpp probes/probes.cpp probes/flow_probes.cpp probes/workability_probes.cpp probes/dem_probes.cpp
  io/atomic_file.cpp io/vtk_writer.cpp io/checkpoint.cpp
  app/simulation.cpp app/wait_policy.cpp)
target_include_directories(cfcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
add_dependencies(cfcore cfsim_version)
target_link_libraries(cfcore PUBLIC cfsim::plugin_api Eigen3::Eigen yaml-cpp fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
                                    OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS}
                             PRIVATE ${VTK_LIBRARIES})

add_executable(cfsim app/cfsim.cpp)
target_link_libraries(cfsim PRIVATE cfcore CLI11::CLI11)
install(TARGETS cfsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# DEM set-up of the standing-time model: formulas, touching pairs, clump seeding, bond placement.
target_sources(cfcore PRIVATE
  methods/dem/standing_time.cpp methods/dem/contact_graph.cpp
  methods/dem/clump_seeding.cpp methods/dem/bond_placement.cpp)
