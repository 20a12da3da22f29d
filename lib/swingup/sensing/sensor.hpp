#pragma once
// The sensors of a rig (beyond the paper; docs/sensing.md): per joint an incremental
// encoder that quantises the angle to its counts per revolution, and a transport delay
// of whole control samples; no velocity sensor. Measurement noise, when a trial draws
// it, is added before the quantiser (the encoder reads a vibrating, imperfectly mounted
// shaft). Generic over the number of joints N (the APP's 3, a chain's 2 to 4,
// docs/plants.md 'Sensing'); fixed-size throughout: nothing here allocates inside the
// control loop.
#include <array>
#include <cmath>

#include <Eigen/Core>

namespace swingup {

/// The longest sensor delay a config may ask for [control samples]: the delay line and
/// the estimators' command history are fixed-size arrays of this length.
inline constexpr int kMaxSensorDelay = 16;
/// The coarsest encoder a config may name [counts per revolution].
inline constexpr double kMinCountsPerRev = 16;

template <int N>
struct BasicSensorParams {
  /// per joint; 0: an ideal angle sensor (no quantisation)
  using Angles = Eigen::Matrix<double, N, 1>;
  Angles counts_per_rev = Angles::Zero();
  int delay_samples = 0;  ///< the angles reach the controller this many samples late
  bool any() const { return counts_per_rev.maxCoeff() > 0 || delay_samples > 0; }
};
using SensorParams = BasicSensorParams<3>;

/// The angle an encoder of `counts` per revolution reports: the nearest multiple of
/// 2 pi / counts (counts = 0: the angle itself). Idempotent: quantise(quantise(a)) = quantise(a).
inline double quantise(double angle, double counts) {
  if (counts <= 0) return angle;
  const double step = 6.28318530717958647692 / counts;
  return std::round(angle / step) * step;
}

/// The variance of an encoder's rounding error, step^2 / 12 (uniform over one count):
/// the measurement covariance the estimators assume by default.
inline double quantisation_variance(double counts) {
  if (counts <= 0) return 0.0;
  const double step = 6.28318530717958647692 / counts;
  return step * step / 12.0;
}

/// A delay of d samples: push the sample's reading, get the one of d samples earlier
/// (the first reading before d samples have passed: the sensor starts with the arm at rest).
template <int N>
class BasicDelayLine {
 public:
  using Reading = Eigen::Matrix<double, N, 1>;
  explicit BasicDelayLine(int delay = 0) : d_(delay) { ring_.fill(Reading::Zero()); }
  Reading push(long sample, const Reading& y) {
    ring_[static_cast<size_t>(sample % kSize)] = y;
    const long from = sample - d_ < 0 ? 0 : sample - d_;
    return ring_[static_cast<size_t>(from % kSize)];
  }

 private:
  static constexpr long kSize = kMaxSensorDelay + 1;
  int d_;
  std::array<Reading, kSize> ring_;
};
using DelayLine = BasicDelayLine<3>;

/// The angles the controller receives at `sample` from the true q (plus noise `w`):
/// quantised, then delayed. (N is deduced from the sensor alone, so that q may be an expression.)
template <int N>
Eigen::Matrix<double, N, 1> encoder_reading(const BasicSensorParams<N>& s,
                                            const typename BasicSensorParams<N>::Angles& q_plus_noise) {
  Eigen::Matrix<double, N, 1> y;
  for (int j = 0; j < N; ++j) y(j) = quantise(q_plus_noise(j), s.counts_per_rev(j));
  return y;
}

}  // namespace swingup
