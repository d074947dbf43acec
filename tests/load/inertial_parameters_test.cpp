#include "loadcomp/load/inertial_parameters.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace loadcomp::load {
namespace {

// The paper's test load: aluminium cylinder, 1.042 kg, 11.5 cm diameter, 3.6 cm high, its
// centre 2 cm + half its height above the sensor on the z axis.
constexpr double kMass = 1.042, kRadius = 0.0575, kHeight = 0.036;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(InertialParameters, CylinderVectorLayoutAndParallelAxis) {
  const Eigen::Vector3d c(0.0, 0.0, 0.02 + kHeight / 2);
  const Eigen::Matrix3d I_c = InertialParameters::solid_cylinder_inertia(kMass, kRadius, kHeight);
  EXPECT_NEAR(I_c(0, 0), kMass * (3 * kRadius * kRadius + kHeight * kHeight) / 12, 1e-15);
  EXPECT_NEAR(I_c(2, 2), 0.5 * kMass * kRadius * kRadius, 1e-15);
  const InertialParameters p = InertialParameters::from_com_inertia(kMass, c, I_c);
  const Vector10d& phi = p.vector();
  EXPECT_DOUBLE_EQ(phi(0), kMass);
  EXPECT_NEAR(phi(3), kMass * c.z(), 1e-15);
  EXPECT_NEAR(phi(InertialParameters::kIxx), I_c(0, 0) + kMass * c.z() * c.z(), 1e-15);
  EXPECT_NEAR(phi(InertialParameters::kIyy), I_c(1, 1) + kMass * c.z() * c.z(), 1e-15);
  EXPECT_NEAR(phi(InertialParameters::kIzz), I_c(2, 2), 1e-15);
  EXPECT_EQ(phi(InertialParameters::kIxy), 0.0);
  EXPECT_NEAR((p.com() - c).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.inertia_com() - I_c).norm(), 0.0, 1e-15);
}

TEST(InertialParameters, ProductsOfInertiaAreTensorEntries) {
  // Two point masses of 0.5 kg at ±(0.1, 0.2, 0) about the origin: I_xy = −Σ m x y = −0.02.
  // A tiny sphere-like spread keeps I_c positive definite.
  const double m = 1.0;
  Eigen::Matrix3d I_s = Eigen::Matrix3d::Zero();
  for (double s : {1.0, -1.0}) {
    const Eigen::Vector3d r = s * Eigen::Vector3d(0.1, 0.2, 0.0);
    I_s += 0.5 * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  I_s += 1e-4 * Eigen::Matrix3d::Identity();
  const InertialParameters p = InertialParameters::from_sensor_inertia(m, Eigen::Vector3d::Zero(), I_s);
  EXPECT_NEAR(p.vector()(InertialParameters::kIxy), -0.02, 1e-15);
  EXPECT_NEAR((p.inertia_sensor() - I_s).norm(), 0.0, 1e-15);
}

TEST(InertialParameters, FactoriesAgree) {
  const Eigen::Vector3d c(0.01, -0.02, 0.05);
  Eigen::Matrix3d I_c;
  I_c << 2e-3, 1e-4, -2e-4, 1e-4, 3e-3, 5e-5, -2e-4, 5e-5, 4e-3;
  const InertialParameters a = InertialParameters::from_com_inertia(0.8, c, I_c);
  const InertialParameters b = InertialParameters::from_sensor_inertia(0.8, c, a.inertia_sensor());
  const InertialParameters v = InertialParameters::from_vector(a.vector());
  EXPECT_NEAR((a.vector() - b.vector()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.vector() - v.vector()).norm(), 0.0, 0.0);
}

TEST(InertialParameters, RejectsUnphysicalParameters) {
  const Eigen::Matrix3d I_c = InertialParameters::solid_cylinder_inertia(kMass, kRadius, kHeight);
  const Eigen::Vector3d c(0, 0, 0.038);
  EXPECT_NE(error_of([&] { InertialParameters::from_com_inertia(0.0, c, I_c); }).find("mass"),
            std::string::npos);
  EXPECT_NE(error_of([&] { InertialParameters::from_com_inertia(-1.0, c, I_c); }).find("mass"),
            std::string::npos);
  // Not positive definite.
  Eigen::Matrix3d bad = I_c;
  bad(2, 2) = -1e-4;
  EXPECT_NE(error_of([&] { InertialParameters::from_com_inertia(kMass, c, bad); })
                .find("positive definite"),
            std::string::npos);
  // Triangle inequality: Ixx + Iyy < Izz.
  bad = Eigen::Vector3d(1e-3, 1e-3, 3e-3).asDiagonal();
  EXPECT_NE(error_of([&] { InertialParameters::from_com_inertia(kMass, c, bad); })
                .find("triangle"),
            std::string::npos);
  // Asymmetric.
  bad = I_c;
  bad(0, 1) = 1e-4;
  EXPECT_NE(error_of([&] { InertialParameters::from_com_inertia(kMass, c, bad); }).find("symmetric"),
            std::string::npos);
  // An inertia about the sensor origin smaller than the com's offset allows (I_c would be < 0).
  EXPECT_NE(error_of([&] { InertialParameters::from_sensor_inertia(kMass, c, I_c); })
                .find("load.inertia"),
            std::string::npos);
  // A thin disc (I_xx + I_yy = I_zz exactly) is physical.
  const Eigen::Matrix3d disc = Eigen::Vector3d(1e-3, 1e-3, 2e-3).asDiagonal();
  EXPECT_NO_THROW(InertialParameters::from_com_inertia(kMass, c, disc));
  // Default-constructed parameters are invalid.
  EXPECT_THROW(InertialParameters().validate(), std::invalid_argument);
  Vector10d phi = InertialParameters::from_com_inertia(kMass, c, I_c).vector();
  phi(4) = std::nan("");
  EXPECT_THROW(InertialParameters::from_vector(phi), std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::load
