add_executable(swingup_bench bench_main.cpp)
target_link_libraries(swingup_bench PRIVATE swingup_core swingup_montecarlo benchmark::benchmark)
target_compile_definitions(swingup_bench PRIVATE SWINGUP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
