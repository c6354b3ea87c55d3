# export/ tests (issue 7): the reduced-blade export (MAT v5, JSON) and the simulator runtime.
ab_test(test_export SOURCES test_export.c LIBS ab_export ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
target_compile_definitions(test_export PRIVATE AB_DEMO="$<TARGET_FILE:flightmodel_demo>")
add_dependencies(test_export aeroblade flightmodel_demo)
# an independent consumer: SciPy (Debian python3-scipy) reads the .mat; Octave when installed
find_program(AB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT AB_PYTHON3)
  find_program(AB_PYTHON3 python3 REQUIRED)
endif()
add_test(NAME test_export_scipy COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_export.py
         --cli $<TARGET_FILE:aeroblade> --demo $<TARGET_FILE:flightmodel_demo> --examples ${AB_EXAMPLES_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR}/scipy)
# the MAT v5 structural check before libmatio (export/mat5_check.c): an independent writer (SciPy) passes,
# corruptions get their exact messages, random ones never a signal
add_test(NAME test_mat5_check COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_mat5.py
         --cli $<TARGET_FILE:aeroblade> --demo $<TARGET_FILE:flightmodel_demo> --examples ${AB_EXAMPLES_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR}/mat5)
# the runtime per frame: ABM4 history at sampled inputs, cached get, set_omega, airfoil tables from memory
ab_test(test_runtime SOURCES test_runtime.c LIBS ab_export ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the runtime's start: periodic by default, a trim call, a free rotor speed as in the loop
ab_test(test_runtime_start SOURCES test_runtime_start.c LIBS ab_export ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# GNU Octave as a second independent consumer (load_aeroblade.m); skipped (77) without octave-cli
add_test(NAME test_export_octave COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_octave.py
         --cli $<TARGET_FILE:aeroblade> --demo $<TARGET_FILE:flightmodel_demo> --examples ${AB_EXAMPLES_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/octave)
set_tests_properties(test_export_octave test_export_scipy test_mat5_check PROPERTIES SKIP_RETURN_CODE 77)
