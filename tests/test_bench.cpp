// The slow-down criterion of scripts/bench-compare.sh and the nightly pages
// (reports/bench_compare.hpp) and the benchmark trend section, on synthetic Google
// Benchmark JSON: no benchmark runs here.
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench_compare.hpp"
#include "bench_trend.hpp"
#include "swingup/files/config_reader.hpp"

using namespace swingup::report;
namespace fs = std::filesystem;

namespace {
// BM_A 100 ns and BM_B 50 us, each repetition base * scale * (1 + uniform(-noise, noise)).
nlohmann::json bench_json(unsigned seed, double scale_b, int reps = 9, double noise = 0.02) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [name, base, scale, unit] : {std::tuple{"BM_A", 100.0, 1.0, "ns"}, std::tuple{"BM_B", 50.0, scale_b, "us"}}) {
    for (int r = 0; r < reps; ++r) {
      const double t = base * scale * (1 + u(rng));
      rows.push_back({{"name", name}, {"run_type", "iteration"}, {"repetition_index", r}, {"time_unit", unit},
                      {"real_time", t}, {"cpu_time", t}, {"iterations", 1000}});
    }
    rows.push_back({{"name", std::string(name) + "_median"}, {"run_type", "aggregate"}, {"time_unit", unit},
                    {"real_time", base}, {"cpu_time", base}});
  }
  return {{"context", {{"date", "x"}}}, {"benchmarks", rows}};
}

std::string temp_dir() {
  char tmpl[] = "/tmp/swingup-bench-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  return tmpl;
}

BenchRun run_of(const nlohmann::json& j, const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << j.dump();
  return read_bench_json(path);
}

const BenchComparison& of(const std::vector<BenchComparison>& rs, const std::string& name) {
  for (const BenchComparison& r : rs)
    if (r.name == name) return r;
  FAIL("no comparison of " << name);
  throw 0;
}
}  // namespace

TEST_CASE("The U test p-value equals scipy's mannwhitneyu (two-sided, asymptotic)", "[bench]") {
  std::vector<double> lo, hi;
  for (int i = 1; i <= 9; ++i) lo.push_back(i), hi.push_back(i + 9);
  // Values from scipy 1.10 (Debian 12's python3-scipy).
  CHECK(mann_whitney_p(lo, hi) == Approx(0.00041229480206169127).epsilon(1e-12));
  CHECK(mann_whitney_p(hi, lo) == Approx(0.00041229480206169127).epsilon(1e-12));
  CHECK(mann_whitney_p({1, 2, 2, 3, 3, 3, 4, 5, 6}, {3, 4, 4, 5, 5, 6, 7, 7, 8}) == Approx(0.015934147250231023).epsilon(1e-12));
  CHECK(mann_whitney_p({10.1, 10.3, 9.9, 10.0, 10.2, 10.05, 9.95, 10.15, 10.25, 10.12},
                       {10.2, 10.4, 10.0, 10.1, 10.3, 10.15, 10.05, 10.25, 10.35}) == Approx(0.16382386718665232).epsilon(1e-12));
  CHECK(mann_whitney_p(std::vector<double>(9, 1.0), std::vector<double>(9, 1.0)) == 1.0);
}

