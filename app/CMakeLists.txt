add_executable(swingup main.cpp common.cpp cmd_evaluate.cpp cmd_optimize.cpp cmd_simulate.cpp cmd_sweep.cpp cmd_report.cpp cmd_roa.cpp cmd_plant.cpp cmd_realaigym.cpp cmd_replay.cpp cmd_bench_compare.cpp)
target_link_libraries(swingup PRIVATE swingup_core swingup_montecarlo swingup_reports CLI11::CLI11)
# `swingup collocate` runs this program (main.cpp says why): Ipopt stays out of the MPI process.
add_executable(swingup-collocate collocate_main.cpp common.cpp cmd_collocate.cpp collocate_chain.cpp)
target_link_libraries(swingup-collocate PRIVATE swingup_core swingup_collocation CLI11::CLI11)
add_dependencies(swingup swingup-collocate)
