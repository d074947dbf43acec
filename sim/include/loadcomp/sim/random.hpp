#pragma once
/// @file Seeded random streams that give the same numbers with every standard library.

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace loadcomp::sim {

/// Uniform and Gaussian variates from the raw output of std::mt19937_64, whose sequence for a
/// given seed is fixed by the C++ standard ([rand.predef]: the 10000th output of a
/// default-constructed engine is 9981545732273789042). The std distributions are not specified
/// and differ between standard libraries, so the variates are made here by fixed formulas:
///   uniform() = ⌊x / 2¹¹⌋ · 2⁻⁵³ ∈ [0, 1)               (the top 53 bits of one output x),
///   normal():   Marsaglia's polar method — u, v = 2·uniform() − 1 (u first), redrawn until
///               0 < s = u² + v² < 1; then u·√(−2 ln s / s) is returned and v·√(−2 ln s / s)
///               is kept for the next call.
/// Every draw of a vector takes its components in index order. The only platform dependence
/// left is the last bit of std::log and std::sqrt.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  /// One raw 64-bit output.
  std::uint64_t bits() { return engine_(); }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal, N(0, 1).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * scale;
    has_spare_ = true;
    return u * scale;
  }
  /// N(mean, std²).
  double normal(double mean, double std) { return mean + std * normal(); }
  /// N entries of N(0, 1), in index order.
  template <int N>
  Eigen::Matrix<double, N, 1> normal_vector() {
    Eigen::Matrix<double, N, 1> x;
    for (int i = 0; i < N; ++i) x(i) = normal();
    return x;
  }
  /// N entries uniform in [lo, hi), in index order.
  template <int N>
  Eigen::Matrix<double, N, 1> uniform_vector(double lo, double hi) {
    Eigen::Matrix<double, N, 1> x;
    for (int i = 0; i < N; ++i) x(i) = uniform(lo, hi);
    return x;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace loadcomp::sim
