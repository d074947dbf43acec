#include "loadcomp/baseline/remez.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::baseline {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kConvergence = 1e-4;  ///< relative spread of |E| at the extremals (scipy's)

/// Number of grid points of a band of normalised width `width` (scipy's rounding).
int band_grid_points(double width, int r, int grid_density) {
  return static_cast<int>(2.0 * r * grid_density * width + 0.5);
}

/// The dense grid: normalised frequencies (cycles/sample), target and weight at each point.
struct Grid {
  std::vector<double> f, D, W;
};

Grid dense_grid(const std::vector<double>& edges, const std::vector<double>& desired,
                const std::vector<double>& weights, int r, int grid_density) {
  const double delf = 0.5 / (grid_density * r);
  Grid grid;
  for (std::size_t band = 0; band < desired.size(); ++band) {
    double f = edges[2 * band];
    const double high = edges[2 * band + 1];
    const int points = band_grid_points(high - f, r, grid_density);
    for (int i = 0; i < points; ++i) {
      grid.f.push_back(f);
      grid.D.push_back(desired[band]);
      grid.W.push_back(weights[band]);
      f += delf;
    }
    grid.f.back() = high;
  }
  return grid;
}

/// The interpolant of step 3 on the current extremals: nodes x_i, barycentric weights β_i and
/// values y_i.
struct Interpolant {
  std::vector<double> x, beta, y;
  double delta = 0.0;

  /// P(cos 2πf) by the barycentric formula.
  double operator()(double f) const {
    const double xc = std::cos(2.0 * kPi * f);
    double numer = 0.0, denom = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      double c = xc - x[i];
      if (std::abs(c) < 1e-7) return y[i];  // at a node
      c = beta[i] / c;
      denom += c;
      numer += c * y[i];
    }
    return numer / denom;
  }
};

Interpolant interpolate(const std::vector<int>& ext, const Grid& grid) {
  const std::size_t n = ext.size();
  Interpolant p;
  p.x.resize(n);
  p.beta.resize(n);
  p.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.x[i] = std::cos(2.0 * kPi * grid.f[ext[i]]);
  // The product is taken in interleaved strides (as scipy) so that it neither under- nor
  // overflows for long filters; the factor 2 keeps the factors of order one.
  const std::size_t stride = (n - 2) / 15 + 1;
  for (std::size_t i = 0; i < n; ++i) {
    double denom = 1.0;
    for (std::size_t j = 0; j < stride; ++j)
      for (std::size_t k = j; k < n; k += stride)
        if (k != i) denom *= 2.0 * (p.x[i] - p.x[k]);
    if (std::abs(denom) < 1e-5) denom = 1e-5;
    p.beta[i] = 1.0 / denom;
  }
  double numer = 0.0, denom = 0.0, sign = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    numer += p.beta[i] * grid.D[ext[i]];
    denom += sign * p.beta[i] / grid.W[ext[i]];
    sign = -sign;
  }
  p.delta = numer / denom;
  sign = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    p.y[i] = grid.D[ext[i]] - sign * p.delta / grid.W[ext[i]];
    sign = -sign;
  }
  return p;
}

/// Step 4: the new r+1 extremals of the error E, or false if the grid has too few or too many.
bool search_extremals(const std::vector<double>& E, std::vector<int>& ext) {
  const int r = static_cast<int>(ext.size()) - 1;
  const int g = static_cast<int>(E.size());
  std::vector<int> found;
  found.reserve(2 * r);
  if ((E[0] > 0.0 && E[0] > E[1]) || (E[0] < 0.0 && E[0] < E[1])) found.push_back(0);
  for (int i = 1; i < g - 1; ++i) {
    if ((E[i] >= E[i - 1] && E[i] > E[i + 1] && E[i] > 0.0) ||
        (E[i] <= E[i - 1] && E[i] < E[i + 1] && E[i] < 0.0)) {
      if (static_cast<int>(found.size()) >= 2 * r) return false;
      found.push_back(i);
    }
  }
  const int last = g - 1;
  if ((E[last] > 0.0 && E[last] > E[last - 1]) || (E[last] < 0.0 && E[last] < E[last - 1])) {
    if (static_cast<int>(found.size()) >= 2 * r) return false;
    found.push_back(last);
  }
  if (static_cast<int>(found.size()) < r + 1) return false;

  for (int extra = static_cast<int>(found.size()) - (r + 1); extra > 0; --extra) {
    const int k = static_cast<int>(found.size());
    bool up = E[found[0]] > 0.0;
    bool alternating = true;
    int smallest = 0;
    for (int j = 1; j < k; ++j) {
      if (std::abs(E[found[j]]) < std::abs(E[found[smallest]])) smallest = j;
      if (up && E[found[j]] < 0.0) {
        up = false;
      } else if (!up && E[found[j]] > 0.0) {
        up = true;
      } else {
        alternating = false;
        break;
      }
    }
    if (alternating && extra == 1)
      smallest = std::abs(E[found[k - 1]]) < std::abs(E[found[0]]) ? k - 1 : 0;
    found.erase(found.begin() + smallest);
  }
  ext = found;
  return true;
}

bool converged(const std::vector<int>& ext, const std::vector<double>& E) {
  double lo = std::abs(E[ext[0]]), hi = lo;
  for (int i : ext) {
    lo = std::min(lo, std::abs(E[i]));
    hi = std::max(hi, std::abs(E[i]));
  }
  return (hi - lo) / hi < kConvergence;
}

}  // namespace

