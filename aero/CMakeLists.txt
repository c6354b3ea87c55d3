ab_module(aero DEPS ab_input ab_core PRIVATE ab::lapacke m)
# the section loads and the table look-up are the inner loop of the aeroelastic loop (every station, every step):
# optimised builds vectorise them and inline sqrt (no errno is ever read)
if(TARGET ab_aero AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/blade_element.c ${CMAKE_CURRENT_SOURCE_DIR}/airfoil.c
                              PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
endif()
