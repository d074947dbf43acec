#pragma once
/// @file The differentiator variants the estimation tests run side by side: every
/// (model, orientation filter) pair the configuration accepts, with its default tuning and the
/// filters' own σ (sigma filter).

#include <string>
#include <vector>

#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::test {

struct Variant {
  std::string name;  ///< "model/filter"
  estimation::PoseDifferentiatorParams params;
};

inline estimation::PoseDifferentiatorParams variant_params(estimation::DifferentiatorModel model,
                                                           estimation::AngularFilter filter) {
  estimation::PoseDifferentiatorParams p;
  p.model = model;
  p.angular.filter = filter;
  p.sigma = estimation::DifferentiatorSigma::kFilter;
  return p;
}

/// The constant-jerk model with the error-state filter, default tuning, the filters' own σ.
inline estimation::PoseDifferentiatorParams constant_jerk_params() {
  return variant_params(estimation::DifferentiatorModel::kConstantJerk,
                        estimation::AngularFilter::kEskf);
}

inline std::vector<Variant> variants() {
  using estimation::AngularFilter;
  using estimation::DifferentiatorModel;
  std::vector<Variant> out;
  for (DifferentiatorModel m : {DifferentiatorModel::kPaper, DifferentiatorModel::kConstantAcceleration,
                                DifferentiatorModel::kConstantJerk}) {
    for (AngularFilter f : {AngularFilter::kEkf, AngularFilter::kEskf, AngularFilter::kUkf}) {
      if (f == AngularFilter::kEkf && m != DifferentiatorModel::kPaper) continue;
      out.push_back({std::string(to_string(m)) + "/" + std::string(to_string(f)), variant_params(m, f)});
    }
  }
  return out;
}

/// The constant-jerk model with white jerk added to the white snap, tuned so that the gain peak
/// of â and ω̂̇ stays below +2 dB (docs/estimation.md: the compliant-mount tuning).
inline estimation::PoseDifferentiatorParams bounded_peak_params() {
  estimation::PoseDifferentiatorParams p = constant_jerk_params();
  p.linear.constant_jerk.snap_psd.setConstant(100.0);
  p.linear.constant_jerk.jerk_psd.setConstant(0.32);
  p.angular.constant_jerk.snap_psd.setConstant(500.0);
  p.angular.constant_jerk.jerk_psd.setConstant(2.0);
  return p;
}

/// The loop's own command (servo model) with the residual tuning
/// (PoseDifferentiatorParams::with_servo).
inline estimation::PoseDifferentiatorParams servo_params(double natural_frequency = 15.0,
                                                         double delay = 0.0) {
  return estimation::PoseDifferentiatorParams::with_servo({true, natural_frequency, 1.0, delay});
}

}  // namespace loadcomp::test
