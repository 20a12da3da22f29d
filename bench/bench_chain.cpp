// The chain's right-hand side (model/chain.hpp) against the APP's own (model/model.hpp)
// on the same plant and states: what moving the APP's hot paths onto the generic chain
// would cost (docs/plants.md, 'Model and data'), and the double pendulum's for scale.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "swingup/model/chain_config.hpp"
#include "swingup/model/model.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

template <int NX>
std::vector<Eigen::Matrix<double, NX, 1>> states(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Eigen::Matrix<double, NX, 1>> xs(n);
  for (auto& x : xs)
    for (int i = 0; i < NX; ++i) x(i) = u(rng);
  return xs;
}
}  // namespace

static void BM_Rhs_AppModel(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const auto xs = states<6>(256);
  size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(state_derivative(c, xs[i++ & 255], 10.0));
}
BENCHMARK(BM_Rhs_AppModel);

static void BM_Rhs_ChainApp(benchmark::State& st) {
  const ChainModel<3> c = make_chain_model(std::get<ChainParams<3>>(load_chain_config(src("configs/plants/app.toml")).params));
  const auto xs = states<6>(256);
  const Eigen::Vector3d tau(10.0, 0, 0);
  size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(state_derivative<3>(c, xs[i++ & 255], tau));
}
BENCHMARK(BM_Rhs_ChainApp);

static void BM_Rhs_ChainAcrobot(benchmark::State& st) {
  const ChainModel<2> c = make_chain_model(std::get<ChainParams<2>>(load_chain_config(src("configs/plants/acrobot.toml")).params));
  const auto xs = states<4>(256);
  const Eigen::Vector2d tau(0, 1.0);
  size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(state_derivative<2>(c, xs[i++ & 255], tau));
}
BENCHMARK(BM_Rhs_ChainAcrobot);
