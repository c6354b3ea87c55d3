ab_test(test_modal SOURCES test_modal.c LIBS ab_modal ab_fem)
if(AB_BUILD_BENCH)
  # solver-only benchmark (not a ctest): build-*/tests/modal/bench_modes_solver
  add_executable(bench_modes_solver ${AB_TESTS_DIR}/bench/bench_modes_solver.c)
  target_link_libraries(bench_modes_solver PRIVATE ab_options ab_modal ab_fem m)
  target_include_directories(bench_modes_solver PRIVATE ${AB_TESTS_DIR})
endif()
ab_test(test_modal_check SOURCES test_check.c LIBS ab_modal ab_beam ab_fem ab_input ab_core)
