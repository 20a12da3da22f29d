#include "swingup/optimisation/objective.hpp"

#include <algorithm>
#include <cmath>

#include "swingup/numerics/counter_rng.hpp"

namespace swingup {

std::vector<PlantParams> perturbed_plants(const PlantParams& nominal, int count, double mass, double inertia,
                                          std::uint64_t seed, std::uint64_t first) {
  std::vector<PlantParams> plants;
  const CounterRng rng{seed, 0x524F42555354ULL};  // "ROBUST"
  for (std::uint64_t k = first; k < first + static_cast<std::uint64_t>(count); ++k) {
    PlantParams p = nominal;
    for (int i = 0; i < 3; ++i) {
      p.m(i) *= 1.0 + mass * rng.symmetric(k, i);
      p.J(i) *= 1.0 + inertia * rng.symmetric(k, 16 + i);
    }
    plants.push_back(p);
  }
  return plants;
}

std::vector<PlantParams> robust_plant_set(const PlantParams& nominal, const OptimizerOptions& o) {
  std::vector<PlantParams> plants{nominal};
  for (const PlantParams& p : perturbed_plants(nominal, o.robust_plants, o.robust_mass, o.robust_inertia, o.robust_seed))
    plants.push_back(p);
  return plants;
}

std::vector<PassivePredictor> plant_workers(const SwingUpProblem& problem, const std::vector<PlantParams>& plants,
                                            const IntegratorOptions& integ) {
  std::vector<PassivePredictor> out;
  out.reserve(std::max<size_t>(plants.size(), 1));
  if (plants.empty()) out.emplace_back(problem, integ);
  for (const PlantParams& pl : plants) {
    SwingUpProblem pb = problem;
    pb.plant = pl;
    out.emplace_back(pb, integ);
  }
  return out;
}

bool stacked_end_residual(std::vector<PassivePredictor>& plants, const TrajectoryParams& p, Eigen::VectorXd& r) {
  r.resize(6 * static_cast<int>(plants.size()));
  for (size_t k = 0; k < plants.size(); ++k) {
    const Prediction pr = plants[k].predict(p);
    if (!pr.ok()) return false;
    r.segment<6>(6 * static_cast<int>(k)) = end_state_residual(pr.x, plants[k].problem().q_target);
  }
  return r.allFinite();
}

double mean_l1(const Eigen::VectorXd& r) {
  return r.size() > 0 && r.allFinite() ? r.cwiseAbs().sum() / (r.size() / 6) : INFINITY;
}

SwitchingObjective::SwitchingObjective(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       int n_gauss, int threads, const std::vector<PlantParams>& plants)
    : n_gauss_(n_gauss) {
  for (int t = 0; t < threads; ++t) workers_.push_back(plant_workers(problem, plants, integ));
}

double SwitchingObjective::operator()(const double* x, int thread) {
  const TrajectoryParams p = unpack(x, n_gauss_);
  double sum = 0;
  for (PassivePredictor& w : workers_[thread]) sum += evaluate_switching_cost(w, p).f;  // eq. (11)
  return sum / workers_[thread].size();
}

bool SwitchingObjective::residual(const double* x, int thread, Eigen::VectorXd& r) {
  return stacked_end_residual(workers_[thread], unpack(x, n_gauss_), r);
}

bool SwitchingObjective::shooting_start(const double* x, int M, int thread, Eigen::VectorXd& z) {
  PassivePredictor& w = workers_[thread][0];  // multiple shooting: the nominal plant only
  const TrajectoryParams p = unpack(x, n_gauss_);
  const int np = p.size();
  z.resize(np + 4 * (M - 1));
  for (int i = 0; i < np; ++i) z(i) = x[i];
  double y[4] = {w.problem().x0(1), w.problem().x0(2), w.problem().x0(4), w.problem().x0(5)}, y1[4];
  for (int k = 0; k + 1 < M; ++k) {
    if (w.segment(p, p.ts * k / M, y, p.ts * (k + 1) / M, y1) != 0) return false;
    for (int i = 0; i < 4; ++i) z(np + 4 * k + i) = y[i] = y1[i];
  }
  return true;
}

bool SwitchingObjective::shooting_residual(const Eigen::VectorXd& z, int M, int thread, Eigen::VectorXd& r) {
  PassivePredictor& w = workers_[thread][0];
  const TrajectoryParams p = unpack(z.data(), n_gauss_);
  const int np = p.size();
  r.resize(4 * (M - 1) + 6);
  double y0[4] = {w.problem().x0(1), w.problem().x0(2), w.problem().x0(4), w.problem().x0(5)}, y1[4];
  for (int k = 0; k < M; ++k) {
    const double* start = k == 0 ? y0 : z.data() + np + 4 * (k - 1);
    if (w.segment(p, p.ts * k / M, start, p.ts * (k + 1) / M, y1) != 0) return false;
    if (k + 1 < M) {
      for (int i = 0; i < 4; ++i) r(4 * k + i) = y1[i] - z(np + 4 * k + i);
    } else {
      r.tail<6>() = end_state_residual(w.full_state(p.ts, y1), w.problem().q_target);
    }
  }
  return true;
}

}  // namespace swingup
