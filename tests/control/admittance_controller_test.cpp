#include "loadcomp/control/admittance_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/random.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

AdmittanceControllerParams unlimited(AdmittanceControllerParams p = {}) {
  p.max_linear_speed = p.max_angular_speed = kNoLimit;
  p.max_linear_acceleration = p.max_angular_acceleration = kNoLimit;
  return p;
}

Pose pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Pose x;
  x.p = p;
  x.q = q;
  return x;
}

Pose some_pose() {
  return pose(Eigen::Vector3d(0.4, -0.2, 0.6),
              Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
}

/// A random SPD matrix with eigenvalues in [lo, lo + spread·6].
Matrix6d random_spd(sim::RandomStream& rng, double lo, double spread) {
  Matrix6d A;
  for (int i = 0; i < 36; ++i) A(i) = rng.normal();
  return spread * A * A.transpose() / 6.0 + lo * Matrix6d::Identity();
}

/// Step sizes: fixed ones and a jittered 500 Hz clock (1–3 ms).
std::vector<double> steps(double dt, int n, sim::RandomStream* rng = nullptr) {
  std::vector<double> out(static_cast<std::size_t>(n), dt);
  if (rng)
    for (double& x : out) x = rng->uniform(0.001, 0.003);
  return out;
}

bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}
bool same_bits(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), sizeof(double) * 4) == 0;
}

void expect_same(const AdmittanceReference& a, const AdmittanceReference& b) {
  EXPECT_TRUE(same_bits(a.p_base_ref, b.p_base_ref));
  EXPECT_TRUE(same_bits(a.q_base_ref, b.q_base_ref));
  EXPECT_TRUE((a.twist.array() == b.twist.array()).all());
  EXPECT_TRUE((a.acceleration.array() == b.acceleration.array()).all());
  EXPECT_EQ(a.speed_limited, b.speed_limited);
  EXPECT_EQ(a.acceleration_limited, b.acceleration_limited);
  EXPECT_EQ(a.at_workspace_limit, b.at_workspace_limit);
  EXPECT_EQ(a.stopping, b.stopping);
}

template <typename F>
void expect_throws_naming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
  }
}

TEST(AdmittanceController, ValidatesParamsNamingTheField) {
  EXPECT_NO_THROW(AdmittanceController{AdmittanceControllerParams{}});
  EXPECT_NO_THROW(AdmittanceController{unlimited()});
  auto with = [](auto edit) {
    AdmittanceControllerParams p;
    edit(p);
    return [p] { AdmittanceController c(p); };
  };
  expect_throws_naming(with([](auto& p) { p.inertia(0, 1) = 1.0; }), "inertia");
  expect_throws_naming(with([](auto& p) { p.inertia(2, 2) = -1.0; }), "inertia");
  expect_throws_naming(with([](auto& p) { p.inertia(3, 3) = kNaN; }), "inertia");
  expect_throws_naming(with([](auto& p) { p.damping(5, 5) = 0.0; }), "damping");
  expect_throws_naming(with([](auto& p) { p.max_linear_speed = 0.0; }), "max_linear_speed");
  expect_throws_naming(with([](auto& p) { p.max_angular_speed = kNaN; }), "max_angular_speed");
  expect_throws_naming(with([](auto& p) { p.max_linear_acceleration = -1.0; }),
                       "max_linear_acceleration");
  expect_throws_naming(with([](auto& p) { p.max_angular_acceleration = 0.0; }),
                       "max_angular_acceleration");
  expect_throws_naming(with([](auto& p) { p.workspace_min.x() = 1.0; p.workspace_max.x() = 0.0; }),
                       "workspace_max");
  expect_throws_naming(with([](auto& p) { p.workspace_min.y() = kNaN; }), "workspace_min");
}

