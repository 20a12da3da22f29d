# Fuzz harnesses of the readers (docs/dependencies.md, 'Fuzzing'). With clang and
# SWINGUP_FUZZ=ON (scripts/fuzz.sh) they are libFuzzer programs, and ctest runs each for
# a few seconds; otherwise each is a replay program that runs the harness once on every
# seed input, so the corpus stays a regression test of any build.
set(SWINGUP_FUZZ_HARNESSES case_config sweep_config params sweep_rows report_input nominal_file plant_file chain_nominal)
set(SWINGUP_FUZZ_SECONDS 5 CACHE STRING "seconds of each fuzzer's ctest run (SWINGUP_FUZZ=ON)")
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(seeds_case_config ${CMAKE_SOURCE_DIR}/configs ${CMAKE_SOURCE_DIR}/tests/data/bad)
set(seeds_sweep_config ${corpus}/sweep_config ${CMAKE_SOURCE_DIR}/tests/data/bad_sweeps)
set(seeds_params ${corpus}/params)
set(seeds_sweep_rows ${corpus}/sweep_rows)
set(seeds_report_input ${corpus}/report_input)
set(seeds_nominal_file ${corpus}/nominal_file)
set(seeds_plant_file ${CMAKE_SOURCE_DIR}/configs/plants ${corpus}/plant_file)
set(seeds_chain_nominal ${corpus}/chain_nominal)
foreach(h ${SWINGUP_FUZZ_HARNESSES})
  if(SWINGUP_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    # A fresh corpus directory per run (libFuzzer writes new inputs to the first one).
    add_test(NAME fuzz.${h}
      COMMAND bash -c "rm -rf $0 && mkdir -p $0 && exec \"$1\" -max_total_time=${SWINGUP_FUZZ_SECONDS} -timeout=1 -rss_limit_mb=2048 \"$0\" \"\${@:2}\""
              ${CMAKE_CURRENT_BINARY_DIR}/work_${h} $<TARGET_FILE:fuzz_${h}> ${seeds_${h}})
  else()
    add_executable(fuzz_${h} fuzz_${h}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay.${h} COMMAND fuzz_${h} ${seeds_${h}})
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/seeds_${h}.txt "${seeds_${h}}")  # for scripts/fuzz.sh
  target_link_libraries(fuzz_${h} PRIVATE swingup_reports swingup_montecarlo swingup_core)
  target_compile_definitions(fuzz_${h} PRIVATE SWINGUP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
