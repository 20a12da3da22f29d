#pragma once
// A sweep directory's row files and final files (the layout is in sweep_runner.hpp),
// read and written alike by a run and by a merge of shards. Everything read back is
// checked (swingup/io/json_file.hpp): a bad file is a ConfigError naming it and the line
// or key, never an exception of the JSON library.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/io/json_file.hpp"

namespace swingup::mc {

/// The build's code revision (git, refreshed at every build; "-dirty" with uncommitted
/// changes): manifests, summaries and run.json record it, and a resume or a merge
/// refuses rows of another revision unless told.
std::string code_revision();

/// Checks a row of journal.jsonl or trials.jsonl: "cell" a string, "trial" an integer
/// >= 0, "success" a boolean, "failure" a string, "metrics" an object or null.
void check_row(const nlohmann::json& row, const std::string& path, long line);
/// Every row of a row file, checked; `tail` as for read_json_lines (Drop for a journal).
JsonLines read_rows(const std::string& path, TornTail tail);
/// Checks a manifest read back (a shard's): seed, config.trials, and the cells with
/// distinct ids and every key the summary reads, within kMaxSweepTrials.
void check_manifest(const nlohmann::json& m, const std::string& file);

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
  void append(const std::string& line);  ///< line ends in '\n'
  void close();                          ///< fsync and close; throws if that fails

 private:
  std::string path_;
  int fd_ = -1;
  long lines_ = 0;
};

/// trials.jsonl and, when the rows are a whole sweep, summary.json, rendered in memory
/// (so that a bad row stops a merge before anything is written), then written atomically.
struct FinalFiles {
  std::string trials, summary;
};
FinalFiles render_final(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows, bool whole);
void write_final(const std::string& dir, const FinalFiles& f);
/// run.json: `run` plus the machine and the code revision.
void write_run(const std::string& dir, nlohmann::json run);

}  // namespace swingup::mc
