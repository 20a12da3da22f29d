add_executable(swingup main.cpp cmd_evaluate.cpp cmd_optimize.cpp cmd_simulate.cpp)
target_link_libraries(swingup PRIVATE swingup_core CLI11::CLI11)