TEST_CASE("A clear slow-down with 9 repetitions is flagged; equal runs and noise are not", "[bench]") {
  const std::string d = temp_dir();
  const BenchRun old = run_of(bench_json(1, 1.0), d, "old.json");
  const SlowdownCriterion c;
  SECTION("20 % slower BM_B") {
    const auto rs = compare_runs(old, run_of(bench_json(2, 1.2), d, "new.json"), c);
    REQUIRE(rs.size() == 2);  // the aggregates are not benchmarks of their own
    CHECK(of(rs, "BM_B").slowdown);
    CHECK(of(rs, "BM_B").change == Approx(0.2).margin(0.03));
    CHECK(of(rs, "BM_B").p < 0.001);
    CHECK_FALSE(of(rs, "BM_A").slowdown);
  }
  SECTION("the same file") {
    for (const BenchComparison& r : compare_runs(old, old, c)) {
      CHECK_FALSE(r.slowdown);
      CHECK(r.change == 0);
      CHECK(r.p > 0.9);
    }
  }
  SECTION("another draw of the same distributions, and a 1 % shift within 2 % noise") {
    for (const BenchComparison& r : compare_runs(old, run_of(bench_json(3, 1.0), d, "same.json"), c)) CHECK_FALSE(r.slowdown);
    // 1 % slower everywhere with 0.2 % noise: significant, but below the 5 % threshold.
    const BenchRun a = run_of(bench_json(4, 1.0, 9, 0.002), d, "a.json"), b = run_of(bench_json(5, 1.01, 9, 0.002), d, "b.json");
    const auto rs = compare_runs(a, b, c);
    CHECK(of(rs, "BM_B").p < c.alpha);
    CHECK_FALSE(of(rs, "BM_B").slowdown);
  }
  SECTION("fewer than 9 repetitions are not judged, however slow") {
    const auto rs = compare_runs(run_of(bench_json(6, 1.0, 8), d, "few.json"), run_of(bench_json(7, 1.5, 8), d, "few2.json"), c);
    CHECK_FALSE(of(rs, "BM_B").trusted);
    CHECK_FALSE(of(rs, "BM_B").slowdown);
  }
  fs::remove_all(d);
}

TEST_CASE("A bad bench.json names the file and the key", "[bench]") {
  const std::string d = temp_dir();
  nlohmann::json j = bench_json(1, 1.0);
  j["benchmarks"][3]["real_time"] = "fast";
  CHECK_THROWS_WITH(run_of(j, d, "bench.json"), Catch::Contains(d + "/bench.json") && Catch::Contains("benchmarks[3].real_time"));
  j = bench_json(1, 1.0);
  j["benchmarks"][0]["time_unit"] = "fortnights";
  CHECK_THROWS_WITH(run_of(j, d, "bench.json"), Catch::Contains("benchmarks[0].time_unit"));
  CHECK_THROWS_AS(run_of(nlohmann::json{{"context", {}}}, d, "bench.json"), swingup::ConfigError);
  std::ofstream(d + "/cut.json") << bench_json(1, 1.0).dump().substr(0, 200);
  CHECK_THROWS_WITH(read_bench_json(d + "/cut.json"), Catch::Contains(d + "/cut.json"));
  fs::remove_all(d);
}

TEST_CASE("Google Benchmark's NaN and Infinity are read as null, strings left alone", "[bench]") {
  CHECK(benchmark_json_text(R"({"a": NaN, "b": -NaN, "c": Infinity, "d": -Infinity, "e": 1})") ==
        R"({"a": null, "b": null, "c": null, "d": null, "e": 1})");
  // Inside strings (an escaped quote included) nothing changes.
  const std::string in_strings = R"({"name": "BM_NaN/Infinity", "label": "say \"NaN\" -Infinity"})";
  CHECK(benchmark_json_text(in_strings) == in_strings);
  // A file as Google Benchmark writes it with repetitions: the aggregate's cv of a zero
  // counter is NaN; the iterations are read as before.
  const std::string d = temp_dir();
  std::string text = bench_json(1, 1.0).dump();
  const std::string agg = R"("run_type":"aggregate")";
  text.replace(text.find(agg), agg.size(), agg + R"(,"aggregate_name":"cv","max_diff_vs_rk4":NaN,"other":-Infinity)");
  std::ofstream(d + "/bench.json") << text;
  const BenchRun run = read_bench_json(d + "/bench.json");
  REQUIRE(run.benchmarks.size() == 2);
  CHECK(run.benchmarks[0].real_time.size() == 9);
  // A NaN where the criterion reads a time is still refused, naming the key.
  std::string bad = bench_json(1, 1.0).dump();
  const size_t at = bad.find(R"("real_time":)");
  bad.replace(at, bad.find(',', at) - at, R"("real_time":NaN)");
  std::ofstream(d + "/bad.json") << bad;
  CHECK_THROWS_WITH(read_bench_json(d + "/bad.json"), Catch::Contains("real_time"));
  fs::remove_all(d);
}

