// swingup report: the nightly HTML report of a sweep directory.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "report.hpp"

namespace swingup::cli {

namespace {
struct ReportCmd {
  CommonOptions common;
  std::string dir, baseline, out;
  bool no_examples = false;
};
}  // namespace

Runner register_report(CLI::App& app) {
  auto o = std::make_shared<ReportCmd>();
  CLI::App* sub = app.add_subcommand("report", "self-contained HTML report of a sweep directory");
  add_common_options(*sub, o->common, false);
  sub->add_option("dir", o->dir, "sweep directory (summary.json, trials.jsonl)")->required();
  sub->add_option("--baseline", o->baseline, "an earlier sweep directory: adds the trend section");
  sub->add_option("--out", o->out, "HTML file to write")->required();
  sub->add_flag("--no-examples", o->no_examples, "skip the simulated example runs");
  return [o] {
    report::write_report({o->dir, o->baseline, o->out, !o->no_examples});
    if (!o->common.quiet) std::printf("wrote %s\n", o->out.c_str());
    return 0;
  };
}

}  // namespace swingup::cli
