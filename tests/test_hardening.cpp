// Hardening: bounded draws, exceptions out of OpenMP loops, the checked JSON reader, the
// journal's checked writes, the output lock, and the summary on incomplete rows.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "swingup/files/json_file.hpp"
#include "swingup/numerics/parallel.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "sweep_files.hpp"
#include "sweep_summary.hpp"
#include "trial.hpp"

using namespace swingup;
using namespace swingup::mc;

namespace {
std::string temp_dir() {
  char tmpl[] = "/tmp/swingup-hardening-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  return tmpl;
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
}  // namespace

TEST_CASE("Truncated normal draws equal the plain ones within 4 sigma and never leave it", "[hardening]") {
  const CounterRng rng{11, 22};
  long beyond = 0;
  for (std::uint64_t a = 0; a < 200000; ++a) {
    const double z = rng.normal(a, 3), zt = rng.normal_within(a, 3, 4.0);
    REQUIRE(std::abs(zt) <= 4.0);
    if (std::abs(z) <= 4.0) REQUIRE(zt == z);
    beyond += std::abs(z) > 4.0;
  }
  CHECK(beyond > 0);  // 6.3e-5 of 2e5 draws: about 13 were redrawn
}

TEST_CASE("A normal spread the validation accepts keeps every drawn mass positive", "[hardening]") {
  // spread x level / 100 = 0.2495 < 1/4 passes the check; an untruncated draw below
  // -4.008 sigma (about 3e-5 of them, some 18 of the 600,000 here) would make a mass negative.
  SweepConfig s = load_sweep_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/smoke.toml");
  const Cell& c = enumerate_cells(s)[2];
  REQUIRE(s.levels[c.level_index] == 5.0);
  s.distribution = Distribution::Normal;
  s.spread.mass = 0.2495 / 0.05;
  double lowest = 1e300;
  for (int t = 0; t < 200000; ++t) {
    const TrialDraw d = draw_trial(s, c, t, 5);
    lowest = std::min(lowest, d.plant.m.minCoeff() / s.cases[0].problem.plant.m.maxCoeff());
    if (!(d.plant.m.minCoeff() > 0.0)) FAIL("trial " << t << " drew a mass of " << d.plant.m.minCoeff());
  }
  CHECK(lowest > 0.0);
}

TEST_CASE("parallel_for rethrows the body's exception after the loop", "[hardening]") {
  for (int threads : {1, 2}) {
    std::atomic<long> ran{0};
    auto body = [&](long i) {
      ++ran;
      if (i == 10) throw std::runtime_error("trial 10 failed");
      // Work that takes time, as trials do: on 2 threads the other thread would need
      // 0.1 s to run every remaining iteration while the thrower is held off the core.
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    };
    REQUIRE_THROWS_WITH(parallel_for(1000, threads, body), "trial 10 failed");
    // The remaining iterations are skipped: on one thread exactly those after the 11th.
    if (threads == 1) CHECK(ran.load() == 11);
    CHECK(ran.load() < 1000);
  }
  std::atomic<long> sum{0};
  parallel_for(100, 2, [&](long i) { sum += i; });
  CHECK(sum.load() == 4950);
}

TEST_CASE("The checked JSON reader names the file, the line and the key", "[hardening]") {
  REQUIRE_THROWS_AS(parse_json("{\"ts\": 1e999}", "p.json"), ConfigError);
  REQUIRE_THROWS_WITH(parse_json("{\"ts\": ", "p.json"), Catch::Contains("p.json: cannot parse JSON"));
  const nlohmann::json j = parse_json(R"({"n": 5, "x": "five", "u": 18446744073709551615})", "f.json");
  CHECK(need_integer(j, "n", 1, 5, "f.json") == 5);
  REQUIRE_THROWS_WITH(need_integer(j, "n", 1, 4, "f.json"), Catch::Contains("key 'n'") && Catch::Contains("1 to 4"));
  REQUIRE_THROWS_WITH(need_integer(j, "u", 0, 10, "f.json"), Catch::Contains("key 'u'"));
  REQUIRE_THROWS_WITH(need_number(j, "x", Range::positive(), "f.json"), Catch::Contains("key 'x'"));
  REQUIRE_THROWS_WITH(need_as<double>(j, "missing", "f.json", "a."), Catch::Contains("key 'a.missing': missing"));
  REQUIRE_THROWS_WITH(need_as<bool>(j, "n", "f.json"), Catch::Contains("wrong type"));

  const std::string dir = temp_dir(), rows = dir + "/rows.jsonl";
  write_text(rows, "{\"a\": 1}\n\n{\"a\": 2}\n{\"a\": 3");
  REQUIRE_THROWS_WITH(read_json_lines(rows, TornTail::Refuse, false), Catch::Contains("rows.jsonl line 4: is cut short"));
  const JsonLines l = read_json_lines(rows, TornTail::Drop, false);
  CHECK(l.rows.size() == 2);
  CHECK(l.lines == std::vector<long>{1, 3});
  CHECK(l.torn_tail);
  CHECK(l.complete_bytes == 19);
  write_text(rows, "{\"a\": 1}\n{\"a\": oops}\n");
  REQUIRE_THROWS_WITH(read_json_lines(rows, TornTail::Drop, false), Catch::Contains("rows.jsonl line 2: cannot parse JSON"));
  CHECK(read_json_lines(dir + "/absent.jsonl", TornTail::Drop, true).rows.empty());
  REQUIRE_THROWS_AS(read_json_lines(dir + "/absent.jsonl", TornTail::Drop, false), ConfigError);
  std::remove(rows.c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("A row read back must have the keys and types the summary relies on", "[hardening]") {
  const nlohmann::json good = {{"cell", "a/b"}, {"trial", 0}, {"success", false}, {"failure", "x"}, {"metrics", nullptr}};
  check_row(good, "t.jsonl", 1);
  for (const char* key : {"cell", "trial", "success", "failure", "metrics"}) {
    nlohmann::json r = good;
    r.erase(key);
    REQUIRE_THROWS_WITH(check_row(r, "t.jsonl", 7), Catch::Contains("t.jsonl line 7: key '" + std::string(key) + "'"));
  }
  nlohmann::json r = good;
  r["trial"] = -1;
  REQUIRE_THROWS_AS(check_row(r, "t.jsonl", 1), ConfigError);
}

TEST_CASE("The summary reads absent metrics as missing values", "[hardening]") {
  const nlohmann::json manifest = {
      {"seed", 1},
      {"config", {{"name", "x"}}},
      {"cells", {{{"id", "c"}, {"pipeline", "p"}, {"case", "k"}, {"parameter", "all"}, {"level", 0}, {"scenario", "none"}}}}};
  const std::vector<nlohmann::json> rows = {
      {{"cell", "c"}, {"trial", 0}, {"success", true}, {"failure", ""}, {"metrics", nlohmann::json::object()}},
      {{"cell", "c"}, {"trial", 1}, {"success", false}, {"failure", "x"}, {"metrics", {{"fluctuation", {1}}}}}};
  const nlohmann::json s = summarise(manifest, rows);
  CHECK(s["cells"][0]["trials"] == 2);
  CHECK(s["cells"][0]["metrics"]["delta_q1"]["n"] == 0);
  CHECK(s["cells"][0]["metrics"]["max_torque"]["p50"].is_null());
}

TEST_CASE("A failed journal write throws at once and names the file", "[hardening]") {
  Journal j("/dev/full", 0, false);  // every write fails with ENOSPC
  REQUIRE_THROWS_WITH(j.append("{\"trial\": 0}\n"), Catch::Contains("/dev/full") && Catch::Contains("No space left"));
  const std::string dir = temp_dir(), path = dir + "/journal.jsonl";
  write_text(path, "{\"a\": 1}\n{\"a\":");  // a torn tail, as a kill leaves it
  {
    Journal k(path, 9, true);
    k.append("{\"a\": 2}\n");
    k.close();
  }
  const JsonLines l = read_json_lines(path, TornTail::Refuse, false);
  CHECK(l.rows.size() == 2);
  CHECK(l.rows[1]["a"] == 2);
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("Only one process at a time writes a sweep directory", "[hardening]") {
  const std::string dir = temp_dir();
  write_text(dir + "/summary.json.tmp.12345", "half");  // a killed writer's temporary
  {
    const DirLock first(dir);
    CHECK(::access((dir + "/summary.json.tmp.12345").c_str(), F_OK) != 0);
    REQUIRE_THROWS_WITH(DirLock(dir), Catch::Contains("in use"));
  }
  const DirLock again(dir);  // released with the first
  std::remove((dir + "/.lock").c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("Trial length and output directory are checked before any work", "[hardening]") {
  REQUIRE_NOTHROW(check_trial_length("c.toml", "simulation.rate_hz", 1000, 3, 5));
  REQUIRE_THROWS_WITH(check_trial_length("c.toml", "simulation.rate_hz", 1e7, 3, 1000),
                      Catch::Contains("key 'simulation.rate_hz'") && Catch::Contains("<= 1e6"));
  REQUIRE_THROWS_WITH(ensure_dir("/tmp/swingup-no-such-parent-dir/out"),
                      Catch::Contains("parent directory /tmp/swingup-no-such-parent-dir does not exist"));
}
