#include "sweep_files.hpp"

#include "swingup/numerics/vector_math.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <climits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/gzip_file.hpp"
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

// The math kernels are part of a build's identity: vector_math.hpp's two paths agree to a
// few ulp, not bitwise, so trials that sit on a limit cycle's edge can differ. Shards and
// resumed rows from a machine on the other path then count as another build's.
std::string code_revision() {
  return std::string(SWINGUP_GIT_REVISION) + (vector_math_is_vectorised() ? "" : "+std-math");
}

std::string final_rows_path(const std::string& dir) {
  const std::string gz = dir + "/" + kFinalRows, plain = dir + "/" + kLegacyFinalRows;
  return ::access(gz.c_str(), F_OK) != 0 && ::access(plain.c_str(), F_OK) == 0 ? plain : gz;
}

std::string run_identity(const nlohmann::json& m) {
  return content_digest(nlohmann::json{{"seed", m.at("seed")}, {"config", m.at("config")}, {"cells", m.at("cells")}}.dump());
}

std::string content_digest(const std::string& text) {
  std::uint64_t h = fnv1a(text);
  h ^= h >> 33, h *= 0xff51afd7ed558ccdULL, h ^= h >> 33;  // a final mix: nearby runs look apart
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void check_row_run(const nlohmann::json& r, const std::string& run, const std::string& where) {
  const auto it = r.find("run");
  if (it == r.end() || !it->is_string() || it->get<std::string>() != run)
    throw ConfigError(where, "run", (it == r.end() ? std::string("is missing") : "= " + it->dump()) + ": the row is not of this run (" +
                                        run + "); rows of another run, seed or build are never adopted: use another --out or remove them");
}

namespace {
// check_row's checks, errors naming `file` (a line or a byte offset of a row file).
void check_row_at(const nlohmann::json& r, const std::string& file) {
  if (!r.is_object()) throw ConfigError(file, "", "is not a JSON object (a trial's row)");
  need_as<std::string>(r, "cell", file);
  need_integer(r, "trial", 0, 100000000, file);
  need_as<bool>(r, "success", file);
  need_as<std::string>(r, "failure", file);
  if (r.contains("run")) need_as<std::string>(r, "run", file);  // absent in rows of builds before it
  const nlohmann::json& m = need(r, "metrics", file);
  if (!m.is_object() && !m.is_null()) throw ConfigError(file, "metrics", "must be an object or null");
}
}  // namespace

void check_row(const nlohmann::json& r, const std::string& path, long line) { check_row_at(r, line_of(path, line)); }

JsonLines read_rows(const std::string& path, TornTail tail) {
  JsonLines rows = read_json_lines(path, tail, true);
  for (size_t i = 0; i < rows.rows.size(); ++i) check_row(rows.rows[i], path, rows.lines[i]);
  return rows;
}

JsonLines scan_rows(const std::string& path, TornTail tail, std::uint32_t file, const RowVisitor& take) {
  return for_each_json_line(path, tail, true, [&](nlohmann::json& row, long line, size_t offset, size_t length) {
    check_row(row, path, line);
    if (length > UINT32_MAX) throw ConfigError(line_of(path, line), "", "is longer than 4 GB");
    take(row, line, RowRef{offset, static_cast<std::uint32_t>(length), file});
  });
}

RowFiles::~RowFiles() {
  for (int fd : fds_)
    if (fd >= 0) ::close(fd);
}

std::uint32_t RowFiles::add(const std::string& path) {
  paths_.push_back(path);
  fds_.push_back(-1);
  return static_cast<std::uint32_t>(paths_.size() - 1);
}

nlohmann::json RowFiles::read(const RowRef& at) {
  const std::string& path = paths_.at(at.file);
  int& fd = fds_.at(at.file);
  if (fd < 0) fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(path, "", std::string("cannot be read back: ") + std::strerror(errno));
  const std::string where = path + " byte " + std::to_string(at.offset);
  std::string text(at.length, '\0');
  size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::pread(fd, &text[got], text.size() - got, static_cast<off_t>(at.offset + got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(where, "", std::string("cannot be read back: ") + std::strerror(errno));
    if (n == 0) throw ConfigError(where, "", "cannot be read back: the file is shorter than when it was read");
    got += static_cast<size_t>(n);
  }
  nlohmann::json row = parse_json(text, where);
  check_row_at(row, where);
  return row;
}

void check_manifest(const nlohmann::json& m, const std::string& file) {
  if (!need(m, "seed", file).is_number_unsigned()) throw ConfigError(file, "seed", "must be an integer from 0 to 2^64 - 1");
  const long trials = need_integer(need(m, "config", file), "trials", 1, 10000000, file, "config.");
  const nlohmann::json& cells = need(m, "cells", file);
  if (!cells.is_array() || cells.empty()) throw ConfigError(file, "cells", "must be a non-empty array");
  std::set<std::string> ids;
  double total = 0;
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string at = "cells[" + std::to_string(i) + "].";
    for (const char* k : {"pipeline", "case", "parameter", "scenario"}) need_as<std::string>(cells[i], k, file, at);
    need_as<double>(cells[i], "level", file, at);
    total += cells[i].contains("trials") ? need_integer(cells[i], "trials", 1, 10000000, file, at) : trials;
    if (!ids.insert(need_as<std::string>(cells[i], "id", file, at)).second)
      throw ConfigError(file, at + "id", "repeats the id of an earlier cell");
  }
  if (total > kMaxSweepTrials) throw ConfigError(file, "config.trials", "x the number of cells exceeds 500000 trials");
  if (m.contains("run_id") && need_as<std::string>(m, "run_id", file) != run_identity(m))
    throw ConfigError(file, "run_id", "does not match the manifest's own seed, config and cells (edited by hand?)");
}

TrialIndex trial_index(const nlohmann::json& manifest) {
  const int trials = manifest.at("config").at("trials").get<int>();
  TrialIndex ix;
  for (const nlohmann::json& c : manifest.at("cells")) ix.add(c.value("trials", trials));
  return ix;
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
  fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);  // a planted link is refused
  if (fd_ < 0 && errno == ELOOP) throw ConfigError(p, "", "is a symbolic link; allowed: a plain file (or none), which the sweep creates");
  if (fd_ < 0) throw std::runtime_error("cannot open " + p + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    if (err == EWOULDBLOCK)
      throw ConfigError(dir, "", "is in use by another swingup sweep or merge (it holds " + p +
                                     "); wait for it to end, or use another --out");
    throw std::runtime_error("cannot lock " + p + ": " + std::strerror(err));
  }
  // Temporaries of a writer killed mid-write (write_file_atomically's FILE.tmp.XXXXXX):
  // nobody else writes here now, so they can go.
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* f : {"manifest.json.tmp.", "trials.jsonl.tmp.", "trials.jsonl.gz.tmp.", "trials.resume.jsonl.tmp.", "summary.json.tmp.",
                          "run.json.tmp."})
      if (name.rfind(f, 0) == 0) std::filesystem::remove(e.path(), ec);
    if (name == kResumeRows) std::filesystem::remove(e.path(), ec);  // a resume's copy, remade from the rows
  }
}
DirLock::~DirLock() { ::close(fd_); }  // closing releases the lock

