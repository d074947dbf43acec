#include "loadcomp/contact/uncertainty_threshold.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

load::InertialParameters cylinder() {
  return load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

TEST(UncertaintyThreshold, AtRestOnlyTheLoadParametersCount) {
  const UncertaintyThreshold th(UncertaintyThresholdParams{}, cylinder());
  load::SensorMotion rest;
  rest.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Vector6d dF = th.uncertainty(rest, Eigen::Matrix3d::Identity(), zero, zero, zero);
  // f_z = m·9.81 → Δf_z = 2 % of it; τ_x,y = ∓m c_z·g_y,x = 0 here; f_x,y need ω, ω̇ or a.
  EXPECT_NEAR(dF(2), 0.02 * 1.042 * 9.81, 1e-12);
  EXPECT_NEAR(dF(0), 0.0, 1e-12);
  EXPECT_NEAR(dF.tail<3>().norm(), 0.0, 1e-12);
  const Vector6d F_th = th.threshold(rest, Eigen::Matrix3d::Identity(), zero, zero, zero);
  EXPECT_NEAR((F_th - dF - UncertaintyThresholdParams{}.f_min).norm(), 0.0, 1e-15);
  // Tilted 90° about x: gravity along −y in sensor axes gives a torque uncertainty 2 %·m c_z g.
  rest.g_sensor = Eigen::Vector3d(0, 9.81, 0);
  const Vector6d dG = th.uncertainty(rest, Eigen::Matrix3d::Identity(), zero, zero, zero);
  EXPECT_NEAR(dG(3), 0.02 * 1.042 * 0.038 * 9.81, 1e-12);
}

TEST(UncertaintyThreshold, Eq31SumOfSquares) {
  UncertaintyThresholdParams p;
  p.load_relative = 0.0;
  p.load_absolute.setZero();
  p.load_absolute(load::InertialParameters::kMass) = 0.01;
  p.confidence = 2.0;
  const load::InertialParameters L = cylinder();
  const UncertaintyThreshold th(p, L);
  load::SensorMotion m;
  m.a_sensor = Eigen::Vector3d(1.0, -2.0, 0.5);
  m.omega_sensor = Eigen::Vector3d(0.4, 0.3, -1.0);
  m.domega_sensor = Eigen::Vector3d(2.0, -1.0, 3.0);
  m.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d sa = Eigen::Vector3d::Constant(0.05);  // isotropic: any R gives Eq. 31
  const Eigen::Vector3d sw(1e-3, 2e-3, 3e-3), sdw(0.1, 0.2, 0.3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector6d dF = th.uncertainty(m, R, sa, sw, sdw);

  const load::NonContactJacobian J = load::non_contact_jacobian(m, L.vector());
  Eigen::Matrix<double, 19, 1> dTheta = Eigen::Matrix<double, 19, 1>::Zero();
  dTheta << 2 * sa, 2 * sw, 2 * sdw, p.load_absolute;
  for (int i = 0; i < 6; ++i) {
    double sum = 0.0;
    for (int j = 0; j < 19; ++j) sum += J(i, j) * J(i, j) * dTheta(j) * dTheta(j);
    EXPECT_NEAR(dF(i), std::sqrt(sum), 1e-12) << i;
  }
}

TEST(UncertaintyThreshold, AccelerationCovarianceIsRotatedWhole) {
  UncertaintyThresholdParams p;
  p.load_relative = 0.0;
  const UncertaintyThreshold th(p, cylinder());
  load::SensorMotion m;
  m.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d sa_base(0.01, 0.05, 0.2);  // very anisotropic base-axis σ
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const Vector6d dF = th.uncertainty(m, R, sa_base, zero, zero);
  // Independent check: the base-axis errors are independent; each moves a_s by Rᵀ·e_k·2σ_k.
  const load::NonContactJacobian J = load::non_contact_jacobian(m, cylinder().vector());
  Vector6d var = Vector6d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vector6d d = J.block<6, 3>(0, load::kThetaA) * R.transpose() *
                       Eigen::Vector3d::Unit(k) * 2.0 * sa_base(k);
    var += d.cwiseAbs2();
  }
  EXPECT_NEAR((dF - var.cwiseSqrt()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  // Identity R: the same as Eq. 31 with the diagonal σ.
  const Vector6d dI = th.uncertainty(m, Eigen::Matrix3d::Identity(), sa_base, zero, zero);
  EXPECT_NEAR(dI(0), 1.042 * 2 * sa_base(0), 1e-12);
  EXPECT_NEAR(dI(2), 1.042 * 2 * sa_base(2), 1e-12);
}

TEST(UncertaintyThreshold, ValidatesAndDoesNotAllocate) {
  UncertaintyThresholdParams p;
  p.f_min(3) = -0.1;
  try {
    UncertaintyThreshold(p, cylinder());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threshold.f_min"), std::string::npos);
  }
  p = UncertaintyThresholdParams{};
  p.confidence = 0.0;
  EXPECT_THROW(UncertaintyThreshold(p, cylinder()), std::invalid_argument);
  p = UncertaintyThresholdParams{};
  p.load_relative = -0.02;
  EXPECT_THROW(UncertaintyThreshold(p, cylinder()), std::invalid_argument);
  EXPECT_THROW(UncertaintyThreshold(UncertaintyThresholdParams{}, load::InertialParameters{}),
               std::invalid_argument);

  const UncertaintyThreshold th(UncertaintyThresholdParams{}, cylinder());
  load::SensorMotion m;
  m.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d s = Eigen::Vector3d::Constant(0.01);
  Vector6d out;
  test::AllocationCounter c;
  out = th.threshold(m, Eigen::Matrix3d::Identity(), s, s, s);
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(out.allFinite());
}

}  // namespace
}  // namespace loadcomp::contact
