# The core library, one folder per stage of the data flow (docs/architecture.md):
# numerics and files below everything, then model -> trajectory -> optimisation -> sensing
# -> control -> simulation; io (whole configs, results) on top. Listed in that order.
add_library(swingup_core
  swingup/numerics/vector_math.cpp
  swingup/numerics/riccati.cpp
  swingup/numerics/integrator.cpp
  swingup/files/config_reader.cpp
  swingup/files/atomic_file.cpp
  swingup/files/input_file.cpp
  swingup/files/json_file.cpp
  swingup/files/gzip_file.cpp
  swingup/model/model.cpp
  swingup/model/chain_config.cpp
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
  swingup/sensing/estimator.cpp
  swingup/control/tvlqr.cpp
  swingup/control/chain_lqr.cpp
  swingup/control/chain_tvlqr.cpp
  swingup/control/dfki_tvlqr.cpp
  swingup/control/registry.cpp
  swingup/control/pipeline.cpp
  swingup/simulation/closed_loop.cpp
  swingup/simulation/chain_balance.cpp
  swingup/simulation/chain_flight.cpp
  swingup/io/config.cpp
  swingup/io/params_json.cpp
  swingup/io/closed_loop_io.cpp
  swingup/io/nominal_file.cpp
  swingup/io/chain_nominal_file.cpp
  swingup/io/dfki_trajectory_file.cpp
  swingup/io/hardware_log_file.cpp
  swingup/simulation/log_replay.cpp
)
target_include_directories(swingup_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_core
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE SUNDIALS::arkode_shared tomlplusplus::tomlplusplus ZLIB::ZLIB ${LAPACK_LIBRARIES})
target_compile_features(swingup_core PUBLIC cxx_std_17)

# Trials side by side in the closed loop (swingup/simulation/closed_loop.hpp,
# docs/performance.md, 'Trials in lanes'): the default of `sweep --lanes`. 4, or 1 for the
# scalar loop; the rows are the same bytes either way.
set(SWINGUP_LANES 4 CACHE STRING "Trials side by side in the closed loop by default: 4, or 1")
if(NOT SWINGUP_LANES MATCHES "^(1|4)$")
  message(FATAL_ERROR "SWINGUP_LANES=${SWINGUP_LANES}: allowed 1 or 4")
endif()
target_compile_definitions(swingup_core PUBLIC SWINGUP_LANES=${SWINGUP_LANES})
# No fused multiply-add by contraction (GCC's default where FMA exists, e.g. -march=native):
# the lanes and the scalar loop must round alike, operation for operation.
target_compile_options(swingup_core PRIVATE -ffp-contract=off)

# glibc's vector math library (part of libc6 on amd64) for the hot paths' sin, cos, exp, log
# and tanh (swingup/numerics/vector_math.hpp); without it, or with -DSWINGUP_LIBMVEC=OFF, they use
# the std:: functions (results then agree with another path's to a few ulp, not bitwise).
option(SWINGUP_LIBMVEC "Use glibc's libmvec AVX2 kernels where the CPU has AVX2" ON)
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_compiles([[
#include <immintrin.h>
extern "C" __m256d _ZGVdN4v_sin(__m256d);
extern "C" __m256d _ZGVdN4v_tanh(__m256d);  // glibc 2.35 on
extern "C" __m256d _ZGVdN4v_log(__m256d);
__attribute__((target("avx2"))) int main() {
  volatile double r = _mm256_cvtsd_f64(_ZGVdN4v_sin(_mm256_set1_pd(0.5))) +
                      _mm256_cvtsd_f64(_ZGVdN4v_tanh(_mm256_set1_pd(0.5))) + _mm256_cvtsd_f64(_ZGVdN4v_log(_mm256_set1_pd(0.5)));
  return r > 1.0;
}]] SWINGUP_HAVE_LIBMVEC)
unset(CMAKE_REQUIRED_LIBRARIES)
if(SWINGUP_LIBMVEC AND NOT SWINGUP_HAVE_LIBMVEC)
  message(STATUS "libmvec's AVX2 sin, tanh or log not found (glibc 2.35 or later has all three): the std:: path, "
                 "whose results differ from the vectorised one's in the last bits")
endif()
if(SWINGUP_LIBMVEC AND SWINGUP_HAVE_LIBMVEC)
  target_compile_definitions(swingup_core PRIVATE SWINGUP_HAVE_LIBMVEC)
  target_link_libraries(swingup_core PRIVATE mvec)
endif()

# Direct collocation (Ipopt) on its own, so only what plans trajectories links Ipopt.
add_library(swingup_collocation swingup/optimisation/collocation.cpp swingup/optimisation/chain_collocation.cpp swingup/control/robust_nominal.cpp
  swingup/control/chain_robust_nominal.cpp)
target_link_libraries(swingup_collocation PUBLIC swingup_core PkgConfig::IPOPT PRIVATE SUNDIALS::arkode_shared)