TEST(AdmittanceController, DefaultsAndShape) {
  const AdmittanceControllerParams p;
  EXPECT_EQ(p.max_linear_speed, 0.25);
  EXPECT_EQ(p.angular_axes, AngularAxes::kBase);
  AdmittanceController c(p);
  // Λ/D = 0.25 s on every axis.
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(c.modal_rates()(i), 4.0);
  EXPECT_FALSE(c.ready());
  EXPECT_EQ(c.update(Vector6d::Ones(), 0.002), Status::kNotReady);
  EXPECT_EQ(c.reset(some_pose()), Status::kInitialized);
  EXPECT_TRUE(c.ready());
  EXPECT_TRUE(c.at_rest());
  EXPECT_EQ(c.update(Vector6d::Zero(), 0.002), Status::kOk);
}

double worst_step_errors[2] = {0.0, 0.0};  // v, position or angle

/// Eq. 1 per axis from rest under a step F: v = F/D·(1 − e^{−t/τ}), x = F/D·(t − τ(1 − e^{−t/τ})),
/// τ = Λ/D; the rotation is about a fixed axis, so its angle follows x too.
void check_axis_step_response(const AdmittanceControllerParams& params, int axis,
                              const std::vector<double>& dts, const char* what) {
  AdmittanceController c(params);
  ASSERT_EQ(c.reset(Pose{}), Status::kInitialized);
  const double L = params.inertia(axis, axis), D = params.damping(axis, axis);
  const double tau = L / D;
  const double F = axis < 3 ? 7.0 : 0.6;
  Vector6d w = Vector6d::Zero();
  w(axis) = F;
  double t = 0.0, max_v_err = 0.0, max_x_err = 0.0;
  for (double dt : dts) {
    ASSERT_EQ(c.update(w, dt), Status::kOk);
    t += dt;
    const AdmittanceReference& r = c.reference();
    const double v = F / D * -std::expm1(-t / tau);
    const double x = F / D * (t - tau * -std::expm1(-t / tau));
    max_v_err = std::max(max_v_err, std::abs(r.twist(axis) - v));
    for (int j = 0; j < 6; ++j)
      if (j != axis) {
        ASSERT_EQ(r.twist(j), 0.0) << what << " axis " << axis;
      }
    const double x_num =
        axis < 3 ? r.p_base_ref(axis) : math::rotation_vector(r.q_base_ref)(axis - 3);
    max_x_err = std::max(max_x_err, std::abs(x_num - x));
  }
  EXPECT_LT(max_v_err, 1e-12) << what << " axis " << axis;
  EXPECT_LT(max_x_err, 1e-12) << what << " axis " << axis;
  worst_step_errors[0] = std::max(worst_step_errors[0], max_v_err);
  worst_step_errors[1] = std::max(worst_step_errors[1], max_x_err);
}

TEST(AdmittanceController, StepResponseOfEachAxisIsEq1) {
  sim::RandomStream rng(1);
  AdmittanceControllerParams distinct = unlimited();
  distinct.inertia = (Vector6d() << 10, 20, 5, 0.5, 0.8, 0.3).finished().asDiagonal();
  distinct.damping = (Vector6d() << 40, 30, 60, 2, 1, 3).finished().asDiagonal();
  AdmittanceControllerParams sensor = distinct;
  sensor.angular_axes = AngularAxes::kSensor;
  for (const auto* params : {&distinct, &sensor}) {
    const AdmittanceControllerParams defaults = unlimited();
    for (const auto* p : {params, &defaults})
      for (int axis = 0; axis < 6; ++axis) {
        check_axis_step_response(*p, axis, steps(0.002, 1500), "2 ms");
        check_axis_step_response(*p, axis, steps(0.001, 3000), "1 ms");
        check_axis_step_response(*p, axis, steps(0.01, 300), "10 ms");
        check_axis_step_response(*p, axis, steps(0.1, 30), "100 ms");
        check_axis_step_response(*p, axis, steps(1.0, 5), "1 s");
        check_axis_step_response(*p, axis, steps(0.0, 1500, &rng), "jittered");
      }
  }
  std::printf("worst step-response errors: v %.1e, position/angle %.1e\n", worst_step_errors[0],
              worst_step_errors[1]);
}

