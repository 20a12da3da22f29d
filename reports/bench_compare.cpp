#include "bench_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "swingup/files/config_reader.hpp"
#include "statistics.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/files/json_file.hpp"

namespace swingup::report {

using nlohmann::json;

const BenchSamples* BenchRun::find(const std::string& name) const {
  for (const BenchSamples& b : benchmarks)
    if (b.name == name) return &b;
  return nullptr;
}

double seconds_per_unit(const std::string& unit) {
  if (unit == "ns") return 1e-9;
  if (unit == "us") return 1e-6;
  if (unit == "ms") return 1e-3;
  if (unit == "s") return 1.0;
  return 0;
}

namespace {
// One row of "benchmarks": aggregates (mean, median, ...) are skipped, as bench-compare.sh
// always did; an iteration row adds a repetition to its benchmark.
void read_row(const json& row, const std::string& path, const std::string& at, BenchRun& run,
              std::map<std::string, size_t>& index) {
  if (!row.is_object()) throw ConfigError(path, at, "must be an object");
  const std::string name = need_as<std::string>(row, "name", path, at + ".");
  if (need_as<std::string>(row, "run_type", path, at + ".") != "iteration") return;
  const std::string unit = need_as<std::string>(row, "time_unit", path, at + ".");
  if (seconds_per_unit(unit) == 0) throw ConfigError(path, at + ".time_unit", "must be ns, us, ms or s (is '" + unit + "')");
  const double real = need_number(row, "real_time", Range::non_negative(), path, at + ".");
  const double cpu = need_number(row, "cpu_time", Range::non_negative(), path, at + ".");
  auto [it, added] = index.emplace(name, run.benchmarks.size());
  if (added) run.benchmarks.push_back({name, unit, {}, {}});
  BenchSamples& b = run.benchmarks[it->second];
  if (b.time_unit != unit) throw ConfigError(path, at + ".time_unit", "differs from the first row of " + name);
  b.real_time.push_back(real);
  b.cpu_time.push_back(cpu);
}

// Average ranks, ties sharing the mean of their positions (scipy's rankdata), and the
// tie term sum(t^3 - t) over the groups of equal values.
std::vector<double> average_ranks(const std::vector<double>& v, double& tie_term) {
  std::vector<size_t> order(v.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  tie_term = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double t = static_cast<double>(j - i + 1);
    for (size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * static_cast<double>(i + j) + 1;
    tie_term += t * t * t - t;
    i = j + 1;
  }
  return rank;
}

// compare.py's calculate_change.
double relative_change(double old_v, double new_v) {
  if (old_v == 0 && new_v == 0) return 0;
  if (old_v == 0) return (new_v - old_v) / ((old_v + new_v) / 2);
  return (new_v - old_v) / std::fabs(old_v);
}
}  // namespace

std::string benchmark_json_text(const std::string& text) {
  static const char* const tokens[] = {"-Infinity", "Infinity", "-NaN", "NaN"};
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (size_t i = 0; i < text.size();) {
    const char ch = text[i];
    if (in_string) {
      out += ch;
      if (ch == '\\' && i + 1 < text.size()) out += text[++i];
      else if (ch == '"') in_string = false;
      ++i;
      continue;
    }
    if (ch == '"') in_string = true;
    const char* hit = nullptr;
    for (const char* t : tokens)
      if (text.compare(i, std::strlen(t), t) == 0) {
        hit = t;
        break;
      }
    if (hit) {
      out += "null";
      i += std::strlen(hit);
    } else {
      out += ch;
      ++i;
    }
  }
  return out;
}

BenchRun read_bench_json(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(path, "", e.what());
  }
  const json j = parse_json(benchmark_json_text(text), path);
  if (!j.is_object()) throw ConfigError(path, "", "must be a JSON object (Google Benchmark --benchmark_out_format=json)");
  const json& rows = need(j, "benchmarks", path);
  if (!rows.is_array()) throw ConfigError(path, "benchmarks", "must be an array");
  BenchRun run;
  run.file = path;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < rows.size(); ++i) read_row(rows[i], path, "benchmarks[" + std::to_string(i) + "]", run, index);
  return run;
}

double mann_whitney_p(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) return 1;
  std::vector<double> xy = x;
  xy.insert(xy.end(), y.begin(), y.end());
  double tie_term = 0;
  const std::vector<double> rank = average_ranks(xy, tie_term);
  const double n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size()), n = n1 + n2;
  double r1 = 0;
  for (size_t i = 0; i < x.size(); ++i) r1 += rank[i];
  const double u1 = r1 - n1 * (n1 + 1) / 2, u = std::max(u1, n1 * n2 - u1);
  const double s = std::sqrt(n1 * n2 / 12 * ((n + 1) - tie_term / (n * (n - 1))));
  // All values equal: s = 0 and the numerator is -1/2, so z = -inf and p = 1, as scipy.
  const double z = (u - n1 * n2 / 2 - 0.5) / s;
  return std::clamp(std::erfc(z / std::sqrt(2.0)), 0.0, 1.0);  // 2 * normal survival function
}

double median(std::vector<double> v) { return mc::percentile(std::move(v), 50); }

std::vector<BenchComparison> compare_runs(const BenchRun& old, const BenchRun& now, const SlowdownCriterion& c) {
  std::vector<BenchComparison> out;
  for (const BenchSamples& o : old.benchmarks) {
    const BenchSamples* n = now.find(o.name);
    if (!n || n->time_unit != o.time_unit) continue;
    BenchComparison r{o.name, o.time_unit, o.real_time.size(), n->real_time.size(), median(o.real_time),
                      median(n->real_time)};
    std::vector<double> changes;
    for (size_t i = 0; i < std::min(r.old_repetitions, r.new_repetitions); ++i)
      changes.push_back(relative_change(o.real_time[i], n->real_time[i]));
    r.change = median(changes);
    const size_t reps = std::min(r.old_repetitions, r.new_repetitions);
    r.p = reps >= 2 ? mann_whitney_p(o.real_time, n->real_time) : 1;
    r.trusted = reps >= SlowdownCriterion::kMinRepetitions;
    r.slowdown = r.trusted && r.p < c.alpha && r.change > c.threshold;
    out.push_back(r);
  }
  return out;
}

}  // namespace swingup::report
