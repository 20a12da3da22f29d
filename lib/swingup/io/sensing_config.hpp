#pragma once
// [sensing] for a plant of N joints (docs/sensing.md; docs/config-reference.md): read from
// a case's table or a sweep's [[sensing]] entry, and written back as JSON. The APP's case
// reader and a chain sweep's both read it here.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/sensing/estimator.hpp"

namespace swingup {

namespace sensing_detail {
// A covariance key: N numbers (the diagonal) or N x N (the matrix, row by row), symmetric
// positive definite.
template <int M>
Eigen::Matrix<double, M, M> read_covariance(TableReader& t, const std::string& key, const Eigen::Matrix<double, M, M>& def) {
  if (!t.has(key)) return def;
  const std::vector<double> v = t.number_list(key, Range::any());
  Eigen::Matrix<double, M, M> m = Eigen::Matrix<double, M, M>::Zero();
  if (v.size() == M) {
    for (int i = 0; i < M; ++i) m(i, i) = v[static_cast<size_t>(i)];
  } else if (v.size() == M * M) {
    for (int i = 0; i < M * M; ++i) m(i / M, i % M) = v[static_cast<size_t>(i)];
  } else {
    t.fail(key, "has " + std::to_string(v.size()) + " numbers; expected " + std::to_string(M) + " (the diagonal) or " +
                    std::to_string(M * M) + " (the matrix, row by row)");
  }
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * m.cwiseAbs().maxCoeff())
    t.fail(key, "is not symmetric; a covariance must be symmetric positive definite");
  if (m.llt().info() != Eigen::Success || m.diagonal().minCoeff() <= 0)
    t.fail(key, "is not positive definite; a covariance must be symmetric positive definite");
  return m;
}
// Row by row.
template <class M>
nlohmann::json matrix_json(const M& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < m.rows() * m.cols(); ++i) a.push_back(m(i / m.cols(), i % m.cols()));
  return a;
}
}  // namespace sensing_detail

/// Reads a [sensing] table for a controller sampled at rate_hz (0: continuous, where the
/// table must leave sensing off; `rate_key` names the key that set the rate in that error).
template <int N>
BasicSensingParams<N> read_sensing(TableReader& t, double rate_hz, const std::string& rate_key) {
  BasicSensingParams<N> p;
  p.estimator = t.enum_or("estimator", EstimatorKind::None, kEstimatorNames);
  if (t.has("counts_per_rev")) {
    const std::vector<double> c = t.numbers("counts_per_rev", N, Range::closed(0.0, 1e9));
    for (int j = 0; j < N; ++j) {
      if ((c[j] != 0 && c[j] < kMinCountsPerRev) || c[j] != std::floor(c[j]))
        t.fail("counts_per_rev[" + std::to_string(j) + "]",
               "= " + std::to_string(c[j]) + "; allowed: 0 (an ideal angle sensor) or a whole number from 16 to 1e9");
      p.sensor.counts_per_rev(j) = c[j];
    }
  }
  p.sensor.delay_samples = static_cast<int>(t.integer_or("delay", 0, 0, kMaxSensorDelay));
  const double nyquist = rate_hz > 0 ? rate_hz / 2 : 1e300;
  p.cutoff_hz = t.number_or("cutoff_hz", std::min(p.cutoff_hz, nyquist), Range::open_closed(0.0, nyquist));
  p.process_covariance = sensing_detail::read_covariance<2 * N>(t, "process_covariance", p.process_covariance);
  p.balance_process_covariance =
      sensing_detail::read_covariance<2 * N>(t, "balance_process_covariance", p.balance_process_covariance);
  p.measurement_covariance = sensing_detail::read_covariance<N>(t, "measurement_covariance", p.measurement_covariance);
  if (t.has("initial_std")) {
    const std::vector<double> v = t.numbers("initial_std", 2 * N, Range::open_closed(0.0, 1e3));
    for (int i = 0; i < 2 * N; ++i) p.initial_std(i) = v[i];
  }
  p.observer_start_dq_std = t.number_or("observer_start_dq_std", p.observer_start_dq_std, Range::closed(0.0, 1e3));
  if (p.active() && rate_hz <= 0)
    t.fail(t.has("estimator") ? "estimator" : "counts_per_rev",
           "needs a digital controller (" + rate_key + " > 0); allowed with a continuous one: no [sensing] table");
  try {  // the ranges above are the struct's own (BasicSensingParams::validate); one check for library users too
    p.validate(rate_hz);
  } catch (const InvalidOption& e) {
    const std::string f = e.field == "sensor.counts_per_rev" ? "counts_per_rev" : e.field == "sensor.delay_samples" ? "delay" : e.field;
    t.fail(f, e.problem());
  }
  t.finish();
  return p;
}

/// The sensing a run used, as its JSON: {"estimator": "none"} when it is off.
template <int N>
nlohmann::json sensing_json(const BasicSensingParams<N>& p) {
  using sensing_detail::matrix_json;
  if (!p.active()) return {{"estimator", "none"}};
  return {{"estimator", to_string(p.estimator)},
          {"counts_per_rev", matrix_json(p.sensor.counts_per_rev.transpose())},
          {"delay", p.sensor.delay_samples},
          {"cutoff_hz", p.cutoff_hz},
          {"process_covariance", matrix_json(p.process_covariance)},
          {"balance_process_covariance", matrix_json(p.balance_process_covariance)},
          {"measurement_covariance", matrix_json(p.measurement_covariance)},
          {"initial_std", matrix_json(p.initial_std.transpose())},
          {"observer_start_dq_std", p.observer_start_dq_std}};
}

}  // namespace swingup
