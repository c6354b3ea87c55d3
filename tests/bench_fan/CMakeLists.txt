# Fan-diagram sweep benchmark (a program, not a ctest): build/tests/bench_fan/bench_fan
add_executable(bench_fan bench_fan.c)
target_link_libraries(bench_fan PRIVATE ab_options ab_modal ab_beam ab_fem ab_input ab_core m)
# Sweep fast path vs full solves at every point (fan and H study on bo105, 50 elements), full-solve count, no allocation per point
ab_test(test_sweep SOURCES test_sweep.c LIBS ab_modal ab_beam ab_fem ab_input ab_core LABELS modal)