/// V(t) of Eq. 1 for general SPD Λ, D with piecewise-constant F, by the matrix exponential:
///   V(t0 + s) = e^{−As}V(t0) + (1 − e^{−As})D⁻¹F,  A = Λ⁻¹D,
///   p(t0 + s) = p(t0) + A⁻¹(1 − e^{−As})V(t0) + (s − A⁻¹(1 − e^{−As}))D⁻¹F  (linear rows).
TEST(AdmittanceController, NonDiagonalSpdMatchesMatrixExponential) {
  sim::RandomStream rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    AdmittanceControllerParams p = unlimited();
    p.inertia = random_spd(rng, 0.5, 5.0);
    p.damping = random_spd(rng, 2.0, 20.0);
    AdmittanceController c(p);
    ASSERT_EQ(c.reset(Pose{}), Status::kInitialized);
    const Matrix6d A = p.inertia.inverse() * p.damping;
    Vector6d V = Vector6d::Zero(), x = Vector6d::Zero();
    double max_v_err = 0.0, max_p_err = 0.0;
    for (int phase = 0; phase < 3; ++phase) {
      Vector6d F;
      for (int i = 0; i < 6; ++i)
        F(i) = phase == 2 ? 0.0 : rng.normal(0.0, 3.0);  // the last: free decay
      const Vector6d V_ss = p.damping.lu().solve(F);
      const Vector6d V0 = V, x0 = x;
      double s = 0.0;
      for (double dt : steps(0.0, 400, &rng)) {
        ASSERT_EQ(c.update(F, Eigen::Quaterniond::Identity(), dt), Status::kOk);  // F_c = F
        s += dt;
        const Matrix6d E = (-A * s).exp();
        const Matrix6d G = A.lu().solve(Matrix6d::Identity() - E);
        V = E * V0 + (Matrix6d::Identity() - E) * V_ss;
        x = x0 + G * V0 + (s * Matrix6d::Identity() - G) * V_ss;
        max_v_err = std::max(max_v_err, (c.reference().twist - V).cwiseAbs().maxCoeff());
        max_p_err = std::max(max_p_err, (c.reference().p_base_ref - x.head<3>()).cwiseAbs().maxCoeff());
      }
    }
    std::printf("trial %d: max error v %.1e, p %.1e\n", trial, max_v_err, max_p_err);
    EXPECT_LT(max_v_err, 1e-12) << "trial " << trial;
    EXPECT_LT(max_p_err, 1e-12) << "trial " << trial;
  }
}

TEST(AdmittanceController, ExactDiscretisationIsStableForAnyStep) {
  AdmittanceControllerParams p = unlimited();
  p.damping *= 1e4;  // λ = 4e4 1/s: λΔt up to 4e7
  AdmittanceController c(p);
  ASSERT_EQ(c.reset(Pose{}), Status::kInitialized);
  Vector6d w = Vector6d::Constant(5.0);
  for (double dt : {1e-300, 1e-9, 1e-3, 1.0, 1e3, 1e300}) {
    ASSERT_EQ(c.update(w, dt), Status::kOk);
    EXPECT_TRUE(c.reference().twist.allFinite());
    EXPECT_TRUE(c.reference().p_base_ref.allFinite());
  }
  // After long steps V is the steady state F/D.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.reference().twist(i), 5.0 / p.damping(i, i), 1e-15);
}