TEST_CASE("A damaged night's bench.json costs its benchmarks, not the section", "[bench]") {
  const std::string d = temp_dir();
  for (const auto& [night, seed] : {std::pair{"2024-03-01", 1u}, std::pair{"2024-03-03", 2u}}) {
    fs::create_directories(d + "/" + night);
    std::ofstream(d + "/" + night + "/bench.json") << bench_json(seed, 1.0).dump();
  }
  fs::create_directories(d + "/2024-03-02");
  std::ofstream(d + "/2024-03-02/bench.json") << bench_json(3, 1.0).dump().substr(0, 200);  // cut short
  const std::vector<BenchNight> nights = read_bench_nights(d, "", 14);
  REQUIRE(nights.size() == 3);
  CHECK(nights[0].damage.empty());
  CHECK_THAT(nights[1].damage, Catch::Contains(d + "/2024-03-02/bench.json"));
  Html h;
  bench_section(h, nights, 14, SlowdownCriterion{});
  const std::string s = h.body.str();
  CHECK_THAT(s, Catch::Contains("The benchmarks of 2024-03-02 are missing from this section"));
  CHECK_THAT(s, Catch::Contains("2024-03-03 against 2024-03-01: 0 slow-downs<"));  // the damaged night is skipped
  CHECK_THAT(s, Catch::Contains("2 nights with a <code>bench.json</code>"));
  fs::remove_all(d);
}

TEST_CASE("The trend section flags the night of a slow-down and skips nights without bench.json", "[bench]") {
  const std::string d = temp_dir();
  for (const auto& [night, seed, scale] : {std::tuple{"2024-03-01", 1u, 1.0}, std::tuple{"2024-03-03", 2u, 1.0},
                                           std::tuple{"2024-03-04", 3u, 1.25}}) {
    fs::create_directories(d + "/" + night);
    std::ofstream(d + "/" + night + "/bench.json") << bench_json(seed, scale).dump();
  }
  fs::create_directories(d + "/2024-03-02");  // a night that ran no benchmarks
  const std::vector<BenchNight> nights = read_bench_nights(d, "", 14);
  REQUIRE(nights.size() == 3);
  Html h;
  bench_section(h, nights, 14, SlowdownCriterion{});
  const std::string s = h.body.str();
  CHECK_THAT(s, Catch::Contains("2024-03-04 against 2024-03-03: 1 slow-down<"));
  const size_t row_b = s.find("<code>BM_B</code></td>"), row_a = s.find("<code>BM_A</code></td>");
  REQUIRE(row_b != std::string::npos);
  REQUIRE(row_a != std::string::npos);
  CHECK(s.substr(row_b, s.find("</tr>", row_b) - row_b).find("<td>2024-03-04</td>") != std::string::npos);
  CHECK(s.substr(row_a, s.find("</tr>", row_a) - row_a).find("<td>none</td>") != std::string::npos);
  size_t flagged = 0;  // exactly one flagged row
  for (size_t at = s.find("class='moved'"); at != std::string::npos; at = s.find("class='moved'", at + 1)) ++flagged;
  CHECK(flagged == 1);
  CHECK(s.find("3 nights with a <code>bench.json</code>") != std::string::npos);
  CHECK(s.substr(0, s.find("<div class='row'>")).find("2024-03-02") == std::string::npos);  // tables; the axes tick every day
  // One figure per benchmark; only 2 nights shown, the first still compared with the one before.
  Html two;
  bench_section(two, read_bench_nights(d, "", 2), 2, SlowdownCriterion{});
  CHECK_THAT(two.body.str(), Catch::Contains("2 nights with a <code>bench.json</code>"));
  CHECK_THAT(two.body.str(), Catch::Contains("<td>2024-03-04</td>"));
  // Up to an earlier night: the slow-down is not there yet.
  Html early;
  bench_section(early, read_bench_nights(d, "2024-03-03", 14), 14, SlowdownCriterion{});
  CHECK_THAT(early.body.str(), Catch::Contains("2024-03-03 against 2024-03-01: 0 slow-downs<"));
  fs::remove_all(d);
}
