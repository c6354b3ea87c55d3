# Benchmark of the aeroelastic loop (issue 6 performance target): built, not a ctest.
add_executable(bench_coupling bench_coupling.c)
target_link_libraries(bench_coupling PRIVATE ab_options ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core m)
target_include_directories(bench_coupling PRIVATE ${AB_TESTS_DIR})
target_compile_definitions(bench_coupling PRIVATE AB_EXAMPLES_DIR="${AB_EXAMPLES_DIR}")
# Benchmark of the stability analysis (eigen, Floquet, a rotor-speed sweep)
add_executable(bench_stability bench_stability.c)
target_link_libraries(bench_stability PRIVATE ab_options ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core m)
target_compile_definitions(bench_stability PRIVATE AB_EXAMPLES_DIR="${AB_EXAMPLES_DIR}")