TEST(AdmittanceController, SpeedAndAccelerationLimitsHoldAtEveryStep) {
  sim::RandomStream rng(3);
  for (AngularAxes axes : {AngularAxes::kBase, AngularAxes::kSensor}) {
    AdmittanceControllerParams p;
    p.angular_axes = axes;
    AdmittanceController c(p);
    ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);
    int speed_limited = 0, acceleration_limited = 0;
    Vector6d w = Vector6d::Zero();
    const auto dts = steps(0.0, 20000, &rng);
    for (std::size_t k = 0; k < dts.size(); ++k) {
      if (k % 400 == 0) {  // a new push every ~0.8 s, up to 60 N / 6 N·m, or none
        const double s = (k / 400) % 4 == 3 ? 0.0 : rng.uniform(0.0, 60.0);
        for (int i = 0; i < 6; ++i) w(i) = s * rng.normal() * (i < 3 ? 1.0 : 0.1);
      }
      const Vector6d V0 = c.reference().twist;
      const Eigen::Vector3d p0 = c.reference().p_base_ref;
      const double dt = dts[k];
      ASSERT_EQ(c.update(w, dt), Status::kOk);
      const AdmittanceReference& r = c.reference();
      ASSERT_LE(r.twist.head<3>().norm(), p.max_linear_speed * (1 + 1e-12));
      ASSERT_LE(r.twist.tail<3>().norm(), p.max_angular_speed * (1 + 1e-12));
      ASSERT_LE((r.twist - V0).head<3>().norm(), p.max_linear_acceleration * dt * (1 + 1e-12));
      ASSERT_LE((r.twist - V0).tail<3>().norm(), p.max_angular_acceleration * dt * (1 + 1e-12));
      ASSERT_LE((r.p_base_ref - p0).norm(), p.max_linear_speed * dt * (1 + 1e-12));
      ASSERT_NEAR(r.q_base_ref.norm(), 1.0, 1e-14);
      speed_limited += r.speed_limited;
      acceleration_limited += r.acceleration_limited;
    }
    EXPECT_GT(speed_limited, 1000);  // the limits were exercised
    EXPECT_GT(acceleration_limited, 1000);
  }
}

TEST(AdmittanceController, NormLimitsKeepTheDirection) {
  AdmittanceController c{AdmittanceControllerParams{}};
  ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);
  const Vector6d w = (Vector6d() << 30, -60, 45, 3, 1, -2).finished();
  const Eigen::Matrix3d R = some_pose().q.toRotationMatrix();
  const Eigen::Vector3d f_base = R * w.head<3>();
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(c.update(w, some_pose().q, 0.002), Status::kOk);  // measured orientation fixed
    const Eigen::Vector3d v = c.reference().twist.head<3>();
    ASSERT_LT(v.normalized().cross(f_base.normalized()).norm(), 1e-12);
  }
  EXPECT_NEAR(c.reference().twist.head<3>().norm(), 0.25, 1e-15);
}

TEST(AdmittanceController, WorkspaceBoxHolds) {
  sim::RandomStream rng(11);
  AdmittanceControllerParams p;
  p.workspace_min = Eigen::Vector3d(-0.1, -0.2, 0.0);
  p.workspace_max = Eigen::Vector3d(0.1, 0.2, 0.3);
  AdmittanceController c(p);
  ASSERT_EQ(c.reset(pose(Eigen::Vector3d(0.0, 0.0, 0.15), some_pose().q)), Status::kInitialized);
  Vector6d w = Vector6d::Zero();
  int at_wall = 0;
  double worst_acceleration = 0.0;
  for (int k = 0; k < 50000; ++k) {
    if (k % 500 == 0)
      for (int i = 0; i < 3; ++i) w(i) = rng.normal(0.0, 40.0);
    const Vector6d V0 = c.reference().twist;
    ASSERT_EQ(c.update(w, 0.002), Status::kOk);
    const AdmittanceReference& r = c.reference();
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(r.p_base_ref(i), p.workspace_min(i));
      ASSERT_LE(r.p_base_ref(i), p.workspace_max(i));
      if (r.p_base_ref(i) == p.workspace_min(i)) {
        ASSERT_GE(r.twist(i), 0.0);
      }
      if (r.p_base_ref(i) == p.workspace_max(i)) {
        ASSERT_LE(r.twist(i), 0.0);
      }
    }
    at_wall += r.at_workspace_limit;
    worst_acceleration = std::max(worst_acceleration, (r.twist - V0).head<3>().norm() / 0.002);
  }
  EXPECT_GT(at_wall, 20000);  // measured 40047 steps
  // Braking toward the walls shares the acceleration limit with the rest of the motion.
  std::printf("worst linear acceleration with walls: %.12f m/s^2 (limit %.1f)\n",
              worst_acceleration, p.max_linear_acceleration);
  EXPECT_LE(worst_acceleration, p.max_linear_acceleration * (1.0 + 1e-9));
}

