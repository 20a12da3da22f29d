#include "sweep_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "swingup/io/atomic_file.hpp"
#include "sweep_config.hpp"
#include "sweep_summary.hpp"

#include "swingup_revision.hpp"  // generated at every build: SWINGUP_GIT_REVISION

namespace swingup::mc {

namespace {
std::string machine_text() {
  struct utsname u;
  std::string s = ::uname(&u) == 0 ? std::string(u.sysname) + " " + u.release + " " + u.machine : "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      s += ", " + line.substr(line.find(':') + 2);
      break;
    }
  return s + ", " + std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

std::string parent_of(const std::string& d) {
  std::string p = d;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
}
}  // namespace

std::string code_revision() { return SWINGUP_GIT_REVISION; }

void check_row(const nlohmann::json& r, const std::string& path, long line) {
  const std::string file = line_of(path, line);
  if (!r.is_object()) throw ConfigError(file, "", "is not a JSON object (a trial's row)");
  need_as<std::string>(r, "cell", file);
  need_integer(r, "trial", 0, 100000000, file);
  need_as<bool>(r, "success", file);
  need_as<std::string>(r, "failure", file);
  const nlohmann::json& m = need(r, "metrics", file);
  if (!m.is_object() && !m.is_null()) throw ConfigError(file, "metrics", "must be an object or null");
}

JsonLines read_rows(const std::string& path, TornTail tail) {
  JsonLines rows = read_json_lines(path, tail, true);
  for (size_t i = 0; i < rows.rows.size(); ++i) check_row(rows.rows[i], path, rows.lines[i]);
  return rows;
}

void check_manifest(const nlohmann::json& m, const std::string& file) {
  if (!need(m, "seed", file).is_number_unsigned()) throw ConfigError(file, "seed", "must be an integer from 0 to 2^64 - 1");
  const long trials = need_integer(need(m, "config", file), "trials", 1, 10000000, file, "config.");
  const nlohmann::json& cells = need(m, "cells", file);
  if (!cells.is_array() || cells.empty()) throw ConfigError(file, "cells", "must be a non-empty array");
  if (static_cast<double>(cells.size()) * trials > kMaxSweepTrials)
    throw ConfigError(file, "config.trials", "x the number of cells exceeds 500000 trials");
  std::set<std::string> ids;
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string at = "cells[" + std::to_string(i) + "].";
    for (const char* k : {"pipeline", "case", "parameter", "scenario"}) need_as<std::string>(cells[i], k, file, at);
    need_as<double>(cells[i], "level", file, at);
    if (!ids.insert(need_as<std::string>(cells[i], "id", file, at)).second)
      throw ConfigError(file, at + "id", "repeats the id of an earlier cell");
  }
}

void ensure_dir(const std::string& d) {
  if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST) {
    const int err = errno;
    if (err == ENOENT)
      throw ConfigError(d, "", "cannot be created: its parent directory " + parent_of(d) +
                                   " does not exist (create it first)");
    throw std::runtime_error("cannot create the directory " + d + ": " + std::strerror(err));
  }
  struct stat st;
  if (::stat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw ConfigError(d, "", "exists and is not a directory");
}

DirLock::DirLock(const std::string& dir) {
  const std::string p = dir + "/.lock";
  fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + p + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    if (err == EWOULDBLOCK)
      throw ConfigError(dir, "", "is in use by another swingup sweep or merge (it holds " + p +
                                     "); wait for it to end, or use another --out");
    throw std::runtime_error("cannot lock " + p + ": " + std::strerror(err));
  }
  // Temporaries of a writer killed mid-write (write_file_atomically's FILE.tmp.PID):
  // nobody else writes here now, so they can go.
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* f : {"manifest.json.tmp.", "trials.jsonl.tmp.", "summary.json.tmp.", "run.json.tmp."})
      if (name.rfind(f, 0) == 0) std::filesystem::remove(e.path(), ec);
  }
}
DirLock::~DirLock() { ::close(fd_); }  // closing releases the lock

Journal::Journal(const std::string& path, size_t complete_bytes, bool torn_tail) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot append to " + path + ": " + std::strerror(errno));
  if (torn_tail && ::ftruncate(fd_, static_cast<off_t>(complete_bytes)) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error("cannot cut the torn last line of " + path + ": " + std::strerror(err));
  }
}
Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const std::string& line) {
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      if (before >= 0 && ::ftruncate(fd_, before) != 0) {}  // best effort: no torn line left behind
      throw std::runtime_error("cannot append to " + path_ + ": " + std::strerror(err) + "; the sweep stops here, with " +
                               std::to_string(lines_) + " trials journaled by this run kept (rerun the same command "
                               "to resume once the disk has room)");
    }
    done += static_cast<size_t>(n);
  }
  ++lines_;
}

void Journal::close() {
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

FinalFiles render_final(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows, bool whole) {
  std::ostringstream lines;
  for (const nlohmann::json& r : rows) lines << r.dump() << '\n';
  FinalFiles f{lines.str(), ""};
  if (whole) f.summary = summarise(manifest, rows).dump(2) + "\n";
  return f;
}

void write_final(const std::string& dir, const FinalFiles& f) {
  write_file_atomically(dir + "/trials.jsonl", f.trials);
  if (!f.summary.empty()) write_file_atomically(dir + "/summary.json", f.summary);
}

void write_run(const std::string& dir, nlohmann::json run) {
  run["machine"] = machine_text();
  run["git_revision"] = code_revision();
  write_file_atomically(dir + "/run.json", run.dump(2) + "\n");
}

}  // namespace swingup::mc
