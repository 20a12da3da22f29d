# The core library, one folder per stage of the data flow (docs/architecture.md):
# model -> trajectory -> optimisation -> control -> simulation; io reads and writes them.
add_library(swingup_core
  swingup/model/model.cpp
  swingup/trajectory/trajectory.cpp
  swingup/trajectory/passive_prediction.cpp
  swingup/trajectory/nominal.cpp
  swingup/optimisation/switching_cost.cpp
  swingup/optimisation/levenberg_marquardt.cpp
  swingup/optimisation/optimizer_options.cpp
  swingup/optimisation/objective.cpp
  swingup/optimisation/hybrid_search.cpp
  swingup/optimisation/terminal_correction.cpp
  swingup/optimisation/trajectory_optimizer.cpp
  swingup/optimisation/open_loop_refinement.cpp
  swingup/control/lqr.cpp
  swingup/control/tvlqr.cpp
  swingup/control/registry.cpp
  swingup/control/pipeline.cpp
  swingup/simulation/integrator.cpp
  swingup/simulation/closed_loop.cpp
  swingup/sensing/estimator.cpp
  swingup/io/config_reader.cpp
  swingup/io/config.cpp
  swingup/io/params_json.cpp
  swingup/io/atomic_file.cpp
  swingup/io/json_file.cpp
  swingup/io/closed_loop_io.cpp
  swingup/io/nominal_file.cpp
)
target_include_directories(swingup_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_core
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE SUNDIALS::arkode_shared tomlplusplus::tomlplusplus ${LAPACK_LIBRARIES})
target_compile_features(swingup_core PUBLIC cxx_std_17)

# Direct collocation (Ipopt) on its own, so only what plans trajectories links Ipopt.
add_library(swingup_collocation swingup/optimisation/collocation.cpp swingup/control/robust_nominal.cpp)
target_link_libraries(swingup_collocation PUBLIC swingup_core PkgConfig::IPOPT PRIVATE SUNDIALS::arkode_shared)
