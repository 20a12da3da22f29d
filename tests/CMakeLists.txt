find_package(Catch2 2.13 REQUIRED)
include(Catch)
add_executable(swingup_tests
  main.cpp
  test_model.cpp
  test_trajectory.cpp
  test_switching_cost.cpp
  test_config.cpp
  test_ide.cpp
  test_lm.cpp
  test_controllers.cpp
  test_closed_loop.cpp
  test_montecarlo.cpp
  test_tvlqr.cpp
)
target_link_libraries(swingup_tests PRIVATE swingup_core swingup_montecarlo Catch2::Catch2)
target_compile_definitions(swingup_tests PRIVATE SWINGUP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
catch_discover_tests(swingup_tests)

# The command line, end to end: bad configs fail cleanly, outputs round-trip.
add_test(NAME cli.bad_configs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_configs.sh $<TARGET_FILE:swingup> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
add_test(NAME cli.evaluate_roundtrip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/evaluate_roundtrip.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME cli.optimize_roundtrip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/optimize_roundtrip.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME cli.sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sweeps)
add_test(NAME cli.report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME bench.compare_flags_regressions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_compare.sh ${CMAKE_SOURCE_DIR})
add_test(NAME cli.shards
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/shards.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)

# The independent Python model of the objective (bench/peers/objective_scipy.py), when
# a python3 with scipy is present (scripts/setup.sh --with-bench-tools installs it).
set(SWINGUP_SCIPY_PYTHON "")
foreach(candidate python3 /usr/bin/python3)
  execute_process(COMMAND ${candidate} -c "import scipy"
                  RESULT_VARIABLE scipy_rc OUTPUT_QUIET ERROR_QUIET)
  if(scipy_rc EQUAL 0)
    set(SWINGUP_SCIPY_PYTHON ${candidate})
    break()
  endif()
endforeach()
if(SWINGUP_SCIPY_PYTHON)
  message(STATUS "cli.peer_scipy: scipy found (${SWINGUP_SCIPY_PYTHON})")
  add_test(NAME cli.peer_scipy
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/peer_scipy.sh ${SWINGUP_SCIPY_PYTHON} $<TARGET_FILE:swingup>
            ${CMAKE_SOURCE_DIR}/configs ${CMAKE_SOURCE_DIR}/bench/peers/objective_scipy.py)
else()
  message(STATUS "cli.peer_scipy: not registered (no python3 that imports scipy; scripts/setup.sh --with-bench-tools)")
endif()

if(SWINGUP_MPI_ENABLED)
  add_test(NAME cli.mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
endif()
