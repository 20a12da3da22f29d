#include "mpi_executor.hpp"

#include <mpi.h>
#include <omp.h>

#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "swingup/numerics/parallel.hpp"

namespace swingup::mc {

namespace {
constexpr int kTagResult = 1;  // worker -> master: rows of the last chunk ("" at first), then its thread count
constexpr int kTagWork = 2;    // master -> worker: int pairs (cell, trial)
constexpr int kTagStop = 3;    // master -> worker: no more work
bool g_active = false;
}  // namespace

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

void mpi_start(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  g_active = true;
}
void mpi_stop() {
  if (g_active) MPI_Finalize();
  g_active = false;
}
void mpi_abort(int code) {
  if (g_active) MPI_Abort(MPI_COMM_WORLD, code);
}
int mpi_rank() {
  int r = 0;
  if (g_active) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int mpi_size() {
  int n = 1;
  if (g_active) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

namespace {
// Rows of a chunk, one JSON line each, in chunk order.
std::string run_chunk(const SweepPlan& s, const std::vector<int>& pairs, std::uint64_t seed, int threads) {
  const int n = static_cast<int>(pairs.size() / 2);
  std::vector<std::pair<int, int>> pending;
  for (int i = 0; i < n; ++i) pending.push_back({pairs[2 * i], pairs[2 * i + 1]});
  const std::vector<std::pair<size_t, size_t>> batches = trial_batches(s, pending, threads);  // rows as alone, byte for byte
  std::vector<std::string> lines(n);
  parallel_for(static_cast<long>(batches.size()), threads, [&](long k) {
    const std::vector<nlohmann::json> rows = run_batch(s, pending, batches[k], seed);
    for (size_t i = batches[k].first; i < batches[k].second; ++i) lines[i] = rows[i - batches[k].first].dump() + "\n";
  });
  std::string out;
  for (const std::string& l : lines) out += l;
  return out;
}
}  // namespace

TrialExecutor mpi_master_executor() {
  return [](const SweepPlan& s, const std::vector<std::pair<int, int>>& pending, std::uint64_t seed, int threads,
            const RowSink& sink) {
    std::map<std::string, int> index;
    for (size_t i = 0; i < s.cells.size(); ++i) index[s.cells[i].id] = static_cast<int>(i);
    size_t next = 0;
    auto take = [&](size_t count) {
      std::vector<int> pairs;
      for (; count > 0 && next < pending.size(); --count, ++next) {
        pairs.push_back(pending[next].first);
        pairs.push_back(pending[next].second);
      }
      return pairs;
    };
    auto deliver = [&](const std::string& text) {
      std::istringstream in(text);
      for (std::string line; std::getline(in, line);) {
        if (line.empty()) continue;
        nlohmann::json row = nlohmann::json::parse(line);
        const int ci = index.at(row["cell"].get<std::string>()), t = row["trial"];
        sink(ci, t, std::move(row));
      }
    };
    int active = mpi_size() - 1;
    while (active > 0 || next < pending.size()) {
      int flag = 0;
      MPI_Status st;
      if (next < pending.size()) {
        MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
      } else {  // nothing left to do here: wait for the workers without spinning
        MPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &st);
        flag = 1;
      }
      if (flag) {
        int bytes = 0;
        MPI_Get_count(&st, MPI_CHAR, &bytes);
        std::string msg(static_cast<size_t>(bytes), '\0');
        MPI_Recv(msg.data(), bytes, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        // The message is "<threads>\n" followed by the rows of the worker's last chunk.
        const size_t nl = msg.find('\n');
        const int worker_threads = std::max(1, std::atoi(msg.substr(0, nl).c_str()));
        deliver(msg.substr(nl + 1));
        // Four trials per worker thread: enough that a worker is rarely left waiting while
        // rank 0 finishes a trial of its own, few enough to balance the tail.
        const std::vector<int> pairs = take(4 * static_cast<size_t>(worker_threads));
        if (pairs.empty()) {
          MPI_Send(nullptr, 0, MPI_INT, st.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
          --active;
        } else {
          MPI_Send(pairs.data(), static_cast<int>(pairs.size()), MPI_INT, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
        }
      } else if (next < pending.size()) {
        deliver(run_chunk(s, take(static_cast<size_t>(threads)), seed, threads));  // rank 0 works too
      }
    }
  };
}

void mpi_worker(const SweepPlan& s, std::uint64_t seed, int threads) {
  std::string rows;
  for (;;) {
    const std::string msg = std::to_string(threads) + "\n" + rows;
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int n = 0;
    MPI_Get_count(&st, MPI_INT, &n);
    std::vector<int> pairs(static_cast<size_t>(n));
    MPI_Recv(pairs.data(), n, MPI_INT, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagStop) return;
    rows = run_chunk(s, pairs, seed, threads);
  }
}

}  // namespace swingup::mc
