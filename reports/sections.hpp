#pragma once
// The sections of a sweep report, each appending to the page.
#include <map>
#include <string>

#include "bench_trend.hpp"
#include "html.hpp"
#include "report_input.hpp"
#include "swingup/sensing/estimator.hpp"

namespace swingup::mc {
struct SweepConfig;
struct ChainSweepConfig;
}

namespace swingup::report {

/// Per case name: the actuator limit |tau1| <= limit [N m] of its config (0: none).
using TorqueLimits = std::map<std::string, double>;


/// The first screen: with a baseline (`base` not null), the cells that moved beyond their
/// intervals since it, largest drop first; the benchmarks that slowed since the night
/// before, worst first; then every case and pipeline's success level by level, and the
/// most robust of them.
/// Cases are labelled with their torque limit where `limits` has them.
void glance_section(Html& h, const SweepInput& in, const nlohmann::json* base, const std::string& base_dir,
                    const std::vector<BenchNight>& bench, const TorqueLimits& limits);
void about_section(Html& h, const SweepInput& in);
void pipelines_table(Html& h, const SweepInput& in);
void trend_section(Html& h, const SweepInput& in, const nlohmann::json& base, const std::string& base_dir);
void success_section(Html& h, const SweepInput& in);
void distributions_section(Html& h, const SweepInput& in, const TorqueLimits& limits);
void roa_section(Html& h, const SweepInput& in);
void comparison_section(Html& h, const SweepInput& in);
void cells_section(Html& h, const SweepInput& in);
/// Per case name (a sweep's expanded `<case>@<entry>`): the sensing it ran with.
using SensingOf = std::map<std::string, SensingParams>;

/// Cells with sensors and an estimator on (none: no section): a table, then (when the
/// sweep config was reloaded, `of` not empty) success against resolution and delay.
void sensing_section(Html& h, const SweepInput& in, const SensingOf& of);
/// The figures of the sensing section: per case, pipeline, level and scenario, success
/// against the encoder resolution (at the entries' most common delay) and against the
/// delay (at their most common resolution), a line per estimator with Wilson intervals.
void sensing_figures(Html& h, const SweepInput& in, const SensingOf& of);
/// Nominal runs of every case and pipeline; `sweep` is the sweep config, reloaded.
void examples_section(Html& h, const SweepInput& in, const mc::SweepConfig& sweep);
/// The same for a chain sweep: one panel per joint, then velocities and torque.
void chain_examples_section(Html& h, const mc::ChainSweepConfig& sweep);

}  // namespace swingup::report
