# The Monte Carlo sweep driver: sweep configs, per-trial draws, the resumable runner.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE SWINGUP_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SWINGUP_GIT_REVISION)
  set(SWINGUP_GIT_REVISION unknown)
endif()
add_library(swingup_montecarlo sweep_config.cpp trial.cpp sweep_runner.cpp)
target_include_directories(swingup_montecarlo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_montecarlo PUBLIC swingup_core)
target_compile_definitions(swingup_montecarlo PRIVATE SWINGUP_GIT_REVISION="${SWINGUP_GIT_REVISION}")
