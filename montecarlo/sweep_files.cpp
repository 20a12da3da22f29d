#include "sweep_files.hpp"

#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "swingup/io/atomic_file.hpp"
#include "sweep_summary.hpp"

#ifndef SWINGUP_GIT_REVISION
#define SWINGUP_GIT_REVISION "unknown"
#endif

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
}  // namespace

std::vector<nlohmann::json> read_rows(const std::string& path) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(path);
  if (!in) return rows;
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t start = 0;
  while (start < all.size()) {
    const size_t nl = all.find('\n', start);
    if (nl == std::string::npos) break;  // no newline: the write was cut short
    try {
      rows.push_back(nlohmann::json::parse(all.begin() + start, all.begin() + nl));
    } catch (const nlohmann::json::parse_error&) {
    }
    start = nl + 1;
  }
  return rows;
}

void ensure_dir(const std::string& d) {
  ::mkdir(d.c_str(), 0755);
  struct stat st;
  if (::stat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw std::runtime_error("cannot create the directory " + d);
}

void write_final(const std::string& dir, const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows,
                 bool whole) {
  std::ostringstream lines;
  for (const nlohmann::json& r : rows) lines << r.dump() << '\n';
  write_file_atomically(dir + "/trials.jsonl", lines.str());
  if (whole) write_file_atomically(dir + "/summary.json", summarise(manifest, rows).dump(2) + "\n");
}

void write_run(const std::string& dir, nlohmann::json run) {
  run["machine"] = machine_text();
  run["git_revision"] = SWINGUP_GIT_REVISION;
  write_file_atomically(dir + "/run.json", run.dump(2) + "\n");
}

}  // namespace swingup::mc
