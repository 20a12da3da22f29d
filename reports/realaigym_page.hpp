#pragma once
// The RealAIGym page (docs/realaigym.md): a protocol run's six category
// scores and the overall one beside the published leaderboard's rows, and each category's
// runs as a grid of successes.
#include <string>

#include <nlohmann/json.hpp>

#include "html.hpp"

namespace swingup::report {

/// `result`: run_realaigym's JSON; `leaderboard`: their leaderboard CSV (Controller, ...,
/// Model [%] .. Perturbations [%], Overall Robustness Score), empty for none. ConfigError
/// naming the CSV and its line for a row that is not one.
std::string realaigym_page(const nlohmann::json& result, const std::string& leaderboard);
/// The same two sections (scores, runs) appended to a page: a sweep report's.
void realaigym_sections(Html& h, const nlohmann::json& result, const std::string& leaderboard);

}  // namespace swingup::report
