# coupling/ tests: the aeroelastic loop (issue 6 acceptance) and the modal reduction on real beams.
ab_test(test_coupling SOURCES test_coupling.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the reduced GHM blade (examples/ghm.yaml): reduction properties and the H study
ab_test(test_coupling_ghm SOURCES test_coupling_ghm.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the full chain (beam finite elements -> modes -> reduction -> loop) on the stiff hinged blade
ab_test(test_coupling_fe SOURCES test_coupling_fe.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the simulate and trim commands (spec/cli.md)
ab_test(test_coupling_cli SOURCES test_coupling_cli.c LIBS ab::cjson)
add_dependencies(test_coupling_cli aeroblade)
# the robust loop: exponential integrator, Newton shooting, trim on model A and the GHM
ab_test(test_coupling_robust SOURCES test_coupling_robust.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# stability: hover eigenvalues, Floquet, the classical flap equation in forward flight
ab_test(test_stability SOURCES test_stability.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
ab_test(test_autorotation SOURCES test_autorotation.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the rotor speed as a degree of freedom: spin-up, free autorotation, governor
ab_test(test_speed_dof SOURCES test_speed_dof.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
# the aeroelastic LTI model: steady gain vs the derivatives, collective step vs the loop
ab_test(test_lti SOURCES test_lti.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
ab_test(test_derivatives SOURCES test_derivatives.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
ab_test(test_ground_resonance SOURCES test_ground_resonance.c LIBS ab_coupling ab_modal ab_beam ab_fem ab_aero ab_input ab_core)
find_program(AB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# seed 000's trend: the regressing-lag damping settles as Peters-He harmonics are added (zero collective)
add_test(NAME test_inflow_trend COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_inflow_trend.py
         --cli $<TARGET_FILE:aeroblade> --examples ${PROJECT_SOURCE_DIR}/examples --work ${CMAKE_CURRENT_BINARY_DIR}/inflow_trend)
# the flight-model commands end to end: linearize -o, export --linear, simulate with a free rotor speed
add_test(NAME test_flightmodel_cli COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_flightmodel_cli.py
         --cli $<TARGET_FILE:aeroblade> --examples ${PROJECT_SOURCE_DIR}/examples --work ${CMAKE_CURRENT_BINARY_DIR}/flightmodel_cli)
# the Floquet analysis of a rigid flapping blade against SciPy's solution of the classical flap equation
add_test(NAME test_stability_scipy COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_stability.py
         --cli $<TARGET_FILE:aeroblade> --work ${CMAKE_CURRENT_BINARY_DIR}/stability_scipy)
set_tests_properties(test_stability_scipy PROPERTIES SKIP_RETURN_CODE 77)
# Hammond's ground-resonance rotor (examples/hammond.yaml) against an independent SciPy Floquet model
add_test(NAME test_hammond_scipy COMMAND ${AB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_hammond.py
         --cli $<TARGET_FILE:aeroblade> --model ${PROJECT_SOURCE_DIR}/examples/hammond.yaml
         --work ${CMAKE_CURRENT_BINARY_DIR}/hammond_scipy)
set_tests_properties(test_hammond_scipy PROPERTIES SKIP_RETURN_CODE 77)
