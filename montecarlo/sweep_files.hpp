#pragma once
// A sweep directory's row files and final files (the layout is in sweep_runner.hpp),
// read and written alike by a run and by a merge of shards.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swingup::mc {

/// Lines of a JSON Lines file that parse completely; a torn last line is skipped.
std::vector<nlohmann::json> read_rows(const std::string& path);
/// Creates directory d if needed; throws if d is not a directory then.
void ensure_dir(const std::string& d);
/// trials.jsonl from rows in (cell, trial) order, and summary.json when the rows are a
/// whole sweep.
void write_final(const std::string& dir, const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows,
                 bool whole);
/// run.json: `run` plus the machine and the git revision.
void write_run(const std::string& dir, nlohmann::json run);

}  // namespace swingup::mc
