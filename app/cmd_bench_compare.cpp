// swingup bench-compare: the slow-down criterion (reports/bench_compare.hpp) on two
// Google Benchmark JSON files; scripts/bench-compare.sh runs it, the nightly pages use it.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "bench_compare.hpp"
#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"

namespace swingup::cli {

namespace {
struct BenchCompareCmd {
  std::string old_file, new_file, json_out;
  report::SlowdownCriterion criterion;
};

nlohmann::json to_json(const std::vector<report::BenchComparison>& rs) {
  nlohmann::json out = nlohmann::json::array();
  for (const report::BenchComparison& r : rs)
    out.push_back({{"name", r.name}, {"time_unit", r.time_unit}, {"old_repetitions", r.old_repetitions},
                   {"new_repetitions", r.new_repetitions}, {"old_median", r.old_median}, {"new_median", r.new_median},
                   {"change", r.change}, {"time_pvalue", r.p}, {"trusted", r.trusted}, {"slowdown", r.slowdown}});
  return out;
}

int print_comparison(const std::vector<report::BenchComparison>& rs) {
  std::printf("%-48s %12s %12s %9s %8s\n", "benchmark (real time, median)", "old", "new", "change", "U p");
  for (const report::BenchComparison& r : rs)
    std::printf("%-48s %9.5g %-2s %9.5g %-2s %+8.1f%% %8.4f\n", r.name.c_str(), r.old_median, r.time_unit.c_str(),
                r.new_median, r.time_unit.c_str(), 100 * r.change, r.p);
  int flagged = 0;
  for (const report::BenchComparison& r : rs) {
    if (std::min(r.old_repetitions, r.new_repetitions) < 2)
      std::printf("note: %s: no U test (needs repetitions in both files)\n", r.name.c_str());
    else if (!r.trusted)
      std::printf("note: %s: fewer than %zu repetitions, the U test is not trusted\n", r.name.c_str(),
                  report::SlowdownCriterion::kMinRepetitions);
    if (!r.slowdown) continue;
    ++flagged;
    std::printf("REGRESSION %s: %+.1f %% (U test p = %.4f)\n", r.name.c_str(), 100 * r.change, r.p);
  }
  std::printf("%d significant regression(s)\n", flagged);
  return flagged ? 1 : 0;
}
}  // namespace

Runner register_bench_compare(CLI::App& app) {
  auto o = std::make_shared<BenchCompareCmd>();
  CLI::App* sub = app.add_subcommand("bench-compare", "flag significant slow-downs between two Google Benchmark JSON files");
  sub->footer(
      "Example:\n"
      "  swingup bench-compare results/nightly/2024-05-01/bench.json results/nightly/2024-05-02/bench.json\n"
      "A benchmark is a slow-down when both files hold at least 9 repetitions of it, the two-sided Mann-Whitney\n"
      "U test of the real times gives p < ALPHA and the median of the paired relative changes exceeds THRESHOLD\n"
      "(compare.py's test, as scripts/bench-compare.sh always applied it). Exit code 1 when one is flagged,\n"
      "2 on bad input (naming the file and the key).");
  sub->add_option("old", o->old_file, "the earlier run (scripts/bench.sh --out)")->required();
  sub->add_option("new", o->new_file, "the later run")->required();
  sub->add_option("--alpha", o->criterion.alpha, "significance level of the U test")->check(in_range(0.0, 1.0));
  sub->add_option("--threshold", o->criterion.threshold, "smallest median slow-down flagged (0.05: 5 %)")
      ->check(in_range(0.0, 1e6));
  sub->add_option("--json", o->json_out, "also write every comparison as JSON (written atomically)");
  return [o] {
    const report::BenchRun old_run = report::read_bench_json(o->old_file), new_run = report::read_bench_json(o->new_file);
    const std::vector<report::BenchComparison> rs = report::compare_runs(old_run, new_run, o->criterion);
    if (!o->json_out.empty()) write_file_atomically(o->json_out, to_json(rs).dump(1) + "\n");
    return print_comparison(rs);
  };
}

}  // namespace swingup::cli
