#pragma once
// What the search minimises: f of eq. (11) over the packed decision vector
// (trajectory.hpp's pack), and the signed end-state residuals LM drives to zero, on the
// nominal plant or on a robust plant set (then f is the mean over the plants).
#include <Eigen/Core>
#include <vector>

#include "swingup/optimisation/optimizer_options.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

/// `count` plants with each link's mass and inertia scaled by 1 + a uniform draw in
/// [-mass, mass] and [-inertia, inertia], from the counter-based generator at `seed`:
/// draws first .. first + count - 1 of its stream.
std::vector<PlantParams> perturbed_plants(const PlantParams& nominal, int count, double mass, double inertia,
                                          std::uint64_t seed, std::uint64_t first = 0);

/// The plants a robust objective averages over: the nominal first, then the draws.
std::vector<PlantParams> robust_plant_set(const PlantParams& nominal, const OptimizerOptions& o);

/// One predictor per plant of the set (the nominal alone when the set is empty).
std::vector<PassivePredictor> plant_workers(const SwingUpProblem& problem, const std::vector<PlantParams>& plants,
                                            const IntegratorOptions& integ);
/// The 6 signed end-state residuals of every plant, stacked; false if one integration failed.
bool stacked_end_residual(std::vector<PassivePredictor>& plants, const TrajectoryParams& p, Eigen::VectorXd& r);
/// Mean L1 end error over the plants of a stacked residual: f of eq. (11) as the IDE
/// scores it (+inf for an empty or non-finite residual).
double mean_l1(const Eigen::VectorXd& r);

/// The objective f of eq. (11) with one PassivePredictor per thread (and per plant, for
/// a robust objective: f is then the mean over the plants).
class SwitchingObjective {
 public:
  SwitchingObjective(const SwingUpProblem& problem, const IntegratorOptions& integ, int n_gauss, int threads,
                     const std::vector<PlantParams>& plants = {});
  /// 6 per plant.
  int residual_size() const { return 6 * static_cast<int>(workers_[0].size()); }
  double operator()(const double* x, int thread);
  /// Signed end-state residuals [q - q*, dq] at t_s, plant after plant; false if an
  /// integration failed.
  bool residual(const double* x, int thread, Eigen::VectorXd& r);
  /// Multiple shooting with M segments of equal length on [0, t_s]: z = [params,
  /// passive states at the M - 1 inner nodes]; residuals = continuity defects (4 per
  /// inner node) then the 6 end-state residuals.
  bool shooting_residual(const Eigen::VectorXd& z, int M, int thread, Eigen::VectorXd& r);
  /// Initial nodes for z from one single-shooting pass (zero defects).
  bool shooting_start(const double* x, int M, int thread, Eigen::VectorXd& z);
  int n_gauss() const { return n_gauss_; }

 private:
  std::vector<std::vector<PassivePredictor>> workers_;  // [thread][plant]
  int n_gauss_;
};

}  // namespace swingup