TEST(AdmittanceController, OutsideTheBoxOnlyMovesBackIn) {
  AdmittanceControllerParams p;
  p.workspace_min = Eigen::Vector3d::Constant(-0.1);
  p.workspace_max = Eigen::Vector3d::Constant(0.1);
  AdmittanceController c(p);
  const Eigen::Vector3d start(0.3, 0.0, -0.2);  // outside in +x and −z
  ASSERT_EQ(c.reset(pose(start, Eigen::Quaterniond::Identity())), Status::kInitialized);
  const Vector6d out = (Vector6d() << 20, 5, -20, 0, 0, 0).finished();
  for (int k = 0; k < 500; ++k) ASSERT_EQ(c.update(out, 0.002), Status::kOk);
  EXPECT_EQ(c.reference().p_base_ref.x(), start.x());  // no jump into the box, no further out
  EXPECT_EQ(c.reference().p_base_ref.z(), start.z());
  EXPECT_GT(c.reference().p_base_ref.y(), 0.0);
  for (int k = 0; k < 500; ++k) ASSERT_EQ(c.update(-out, 0.002), Status::kOk);
  EXPECT_LT(c.reference().p_base_ref.x(), start.x());
  EXPECT_GT(c.reference().p_base_ref.z(), start.z());
}

TEST(AdmittanceController, LockedAxesNeverMoveAndFreeAxesFollowTheConstrainedModel) {
  sim::RandomStream rng(5);
  AdmittanceControllerParams p = unlimited();
  p.inertia = random_spd(rng, 0.5, 5.0);
  p.damping = random_spd(rng, 2.0, 20.0);
  p.axis_enabled = {true, true, false, false, false, true};  // x, y, yaw: keep level
  AdmittanceController c(p);
  const Pose start = some_pose();
  ASSERT_EQ(c.reset(start), Status::kInitialized);
  // Reduced model on the free axes {0, 1, 5}.
  const int free_axes[3] = {0, 1, 5};
  Eigen::Matrix3d Lf, Df;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Lf(i, j) = p.inertia(free_axes[i], free_axes[j]);
      Df(i, j) = p.damping(free_axes[i], free_axes[j]);
    }
  const Eigen::Matrix3d A = Lf.inverse() * Df;
  const Vector6d w = (Vector6d() << 3, -2, 50, 4, -4, 1).finished();
  // F_c in base axes; the locked rotations keep R constant about the free yaw only — use the
  // measured-orientation overload with the start orientation to hold F_c constant.
  const Eigen::Matrix3d R = start.q.toRotationMatrix();
  Vector6d F;
  F << R * w.head<3>(), R * w.tail<3>();
  const Eigen::Vector3d Ff(F(0), F(1), F(5));
  const Eigen::Vector3d Vss = Df.lu().solve(Ff);
  double t = 0.0, err = 0.0;
  for (double dt : steps(0.0, 2000, &rng)) {
    ASSERT_EQ(c.update(w, start.q, dt), Status::kOk);
    t += dt;
    const AdmittanceReference& r = c.reference();
    ASSERT_EQ(r.p_base_ref.z(), start.p.z());
    ASSERT_EQ(r.twist(2), 0.0);
    ASSERT_EQ(r.twist(3), 0.0);
    ASSERT_EQ(r.twist(4), 0.0);
    const Eigen::Vector3d V = (Eigen::Matrix3d::Identity() - (-A * t).exp()) * Vss;
    err = std::max(err, (Eigen::Vector3d(r.twist(0), r.twist(1), r.twist(5)) - V).cwiseAbs().maxCoeff());
    // Only yaw about base z: the increment q·q0⁻¹ is a rotation about base z.
    const Eigen::Vector3d increment = math::rotation_vector(r.q_base_ref * start.q.conjugate());
    ASSERT_LT(increment.head<2>().norm(), 1e-12);
  }
  EXPECT_LT(err, 1e-12);

  // All rotations locked: the orientation is bitwise constant.
  AdmittanceControllerParams q = AdmittanceControllerParams{};
  q.axis_enabled = {true, true, true, false, false, false};
  AdmittanceController d(q);
  ASSERT_EQ(d.reset(start), Status::kInitialized);
  const Eigen::Quaterniond q0 = d.reference().q_base_ref;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(d.update(w, 0.002), Status::kOk);
    ASSERT_TRUE(same_bits(d.reference().q_base_ref, q0));
  }
  EXPECT_GT(d.reference().p_base_ref.norm(), start.p.norm() + 0.5);
}

