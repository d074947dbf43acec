#include "loadcomp/contact/uncertainty_threshold.hpp"

#include <cmath>
#include <cstdio>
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

/// 25 kg, centre of mass 15 cm out along z.
load::InertialParameters heavy() {
  return load::InertialParameters::from_com_inertia(
      25.0, Eigen::Vector3d(0.0, 0.0, 0.15),
      load::InertialParameters::solid_cylinder_inertia(25.0, 0.15, 0.2));
}

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

load::SensorMotion moving() {
  load::SensorMotion m;
  m.a_sensor = Eigen::Vector3d(1.0, -2.0, 0.5);
  m.omega_sensor = Eigen::Vector3d(0.4, 0.3, -1.0);
  m.domega_sensor = Eigen::Vector3d(2.0, -1.0, 3.0);
  m.g_sensor = Eigen::Vector3d(1.0, -2.0, -9.5);
  return m;
}

TEST(UncertaintyThreshold, PaperAtRestOnlyTheLoadParametersCount) {
  const UncertaintyThresholdParams p = UncertaintyThresholdParams::paper();
  EXPECT_EQ(p.f_min, UncertaintyThresholdParams{}.f_min);
  EXPECT_EQ(p.f_min(0), 0.4);
  EXPECT_EQ(p.f_min(3), 0.1);
  const UncertaintyThreshold th(p, cylinder());
  load::SensorMotion rest;
  rest.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Vector6d dF = th.uncertainty(rest, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  // f_z = m·9.81 → Δf_z = 2 % of it; τ_x,y = ∓m c_z·g_y,x = 0 here; f_x,y need ω, ω̇ or a.
  EXPECT_NEAR(dF(2), 0.02 * 1.042 * 9.81, 1e-12);
  EXPECT_NEAR(dF(0), 0.0, 1e-12);
  EXPECT_NEAR(dF.tail<3>().norm(), 0.0, 1e-12);
  EXPECT_NEAR((th.threshold(dF) - dF - p.f_min).norm(), 0.0, 1e-15);
  // Tilted 90° about x: gravity along −y in sensor axes gives a torque uncertainty 2 %·m c_z g.
  rest.g_sensor = Eigen::Vector3d(0, 9.81, 0);
  const Vector6d dG = th.uncertainty(rest, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  EXPECT_NEAR(dG(3), 0.02 * 1.042 * 0.038 * 9.81, 1e-12);
}

TEST(UncertaintyThreshold, PaperIsEq31SumOfSquares) {
  UncertaintyThresholdParams p = UncertaintyThresholdParams::paper();
  p.load_relative = 0.0;
  p.load_absolute.setZero();
  p.load_absolute(load::InertialParameters::kMass) = 0.01;
  const load::InertialParameters L = cylinder();
  UncertaintyThreshold th(p, L);
  th.set_reference(Eigen::Vector3d(0, 0, -9.81), Vector6d::Constant(1.0));  // ignored by the paper's
  const load::SensorMotion m = moving();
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
  UncertaintyThresholdParams p = UncertaintyThresholdParams::paper();
  p.load_relative = 0.0;
  const UncertaintyThreshold th(p, cylinder());
  load::SensorMotion m;
  m.g_sensor = Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d sa_base(0.01, 0.05, 0.2);  // very anisotropic base-axis σ
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const Vector6d dF = th.uncertainty(m, R, sa_base, kZero, kZero);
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
  const Vector6d dI = th.uncertainty(m, Eigen::Matrix3d::Identity(), sa_base, kZero, kZero);
  EXPECT_NEAR(dI(0), 1.042 * 2 * sa_base(0), 1e-12);
  EXPECT_NEAR(dI(2), 1.042 * 2 * sa_base(2), 1e-12);
}

TEST(UncertaintyThreshold, OrientationTermIsTheTiltOfGravityAndAcceleration) {
  // Finite differences: the true orientation R̂·Exp(δθ) sees a_s = Exp(δθ)ᵀ·R̂ᵀa_base and
  // g_s = Exp(δθ)ᵀ·R̂ᵀg_base; ω, ω̇ (body axes) do not change.
  UncertaintyThresholdParams p = UncertaintyThresholdParams::paper();
  p.load_relative = 0.0;
  p.orientation_std = 1e-3;
  p.confidence = 3.0;
  const load::InertialParameters L = heavy();
  const UncertaintyThreshold th(p, L);
  const load::SensorMotion m = moving();
  const double h = 1e-6;
  Eigen::Matrix<double, 6, 3> J_theta;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Matrix3d E = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(j)).toRotationMatrix();
    load::SensorMotion plus = m, minus = m;
    plus.a_sensor = E.transpose() * m.a_sensor;
    plus.g_sensor = E.transpose() * m.g_sensor;
    minus.a_sensor = E * m.a_sensor;
    minus.g_sensor = E * m.g_sensor;
    J_theta.col(j) = (load::non_contact_wrench(plus, L.vector()) -
                      load::non_contact_wrench(minus, L.vector())) / (2 * h);
  }
  const ThresholdTerms t = th.terms(m, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(t.orientation(i), 3.0 * 1e-3 * J_theta.row(i).norm(), 1e-7 * (1 + t.orientation(i))) << i;
  EXPECT_EQ(t.motion.norm(), 0.0);
  EXPECT_EQ(t.load.norm(), 0.0);
}

TEST(UncertaintyThreshold, LoadErrorCountsFromTheOffsetPose) {
  // An offset estimated at rest at g_ref holds V_s(0, 0, 0, g_ref)·(Φ − Φ̂); what is left in the
  // contact estimate at another motion is (V_s(motion) − V_s(0, 0, 0, g_ref))·(Φ − Φ̂).
  UncertaintyThresholdParams p;
  p.sensor_noise_std.setZero();
  p.orientation_std = 0.0;
  const load::InertialParameters L = heavy();
  UncertaintyThreshold th(p, L);
  const Eigen::Vector3d g_ref(0, 0, -9.81);
  load::SensorMotion rest;
  rest.g_sensor = g_ref;
  const ThresholdTerms whole = th.terms(rest, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  EXPECT_NEAR(whole.load(2), 0.02 * 25.0 * 9.81, 1e-9);  // no reference yet: Eq. 31
  th.set_reference(g_ref, Vector6d::Constant(0.01));
  EXPECT_TRUE(th.has_reference());
  const ThresholdTerms at_ref = th.terms(rest, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  EXPECT_NEAR(at_ref.load.norm(), 0.0, 1e-12);  // the parameter error costs nothing here
  EXPECT_NEAR((at_ref.offset - Vector6d::Constant(0.02)).norm(), 0.0, 1e-15);

  const load::SensorMotion m = moving();
  load::SensorMotion at_ref_motion;
  at_ref_motion.g_sensor = g_ref;
  const load::Regressor dV = load::regressor(m) - load::regressor(at_ref_motion);
  const Vector10d dPhi = 0.02 * L.vector().cwiseAbs();
  const ThresholdTerms t = th.terms(m, Eigen::Matrix3d::Identity(), kZero, kZero, kZero);
  for (int i = 0; i < 6; ++i)  // the default adds the entries' magnitudes
    EXPECT_NEAR(t.load(i), dV.row(i).cwiseAbs().dot(dPhi), 1e-9) << i;

  // A perturbed Φ̂: the contact error of the compensated reading is that difference exactly.
  Vector10d phi_model = L.vector();
  for (int j = 0; j < 10; ++j) phi_model(j) *= (j % 2 == 0) ? 1.02 : 0.98;
  const Vector6d offset_error = load::non_contact_wrench(at_ref_motion, L.vector()) -
                                load::non_contact_wrench(at_ref_motion, phi_model);
  const Vector6d contact_error = load::non_contact_wrench(m, phi_model) -
                                 load::non_contact_wrench(m, L.vector()) + offset_error;
  EXPECT_NEAR((contact_error + dV * (L.vector() - phi_model)).norm(), 0.0, 1e-9);

  th.clear_reference();
  EXPECT_FALSE(th.has_reference());
  EXPECT_NEAR((th.terms(rest, Eigen::Matrix3d::Identity(), kZero, kZero, kZero).load - whole.load).norm(),
              0.0, 1e-15);
}

TEST(UncertaintyThreshold, TermsAddInQuadratureThenScaleAndMargin) {
  // The load's bias adds to the random terms' root (the default); in Eq. 31 all share one root.
  UncertaintyThresholdParams p;
  p.scale << 0.5, 1.0, 2.0, 1.0, 0.7, 3.0;
  UncertaintyThresholdParams q = p;
  q.load_propagation = UncertaintyThresholdParams::Propagation::kQuadrature;
  UncertaintyThreshold th(p, cylinder()), th_q(q, cylinder());
  th.set_reference(Eigen::Vector3d(0, 0, -9.81), Vector6d::Constant(0.005));
  th_q.set_reference(Eigen::Vector3d(0, 0, -9.81), Vector6d::Constant(0.005));
  const load::SensorMotion m = moving();
  const Eigen::Vector3d sa(0.1, 0.2, 0.3), sw(1e-3, 2e-3, 3e-3), sdw(0.1, 0.2, 0.3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const ThresholdTerms t = th.terms(m, R, sa, sw, sdw);
  const ThresholdTerms t_q = th_q.terms(m, R, sa, sw, sdw);
  EXPECT_TRUE(t.load_is_bias);
  EXPECT_FALSE(t_q.load_is_bias);
  EXPECT_NEAR((t.sensor - 2.0 * p.sensor_noise_std).norm(), 0.0, 1e-15);
  const Vector6d random = t.motion.cwiseAbs2() + t.orientation.cwiseAbs2() +
                          t.offset.cwiseAbs2() + t.sensor.cwiseAbs2();
  const Vector6d dF = th.uncertainty(m, R, sa, sw, sdw);
  EXPECT_NEAR((dF - (t.load + random.cwiseSqrt())).norm(), 0.0, 1e-12);
  EXPECT_NEAR((th_q.uncertainty(m, R, sa, sw, sdw) - (random + t_q.load.cwiseAbs2()).cwiseSqrt()).norm(),
              0.0, 1e-12);
  EXPECT_NEAR((t_q.motion - t.motion).norm(), 0.0, 1e-15);  // the random terms are the same
  EXPECT_NEAR((th.threshold(dF) - (p.scale.cwiseProduct(dF) + p.f_min)).norm(), 0.0, 1e-15);
  // The motion term is the paper's Eq. 31 over its first nine variables.
  UncertaintyThresholdParams only_motion = UncertaintyThresholdParams::paper();
  only_motion.load_relative = 0.0;
  const UncertaintyThreshold paper(only_motion, cylinder());
  EXPECT_NEAR((paper.uncertainty(m, R, sa, sw, sdw) - t.motion).norm(), 0.0, 1e-12);
}

TEST(UncertaintyThreshold, LinearPropagationAddsMagnitudes) {
  UncertaintyThresholdParams q;
  q.orientation_std = 1e-3;
  q.load_propagation = UncertaintyThresholdParams::Propagation::kQuadrature;
  UncertaintyThresholdParams l = q;
  l.propagation = UncertaintyThresholdParams::Propagation::kLinear;
  l.load_propagation = UncertaintyThresholdParams::Propagation::kLinear;
  const load::InertialParameters L = heavy();
  UncertaintyThreshold quadrature(q, L), linear(l, L);
  const Eigen::Vector3d g_ref(0, 0, -9.81);
  quadrature.set_reference(g_ref, Vector6d::Constant(0.01));
  linear.set_reference(g_ref, Vector6d::Constant(0.01));
  const load::SensorMotion m = moving();
  const Eigen::Vector3d sa(0.1, 0.2, 0.3), sw(1e-3, 2e-3, 3e-3), sdw(0.1, 0.2, 0.3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const ThresholdTerms tq = quadrature.terms(m, R, sa, sw, sdw);
  const ThresholdTerms tl = linear.terms(m, R, sa, sw, sdw);
  // Independent: each variable's worst-case contribution, one at a time, added up.
  const load::NonContactJacobian J = load::non_contact_jacobian(m, L.vector());
  load::SensorMotion rel = m;
  rel.g_sensor -= g_ref;
  const load::Regressor V = load::regressor(rel);
  const Vector10d dPhi = 0.02 * L.vector().cwiseAbs();
  for (int i = 0; i < 6; ++i) {
    double motion = 0.0, tilt = 0.0, load_term = 0.0;
    for (int b = 0; b < 3; ++b)  // a base-axis error of 2σ moves a_s by Rᵀe_b·2σ
      motion += std::abs((J.block<6, 3>(0, load::kThetaA) * R.transpose().col(b))(i)) * 2 * sa(b);
    for (int j = 0; j < 3; ++j)
      motion += std::abs(J(i, load::kThetaOmega + j)) * 2 * sw(j) + std::abs(J(i, load::kThetaDomega + j)) * 2 * sdw(j);
    const Eigen::Vector3d ag = m.a_sensor - m.g_sensor;
    for (int j = 0; j < 3; ++j)  // ∂F/∂θ_j = J_a·[a − g]×·e_j
      tilt += std::abs((J.block<6, 3>(0, load::kThetaA) * ag.cross(Eigen::Vector3d::Unit(j)))(i)) * 2 * 1e-3;
    for (int j = 0; j < 10; ++j) load_term += std::abs(V(i, j)) * dPhi(j);
    EXPECT_NEAR(tl.motion(i), motion, 1e-9 * (1 + motion)) << i;
    EXPECT_NEAR(tl.orientation(i), tilt, 1e-9 * (1 + tilt)) << i;
    EXPECT_NEAR(tl.load(i), load_term, 1e-9 * (1 + load_term)) << i;
    EXPECT_GE(tl.motion(i), tq.motion(i) - 1e-12);
    EXPECT_GE(tl.load(i), tq.load(i) - 1e-12);
  }
  EXPECT_EQ(tl.sensor, tq.sensor);
  EXPECT_EQ(tl.offset, tq.offset);
}

TEST(UncertaintyThreshold, HeavyPayloadAtRestParameterErrorDominatesTheTilt) {
  // 25 kg tilted 30° at rest with the paper's σ_θ-free threshold and with 1e-4 rad of tilt: the
  // load parameters' 2 % (Eq. 31) dwarf the tilt; measured from the offset's pose they vanish.
  const UncertaintyThresholdParams p;
  UncertaintyThreshold th(p, heavy());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitX()).toRotationMatrix();
  load::SensorMotion rest;
  rest.g_sensor = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
  const ThresholdTerms t = th.terms(rest, R, kZero, kZero, kZero);
  std::printf("25 kg at rest, tilted 30 deg: orientation %.4f %.4f %.4f N, %.5f %.5f %.5f N*m; "
              "load %.3f %.3f %.3f N, %.4f %.4f %.4f N*m\n",
              t.orientation(0), t.orientation(1), t.orientation(2), t.orientation(3),
              t.orientation(4), t.orientation(5), t.load(0), t.load(1), t.load(2), t.load(3),
              t.load(4), t.load(5));
  // ∂f/∂θ = m·[−g_s]×: row i has norm m·√(|g|² − g_i²), the three together m·|g|·√2.
  EXPECT_NEAR(t.orientation.head<3>().norm(), 2.0 * 1e-4 * 25.0 * 9.81 * std::sqrt(2.0), 1e-9);
  EXPECT_GT(t.load.head<3>().maxCoeff(), 50.0 * t.orientation.head<3>().maxCoeff());
  EXPECT_GT(t.load.tail<3>().maxCoeff(), 50.0 * t.orientation.tail<3>().maxCoeff());
  th.set_reference(rest.g_sensor, Vector6d::Zero());
  EXPECT_LT(th.terms(rest, R, kZero, kZero, kZero).load.norm(), 1e-12);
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
  const auto rejects = [](auto change, const char* field) {
    UncertaintyThresholdParams q;
    change(q);
    try {
      UncertaintyThreshold(q, cylinder());
      ADD_FAILURE() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  rejects([](UncertaintyThresholdParams& q) { q.confidence = 0.0; }, "threshold.confidence");
  rejects([](UncertaintyThresholdParams& q) { q.load_relative = -0.02; }, "threshold.load_relative");
  rejects([](UncertaintyThresholdParams& q) { q.sensor_noise_std(4) = -1e-3; }, "threshold.sensor_noise_std");
  rejects([](UncertaintyThresholdParams& q) { q.orientation_std = -1e-4; }, "threshold.orientation_std");
  rejects([](UncertaintyThresholdParams& q) { q.scale(2) = 0.0; }, "threshold.scale");
  rejects([](UncertaintyThresholdParams& q) { q.scale(2) = INFINITY; }, "threshold.scale");
  EXPECT_THROW(UncertaintyThreshold(UncertaintyThresholdParams{}, load::InertialParameters{}),
               std::invalid_argument);

  UncertaintyThreshold th(UncertaintyThresholdParams{}, cylinder());
  const load::SensorMotion m = moving();
  const Eigen::Vector3d s = Eigen::Vector3d::Constant(0.01);
  Vector6d out;
  test::AllocationCounter c;
  th.set_reference(m.g_sensor, Vector6d::Zero());
  out = th.threshold(th.uncertainty(m, Eigen::Matrix3d::Identity(), s, s, s));
  th.clear_reference();
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(out.allFinite());
}

TEST(UncertaintyThreshold, TheLoadTermBoundsALoadOffByItsUncertaintyInEveryEntry) {
  // A load off by ±ΔΦ_j in every entry (every sign pattern, 2¹⁰ of them) on a heavy payload in
  // motion, 40° from the offset's pose: the default load term covers each pattern's error and is
  // reached by one; Eq. 31's quadrature is exceeded by some of them.
  const load::InertialParameters L = heavy();
  UncertaintyThresholdParams p;
  UncertaintyThresholdParams q = p;
  q.load_propagation = UncertaintyThresholdParams::Propagation::kQuadrature;
  UncertaintyThreshold linear(p, L), quadrature(q, L);
  const Eigen::Vector3d g_ref(0, 0, -9.81);
  linear.set_reference(g_ref, Vector6d::Zero());
  quadrature.set_reference(g_ref, Vector6d::Zero());
  load::SensorMotion m = moving();
  m.g_sensor = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix().transpose() * g_ref;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Vector6d bound = linear.terms(m, R, kZero, kZero, kZero).load;
  const Vector6d eq31 = quadrature.terms(m, R, kZero, kZero, kZero).load;
  load::SensorMotion rel = m;
  rel.g_sensor -= g_ref;
  const load::Regressor V = load::regressor(rel);
  Vector6d worst = Vector6d::Zero();
  for (unsigned signs = 0; signs < 1024; ++signs) {
    Vector10d error;
    for (int j = 0; j < 10; ++j) error(j) = ((signs >> j) & 1u ? 1.0 : -1.0) * linear.load_uncertainty()(j);
    worst = worst.cwiseMax((V * error).cwiseAbs());
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(worst(i), bound(i) * (1 + 1e-12)) << i;
    EXPECT_NEAR(worst(i), bound(i), 1e-9 * (1 + bound(i))) << i;  // the bound is reached
  }
  const Vector6d missed = worst - eq31;
  EXPECT_GT(missed.head<3>().maxCoeff(), 0.1);   // N
  EXPECT_GT(missed.tail<3>().maxCoeff(), 0.01);  // N·m
  std::printf("25 kg, 40° from the offset's pose: the worst sign pattern exceeds Eq. 31's load term "
              "by %.3f N and %.3f N·m\n", missed.head<3>().maxCoeff(), missed.tail<3>().maxCoeff());
}

}  // namespace
}  // namespace loadcomp::contact
