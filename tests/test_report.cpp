// Report helpers that the browser check (tests/cli/report_browser.sh) sees only when
// Chromium is installed: the ticks of a log axis.
#include <catch2/catch.hpp>

#include <vector>

#include "gnuplot.hpp"
#include "swingup/files/config_reader.hpp"

using swingup::report::log_axis_ticks;
using swingup::report::gnuplot_quoted;
using swingup::is_plain_name;
using swingup::kMaxNameLength;
using V = std::vector<double>;

namespace {
void check_ticks(double lo, double hi, const V& want) {
  const V got = log_axis_ticks(lo, hi);
  INFO("[" << lo << ", " << hi << "]: " << got.size() << " ticks");
  REQUIRE(got.size() == want.size());
  for (size_t i = 0; i < want.size(); ++i) CHECK(got[i] == Approx(want[i]).epsilon(1e-12));
  for (double t : got) CHECK((t >= lo && t <= hi));
}
}  // namespace

TEST_CASE("A log axis gets at least two ticks inside its range, however short", "[report]") {
  check_ticks(0.15, 3.0, {0.2, 0.5, 1, 2});                              // up to four of 1, 2, 5: those
  check_ticks(0.03, 3.0, {0.1, 1});                                      // more, and two decades: the decades
  check_ticks(1e-4, 10.0, {1e-4, 1e-3, 1e-2, 0.1, 1, 10});
  check_ticks(1e-13, 100.0, {1e-13, 1e-10, 1e-7, 1e-4, 0.1, 100});         // sixteen decades: every third
  check_ticks(0.016, 0.8, {0.02, 0.05, 0.1, 0.2, 0.5});                  // the delta-q2 panels' range
  check_ticks(0.065, 0.19, {0.07, 0.08, 0.09, 0.1});                     // one of 1, 2, 5: the 1..9 ladder
  check_ticks(0.11, 0.19, {0.11, 0.19});                                 // none of the ladder: the ends
  CHECK(log_axis_ticks(0.1151, 0.1159).empty());                         // not two at two digits
  CHECK(log_axis_ticks(0.0, 1.0).empty());                               // not a log range
}

TEST_CASE("Names are data: gnuplot sees every name inside one single-quoted string, and the readers refuse names outside the set", "[report][hardening]") {
  // A line break would end gnuplot's command inside the string; a quote would end the string.
  const std::string q = gnuplot_quoted("a'\nsystem('touch x')\r#`id`");
  CHECK(q.front() == '\'');
  CHECK(q.back() == '\'');
  CHECK(q.find('\n') == std::string::npos);
  CHECK(q.find('\r') == std::string::npos);
  // Inside, every quote is doubled: the string never ends before its last character.
  const std::string inner = q.substr(1, q.size() - 2);
  for (size_t i = 0; i < inner.size(); ++i)
    if (inner[i] == '\'') CHECK((i + 1 < inner.size() && inner[++i] == '\''));
  CHECK(is_plain_name("tvlqr/acrobot-ideal@ekf/mass/0.05/none"));
  CHECK(is_plain_name("case2 (unlimited), 1e-05"));
  for (const char* bad : {"", "a'b", "a\"b", "a\nb", "a`id`", "a;b", "a$b", "a|b", "a\\b", "a<b>"}) CHECK_FALSE(is_plain_name(bad));
  CHECK_FALSE(is_plain_name(std::string(kMaxNameLength + 1, 'a')));
}