TEST(AdmittanceController, ZeroInputHoldsBitwiseStillForAnHour) {
  sim::RandomStream rng(2);
  for (bool diagonal : {true, false}) {
    AdmittanceControllerParams p;
    if (!diagonal) {
      p.inertia = random_spd(rng, 0.5, 5.0);
      p.damping = random_spd(rng, 2.0, 20.0);
    }
    AdmittanceController c(p);
    const Pose start = some_pose();
    ASSERT_EQ(c.reset(start), Status::kInitialized);
    const Eigen::Vector3d p0 = c.reference().p_base_ref;
    const Eigen::Quaterniond q0 = c.reference().q_base_ref;
    bool still = true;
    for (int k = 0; k < 1'800'000; ++k) {  // 1 h at 500 Hz
      c.update(Vector6d::Zero(), k % 2 ? 0.002 : 0.0021);
      still = still && same_bits(c.reference().p_base_ref, p0) &&
              same_bits(c.reference().q_base_ref, q0) && c.at_rest();
    }
    EXPECT_TRUE(still) << (diagonal ? "diagonal" : "non-diagonal");
    EXPECT_TRUE(same_bits(c.reference().p_base_ref, start.p));
  }
}

TEST(AdmittanceController, QuaternionStaysUnitOverAnHourOfRotation) {
  for (AngularAxes axes : {AngularAxes::kBase, AngularAxes::kSensor}) {
    AdmittanceControllerParams p;
    p.angular_axes = axes;
    AdmittanceController c(p);
    ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);
    double worst = 0.0;
    for (int k = 0; k < 1'800'000; ++k) {
      const double t = 0.002 * k;  // a torque whose axis wanders
      const Vector6d w = (Vector6d() << 0, 0, 0, std::sin(0.1 * t), std::cos(0.13 * t),
                          0.7 * std::sin(0.05 * t + 1.0)).finished() * 2.0;
      c.update(w, 0.002);
      worst = std::max(worst, std::abs(c.reference().q_base_ref.norm() - 1.0));
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(c.reference().twist.tail<3>().norm(), 0.1);
  }
}

