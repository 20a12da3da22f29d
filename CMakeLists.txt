cmake_minimum_required(VERSION 3.25)
project(swingup VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the suite is numerics, and benchmarks are only
# meaningful optimised. SWINGUP_SANITIZE=ON builds Debug-friendly ASan+UBSan binaries.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(SWINGUP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWINGUP_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SWINGUP_BUILD_BENCH "Build the Google Benchmark executable" ON)
option(SWINGUP_FUZZ "Build the readers' fuzz harnesses as libFuzzer programs (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra)
if(SWINGUP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWINGUP_FUZZ needs clang (CXX=clang++; scripts/fuzz.sh sets it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage of the library, for libFuzzer
endif()
if(SWINGUP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint, the closed loop's RK4 and the objective's embedded pairs (fixed_erk.hpp)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(LAPACK REQUIRED)
find_package(ZLIB REQUIRED)  # zlib1g-dev: a sweep's final rows, trials.jsonl.gz
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # coinor-libipopt-dev: collocation NLPs

add_subdirectory(lib)
add_subdirectory(montecarlo)
add_subdirectory(reports)
add_subdirectory(app)

if(SWINGUP_BUILD_TESTS OR SWINGUP_FUZZ)
  enable_testing()
endif()
if(SWINGUP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(SWINGUP_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()
