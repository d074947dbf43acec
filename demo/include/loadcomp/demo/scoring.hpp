#pragma once
/// @file Scores of an estimate against the simulator's truth: RMS and peak error per component,
/// and the lag of a signal.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace loadcomp::demo {

/// RMS and peak of each component of the errors added: rms_i = √(Σ e_i² / n), peak_i = max |e_i|.
template <int N>
class RmsPeak {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  void add(const Vector& error) {
    sum_sq_ += error.cwiseAbs2();
    peak_ = peak_.cwiseMax(error.cwiseAbs());
    ++count_;
  }
  Vector rms() const {
    return count_ > 0 ? Vector((sum_sq_ / static_cast<double>(count_)).cwiseSqrt())
                      : Vector::Zero();
  }
  const Vector& peak() const { return peak_; }
  std::uint64_t count() const { return count_; }

 private:
  Vector sum_sq_ = Vector::Zero(), peak_ = Vector::Zero();
  std::uint64_t count_ = 0;
};

/// Error of an estimated 3-vector signal x̂ against the truth x over the scored samples:
///   rms         = √(mean ‖x̂[k] − x[k]‖²), all three axes together;
///   lag         = the shift s (s, refined between samples by a parabola through the minimum
///                 and its neighbours) that minimises √(mean ‖x̂[k] − x[k − s]‖²): how late the
///                 estimate is;
///   rms_aligned = that minimum: the error left once the lag is taken out (noise and shape).
struct LagScore {
  double rms = 0.0, lag = 0.0, rms_aligned = 0.0;
};

/// Searches shifts of −max_lead … max_lag samples, every one over the same samples
/// [first, n − max_lead) (n = estimate.size() = truth.size(), first ≥ max_lag); dt the sample
/// period in s. Throws std::invalid_argument when the sizes do not allow it.
LagScore score_lag(const std::vector<Eigen::Vector3d>& estimate,
                   const std::vector<Eigen::Vector3d>& truth, std::size_t first, double dt,
                   int max_lead = 5, int max_lag = 60);

}  // namespace loadcomp::demo
