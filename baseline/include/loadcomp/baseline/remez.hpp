#pragma once
/// @file Parks–McClellan equiripple design of linear-phase FIR filters (Remez exchange), for the
/// paper's baseline (Sec. V): KDL differentiation followed by a 20 Hz low-pass FIR at 500 Hz.

#include <vector>

namespace loadcomp::baseline {

/// A multiband specification, as scipy.signal.remez(numtaps, bands, desired, weight, fs=...).
/// Band k spans [bands[2k], bands[2k+1]] (Hz) with gain desired[k] and error weight weights[k];
/// bands are increasing, within [0, sample_rate/2] and do not overlap. Between two bands is a
/// transition band where the response is free.
struct RemezParams {
  int numtaps = 51;                              ///< N ≥ 3 taps (odd: type I, even: type II)
  std::vector<double> bands{0.0, 20.0, 40.0, 250.0};  ///< Hz, 2·B increasing band edges
  std::vector<double> desired{1.0, 0.0};         ///< gain per band, B values
  std::vector<double> weights{1.0, 1.0};         ///< error weight per band, B positive values
  double sample_rate = 500.0;                    ///< Hz, f_s
  int grid_density = 16;                         ///< dense-grid points per extremal, ≥ 1
  int max_iterations = 25;                       ///< exchange iterations before giving up, ≥ 1

  /// Throws std::invalid_argument naming the offending field. A type II filter (even numtaps)
  /// has H(f_s/2) = 0, so a band ending at f_s/2 must then have zero gain.
  void validate() const;
};

/// The result of a design: the taps and what the exchange converged to.
struct RemezDesign {
  std::vector<double> taps;                      ///< h[0..N−1], symmetric: h[n] = h[N−1−n]
  std::vector<double> extremal_frequencies;      ///< Hz, the r+1 final extremal frequencies
  double deviation = 0.0;                        ///< δ, weighted error at the extremals (signed)
  int iterations = 0;                            ///< exchanges done, the last one converged
};

/// McClellan–Parks–Rabiner (1973) Remez exchange, as scipy.signal.remez (scipy 1.10,
/// type='bandpass') implements it, so that the taps match scipy's.
///
/// A linear-phase FIR with symmetric taps has H(e^{iω}) = e^{−iω(N−1)/2}·A(ω), with the real
/// amplitude
///   type I  (N odd,  r = (N+1)/2):  A(ω) = Σ_{k=0}^{r−1} a_k cos(kω),
///   type II (N even, r = N/2):      A(ω) = cos(ω/2)·P(ω),  P(ω) = Σ_{k=0}^{r−1} b_k cos(kω).
/// With the target D(f) and weight W(f) of the bands, type II is brought to the form of type I by
/// D ← D/cos(πf/f_s), W ← W·cos(πf/f_s). The design minimises max_f |W(f)(D(f) − P(f))| over the
/// bands: by the alternation theorem the optimum P, a cosine polynomial of degree r−1 (a polynomial
/// of degree r−1 in x = cos ω), has r+1 extremal frequencies where the weighted error equals ±δ
/// with alternating sign. The exchange iterates:
///  1. Dense grid: the bands are sampled every Δf = 1/(2·r·grid_density) (normalised to f_s), each
///     band's upper edge replacing its last point; the r+1 initial extremals are evenly spaced
///     grid indices, i·(G−1)/r.
///  2. With x_i = cos(2π f_i) at the extremals f_i, barycentric weights
///       β_i = 1 / Π_{k≠i} 2(x_i − x_k)
///     and the levelled deviation (Oppenheim & Schafer eq. 7.131)
///       δ = Σ β_i D_i / Σ (−1)^i β_i / W_i.
///  3. P is the interpolant of y_i = D_i − (−1)^i δ/W_i at the r+1 nodes, evaluated by the
///     barycentric Lagrange formula (O&S eq. 7.133):
///       P(x) = Σ (β_i/(x − x_i)) y_i / Σ β_i/(x − x_i)   (P(x_i) = y_i);
///     δ makes Σ β_i y_i = 0, the coefficient of x^r, so P has degree r−1 as required.
///  4. E(f) = W(f)(D(f) − P(f)) on the grid; the new extremals are the grid points where E has a
///     local positive maximum or negative minimum (the grid ends included). While more than r+1
///     remain, one is dropped: scanning from the first, at the first two neighbours of equal sign
///     the smallest |E| seen so far; if all alternate, the smaller end when one is surplus, else
///     the smallest |E| overall.
///  5. Converged when (max|E_i| − min|E_i|)/max|E_i| < 1e−4 over the extremals, else back to 2.
///     The final δ is exact on the grid; between grid points the ripple peaks exceed |δ| by up
///     to ~1 % (0.64 % for paper_baseline_fir()).
/// The taps then follow by frequency sampling: A_k = A(k/N) for k = 0..⌊N/2⌋ and
///   h[n] = (A_0 + 2 Σ_{k=1}^{⌈N/2⌉−1} A_k cos(2πk(n − (N−1)/2)/N)) / N.
///
/// Configuration-time code: allocates, and throws std::invalid_argument naming the field for a
/// bad specification, naming max_iterations when the exchange does not converge within them (as
/// scipy: "try reducing transition band width"), and naming bands when the error on the grid has
/// too few or too many extrema.
RemezDesign design_remez(const RemezParams& params);

/// The taps only: design_remez({numtaps, bands, desired, weights, sample_rate}).taps.
std::vector<double> design_remez(int numtaps, const std::vector<double>& bands,
                                 const std::vector<double>& desired,
                                 const std::vector<double>& weights, double sample_rate);

/// The paper's baseline low-pass (Sec. V: "a low-pass FIR filter with 20 Hz cutoff frequency,
/// designed using the Parks-McClellan algorithm") at the paper's 500 Hz; the paper gives neither
/// the length nor the transition band, so these are our choice:
///   numtaps 51, passband [0, 20] Hz (gain 1), stopband [40, 250] Hz (gain 0), equal weights.
/// The 20 Hz transition band lets 51 taps reach δ ≈ 0.0114: passband ripple ±0.1 dB, stopband
/// ≤ −38.8 dB (−3 dB at 27 Hz, −6 dB at 30 Hz). Halving the transition band ([0, 20], [30, 250])
/// at this length costs 14 dB (δ ≈ 0.058); 31 taps with the same bands give δ ≈ 0.044 (−27 dB).
/// Its group delay is (N−1)/2 = 25 samples = 50 ms at 500 Hz, for every frequency: the lag that
/// the paper holds against the baseline, versus the Kalman filter's estimate at the current sample.
RemezParams paper_baseline_fir_params();

/// The taps of paper_baseline_fir_params(): 51 taps, group delay 50 ms at 500 Hz.
std::vector<double> paper_baseline_fir();

}  // namespace loadcomp::baseline
