cfsim_add_plugin(newtonian KIND constitutive SOURCES constitutive/newtonian/newtonian.cpp)
cfsim_add_plugin(bingham KIND constitutive SOURCES constitutive/bingham/bingham.cpp)
cfsim_add_plugin(regularized_bingham KIND constitutive SOURCES constitutive/regularized_bingham/regularized_bingham.cpp)
cfsim_add_plugin(bi_viscosity KIND constitutive SOURCES constitutive/bi_viscosity/bi_viscosity.cpp)
cfsim_add_plugin(vgm KIND constitutive SOURCES constitutive/vgm/vgm.cpp)
cfsim_add_plugin(repulsive KIND boundary SOURCES boundary/repulsive/repulsive.cpp)
cfsim_add_plugin(murata_slip KIND boundary SOURCES boundary/murata_slip/murata_slip.cpp)
cfsim_add_plugin(linear KIND contact SOURCES contact/linear/linear.cpp)
cfsim_add_plugin(linear_rolling KIND contact SOURCES contact/linear_rolling/linear_rolling.cpp)
cfsim_add_plugin(clump KIND contact SOURCES contact/clump/clump.cpp)
cfsim_add_plugin(parallel_bond KIND contact SOURCES contact/parallel_bond/parallel_bond.cpp)

# Each plugin's tests (plugins/<kind>/<name>/test_*.cpp) build into `plugin_tests`, defined in
# plugins/tests.cmake, which tests/CMakeLists.txt includes once cfsim_test() exists.
