#pragma once
// summary.json of a whole sweep: per cell, the success rate with its Wilson 95 %
// interval, the 5/50/95 percentiles of each metric, and the failures by class.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swingup::mc {

/// Summary of complete rows, from the manifest alone (merge needs no config file).
nlohmann::json summarise(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows);

/// The same, a row at a time (so that a sweep need not hold its rows): the summary
/// without "cells", and each entry of "cells" accumulated from that cell's rows. summarise
/// is summary_head with "cells" the CellSummary result of each manifest cell.
nlohmann::json summary_head(const nlohmann::json& manifest);
class CellSummary {
 public:
  CellSummary();
  void add(const nlohmann::json& row);  ///< a checked row of this cell
  nlohmann::json result(const nlohmann::json& cell) const;  ///< from the manifest's cell entry

 private:
  long ok_ = 0, n_ = 0;
  std::map<std::string, long> failures_;    ///< by failure class
  std::vector<std::vector<double>> values_;  ///< per summarised metric, the numeric values met
};

}  // namespace swingup::mc
