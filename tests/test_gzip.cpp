// gzip files (swingup/files/gzip_file.hpp) and the JSON Lines reader on them: a sweep's
// final rows are trials.jsonl.gz, its journal plain.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/files/gzip_file.hpp"
#include "swingup/files/json_file.hpp"

using namespace swingup;
namespace fs = std::filesystem;

namespace {
std::string temp_dir() {
  char tmpl[] = "/tmp/swingup-gzip-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  return tmpl;
}

// Rows like a sweep's: repeated keys, numbers at full precision.
std::string rows(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::string s;
  for (int i = 0; i < n; ++i) {
    nlohmann::json r = {{"cell", "tvlqr/case2/all/5/none"}, {"trial", i}, {"success", i % 3 != 0},
                        {"metrics", {{"max_torque", 100 + g(rng)}, {"final_error_l1", std::abs(g(rng)) * 1e-8}}}};
    s += r.dump() + "\n";
  }
  return s;
}

void write_gzip(const std::string& path, const std::string& text, size_t piece) {
  GzipFileWriter w(path);
  for (size_t at = 0; at < text.size(); at += piece) w.write(text.substr(at, piece));
  w.commit();
}
}  // namespace

TEST_CASE("gzip: what is written reads back, the same bytes whatever the pieces", "[gzip]") {
  const std::string d = temp_dir(), text = rows(2000, 1);
  write_gzip(d + "/a.gz", text, text.size());
  write_gzip(d + "/b.gz", text, 7);
  write_gzip(d + "/c.gz", text, 65536);
  CHECK(read_maybe_gzip(d + "/a.gz") == text);
  CHECK(read_file(d + "/a.gz") == read_file(d + "/b.gz"));  // no time stamp, piece-independent
  CHECK(read_file(d + "/a.gz") == read_file(d + "/c.gz"));
  const std::string packed = read_file(d + "/a.gz");
  CHECK(static_cast<unsigned char>(packed[0]) == 0x1f);  // a gzip member, as zcat expects
  CHECK(static_cast<unsigned char>(packed[1]) == 0x8b);
  CHECK(packed.size() * 3 < text.size());  // it does compress
  fs::remove_all(d);
}

TEST_CASE("gzip: the JSON Lines reader takes gzip and plain files alike", "[gzip]") {
  const std::string d = temp_dir(), text = rows(300, 2);
  write_gzip(d + "/rows.jsonl.gz", text, 1000);
  write_file_atomically(d + "/rows.jsonl", text);
  const JsonLines gz = read_json_lines(d + "/rows.jsonl.gz", TornTail::Refuse, false);
  const JsonLines plain = read_json_lines(d + "/rows.jsonl", TornTail::Refuse, false);
  REQUIRE(gz.rows.size() == 300);
  CHECK(gz.rows == plain.rows);
  CHECK(gz.complete_bytes == text.size());  // offsets are of the content
  CHECK(gz.lines.back() == 300);
  fs::remove_all(d);
}

TEST_CASE("gzip: a cut-short or corrupt gzip file is a ConfigError naming it", "[gzip]") {
  const std::string d = temp_dir(), text = rows(500, 3);
  write_gzip(d + "/rows.jsonl.gz", text, text.size());
  const std::string packed = read_file(d + "/rows.jsonl.gz");
  for (size_t cut : {size_t{4}, size_t{8}, packed.size() / 2}) {
    write_file_atomically(d + "/cut.jsonl.gz", packed.substr(0, packed.size() - cut));
    CHECK_THROWS_WITH(read_json_lines(d + "/cut.jsonl.gz", TornTail::Refuse, false), Catch::Contains(d + "/cut.jsonl.gz"));
    CHECK_THROWS_AS(read_json_lines(d + "/cut.jsonl.gz", TornTail::Drop, false), ConfigError);  // never a torn tail
  }
  std::string bad = packed;
  bad[packed.size() / 2] ^= 0x55;
  write_file_atomically(d + "/bad.jsonl.gz", bad);
  CHECK_THROWS_AS(read_json_lines(d + "/bad.jsonl.gz", TornTail::Refuse, false), ConfigError);
  CHECK_THROWS_WITH(read_json_lines(d + "/none.jsonl.gz", TornTail::Refuse, false), Catch::Contains(d + "/none.jsonl.gz"));
  CHECK(read_json_lines(d + "/none.jsonl.gz", TornTail::Refuse, true).rows.empty());  // missing_ok
  fs::remove_all(d);
}
