# The Monte Carlo sweep driver: sweep configs, per-trial draws, the resumable runner.
add_library(swingup_montecarlo sweep_config.cpp trial.cpp sweep_runner.cpp sweep_summary.cpp sweep_merge.cpp
            sweep_files.cpp roa.cpp realaigym.cpp chain_sweep.cpp)
target_include_directories(swingup_montecarlo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_montecarlo PUBLIC swingup_core)
# The code revision that manifests record, refreshed at every build (a commit without a
# reconfigure must not leave the old one): a resume or a merge compares it.
set(SWINGUP_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/swingup_revision.hpp)
add_custom_target(swingup_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${SWINGUP_REVISION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${SWINGUP_REVISION_HEADER})
add_dependencies(swingup_montecarlo swingup_revision)
target_include_directories(swingup_montecarlo PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# MPI (OpenMPI from Debian): on when found, unless SWINGUP_WITH_MPI=OFF.
option(SWINGUP_WITH_MPI "Spread sweeps over MPI ranks when MPI is installed" ON)
if(SWINGUP_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(SWINGUP_WITH_MPI AND MPI_CXX_FOUND)
  target_sources(swingup_montecarlo PRIVATE mpi_executor.cpp)
  target_link_libraries(swingup_montecarlo PUBLIC MPI::MPI_CXX)
  target_compile_definitions(swingup_montecarlo PUBLIC SWINGUP_HAVE_MPI=1)
  message(STATUS "swingup: MPI sweeps enabled")
  set(SWINGUP_MPI_ENABLED ON CACHE INTERNAL "")
else()
  set(SWINGUP_MPI_ENABLED OFF CACHE INTERNAL "")
  message(STATUS "swingup: MPI not found (or SWINGUP_WITH_MPI=OFF): sweeps run on one process")
endif()