TEST(AdmittanceController, FramesOfTheInputAndTheRotation) {
  const Eigen::Quaterniond qz(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q0 = some_pose().q;
  {  // force along sensor x with the sensor yawed 90°: moves along base +y
    AdmittanceController c(unlimited());
    ASSERT_EQ(c.reset(pose(Eigen::Vector3d::Zero(), qz)), Status::kInitialized);
    ASSERT_EQ(c.update((Vector6d() << 5, 0, 0, 0, 0, 0).finished(), 0.01), Status::kOk);
    EXPECT_NEAR(c.reference().twist(0), 0.0, 1e-15);
    EXPECT_GT(c.reference().twist(1), 0.0);
    EXPECT_TRUE(same_bits(c.reference().q_base_ref, qz));  // pure force: no rotation
  }
  for (AngularAxes axes : {AngularAxes::kBase, AngularAxes::kSensor}) {
    AdmittanceControllerParams p = unlimited();
    p.angular_axes = axes;
    AdmittanceController c(p);
    ASSERT_EQ(c.reset(pose(Eigen::Vector3d(1, 2, 3), q0)), Status::kInitialized);
    // Torque about sensor z, in sensor axes.
    ASSERT_EQ(c.update((Vector6d() << 0, 0, 0, 0, 0, 0.5).finished(), 0.01), Status::kOk);
    const AdmittanceReference& r = c.reference();
    EXPECT_TRUE(same_bits(r.p_base_ref, Eigen::Vector3d(1, 2, 3)));  // about the sensor origin
    const Eigen::Vector3d omega = r.twist.tail<3>();
    const Eigen::Vector3d z_sensor_in_base = q0 * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d expected_axis =
        axes == AngularAxes::kBase ? z_sensor_in_base : Eigen::Vector3d::UnitZ();
    EXPECT_LT((omega.normalized() - expected_axis).norm(), 1e-12);
    // The increment: base axes on the left, sensor axes on the right; both the same rotation.
    const Eigen::Vector3d left = math::rotation_vector(r.q_base_ref * q0.conjugate());
    const Eigen::Vector3d right = math::rotation_vector(q0.conjugate() * r.q_base_ref);
    EXPECT_LT((left.normalized() - z_sensor_in_base).norm(), 1e-12);
    EXPECT_LT((right.normalized() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  }
  {  // the measured orientation overload uses the given R, not the reference
    AdmittanceController c(unlimited());
    ASSERT_EQ(c.reset(Pose{}), Status::kInitialized);
    ASSERT_EQ(c.update((Vector6d() << 5, 0, 0, 0, 0, 0).finished(), qz, 0.01), Status::kOk);
    EXPECT_NEAR(c.reference().twist(0), 0.0, 1e-15);
    EXPECT_GT(c.reference().twist(1), 0.0);
  }
}

TEST(AdmittanceController, StopDeceleratesWithinTheLimitThenHolds) {
  AdmittanceControllerParams p;
  AdmittanceController c(p);
  ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);
  const Vector6d w = (Vector6d() << 20, 10, -5, 1, -1, 0.5).finished();
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(c.update(w, 0.002), Status::kOk);
  const double v0 = c.reference().twist.head<3>().norm();
  ASSERT_NEAR(v0, p.max_linear_speed, 1e-12);
  c.stop();
  EXPECT_TRUE(c.stopping());
  int k = 0;
  Vector6d nan_wrench = Vector6d::Constant(kNaN);
  for (; !c.at_rest() && k < 10000; ++k) {
    const Vector6d V0 = c.reference().twist;
    // The input is ignored while stopping, even when it is garbage (the fault that stopped us).
    ASSERT_EQ(c.update(k % 2 ? w : nan_wrench, 0.002), Status::kOk);
    const Vector6d dV = c.reference().twist - V0;
    ASSERT_LE(dV.head<3>().norm(), p.max_linear_acceleration * 0.002 * (1 + 1e-12));
    ASSERT_LE(dV.tail<3>().norm(), p.max_angular_acceleration * 0.002 * (1 + 1e-12));
    ASSERT_LE(c.reference().twist.head<3>().norm(), V0.head<3>().norm());
  }
  // Straight to zero at the limit: v0/a_max = 0.25 s = 125 steps (+1 for rounding).
  EXPECT_LE(k, 126);
  EXPECT_GE(k, 125);
  const AdmittanceReference held = c.reference();
  for (int j = 0; j < 1000; ++j) ASSERT_EQ(c.update(w, 0.002), Status::kOk);
  EXPECT_TRUE(same_bits(c.reference().p_base_ref, held.p_base_ref));
  EXPECT_TRUE(same_bits(c.reference().q_base_ref, held.q_base_ref));
  c.resume();
  ASSERT_EQ(c.update(w, 0.002), Status::kOk);
  EXPECT_FALSE(c.at_rest());
  c.stop();
  ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);  // reset clears the stop
  EXPECT_FALSE(c.stopping());
}

TEST(AdmittanceController, BadInputLeavesTheStateUntouched) {
  AdmittanceController c{AdmittanceControllerParams{}};
  ASSERT_EQ(c.reset(some_pose()), Status::kInitialized);
  const Vector6d w = (Vector6d() << 20, 10, -5, 1, -1, 0.5).finished();
  for (int k = 0; k < 100; ++k) ASSERT_EQ(c.update(w, 0.002), Status::kOk);
  const AdmittanceReference before = c.reference();
  for (int i = 0; i < 6; ++i)
    for (double bad : {kNaN, kInf, -kInf}) {
      Vector6d b = w;
      b(i) = bad;
      EXPECT_EQ(c.update(b, 0.002), Status::kNonFinite);
      EXPECT_EQ(c.update(b, some_pose().q, 0.002), Status::kNonFinite);
    }
  EXPECT_EQ(c.update(w, kNaN), Status::kNonFinite);
  EXPECT_EQ(c.update(w, kInf), Status::kNonFinite);
  EXPECT_EQ(c.update(w, 0.0), Status::kTimeNotIncreasing);
  EXPECT_EQ(c.update(w, -0.002), Status::kTimeNotIncreasing);
  EXPECT_EQ(c.update(w, Eigen::Quaterniond(kNaN, 0, 0, 0), 0.002), Status::kNonFinite);
  EXPECT_EQ(c.update(w, Eigen::Quaterniond(2, 0, 0, 0), 0.002), Status::kBadQuaternion);
  EXPECT_EQ(c.reset(pose(Eigen::Vector3d(kNaN, 0, 0), Eigen::Quaterniond::Identity())),
            Status::kNonFinite);
  EXPECT_EQ(c.reset(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(0.5, 0, 0, 0))),
            Status::kBadQuaternion);
  expect_same(c.reference(), before);
  c.stop();
  EXPECT_EQ(c.update(w, -1.0), Status::kTimeNotIncreasing);  // Δt is checked while stopping
  EXPECT_EQ(c.update(w, kNaN), Status::kNonFinite);
  AdmittanceReference stopped = before;
  stopped.stopping = true;
  expect_same(c.reference(), stopped);
}

