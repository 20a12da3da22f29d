// The shooting transcription's evaluations (docs/collocation.md, 'Solve time'): its
// constraints (every sample's RK4 flight) and its exact Jacobian (the same flight with
// the derivatives carried through the stages), on case 2's shipped nominal at the
// default 4 steps per sample and 10 samples per segment.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_common.hpp"
#include "swingup/io/nominal_file.hpp"
#include "swingup/optimisation/collocation.hpp"
#include "swingup/optimisation/multiple_shooting.hpp"

using namespace swingup;

namespace {
using Nlp = collocation::ShootingNlp<6, PlantModel>;
struct Transcription {
  PlantCoefficients c;
  Ipopt::SmartPtr<Nlp> nlp;
  std::vector<double> z, g, jac;
  Ipopt::Index n = 0, m = 0, nnz = 0;
};
Transcription& transcription() {
  static Transcription t;
  if (t.z.empty()) {
    const Config& cfg = bench::case2();
    const NominalFile file = read_nominal_file(std::string(SWINGUP_SOURCE_DIR) + "/configs/nominals/case2.json");
    t.c = coefficients(cfg.problem.plant);
    CollocationOptions o;
    t.nlp = new Nlp(PlantModel{&t.c}, cfg.problem.x0, cfg.problem.target(),
                    shooting_setup(o, cfg.problem.ts_min, cfg.problem.ts_max), file.samples);
    Ipopt::Index nh;
    Ipopt::TNLP::IndexStyleEnum style;
    t.nlp->get_nlp_info(t.n, t.m, t.nnz, nh, style);
    t.z.resize(t.n);
    t.nlp->get_starting_point(t.n, true, t.z.data(), false, nullptr, nullptr, t.m, false, nullptr);
    t.g.resize(t.m);
    t.jac.resize(t.nnz);
  }
  return t;
}

void BM_Shooting_Constraints(benchmark::State& state) {
  Transcription& t = transcription();
  for (auto _ : state) {
    t.nlp->eval_g(t.n, t.z.data(), true, t.m, t.g.data());
    benchmark::DoNotOptimize(t.g.data());
  }
  state.counters["samples"] = t.nlp->samples();
}
BENCHMARK(BM_Shooting_Constraints)->Unit(benchmark::kMillisecond);

void BM_Shooting_Jacobian(benchmark::State& state) {
  Transcription& t = transcription();
  for (auto _ : state) {
    t.nlp->eval_jac_g(t.n, t.z.data(), true, t.m, t.nnz, nullptr, nullptr, t.jac.data());
    benchmark::DoNotOptimize(t.jac.data());
  }
  state.counters["samples"] = t.nlp->samples();
}
BENCHMARK(BM_Shooting_Jacobian)->Unit(benchmark::kMillisecond);
}  // namespace
