add_executable(swingup main.cpp cmd_evaluate.cpp cmd_optimize.cpp cmd_simulate.cpp cmd_sweep.cpp cmd_report.cpp cmd_roa.cpp cmd_collocate.cpp)
target_link_libraries(swingup PRIVATE swingup_core swingup_collocation swingup_montecarlo swingup_reports CLI11::CLI11)
