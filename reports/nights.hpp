#pragma once
// A nightly folder as scripts/nightly.sh lays it out: NIGHTS/YYYY-MM-DD/, one per night.
// Shared by the index of the nights and the benchmark trend.
#include <filesystem>
#include <string>
#include <vector>

namespace swingup::report {

/// True for a folder name of the form YYYY-MM-DD.
bool is_night_name(const std::string& name);
/// The night folders of `nights_dir`, oldest first (ConfigError if it is not a directory).
std::vector<std::filesystem::path> night_dirs(const std::string& nights_dir);
/// Seconds since 1970 at 00:00 UTC of a YYYY-MM-DD date (gnuplot's time axis).
double epoch(const std::string& date);
/// gnuplot setup of a date x axis over [first, last]: a tick on the first night, whole
/// days between at most `max_ticks` ticks, and half a day of margin so that one night
/// still shows.
std::string date_axis(const std::string& first, const std::string& last, int max_ticks = 8);

}  // namespace swingup::report
