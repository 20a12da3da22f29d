#pragma once
// summary.json of a whole sweep: per cell, the success rate with its Wilson 95 %
// interval, the 5/50/95 percentiles of each metric, and the failures by class.
#include <vector>

#include <nlohmann/json.hpp>

namespace swingup::mc {

/// Summary of complete rows, from the manifest alone (merge needs no config file).
nlohmann::json summarise(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows);

}  // namespace swingup::mc
