add_executable(swingup_bench bench_main.cpp bench_objective.cpp bench_steppers.cpp bench_sensing.cpp bench_collocation.cpp bench_chain.cpp)
target_link_libraries(swingup_bench PRIVATE swingup_core swingup_collocation swingup_montecarlo benchmark::benchmark
                                            SUNDIALS::arkode_shared)
target_compile_definitions(swingup_bench PRIVATE SWINGUP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Peers (scripts/bench-peers.sh): built only when pagmo2 is installed.
find_package(Pagmo QUIET)
if(Pagmo_FOUND)
  add_executable(swingup_pagmo_peers peers/pagmo_peers.cpp)
  target_link_libraries(swingup_pagmo_peers PRIVATE swingup_core Pagmo::pagmo)
endif()
