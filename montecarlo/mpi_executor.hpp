#pragma once
// Sweeps over MPI ranks (OpenMPI from Debian; built with SWINGUP_WITH_MPI). Rank 0 runs
// the sweep as usual (resume, journal, final files) and hands out trials in small
// chunks on request, working on chunks itself between requests; the other ranks run
// the chunks with their OpenMP threads and send the rows back. Dynamic: a rank asks
// for more when it is done, so uneven trial costs do not idle the others. Trials are
// pure functions of (config, seed, cell, trial), so the files equal a one-process run's.
#include <cstdint>

#include "sweep_runner.hpp"

namespace swingup::mc {

/// True when this process was started by an MPI launcher (mpirun): then MPI is
/// initialised by mpi_start() and finalised by mpi_stop().
bool launched_by_mpi();
void mpi_start(int* argc, char*** argv);
void mpi_stop();
void mpi_abort(int code);
int mpi_rank();
int mpi_size();

/// Rank 0's executor (pass as SweepRunOptions::executor).
TrialExecutor mpi_master_executor();
/// The loop of ranks other than 0: run chunks until rank 0 says stop.
void mpi_worker(const SweepPlan& s, std::uint64_t seed, int threads);

}  // namespace swingup::mc
