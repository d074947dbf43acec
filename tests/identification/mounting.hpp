#pragma once
// The sensor mounting of the identification tests.

#include <Eigen/Geometry>

#include "loadcomp/core/types.hpp"

namespace loadcomp::identification::test {

/// A mounting with a lever arm and a rotation, so that the flange→sensor transform matters.
inline Pose mounting() {
  Pose f2s;
  f2s.p = Eigen::Vector3d(0.01, -0.02, 0.05);
  f2s.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 0.0, 2.0).normalized()));
  return f2s;
}

}  // namespace loadcomp::identification::test
