#pragma once
// Merging the directories of a sharded sweep (run with --shard K/N) into one directory
// whose files equal a single-process run's.
#include <string>
#include <vector>

namespace swingup::mc {

struct SweepOutcome;  // sweep_runner.hpp

/// Merges shard directories into out_dir, with files equal to a single-process run's.
/// Throws ConfigError naming the directory when configs or seeds differ, a shard is
/// missing or given twice, a trial is missing, repeated or in the wrong shard, a file is
/// malformed, or the shards come from two code revisions (unless allowed); nothing is
/// written to out_dir then.
SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                          bool allow_mixed_revisions = false);

}  // namespace swingup::mc