TEST(AdmittanceController, UpdateIsNoexceptAndAllocatesNothing) {
  sim::RandomStream rng(9);
  AdmittanceControllerParams p;
  p.inertia = random_spd(rng, 0.5, 5.0);
  p.damping = random_spd(rng, 2.0, 20.0);
  p.axis_enabled = {true, true, true, true, true, false};
  p.workspace_min = Eigen::Vector3d::Constant(-0.05);
  p.workspace_max = Eigen::Vector3d::Constant(0.05);
  AdmittanceController c(p);
  const Vector6d w = (Vector6d() << 20, 10, -5, 1, -1, 0.5).finished();
  const Eigen::Quaterniond q = some_pose().q;
  static_assert(noexcept(c.update(w, 0.002)));
  static_assert(noexcept(c.update(w, q, 0.002)));
  const Pose origin;
  static_assert(noexcept(c.reset(origin)));
  static_assert(noexcept(c.stop()));
  static_assert(noexcept(c.resume()));
  int ok = 0;
  test::AllocationCounter counter;
  ok += c.reset(origin) == Status::kInitialized;
  for (int k = 0; k < 2000; ++k) {
    ok += c.update(w, 0.002) == Status::kOk;
    ok += c.update(-w, q, 0.002) == Status::kOk;
  }
  c.stop();
  for (int k = 0; k < 200; ++k) ok += c.update(w, 0.002) == Status::kOk;
  c.resume();
  ok += c.update(Vector6d::Constant(kNaN), 0.002) == Status::kNonFinite;
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(ok, 1 + 4000 + 200 + 1);
}

}  // namespace
}  // namespace loadcomp::control
