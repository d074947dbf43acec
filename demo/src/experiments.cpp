#include "loadcomp/demo/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "loadcomp/baseline/fir_filter.hpp"
#include "loadcomp/baseline/kdl_differentiator.hpp"
#include "loadcomp/baseline/remez.hpp"
#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/contact/dead_zone.hpp"
#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/identification/batch_identification.hpp"
#include "loadcomp/identification/excitation.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/sim/scenario.hpp"

namespace loadcomp::demo {

namespace {

constexpr const char* kAxes[] = {"fx", "fy", "fz", "tx", "ty", "tz"};
constexpr const char* kXyz[] = {"x", "y", "z"};

std::vector<std::string> names(const std::string& prefix, const char* const* axes, int n) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(prefix + axes[i]);
  return out;
}
void append(std::vector<std::string>& to, const std::vector<std::string>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

std::string path_in(const ExperimentContext& ctx, const std::string& file) {
  return (std::filesystem::path(ctx.out_dir) / file).string();
}

/// Runs the loop to the end, printing the percentage of steps done at every quarter.
const std::vector<sim::StepRecord>& run_with_progress(sim::ClosedLoop& loop,
                                                      const ExperimentContext& ctx) {
  const int total = loop.steps();
  int next_quarter = 1;
  if (ctx.progress)
    *ctx.progress << "      " << total << " steps at " << loop.params().rate << " Hz:" << std::flush;
  for (int k = 1; loop.step(); ++k) {
    if (ctx.progress && 4 * k >= next_quarter * total) {
      *ctx.progress << " " << 25 * next_quarter << "%" << std::flush;
      ++next_quarter;
    }
  }
  if (ctx.progress) *ctx.progress << "\n" << std::flush;
  return loop.log();
}

/// A built-in scenario with the paper's settings (Sec. V), those of config/paper.yaml: its
/// filters (PoseDifferentiatorParams::with_model(paper)) and its contact chain and threshold
/// (ContactEstimatorParams::with_paper_chain()).
sim::Scenario scenario(const std::string& name, const ExperimentContext& ctx, double quick_duration) {
  sim::Scenario s = sim::builtin_scenario(name);
  control::PipelineParams& pipeline = s.loop.pipeline;
  pipeline.differentiator =
      pipeline.differentiator.with_model(estimation::DifferentiatorModel::kPaper);
  pipeline.contact = pipeline.contact.with_paper_chain();
  if (ctx.quick) s.loop.duration = std::min(s.loop.duration, quick_duration);
  if (ctx.progress) *ctx.progress << "      scenario " << s.name << ": " << s.description << "\n";
  return s;
}

}  // namespace

double Residual::force_rms() const { return rms.head<3>().maxCoeff(); }
double Residual::force_peak() const { return peak.head<3>().maxCoeff(); }
double Residual::torque_rms() const { return rms.tail<3>().maxCoeff(); }
double Residual::torque_peak() const { return peak.tail<3>().maxCoeff(); }

double FreeMotion::model_ratio(std::size_t i) const {
  const Residual& r = model_residuals.at(i);
  return std::max(r.force_rms() / residual.force_rms(), r.torque_rms() / residual.torque_rms());
}

// ---------------------------------------------------------------------------------------------

EstimatorComparison run_estimator_comparison(const ExperimentContext& ctx) {
  const sim::Scenario sc = scenario("estimator_comparison", ctx, 8.0);
  sim::ClosedLoop loop = sim::make_closed_loop(sc);
  const auto& log = run_with_progress(loop, ctx);

  // The baseline sees the same noisy poses as the pipeline: a twin of the robot with the same
  // parameters and seed draws the same noise when it is moved along the same truth.
  sim::Robot twin(sc.loop.robot);
  baseline::KdlDifferentiatorParams kp;
  kp.flange_to_sensor = sc.loop.robot.flange_to_sensor;
  baseline::KdlDifferentiator kdl(kp);
  baseline::FirFilter<12> fir(baseline::paper_baseline_fir());

  EstimatorComparison out;
  const double dt = 1.0 / sc.loop.rate;
  out.fir_delay = fir.group_delay(sc.loop.rate);
  out.duration = log.empty() ? 0.0 : log.back().t;
  // Scored after the script's start (its velocity jumps there) plus 1.5 s of convergence.
  out.score_from = sc.loop.script_delay + 1.5;
  out.csv = path_in(ctx, "estimator_comparison.csv");

  std::vector<std::string> cols{"t"};
  for (const char* q : {"w", "dw", "a"})
    for (const char* who : {"true_", "kf_", "diff_", "fir_"}) append(cols, names(std::string(who) + q, kXyz, 3));
  cols.push_back("scored");  // 1 on the rows the scores cover
  io::CsvWriter csv(out.csv, cols);

  // [quantity][estimator or truth (3)] per row.
  std::array<std::array<std::vector<Eigen::Vector3d>, 4>, 3> series;
  for (auto& q : series)
    for (auto& s : q) s.reserve(log.size());
  std::size_t first = log.size();
  for (const sim::StepRecord& r : log) {
    trajectory::TrajectoryPoint truth = r.truth;
    twin.set_motion(truth);
    kdl.update(twin.measure(r.t));
    const baseline::KdlDerivatives& d = kdl.estimate();
    Eigen::Matrix<double, 12, 1> u;
    u << d.a_base_sensor, d.omega_sensor, d.domega_sensor, Eigen::Vector3d::Zero();
    const Eigen::Matrix<double, 12, 1> y = fir.step(u);
    const std::array<std::array<Eigen::Vector3d, 4>, 3> row = {{
        {r.estimate.a_base_sensor, d.a_base_sensor, y.segment<3>(0), r.truth.a_base},
        {r.estimate.omega_sensor, d.omega_sensor, y.segment<3>(3), r.truth.omega_body},
        {r.estimate.domega_sensor, d.domega_sensor, y.segment<3>(6), r.truth.domega_body},
    }};
    for (std::size_t q = 0; q < 3; ++q)
      for (std::size_t e = 0; e < 4; ++e) series[q][e].push_back(row[q][e]);
    if (first == log.size() && r.t >= out.score_from) first = series[0][0].size() - 1;
    csv.number(r.t);
    for (const std::size_t q : {std::size_t{1}, std::size_t{2}, std::size_t{0}})
      for (const std::size_t e : {std::size_t{3}, std::size_t{0}, std::size_t{1}, std::size_t{2}})
        csv.numbers(row[q][e]);
    // score_lag's span: from score_from (and max_lag = 60 rows in) to max_lead = 5 rows before the end.
    const std::size_t k = series[0][0].size() - 1;
    csv.number(r.t >= out.score_from && k >= 61 && k + 5 < log.size() ? 1.0 : 0.0);
    csv.end_row();
  }
  csv.close();
  if (first + 100 >= log.size()) throw std::runtime_error("estimator_comparison: too short to score");
  first = std::max<std::size_t>(first, 61);
  out.rows = log.size() - first;
  for (std::size_t q = 0; q < 3; ++q) {
    double sum = 0.0;
    for (std::size_t k = first; k < log.size(); ++k) sum += series[q][3][k].squaredNorm();
    out.truth_rms[q] = std::sqrt(sum / static_cast<double>(out.rows));
    for (std::size_t e = 0; e < 3; ++e) out.score[q][e] = score_lag(series[q][e], series[q][3], first, dt);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

Identification run_identification(const ExperimentContext& ctx) {
  constexpr double kRate = 500.0;
  identification::ExcitationParams ep;
  if (ctx.quick) ep.duration = 12.0;
  if (ctx.progress)
    *ctx.progress << "      excitation: " << ep.duration << " s, " << ep.candidates
                  << " candidate trajectories\n" << std::flush;
  const identification::ExcitationTrajectory traj(ep);

  Identification out;
  out.truth = sim::aluminium_cylinder();
  out.offset_truth << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
  out.duration = traj.duration();
  sim::FtSensorParams sp;  // ATI Mini45 noise and quantisation
  sp.offset = out.offset_truth;
  sp.seed = 21;
  sim::FtSensor sensor(sp, out.truth);
  sim::PoseNoise noise(1e-5, 1e-5, 22);  // the robot's: 10 µm, 1e-5 rad

  std::vector<estimation::FlangePoseSample> poses;
  std::vector<Vector6d> readings;
  std::vector<trajectory::TrajectoryPoint> truth;
  const int n = static_cast<int>(traj.duration() * kRate);
  for (int k = 0; k <= n; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k / kRate);
    truth.push_back(x);
    poses.push_back({x.t, noise.position(x.p_base), noise.orientation(x.q_base)});
    readings.push_back(sensor.read(x));
  }
  if (ctx.progress) *ctx.progress << "      " << poses.size() << " samples; RTS smoother, batch fit\n" << std::flush;
  estimation::PoseDifferentiatorParams dp;
  dp.nominal_dt = 1.0 / kRate;
  const estimation::PoseDerivativeTrack track = estimation::smooth_pose_derivatives(poses, dp);
  identification::IdentificationParams ip;
  identification::BatchIdentification id(ip);
  for (std::size_t k = 0; k < readings.size(); ++k)
    if (accepted(track.status[k])) id.add(load::to_sensor_motion(track.estimates[k], sp.g_base), readings[k]);
  const identification::IdentificationResult r = id.solve();

  out.status = identification::to_string(r.status);
  out.identified = r.status == identification::IdentificationStatus::kOk ? r.load : out.truth;
  out.phi_std = r.phi_std;
  out.offset = r.offset;
  out.offset_std = r.offset_std;
  out.residual_rms = r.residual_rms;
  out.reading_std = ip.reading_std;
  out.condition_number = r.condition_number;
  out.samples = r.samples;
  out.data_consistent = r.data_consistent;
  if (r.status == identification::IdentificationStatus::kOk) {
    const identification::DerivedStd derived =
        identification::derived_std(r.load.vector(), r.covariance.topLeftCorner<10, 10>());
    out.com_std = derived.com;
    out.inertia_com_std = derived.inertia_com;
    out.mass_error = std::abs(r.load.mass() - out.truth.mass()) / out.truth.mass();
    out.com_error = (r.load.com() - out.truth.com()).norm();
    out.inertia_error = (r.load.inertia_com() - out.truth.inertia_com()).norm() /
                        out.truth.inertia_com().norm();
  } else {
    out.mass_error = out.com_error = out.inertia_error = 1.0;
  }

  // The data set: the smoothed motion next to the truth, and the reading.
  out.csv = path_in(ctx, "identification.csv");
  std::vector<std::string> cols{"t"};
  append(cols, names("true_dw", kXyz, 3));
  append(cols, names("smoothed_dw", kXyz, 3));
  append(cols, names("reading_", kAxes, 6));
  io::CsvWriter csv(out.csv, cols);
  for (std::size_t k = 0; k < readings.size(); k += 5) {  // 100 Hz is plenty for a plot
    csv.number(truth[k].t);
    csv.numbers(truth[k].domega_body);
    csv.numbers(track.estimates[k].domega_sensor);
    csv.numbers(readings[k]);
    csv.end_row();
  }
  csv.close();
  return out;
}

// ---------------------------------------------------------------------------------------------

FreeMotion run_free_motion(const ExperimentContext& ctx,
                           const std::vector<load::InertialParameters>& models) {
  sim::Scenario sc = scenario("free_motion", ctx, 14.0);
  sc.loop.imu.enabled = true;  // recorded for Fig. 5, not fused (its own random stream)
  sim::ClosedLoop loop = sim::make_closed_loop(sc);
  const auto& log = run_with_progress(loop, ctx);

  std::vector<contact::ContactEstimator> replays;
  for (const load::InertialParameters& m : models) {
    contact::ContactEstimatorParams p = loop.pipeline().params().contact;
    p.compensation.load = m;
    replays.emplace_back(p);
  }
  FreeMotion out;
  out.model_residuals.resize(models.size());
  RmsPeak<6> residual;
  std::vector<RmsPeak<6>> model_residuals(models.size());
  out.csv = path_in(ctx, "free_motion.csv");
  std::vector<std::string> cols{"t", "speed", "acceleration"};
  append(cols, names("measured_", kAxes, 6));
  append(cols, names("contact_", kAxes, 6));
  append(cols, names("human_", kAxes, 6));
  for (std::size_t i = 0; i < models.size(); ++i)
    append(cols, names("model" + std::to_string(i) + "_", kAxes, 6));
  append(cols, names("gyro_", kXyz, 3));
  append(cols, names("omega_", kXyz, 3));
  append(cols, names("true_omega_", kXyz, 3));
  io::CsvWriter csv(out.csv, cols);
  RmsPeak<3> filter_omega, gyro_omega, filter_vs_gyro;

  const Vector6d offset_truth = sc.loop.sensor.offset;
  bool ready = false;
  for (const sim::StepRecord& r : log) {
    for (auto& ce : replays) ce.update(r.t, r.reading, r.estimate);
    if (r.contact.offset_ready && !ready) out.offset_time = r.t, ready = true;
    out.peak_speed = std::max(out.peak_speed, r.truth.v_base.norm());
    out.peak_acceleration = std::max(out.peak_acceleration, r.truth.a_base.norm());
    const Vector6d measured = r.reading - offset_truth;
    csv.number(r.t);
    csv.number(r.truth.v_base.norm());
    csv.number(r.truth.a_base.norm());
    csv.numbers(measured);
    csv.numbers(r.contact.contact);
    csv.numbers(r.contact.human);
    for (const auto& ce : replays) csv.numbers(ce.estimate().contact);
    // The IMU sits at the sensor origin in sensor axes: its gyro reads ω_sensor + bias + noise.
    const Eigen::Vector3d& gyro = r.imu.gyro_imu;
    csv.numbers(gyro);
    csv.numbers(r.estimate.omega_sensor);
    csv.numbers(r.truth.omega_body);
    csv.end_row();
    if (r.t >= 1.5) {  // after the filters' start
      filter_omega.add(r.estimate.omega_sensor - r.truth.omega_body);
      gyro_omega.add(gyro - r.truth.omega_body);
      filter_vs_gyro.add(r.estimate.omega_sensor - gyro);
    }
    if (!r.contact.offset_ready || r.t < sc.loop.script_delay) continue;
    ++out.rows;
    for (std::size_t i = 0; i < 6; ++i)
      out.measured_peak[i] = std::max(out.measured_peak[i], std::abs(measured(static_cast<Eigen::Index>(i))));
    out.false_detections += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    residual.add(r.contact.contact - r.human);
    for (std::size_t i = 0; i < replays.size(); ++i)
      if (replays[i].estimate().offset_ready)
        model_residuals[i].add(replays[i].estimate().contact - r.human);
  }
  csv.close();
  out.residual = Residual::of(residual);
  for (std::size_t i = 0; i < models.size(); ++i)
    out.model_residuals[i] = Residual::of(model_residuals[i]);
  out.filter_omega_rms = filter_omega.rms().norm();
  out.gyro_omega_rms = gyro_omega.rms().norm();
  out.filter_vs_gyro_rms = filter_vs_gyro.rms().norm();
  return out;
}

// ---------------------------------------------------------------------------------------------

Thresholds run_thresholds(const ExperimentContext& ctx) {
  const sim::Scenario sc = scenario("thresholds", ctx, 14.0);
  sim::ClosedLoop loop = sim::make_closed_loop(sc);
  const auto& log = run_with_progress(loop, ctx);
  Thresholds out;
  out.parameter_error = sc.loop.parameter_error;
  out.f_min = loop.pipeline().params().contact.threshold.f_min;
  out.threshold_min.fill(1e300);
  out.csv = path_in(ctx, "thresholds.csv");
  std::vector<std::string> cols{"t"};
  append(cols, names("contact_", kAxes, 6));
  append(cols, names("threshold_", kAxes, 6));
  append(cols, names("fmin_", kAxes, 6));
  io::CsvWriter csv(out.csv, cols);
  for (const sim::StepRecord& r : log) {
    if (!r.contact.offset_ready) continue;
    ++out.rows;
    const Eigen::ArrayXd c = r.contact.contact.cwiseAbs().array();
    out.adaptive_positives += (c > r.contact.threshold.array()).any();
    out.fixed_positives += (c > out.f_min.array()).any();
    out.human_nonzero += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      const auto j = static_cast<Eigen::Index>(i);
      out.contact_peak[i] = std::max(out.contact_peak[i], c(j));
      out.threshold_min[i] = std::min(out.threshold_min[i], r.contact.threshold(j));
      out.threshold_max[i] = std::max(out.threshold_max[i], r.contact.threshold(j));
    }
    csv.number(r.t);
    csv.numbers(r.contact.contact);
    csv.numbers(r.contact.threshold);
    csv.numbers(out.f_min);
    csv.end_row();
  }
  csv.close();
  return out;
}

// ---------------------------------------------------------------------------------------------

HandGuiding run_hand_guiding(const ExperimentContext& ctx) {
  const sim::Scenario sc = scenario("hand_guiding", ctx, 16.0);
  sim::ClosedLoop loop = sim::make_closed_loop(sc);
  const auto& log = run_with_progress(loop, ctx);
  HandGuiding out;
  out.duration = log.empty() ? 0.0 : log.back().t;
  out.csv = path_in(ctx, "hand_guiding.csv");
  std::vector<std::string> cols{"t"};
  append(cols, names("raw_", kAxes, 6));
  append(cols, names("filtered_", kAxes, 6));
  append(cols, names("human_", kAxes, 6));
  append(cols, names("true_", kAxes, 6));
  append(cols, names("ref_p", kXyz, 3));
  append(cols, names("robot_p", kXyz, 3));
  append(cols, names("true_force_base_", kXyz, 3));
  append(cols, names("human_force_base_", kXyz, 3));
  append(cols, {"ref_speed", "faults"});
  io::CsvWriter csv(out.csv, cols);
  const Eigen::Vector3d p0 = log.empty() ? Eigen::Vector3d::Zero() : log.front().reference.p;
  for (const sim::StepRecord& r : log) {
    out.fault_rows += r.faults != 0;
    out.peak_speed = std::max(out.peak_speed, r.reference_twist.head<3>().norm());
    const Eigen::Matrix3d R = r.truth.q_base.toRotationMatrix();
    csv.number(r.t);
    for (const Vector6d* w : {&r.contact.contact, &r.contact.filtered, &r.contact.human, &r.human})
      csv.numbers(*w);
    csv.numbers(r.reference.p - p0);
    csv.numbers(r.truth.p_base - p0);
    csv.numbers(R * r.human.head<3>());
    csv.numbers(R * r.contact.human.head<3>());
    csv.number(r.reference_twist.head<3>().norm());
    csv.number(static_cast<double>(r.faults));
    csv.end_row();
  }
  csv.close();

  // Events in time order: a push is scored until the next event starts.
  const sim::HumanParams& h = sc.loop.human;
  std::vector<double> events;
  for (const sim::Push& p : h.pushes) events.push_back(p.start);
  for (const sim::Impact& i : h.impacts) events.push_back(i.time);
  std::sort(events.begin(), events.end());
  const auto next_event = [&](double t) {
    for (double e : events)
      if (e > t + 1e-9) return e;
    return out.duration + 1.0;
  };
  const auto index_at = [&](double t) {
    return static_cast<std::size_t>(std::clamp(std::lround(t * sc.loop.rate), 0L,
                                               static_cast<long>(log.size()) - 1));
  };
  for (const sim::Push& p : h.pushes) {
    if (p.start > out.duration) continue;
    PushScore s;
    s.start = p.start;
    s.force = p.force_base.norm();
    s.force_base = p.force_base;
    s.detection_delay = s.motion_delay = -1.0;
    const Eigen::Vector3d u = p.force_base.normalized();
    const std::size_t k0 = index_at(p.start), k1 = index_at(next_event(p.start));
    const Eigen::Vector3d p_start = log[k0].reference.p;
    for (std::size_t k = k0; k <= k1 && k < log.size(); ++k) {
      const double moved = (log[k].reference.p - p_start).dot(u);
      s.travel = std::max(s.travel, moved);
      const Eigen::Vector3d input_base = log[k].truth.q_base * log[k].contact.human.head<3>();
      if (s.detection_delay < 0.0 && input_base.dot(u) > HandGuiding::kDetectionForce)
        s.detection_delay = log[k].t - p.start;
      if (s.motion_delay < 0.0 && moved >= HandGuiding::kMotionThreshold)
        s.motion_delay = log[k].t - p.start;
    }
    out.pushes.push_back(s);
  }
  const double mass = loop.pipeline().params().admittance.inertia(0, 0);
  const double damping = loop.pipeline().params().admittance.damping(0, 0);
  for (const sim::Impact& i : h.impacts) {
    if (i.time > out.duration) continue;
    ImpactScore s;
    s.time = i.time;
    s.force = i.force_base.norm();
    const std::size_t k0 = index_at(i.time), k1 = index_at(std::min(i.time + HandGuiding::kImpactWindow, next_event(i.time)));
    const Eigen::Vector3d p_start = log[k0].reference.p;
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero();  // counterfactual
    const double dt = 1.0 / sc.loop.rate;
    for (std::size_t k = k0; k <= k1 && k < log.size(); ++k) {
      const sim::StepRecord& r = log[k];
      Eigen::Vector3d f_sensor;
      for (int j = 0; j < 3; ++j) f_sensor(j) = contact::dead_zone(r.contact.contact(j), r.contact.threshold(j));
      const Eigen::Vector3d a = (r.truth.q_base * f_sensor - damping * v) / mass;
      v += a * dt;
      x += v * dt;
      s.unfiltered_peak_acceleration = std::max(s.unfiltered_peak_acceleration, a.norm());
      s.unfiltered_displacement = std::max(s.unfiltered_displacement, x.norm());
      s.peak_acceleration = std::max(s.peak_acceleration, r.reference_acceleration.head<3>().norm());
      s.raw_peak = std::max(s.raw_peak, log[k].contact.contact.head<3>().norm());
      s.filtered_peak = std::max(s.filtered_peak, log[k].contact.filtered.head<3>().norm());
      s.human_peak = std::max(s.human_peak, log[k].contact.human.head<3>().norm());
      s.displacement = std::max(s.displacement, (log[k].reference.p - p_start).norm());
    }
    out.impacts.push_back(s);
  }
  return out;
}

HeavyPayloads run_heavy_payloads(const ExperimentContext& ctx) {
  struct Variant {
    const char* name;
    const char* key;
    estimation::PoseDifferentiatorParams params;
    bool imu = false;  ///< a simulated IMU on the sensor, fused
  };
  const auto with_imu = [](estimation::PoseDifferentiatorParams p) {
    p.imu.enabled = true;
    return p;
  };
  const auto jerk = [](estimation::AngularFilter filter) {
    estimation::PoseDifferentiatorParams p;
    p.angular.filter = filter;
    p.sigma = estimation::DifferentiatorSigma::kFilter;
    return p;
  };
  sim::RobotParams robot;  // the simulated robot's position loop: critically damped, no delay
  const std::vector<Variant> variants = {
      {"paper/ekf", "paper", estimation::PoseDifferentiatorParams::paper()},
      {"constant_jerk/eskf, sigma filter", "jerk", jerk(estimation::AngularFilter::kEskf)},
      {"constant_jerk/eskf, sigma error (default)", "jerk_error", estimation::PoseDifferentiatorParams{}},
      {"constant_jerk/ukf", "jerk_ukf", jerk(estimation::AngularFilter::kUkf)},
      {"servo model", "servo",
       estimation::PoseDifferentiatorParams::with_servo({true, robot.bandwidth, 1.0, 0.0})},
      {"constant_jerk/eskf + IMU", "jerk_imu", with_imu(jerk(estimation::AngularFilter::kEskf)), true},
      {"servo model + IMU", "servo_imu",
       with_imu(estimation::PoseDifferentiatorParams::with_servo({true, robot.bandwidth, 1.0, 0.0})),
       true}};
  struct Case {
    scenarios::Payload payload;
    bool compliant;
    const char* key;
  };
  scenarios::Payload mounted = scenarios::heavy();
  mounted.name = "25 kg, compliant mount";
  const std::vector<Case> cases = {{scenarios::light(), false, "light"},
                                   {scenarios::heavy(), false, "heavy"},
                                   {mounted, true, "heavy_compliant"}};
  HeavyPayloads out;
  out.csv = path_in(ctx, "heavy_payloads.csv");
  io::CsvWriter csv(out.csv, {"payload_kg", "compliant", "variant", "detection_share",
                              "delay_mean_s", "delay_max_s", "undetected_pushes",
                              "false_positives", "impact_human_n", "residual_rms_n",
                              "exact_residual_rms_n"});
  for (const Case& c : cases) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      sim::ClosedLoopParams p = scenarios::hand_guiding_params(
          c.payload, contact::ContactEstimatorParams{}, 0, variants[v].params);
      p.mount.enabled = c.compliant;
      p.imu.enabled = variants[v].imu;
      HeavyPayloadRow row;
      row.payload = c.payload.name;
      row.differentiator = variants[v].name;
      row.key = std::string(c.key) + "." + variants[v].key;
      sim::ClosedLoop loop(p);
      const std::vector<sim::StepRecord>& log = run_with_progress(loop, ctx);
      scenarios::score_hand_guiding(log, c.payload, row.scores);
      row.scores.offset_refused = scenarios::refused(log);
      p.parameter_error = 0.0;
      sim::ClosedLoop exact_loop(p);
      scenarios::Scores exact_scores;
      scenarios::score_hand_guiding(run_with_progress(exact_loop, ctx), c.payload, exact_scores);
      row.exact_residual = exact_scores.hand_guiding_residual;
      const scenarios::Scores& s = row.scores;
      csv.number(c.payload.load.mass());
      csv.number(c.compliant ? 1.0 : 0.0);
      csv.number(static_cast<double>(v));
      for (const double x : {s.detection_share, s.delay_mean, s.delay_max,
                             static_cast<double>(s.undetected_pushes),
                             static_cast<double>(s.hand_guiding_false), s.impact_leak,
                             s.hand_guiding_residual, row.exact_residual})
        csv.number(x);
      csv.end_row();
      out.rows.push_back(row);
    }
  }
  csv.close();
  return out;
}

}  // namespace loadcomp::demo
