# CLI-level tests: the `aeroblade` program run as a user (and outside tests) would run it.
# Python 3 (Debian's, with NumPy/SciPy) drives the binary and checks the JSON contract of spec/cli.md.
find_program(AB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT AB_PYTHON3)
  find_program(AB_PYTHON3 python3 REQUIRED)
endif()
add_test(NAME cli_modes COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
         --cli $<TARGET_FILE:aeroblade> --examples ${AB_EXAMPLES_DIR} --tests ${AB_TESTS_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli_fan_hstudy COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_fan.py
         --cli $<TARGET_FILE:aeroblade> --examples ${AB_EXAMPLES_DIR} --reference ${AB_REFERENCE_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR}/fan)
add_test(NAME cli_examples COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_examples.py
         --cli $<TARGET_FILE:aeroblade> --examples ${AB_EXAMPLES_DIR} --reference ${AB_REFERENCE_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR}/examples)
# without NumPy/SciPy the example check skips (exit 77) instead of passing
set_tests_properties(cli_examples PROPERTIES SKIP_RETURN_CODE 77)
# the PCA-2 autogiro rotor (examples/pca2.yaml) in free autorotation against NACA TR 515's tunnel tables
add_test(NAME cli_pca2 COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_pca2.py
         --cli $<TARGET_FILE:aeroblade> --model ${AB_EXAMPLES_DIR}/pca2.yaml --reference ${AB_REFERENCE_DIR}
         --work ${CMAKE_CURRENT_BINARY_DIR}/pca2)
