#pragma once
/// @file Pose derivatives of a whole logged trajectory: causal (the online filter) and zero-lag
/// (a fixed-interval smoother), for offline work such as payload identification.

#include <vector>

#include "loadcomp/core/status.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::estimation {

/// Pose derivatives for each logged pose; status[k] is the differentiator's for sample k, and
/// estimates[k] is meaningful only where accepted(status[k]).
struct PoseDerivativeTrack {
  std::vector<PoseDerivatives> estimates;
  std::vector<Status> status;
};

/// Causal: the PoseDifferentiator's estimate after each sample (what runs online).
PoseDerivativeTrack filter_pose_derivatives(const std::vector<FlangePoseSample>& poses,
                                            const PoseDifferentiatorParams& params);

/// Zero-lag: a Rauch–Tung–Striebel smoother over the PoseDifferentiator's own models (whichever
/// `params.model` and `params.angular.filter` select). The forward pass is the
/// PoseDifferentiator itself; backwards, per accepted step k → k+1,
///   P⁻ = F P_k Fᵀ + Q(Δt),  G = P_k Fᵀ (P⁻)⁻¹,
///   x̃_k = x_k ⊞ G (x̃_{k+1} ⊟ f(x_k)),  P̃_k = P_k + G (P̃_{k+1} − P⁻) Gᵀ,
/// with, per filter:
/// - LinearKalmanFilter<N>: F = F_chain(Δt) per axis, ⊞ and ⊟ plain sums;
/// - QuaternionEkf: F = ∂f/∂x (Eq. 24), additive, x̃_{k+1}'s quaternion brought to f(x_k)'s
///   hemisphere and the result renormalised (extended RTS);
/// - ErrorStateQuaternionFilter<N> (eskf and ukf alike): F of its error transition, ⊞/⊟ its
///   retraction and local difference (the unscented forward pass is smoothed with the same
///   linearised backward pass).
/// A filter restart (first sample, gap > max_dt) ends a segment. The `*_std` members are the
/// smoothed √diag(P̃). Offline (payload identification, scoring): allocates.
PoseDerivativeTrack smooth_pose_derivatives(const std::vector<FlangePoseSample>& poses,
                                            const PoseDifferentiatorParams& params);

}  // namespace loadcomp::estimation
