find_package(Catch2 2.13 REQUIRED)
include(Catch)
# Every tests/test_*.cpp: a new test file needs no edit here (docs/controllers.md).
file(GLOB SWINGUP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(swingup_tests main.cpp ${SWINGUP_TEST_SOURCES})
target_link_libraries(swingup_tests PRIVATE swingup_core swingup_collocation swingup_montecarlo swingup_reports Catch2::Catch2)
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
add_test(NAME cli.sensing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sensing.sh $<TARGET_FILE:swingup> ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME cli.report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME cli.report_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_bad_input.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
# The report as Chromium renders it: axis ranges and references (scripts/setup.sh
# --with-browser installs Chromium; scripts/test.sh passes it).
find_program(SWINGUP_CHROMIUM NAMES chromium chromium-browser)
if(SWINGUP_CHROMIUM)
  add_test(NAME cli.report_browser
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_browser.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs ${SWINGUP_CHROMIUM})
else()
  message(STATUS "chromium not found: cli.report_browser is not registered (scripts/setup.sh --with-browser installs it)")
endif()
# swingup plant on every shipped plant file (docs/plants.md).
add_test(NAME cli.plant COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plant.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs/plants)
# With MPI built in, the chain sweep also runs on two ranks.
set(SWINGUP_CHAIN_MPIEXEC "")
if(SWINGUP_MPI_ENABLED)
  set(SWINGUP_CHAIN_MPIEXEC ${MPIEXEC_EXECUTABLE})
endif()
# RealAIGym's published per-run results (scripts/realaigym_fixtures.py): intact, and their
# scores recomputed from their runs.
add_test(NAME data.realaigym_fixtures COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/realaigym_fixtures.py ${CMAKE_SOURCE_DIR})
add_test(NAME cli.chain_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/chain_sweep.sh $<TARGET_FILE:swingup>
         ${CMAKE_CURRENT_SOURCE_DIR}/data ${SWINGUP_CHAIN_MPIEXEC})
# Trials in lanes: the same rows with --lanes 1 and 4, threads, shards, MPI, resume.
add_test(NAME cli.sweep_lanes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_lanes.sh $<TARGET_FILE:swingup>
         ${CMAKE_CURRENT_SOURCE_DIR}/data ${SWINGUP_CHAIN_MPIEXEC})
add_test(NAME cli.realaigym_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/realaigym_sweep.sh $<TARGET_FILE:swingup>
         ${CMAKE_SOURCE_DIR}/configs/realaigym ${SWINGUP_CHAIN_MPIEXEC})
# The APP's golden outputs: a refactor keeps every number within 1e-12 relative
# (docs/architecture.md, 'Golden outputs'; scripts/golden.sh --update rewrites them).
add_test(NAME golden.app COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/golden.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR})
# No function over 60 lines in the library, the sweep driver, the report or the CLI.
add_test(NAME lint.function_lengths
  COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/function_lengths.py --limit 60
          ${CMAKE_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/montecarlo ${CMAKE_SOURCE_DIR}/reports ${CMAKE_SOURCE_DIR}/app)
# Includes follow the data flow: no folder includes one above it, no two folders each
# other (docs/architecture.md, 'Layers'); the self-test plants both and must catch them.
add_test(NAME lint.include_layers COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/include_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME lint.include_layers_self_test COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/include_layers.py --self-test)
# No tracked file names a machine's absolute path (a shipped record must hold on a clone).
add_test(NAME lint.portable_files COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/portable_files.py ${CMAKE_SOURCE_DIR})
add_test(NAME bench.compare_flags_regressions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_compare.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:swingup>)
# The nightly pages' benchmark trend from synthetic nights (no benchmark runs), and a bad bench.json.
add_test(NAME cli.bench_trend
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_trend.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
# scripts/nightly.sh end to end on a small sweep, with the real benchmark binary.
if(SWINGUP_BUILD_BENCH)
  add_test(NAME cli.nightly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/nightly.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
endif()
# swingup bench-compare's p-values and changes against compare.py's own (Debian's
# libbenchmark-tools with python3-scipy; scripts/setup.sh --with-bench-tools).
if(EXISTS /usr/share/benchmark/compare.py)
  execute_process(COMMAND /usr/bin/python3 -c "import scipy" RESULT_VARIABLE compare_py_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(EXISTS /usr/share/benchmark/compare.py AND compare_py_rc EQUAL 0)
  add_test(NAME bench.criterion_vs_compare_py
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_criterion_vs_compare_py.sh $<TARGET_FILE:swingup>)
else()
  message(STATUS "bench.criterion_vs_compare_py: not registered (no compare.py with scipy; scripts/setup.sh --with-bench-tools)")
endif()
# The closed loop's fast path classifies trials as the reference integrator does.
add_test(NAME cli.fast_vs_reference
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fast_vs_reference.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.collocate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/collocate.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME cli.shards
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/shards.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
# Hardening: bad --seed and --out, the output lock, write failures (file-size limit, a
# full tmpfs where it can be mounted), read-only output, code revisions, forged shards, bad rows.
add_test(NAME cli.hardening_round3
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hardening_round3.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
add_test(NAME cli.hardening
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hardening.sh $<TARGET_FILE:swingup> ${CMAKE_SOURCE_DIR}/configs)
# kill -9 at random moments of a sweep and of a merge, then the same command again: the
# files equal an uninterrupted run's (scripts/fault-inject.sh; 3 cycles each here).
add_test(NAME cli.kill_cycles
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fault-inject.sh --bin $<TARGET_FILE:swingup> --cycles 3)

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

# The documentation's mechanically checkable claims: repository paths in backticks exist,
# the controller interface and registry match docs/controllers.md, the OpenMP rule of
# docs/architecture.md names every parallel loop, cited docs sections exist, and comments cite
# the paper and docs/ only.
add_test(NAME lint.doc_claims
  COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/doc_claims.py ${CMAKE_SOURCE_DIR})
