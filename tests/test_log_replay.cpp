// The replay of real-machine logs (simulation/log_replay.hpp, io/hardware_log_file.hpp;
// docs/realaigym.md, 'The real machine'): a log the plant itself wrote, at irregular time
// stamps and with torque on the passive joint, is replayed without error by that plant
// and not by another; the errors grow with the horizon; bad logs are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "swingup/io/hardware_log_file.hpp"
#include "swingup/model/chain_config.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

// The plant's own log: irregular stamps 2 to 3 ms apart, torques on both joints held
// between them, integrated finely.
HardwareLog own_log(const ChainModel<2>& c, double duration) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> gap(0.002, 0.003), torque(-1, 1);
  HardwareLog log;
  Eigen::Vector4d x(0.3, -0.2, 0, 0);
  double t = 0;
  while (t < duration) {
    const Eigen::Vector2d tau(2 * torque(rng), 0.2 * torque(rng));
    log.t.push_back(t), log.x.push_back(x), log.tau.push_back(tau);
    const double dt = gap(rng);
    const int n = 40;
    for (int k = 0; k < n; ++k) {  // RK4 at dt / 40: far finer than the replay's 1 ms
      const double h = dt / n;
      const auto f = [&](const Eigen::Vector4d& y) {
        Eigen::Vector4d d;
        d << y.tail<2>(), forward_dynamics(c, y.head<2>(), y.tail<2>(), Eigen::Vector2d::Zero(), tau);
        return d;
      };
      const Eigen::Vector4d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    t += dt;
  }
  return log;
}
double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

TEST_CASE("Replay: the plant replays its own log, another plant does not, and errors grow with the horizon", "[replay]") {
  const ChainParams<2> p = std::get<ChainParams<2>>(load_chain_config(src("configs/plants/acrobot.toml")).params);
  const ChainModel<2> c = make_chain_model(p);
  const HardwareLog log = own_log(c, 3.0);
  ReplayOptions o, fine;
  fine.max_step = 2.5e-4;
  // RK4 against a finer RK4: at the default 1 ms the stiff atan(100 dq) friction costs
  // some 1e-5 rad, two orders below what the real machine's logs show; 4 times finer, a
  // tenth of that or less.
  const std::vector<ReplayHorizon> same = replay_log(c, log, o), closer = replay_log(c, log, fine);
  REQUIRE(same.size() == 4);
  for (size_t k = 0; k < same.size(); ++k) {
    INFO(same[k].horizon);
    REQUIRE(same[k].angle_error.size() > 40);
    CHECK(*std::max_element(same[k].angle_error.begin(), same[k].angle_error.end()) < 1e-4);
    const double coarse = *std::max_element(same[k].angle_error.begin(), same[k].angle_error.end());
    CHECK(*std::max_element(closer[k].angle_error.begin(), closer[k].angle_error.end()) < coarse / 10);  // it converges
  }
  ChainParams<2> q = p;
  q.coulomb.setZero();
  const std::vector<ReplayHorizon> other = replay_log(make_chain_model(q), log, o);
  CHECK(median(other[0].angle_error) > 1e-4);
  for (size_t h = 1; h < other.size(); ++h) CHECK(median(other[h].angle_error) > median(other[h - 1].angle_error));
  // The passive joint's measured torque acts: dropping it is an error too.
  HardwareLog active_only = log;
  for (Eigen::Vector2d& tau : active_only.tau) tau(1) = 0;
  CHECK(median(replay_log(c, active_only, o)[1].angle_error) > 1e-4);
}

TEST_CASE("Replay: a log that is not one is refused naming the file and the line", "[replay]") {
  const auto refused = [](const std::string& text, const std::string& where, const std::string& what) {
    test::refused_file("log.csv", text, [](const std::string& path) { read_hardware_log(path); }, where, what);
  };
  const std::string head = "time,pos_meas1,pos_meas2,vel_meas1,vel_meas2,tau_meas1,tau_meas2\n";
  refused("time,pos_meas1,pos_meas2,vel_meas1,vel_meas2,tau_meas1\n0,0,0,0,0,0\n", "line 1", "tau_meas2");
  refused(head + "0,0,0,0,0,0,0\n0.002,0,0,0,0,x,0\n", "line 3", "tau_meas1");
  refused(head + "0,0,0,0,0,0,0\n0.002,0,0,0,0,0,0\n0.002,0,0,0,0,0,0\n", "line 4", "does not increase");
  // Their logs: columns found by name, a gzip file read as it is.
  const HardwareLog log = read_hardware_log(src("tests/data/realaigym/hardware/acrobot-ilqr_tvlqr_lqr-experiment01.csv.gz"));
  CHECK(log.t.size() > 4000);
  CHECK(log.t.back() - log.t.front() > 9.0);
}