Journal::Journal(const std::string& path, size_t complete_bytes, bool torn_tail) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0 && errno == ELOOP) throw ConfigError(path, "", "is a symbolic link; allowed: a plain file (or none), which the sweep creates");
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

std::uint64_t Journal::append(const std::string& line) {
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  if (before < 0) throw std::runtime_error("cannot append to " + path_ + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      if (::ftruncate(fd_, before) != 0) {}  // best effort: no torn line left behind
      throw std::runtime_error("cannot append to " + path_ + ": " + std::strerror(err) + "; the sweep stops here, with " +
                               std::to_string(lines_) + " trials journaled by this run kept (rerun the same command "
                               "to resume once the disk has room)");
    }
    done += static_cast<size_t>(n);
  }
  ++lines_;
  return static_cast<std::uint64_t>(before);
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

namespace {
// Once the gzip rows are in place, a plain trials.jsonl of an earlier build would be a
// second, stale copy of them.
void remove_legacy_rows(const std::string& dir) { std::remove((dir + "/" + kLegacyFinalRows).c_str()); }
}  // namespace

void write_final(const std::string& dir, const FinalFiles& f) {
  GzipFileWriter trials(dir + "/" + kFinalRows);
  trials.write(f.trials);
  trials.commit();
  remove_legacy_rows(dir);
  if (!f.summary.empty()) write_file_atomically(dir + "/summary.json", f.summary);
}

void write_final_by_cell(const std::string& dir, const nlohmann::json& manifest, bool whole,
                         const std::function<void(size_t cell, const RowTaker& take)>& rows_of) {
  GzipFileWriter trials(dir + "/" + kFinalRows);
  nlohmann::json summary = summary_head(manifest), cells = nlohmann::json::array();
  const nlohmann::json& manifest_cells = manifest.at("cells");
  std::string lines;  // written in pieces of about 1 MB
  for (size_t i = 0; i < manifest_cells.size(); ++i) {
    CellSummary cell;
    rows_of(i, [&](const nlohmann::json& r) {
      lines += r.dump() + '\n';
      if (lines.size() > (1u << 20)) {
        trials.write(lines);
        lines.clear();
      }
      cell.add(r);
    });
    if (whole) cells.push_back(cell.result(manifest_cells[i]));
  }
  trials.write(lines);
  trials.commit();
  remove_legacy_rows(dir);
  summary["cells"] = cells;
  if (whole) write_file_atomically(dir + "/summary.json", summary.dump(2) + "\n");
}

void write_run(const std::string& dir, nlohmann::json run) {
  run["machine"] = machine_text();
  run["git_revision"] = code_revision();
  write_file_atomically(dir + "/run.json", run.dump(2) + "\n");
}

}  // namespace swingup::mc
