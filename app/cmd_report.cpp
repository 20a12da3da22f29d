// swingup report: the HTML report of a sweep directory, or the index of a nightly folder.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "report.hpp"

namespace swingup::cli {

namespace {
struct ReportCmd {
  CommonOptions common;
  std::string dir, baseline, out, index;
  bool no_examples = false;
  size_t bench_nights = 14;
};
}  // namespace

Runner register_report(CLI::App& app) {
  auto o = std::make_shared<ReportCmd>();
  CLI::App* sub = app.add_subcommand("report", "self-contained HTML report of a sweep directory, or the index of a nightly folder");
  sub->footer(
      "Examples:\n"
      "  swingup report results/nightly/2024-05-01 --baseline results/nightly/2024-04-30 --out report.html\n"
      "  swingup report --index results/nightly --out results/nightly/index.html\n"
      "The index has one line per night (NIGHTLY_DIR/YYYY-MM-DD/summary.json: date, git revision, trials, success\n"
      "rate per pipeline, a link to the night's report.html), the success-rate trend per pipeline and the\n"
      "benchmarks (NIGHTLY_DIR/DATE/bench.json) of the last --bench-nights nights, slow-downs flagged as\n"
      "swingup bench-compare flags them. A sweep directory with a bench.json gets the same section, up to its night.\n"
      "Bad input (unreadable file, missing key) fails naming the file and the key, and writes nothing.");
  add_common_options(*sub, o->common, false);
  CLI::Option* dir = sub->add_option("dir", o->dir, "sweep directory (summary.json, trials.jsonl.gz)");
  CLI::Option* index = sub->add_option("--index", o->index, "NIGHTLY_DIR: write the index of its nights instead of a report");
  dir->excludes(index);
  sub->add_option("--baseline", o->baseline, "an earlier sweep directory: adds the trend section")->excludes(index);
  sub->add_option("--out", o->out, "HTML file to write")->required();
  sub->add_option("--bench-nights", o->bench_nights, "nights in the benchmark trend (nights with a bench.json)")
      ->check(in_range(1, 10000));
  sub->add_flag("--no-examples", o->no_examples, "skip the simulated example runs")->excludes(index);
  sub->callback([o] {
    if (o->index.empty() && o->dir.empty()) throw CLI::RequiredError("a sweep directory or --index NIGHTLY_DIR");
  });
  return [o] {
    if (!o->index.empty())
      report::write_nightly_index(o->index, o->out, o->bench_nights);
    else
      report::write_report({o->dir, o->baseline, o->out, !o->no_examples, o->bench_nights});
    if (!o->common.quiet) std::printf("wrote %s\n", o->out.c_str());
    return 0;
  };
}

}  // namespace swingup::cli
