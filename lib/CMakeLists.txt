# The core library: model, trajectory, integrator, objective, configs, I/O.
add_library(swingup_core
  swingup/model.cpp
  swingup/trajectory.cpp
  swingup/integrator.cpp
  swingup/passive_prediction.cpp
  swingup/switching_cost.cpp
  swingup/config_reader.cpp
  swingup/config.cpp
  swingup/params_json.cpp
  swingup/atomic_file.cpp
  swingup/ide.cpp
  swingup/levenberg_marquardt.cpp
  swingup/trajectory_optimizer.cpp
  swingup/lqr.cpp
  swingup/closed_loop.cpp
  swingup/closed_loop_io.cpp
  swingup/tvlqr.cpp
)
target_include_directories(swingup_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE SUNDIALS::arkode_shared tomlplusplus::tomlplusplus ${LAPACK_LIBRARIES})
target_compile_features(swingup_core PUBLIC cxx_std_17)
