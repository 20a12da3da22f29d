#pragma once
// A sweep directory's row files and final files (the layout is in sweep_runner.hpp),
// read and written alike by a run and by a merge of shards. Everything read back is
// checked (swingup/files/json_file.hpp): a bad file is a ConfigError naming it and the line
// or key, never an exception of the JSON library.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_plan.hpp"

#include "swingup/files/json_file.hpp"

namespace swingup::mc {

/// The build's code revision (git, refreshed at every build; "-dirty" with uncommitted
/// changes): manifests, summaries and run.json record it, and a resume or a merge
/// refuses rows of another revision unless told.
std::string code_revision();

/// The final rows of a sweep directory: trials.jsonl.gz (gzip); a directory written by an
/// earlier build holds them plain, as trials.jsonl.
inline constexpr const char* kFinalRows = "trials.jsonl.gz";
inline constexpr const char* kLegacyFinalRows = "trials.jsonl";
/// An earlier run's final rows unpacked for a resume to read back (removed at its end).
inline constexpr const char* kResumeRows = "trials.resume.jsonl";
/// DIR/trials.jsonl.gz, or DIR/trials.jsonl when only that exists (an earlier build's).
std::string final_rows_path(const std::string& dir);

/// Checks a row of journal.jsonl or trials.jsonl.gz: "cell" a string, "trial" an integer
/// >= 0, "success" a boolean, "failure" a string, "metrics" an object or null.
void check_row(const nlohmann::json& row, const std::string& path, long line);
/// Every row of a row file, checked; `tail` as for read_json_lines (Drop for a journal).
JsonLines read_rows(const std::string& path, TornTail tail);

/// Where a finished trial's row is: bytes [offset, offset + length) of file number
/// `file` of a RowFiles, its newline not counted. length 0: no row (not done yet).
struct RowRef {
  std::uint64_t offset = 0;
  std::uint32_t length = 0;
  std::uint32_t file = 0;
};
/// Every row of a row file, checked and handed to `take` with where it is; none kept.
/// Returns no rows, the file's complete_bytes and torn_tail.
using RowVisitor = std::function<void(nlohmann::json& row, long line, const RowRef& at)>;
JsonLines scan_rows(const std::string& path, TornTail tail, std::uint32_t file, const RowVisitor& take);

/// Row files read back at RowRefs (pread): a row that no longer reads or parses as it
/// did is a ConfigError naming the file and the byte offset.
class RowFiles {
 public:
  RowFiles() = default;
  ~RowFiles();
  RowFiles(const RowFiles&) = delete;
  RowFiles& operator=(const RowFiles&) = delete;
  std::uint32_t add(const std::string& path);  ///< opened at its first read
  nlohmann::json read(const RowRef& at);

 private:
  std::vector<std::string> paths_;
  std::vector<int> fds_;
};

/// Checks a manifest read back (a shard's): seed, config.trials, and the cells with
/// distinct ids and every key the summary reads, within kMaxSweepTrials.
void check_manifest(const nlohmann::json& m, const std::string& file);
/// A sweep's identity: a hash of its seed, resolved config and cells (not of the code
/// revision or the shard: every shard of a run, and its merge, share it). The manifest,
/// the summary and every row carry it, and every reader of rows checks it against the
/// manifest or summary it reads them with, so rows of another run are never adopted.
std::string run_identity(const nlohmann::json& manifest);
/// 16 hex digits of a text's hash (the run identity's): what a config records of an input
/// file whose content, not only its name, decides the runs.
std::string content_digest(const std::string& text);
/// Throws ConfigError(where, "run") unless row r carries the run identity `run`.
void check_row_run(const nlohmann::json& r, const std::string& run, const std::string& where);

/// A checked manifest's cells' trial counts (a cell's "trials", else config.trials) and
/// their global indices, as trial_index of the plan that wrote it.
TrialIndex trial_index(const nlohmann::json& manifest);

/// Creates directory d (not its parents). ConfigError if its parent does not exist or d
/// is not a directory; std::runtime_error naming d if it cannot be created.
void ensure_dir(const std::string& d);

/// An exclusive lock on DIR/.lock (flock), held while the object lives; the kernel
/// releases it on any exit, kill -9 included. ConfigError if another process holds it.
/// Once held, it removes the temporaries (FILE.tmp.PID) a writer killed mid-write left.
class DirLock {
 public:
  explicit DirLock(const std::string& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

/// journal.jsonl, appended one checked write per line. A failed write (a full disk)
/// throws std::runtime_error naming the file, after cutting the file back to its last
/// complete line, so no journaled trial is lost and no line is torn.
class Journal {
 public:
  /// Opens for appending; a torn tail (bytes after the last newline) is cut off first.
  Journal(const std::string& path, size_t complete_bytes, bool torn_tail);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  std::uint64_t append(const std::string& line);  ///< line ends in '\n'; returns its offset
  void close();                          ///< fsync and close; throws if that fails

 private:
  std::string path_;
  int fd_ = -1;
  long lines_ = 0;
};

/// trials.jsonl.gz's rows (its content, plain) and, when the rows are a whole sweep,
/// summary.json, rendered in memory (so that a bad row stops a merge before anything is
/// written), then written atomically (write_final gzips the rows; a legacy plain
/// trials.jsonl in the directory is removed after).
struct FinalFiles {
  std::string trials, summary;
};
FinalFiles render_final(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows, bool whole);
void write_final(const std::string& dir, const FinalFiles& f);
/// trials.jsonl.gz and, when `whole`, summary.json of the manifest's cells, a row at a
/// time: rows_of(i, take) hands cell i's rows to `take` in trial order, each written and
/// added to the cell's summary, then dropped. Both files are written atomically, as by
/// write_final.
using RowTaker = std::function<void(const nlohmann::json& row)>;
void write_final_by_cell(const std::string& dir, const nlohmann::json& manifest, bool whole,
                         const std::function<void(size_t cell, const RowTaker& take)>& rows_of);
/// run.json: `run` plus the machine and the code revision.
void write_run(const std::string& dir, nlohmann::json run);

}  // namespace swingup::mc
