# Tests of the FreeFem++ plugin: each runs the real `FreeFem++ -nw` on a script that asserts
# its results and exits non-zero on failure. FF_LOADPATH = the plugin's build folder + the
# folder of FreeFem's own plugins (MetricPk.so).
# MetricPk's parameter names (plain C++, runs without FreeFem).
add_executable(test_plugin_names test_metricpk_names.cpp)
target_link_libraries(test_plugin_names PRIVATE anisometric_plugin_names doctest::doctest anisometric_warnings)
doctest_discover_tests(test_plugin_names TEST_PREFIX "plugin_names: ")

if(NOT TARGET AnisoMetric)
  message(STATUS "tests/plugin: the AnisoMetric plugin is not built, FreeFem tests skipped")
  return()
endif()
find_program(FREEFEM_EXECUTABLE NAMES FreeFem++ FreeFem++-nw)
if(NOT FREEFEM_EXECUTABLE)
  message(STATUS "tests/plugin: FreeFem++ not found, FreeFem tests skipped")
  return()
endif()

# "\;" keeps FreeFem's path separator inside the single ENVIRONMENT entry.
set(_ff_env "FF_LOADPATH=$<TARGET_FILE_DIR:AnisoMetric>\;${FREEFEM_PLUGIN_DIR}")

function(anisometric_freefem_test name script)
  cmake_parse_arguments(T "" "DIR;TIMEOUT;PASS_REGULAR_EXPRESSION" "ARGS;LABELS" ${ARGN})
  if(NOT T_DIR)
    set(T_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${FREEFEM_EXECUTABLE} -nw -v 0 ${script} ${T_ARGS} WORKING_DIRECTORY ${T_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${_ff_env}" TIMEOUT ${T_TIMEOUT}
    LABELS "plugin;freefem;${T_LABELS}")
  if(T_PASS_REGULAR_EXPRESSION)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_PASS_REGULAR_EXPRESSION}")
  endif()
endfunction()

anisometric_freefem_test(plugin_polynomials_spd test_polynomials.edp)
anisometric_freefem_test(plugin_options test_options.edp)
anisometric_freefem_test(plugin_unknown_option test_unknown_option.edp
  PASS_REGULAR_EXPRESSION "the parameter is 'degre' is unused")
anisometric_freefem_test(plugin_metricpk_x2 test_metricpk_x2.edp)
anisometric_freefem_test(plugin_poisson test_poisson.edp TIMEOUT 300)
anisometric_freefem_test(plugin_p3 test_p3.edp TIMEOUT 300)

# The comparison of the issue: ours below MetricPk at equal counts (rescaled by the optimal
# rate to exactly 2000 triangles) on the thesis' function, for the four metrics.
set(_examples ${PROJECT_SOURCE_DIR}/examples)
foreach(cfg "1;L2" "1;H1" "2;L2" "2;H1")
  list(GET cfg 0 deg)
  list(GET cfg 1 norm)
  anisometric_freefem_test(plugin_beats_metricpk_${norm}_P${deg} anisometric_vs_metricpk.edp DIR ${_examples}
    ARGS -degree ${deg} -norm ${norm} -target 2000 -check 1 TIMEOUT 600 LABELS slow)
endforeach()
# The thesis' alpha = 100 for H1-P1 needs the Part III size regularisation to beat MetricPk
# (raw, BAMG turns it into obtuse slivers).
anisometric_freefem_test(plugin_beats_metricpk_H1_P1_alpha100 anisometric_vs_metricpk.edp DIR ${_examples}
  ARGS -degree 1 -norm H1 -alpha 100 -lipschitz 0.5 -target 2000 -check 1 TIMEOUT 600 LABELS slow)
anisometric_freefem_test(plugin_reference_experiment reference_experiment.edp DIR ${_examples}
  ARGS -passes 3 -check 1 TIMEOUT 900 LABELS slow)

# The gallery benchmark's smoke subset (bench/gallery.py --quick: the curved ridge, L2-P1, 2000
# triangles, the program, the plugin, MetricPk and adaptmesh; fails unless the program's error
# is below the best peer's). About 1.5 min of CPU without its cache.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET anisometric)
  add_test(NAME gallery_quick
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/gallery.py --quick --no-cache --jobs 2
            --exe $<TARGET_FILE:anisometric> --plugin-dir $<TARGET_FILE_DIR:AnisoMetric>
            --out ${CMAKE_CURRENT_BINARY_DIR}/gallery_quick)
  set_tests_properties(gallery_quick PROPERTIES TIMEOUT 900 LABELS "slow;plugin;freefem")
endif()

# FreeFem's own MetricPk examples (Debian package freefem++-doc), each run as shipped and with
# only the two swaps load "MetricPk" -> "AnisoMetric", MetricPk( -> anisoMetric( (by sed in
# the driver); both must exit 0, errors at equal count printed side by side. Skipped when the
# examples are not installed.
find_program(PYTHON3_EXECUTABLE python3)
set(FREEFEM_EXAMPLES_DIR /usr/share/doc/freefem++/examples/plugin CACHE PATH "FreeFem's plugin examples (freefem++-doc)")
function(anisometric_shipped_example stem)
  cmake_parse_arguments(T "" "TIMEOUT" "ARGS" ${ARGN})
  add_test(NAME plugin_shipped_${stem}
    COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/shipped/run_shipped_example.py
      --example ${stem}.edp --examples-dir ${FREEFEM_EXAMPLES_DIR} --freefem ${FREEFEM_EXECUTABLE}
      --work ${CMAKE_CURRENT_BINARY_DIR}/shipped/${stem} ${T_ARGS})
  set_tests_properties(plugin_shipped_${stem} PROPERTIES ENVIRONMENT "${_ff_env}" TIMEOUT ${T_TIMEOUT}
    SKIP_RETURN_CODE 77 LABELS "plugin;freefem;shipped")
endfunction()
if(PYTHON3_EXECUTABLE)
  # the issue's observation: the recovered third derivatives of (x^3/100 + y^3)/6 are exact
  anisometric_shipped_example(APk-MetricPk TIMEOUT 120 ARGS --exact-derivatives 1e-10)
  anisometric_shipped_example(APk-ExplicitPkTest TIMEOUT 300 ARGS --degree 4)
  # the script asks for rDeg=1: ours <= 0.8x MetricPk in the H1 semi-norm at equal count
  anisometric_shipped_example(APk-AdaptEpsDeltaPk TIMEOUT 900 ARGS --degree 3 --max-ratio 0.8 --check H1_P3)
endif()
