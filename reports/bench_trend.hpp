#pragma once
// The benchmarks over the nights: each night's bench.json (scripts/nightly.sh) compared
// with the previous night that has one, by the criterion of bench_compare.hpp.
#include <string>
#include <vector>

#include "bench_compare.hpp"
#include "html.hpp"

namespace swingup::report {

struct BenchNight {
  std::string date;  ///< YYYY-MM-DD, or the folder name outside a nightly folder
  BenchRun run;
  std::string damage;  ///< why its bench.json could not be read (then run is empty); "" if read
};

/// A night's bench.json read, or, when it cannot be read, the night with `damage` set to
/// the ConfigError's message (file and key): one damaged file costs its night's benchmarks,
/// never the page.
BenchNight read_bench_night(const std::string& date, const std::string& path);

/// The last `shown` nights of `nights_dir` up to `until` (a night's name; empty: the
/// newest) that hold a bench.json, and the one before them so that the first shown is
/// compared too; oldest first. Nights without bench.json are skipped; a bad one is kept
/// with its damage (read_bench_night).
std::vector<BenchNight> read_bench_nights(const std::string& nights_dir, const std::string& until, size_t shown);

/// The "Benchmarks" section: a table (latest median, ratio to the previous night, the
/// criterion's verdict, the flagged nights) and per benchmark the median real time night
/// by night with the repetitions' quartiles, flagged nights marked. Shows the last `shown`.
/// A damaged night is named with why its benchmarks are missing and left out of the trends.
void bench_section(Html& h, const std::vector<BenchNight>& nights, size_t shown, const SlowdownCriterion& c);

}  // namespace swingup::report
