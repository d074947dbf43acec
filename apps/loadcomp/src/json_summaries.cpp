#include "json_summaries.hpp"

#include <array>

#include <Eigen/Core>

#include "contract.hpp"

namespace loadcomp::cli {
namespace {

template <class Derived>
std::span<const double> span_of(const Eigen::DenseBase<Derived>& v) {
  return {v.derived().data(), static_cast<std::size_t>(v.size())};
}

/// xx, xy, xz, yy, yz, zz of a symmetric tensor.
Vector6d upper(const Eigen::Matrix3d& I) {
  Vector6d u;
  u << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return u;
}

void percentiles_us(JsonWriter& json, std::string_view key, const sim::Percentiles& ns) {
  json.begin_object(key)
      .value("p50", ns.p50 * 1e-3)
      .value("p90", ns.p90 * 1e-3)
      .value("p99", ns.p99 * 1e-3)
      .value("p99.9", ns.p999 * 1e-3)
      .value("max", ns.max * 1e-3)
      .end_object();
}

}  // namespace

void write_json(const io::ReplayReport& r, std::ostream& out) {
  JsonWriter json(out);
  json.begin_object()
      .value("command", "replay")
      .value("in", r.in_path)
      .value("out", r.out_path)
      .strings("columns", r.columns)
      .value("measured_rate", r.measured_rate)
      .value("configured_rate", r.configured_rate)
      .value("rate_adapted", r.rate_adapted)
      .value("rows_read", r.rows_read)
      .value("rows_written", r.rows_written)
      .value("rows_rejected", r.rows_rejected())
      .begin_array("rejected");
  for (const io::RejectedRows& rejected : r.rejected)
    json.begin_object()
        .value("reason", rejected.reason)
        .value("count", rejected.count)
        .integers("first_lines", rejected.first_lines)
        .end_object();
  json.end_array()
      .value("pose_rejected_share", r.pose_rejected_share())
      .begin_array("implausible");
  for (const io::ImplausibleRows& implausible : r.implausible)
    json.begin_object()
        .value("what", implausible.what)
        .value("count", implausible.count)
        .value("first_line", implausible.first_line)
        .value("worst", implausible.worst)
        .value("limit", implausible.limit)
        .end_object();
  json.end_array()
      .numbers("restart_times_s", r.restart_times)
      .value("initializations", r.initializations)
      .value("sign_flips", r.sign_flips)
      .value("references", r.references)
      .value("references_ignored", r.references_ignored)
      .value("imu", r.imu)
      .value("imu_from_columns", r.imu_from_columns)
      .value("imu_ignored", r.imu_ignored)
      .value("elapsed_s", r.elapsed)
      .value("step_time_mean_s", r.step_time_mean)
      .value("step_time_max_s", r.step_time_max)
      .value("contact", r.contact);
  if (r.contact) {
    json.value("offset_known", r.offset_known);
    if (r.offset_known) json.value("offset_time_s", r.offset_time).numbers("offset", span_of(r.offset));
    json.value("rows_before_offset", r.rows_before_offset)
        .value("rows_saturated", r.rows_saturated);
  }
  json.end_object().finish();
}

void write_json(const identification::ServoFitReport& r, const std::string& out_path,
                std::ostream& out) {
  JsonWriter json(out);
  json.begin_object().value("command", "identify-servo").value("in", r.in_path);
  if (out_path.empty()) json.null("out"); else json.value("out", out_path);
  json.value("ok", r.ok)
      .value("rows_read", r.rows_read)
      .value("rows_used", r.rows_used)
      .value("t_first_s", r.t_first)
      .value("t_last_s", r.t_last)
      .value("reference_travel_m", r.reference_travel)
      .value("reference_rotation_rad", r.reference_rotation);
  if (r.ok) {
    json.value("natural_frequency_hz", r.fitted.natural_frequency)
        .value("damping_ratio", r.fitted.damping_ratio)
        .value("delay_s", r.fitted.delay)
        .value("position_rms_m", r.position_rms)
        .value("rotation_rms_rad", r.rotation_rms);
  } else {
    json.value("why", r.why);
  }
  json.value("default_position_rms_m", r.default_position_rms)
      .value("default_rotation_rms_rad", r.default_rotation_rms)
      .end_object()
      .finish();
}

void write_json(const identification::IdentifyReport& r, const std::string& out_path,
                std::ostream& out) {
  const identification::IdentificationResult& fit = r.result;
  JsonWriter json(out);
  json.begin_object()
      .value("command", "identify")
      .value("in", r.in_path);
  if (out_path.empty()) json.null("out"); else json.value("out", out_path);
  json.value("ok", r.ok())
      .value("status", identification::to_string(fit.status))
      .value("rows_read", r.rows_read)
      .value("rows_used", r.rows_used)
      .value("rows_rejected", r.rows_rejected)
      .value("rows_saturated", r.rows_saturated)
      .value("t_first_s", r.t_first)
      .value("t_last_s", r.t_last)
      .value("condition_number", fit.condition_number)
      .value("angular_acceleration_rms", fit.angular_acceleration_rms)
      .numbers("reading_std", span_of(r.reading_std))
      .value("reading_std_source", r.reading_std_source)
      .value("variance_factor", fit.variance_factor);
  if (r.ok()) {
    json.value("mass", fit.load.mass())
        .value("mass_std", fit.phi_std(0))
        .numbers("com", span_of(fit.load.com()))
        .numbers("com_std", span_of(r.derived.com))
        .numbers("inertia_com", span_of(upper(fit.load.inertia_com())))
        .numbers("inertia_com_std", span_of(r.derived.inertia_com))
        .numbers("offset", span_of(fit.offset))
        .numbers("offset_std", span_of(fit.offset_std))
        .numbers("residual_rms", span_of(fit.residual_rms))
        .value("data_consistent", fit.data_consistent);
    if (!fit.data_consistent) json.value("consistency", fit.consistency);
  }
  json.end_object().finish();
}

void write_json(const sim::RtCheckReport& r, std::ostream& out) {
  JsonWriter json(out);
  json.begin_object()
      .value("command", "rt-check")
      .value("rate", r.rate)
      .value("cycles", r.cycles)
      .value("sched_fifo", r.sched_fifo)
      .value("priority", r.priority)
      .value("sched_error", r.sched_error)
      .value("memory_locked", r.memory_locked)
      .value("mlock_error", r.mlock_error);
  percentiles_us(json, "cycle_time_us", r.cycle_time);
  percentiles_us(json, "wakeup_jitter_us", r.wakeup_jitter);
  json.value("overruns", r.overruns)
      .value("fault_cycles", r.fault_cycles)
      .value("ready", r.ready)
      .end_object()
      .finish();
}

void write_json(const demo::ReportResult& r, std::ostream& out) {
  JsonWriter json(out);
  json.begin_object()
      .value("command", "demo")
      .value("passed", r.passed())
      .strings("failures", r.failures)
      .value("report_md", r.report_md)
      .value("figures", r.figures);
  if (!r.figures) json.value("figures_note", r.figures_note);
  json.value("elapsed_s", r.elapsed).begin_array("merits");
  for (const demo::FigureOfMerit& merit : r.merits) {
    json.begin_object()
        .value("id", merit.id)
        .value("what", merit.what)
        .value("value", merit.value)
        .value("unit", merit.unit);
    switch (merit.bound) {
      case demo::FigureOfMerit::Bound::kNone: json.null("bound"); break;
      case demo::FigureOfMerit::Bound::kAtMost: json.value("bound", "at_most"); break;
      case demo::FigureOfMerit::Bound::kAtLeast: json.value("bound", "at_least"); break;
    }
    if (merit.bound != demo::FigureOfMerit::Bound::kNone) json.value("limit", merit.limit);
    json.value("ok", merit.ok()).end_object();
  }
  json.end_array().end_object().finish();
}

}  // namespace loadcomp::cli