void RemezParams::validate() const {
  require(numtaps >= 3, "numtaps", "must be at least 3");
  require_positive(sample_rate, "sample_rate");
  require(grid_density >= 1, "grid_density", "must be at least 1");
  require(max_iterations >= 1, "max_iterations", "must be at least 1");
  require(!desired.empty(), "desired", "must hold one gain per band (at least one band)");
  require(bands.size() == 2 * desired.size(), "bands",
                "must hold two edges per band (" + std::to_string(2 * desired.size()) +
                    " for " + std::to_string(desired.size()) + " desired gains)");
  require(weights.size() == desired.size(), "weights", "must hold one weight per band");
  for (double d : desired) require_finite(d, "desired");
  for (double w : weights) require_positive(w, "weights");
  for (double b : bands) require_finite(b, "bands");
  require(bands.front() >= 0.0, "bands", "must start at or above 0 Hz");
  require(bands.back() <= 0.5 * sample_rate, "bands", "must end at or below sample_rate/2");
  for (std::size_t i = 0; i + 1 < bands.size(); ++i) {
    // A band is [low, high] with low < high; successive bands may touch but not overlap.
    if (i % 2 == 0)
      require(bands[i] < bands[i + 1], "bands", "each band needs low edge < high edge");
    else
      require(bands[i] <= bands[i + 1], "bands", "must be increasing (bands overlap)");
  }
  const int r = numtaps % 2 == 1 ? (numtaps + 1) / 2 : numtaps / 2;
  for (std::size_t k = 0; k < desired.size(); ++k)
    require(band_grid_points((bands[2 * k + 1] - bands[2 * k]) / sample_rate, r,
                                   grid_density) >= 1,
                  "bands", "band " + std::to_string(k) + " is too narrow for the grid");
  if (numtaps % 2 == 0 && bands.back() == 0.5 * sample_rate)
    require(desired.back() == 0.0, "desired",
                  "an even numtaps (type II) filter has zero gain at sample_rate/2");
}

RemezDesign design_remez(const RemezParams& params) {
  params.validate();
  const int N = params.numtaps;
  const bool odd = N % 2 == 1;
  const int r = odd ? (N + 1) / 2 : N / 2;  // cosine coefficients; r+1 extremals

  std::vector<double> edges(params.bands);
  for (double& e : edges) e /= params.sample_rate;
  Grid grid = dense_grid(edges, params.desired, params.weights, r, params.grid_density);
  const int g = static_cast<int>(grid.f.size());
  require(g >= r + 1, "bands", "the grid holds fewer points than the r+1 extremals");

  // Type II: A = cos(πf)·P, fit P to D/cos(πf) with weight W·cos(πf).
  if (!odd) {
    for (int i = 0; i < g; ++i) {
      const double c = std::cos(kPi * grid.f[i]);
      grid.D[i] /= c;
      grid.W[i] *= c;
    }
  }

  std::vector<int> ext(r + 1);
  for (int i = 0; i <= r; ++i) ext[i] = static_cast<int>(static_cast<long long>(i) * (g - 1) / r);

  std::vector<double> E(g);
  int iteration = 0;
  for (; iteration < params.max_iterations; ++iteration) {
    const Interpolant P = interpolate(ext, grid);
    for (int i = 0; i < g; ++i) E[i] = grid.W[i] * (grid.D[i] - P(grid.f[i]));
    require(search_extremals(E, ext), "bands",
                  "the exchange found too few or too many extrema at iteration " +
                      std::to_string(iteration) + "; try reducing the transition band width");
    if (converged(ext, E)) break;
  }
  require(iteration < params.max_iterations, "max_iterations",
                "no convergence after " + std::to_string(params.max_iterations) +
                    " iterations; try reducing the transition band width");

  const Interpolant P = interpolate(ext, grid);
  // Frequency sampling of A at f = k/N.
  std::vector<double> A(N / 2 + 1);
  for (int k = 0; k <= N / 2; ++k) {
    const double c = odd ? 1.0 : std::cos(kPi * k / N);
    A[k] = P(static_cast<double>(k) / N) * c;
  }
  RemezDesign design;
  design.taps.resize(N);
  const double M = (N - 1.0) / 2.0;
  const int last_k = odd ? (N - 1) / 2 : N / 2 - 1;
  for (int n = 0; n < N; ++n) {
    const double x = 2.0 * kPi * (n - M) / N;
    double value = A[0];
    for (int k = 1; k <= last_k; ++k) value += 2.0 * A[k] * std::cos(x * k);
    design.taps[n] = value / N;
  }
  design.iterations = iteration + 1;
  design.deviation = P.delta;
  for (int i : ext) design.extremal_frequencies.push_back(grid.f[i] * params.sample_rate);
  return design;
}

std::vector<double> design_remez(int numtaps, const std::vector<double>& bands,
                                 const std::vector<double>& desired,
                                 const std::vector<double>& weights, double sample_rate) {
  RemezParams params;
  params.numtaps = numtaps;
  params.bands = bands;
  params.desired = desired;
  params.weights = weights;
  params.sample_rate = sample_rate;
  return design_remez(params).taps;
}

RemezParams paper_baseline_fir_params() {
  RemezParams params;
  params.numtaps = 51;
  params.bands = {0.0, 20.0, 40.0, 250.0};
  params.desired = {1.0, 0.0};
  params.weights = {1.0, 1.0};
  params.sample_rate = 500.0;
  return params;
}

std::vector<double> paper_baseline_fir() { return design_remez(paper_baseline_fir_params()).taps; }

}  // namespace loadcomp::baseline
