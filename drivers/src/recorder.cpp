#include "loadcomp/drivers/recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace loadcomp::drivers {
namespace {

constexpr std::size_t kBufferSize = 1 << 20;
constexpr std::size_t kMaxRowSize = 8192;

constexpr std::string_view kAxes[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
constexpr std::string_view kContactGroups[5] = {"nc", "contact", "filtered", "threshold", "human"};

const char* fault_name(int bit) noexcept {
  switch (1u << bit) {
    case control::kFaultPoseMissing: return "pose missing";
    case control::kFaultPoseStale: return "pose stale";
    case control::kFaultPoseInvalid: return "pose invalid";
    case control::kFaultWrenchMissing: return "no reading (sensor silent, unhealthy or withheld)";
    case control::kFaultWrenchStale: return "reading stale";
    case control::kFaultWrenchInvalid: return "reading invalid";
    case control::kFaultSaturated: return "sensor range reached";
    case control::kFaultTime: return "time not increasing";
    case control::kFaultProgramInvalid: return "programmed motion invalid";
    case control::kFaultImu: return "IMU silent or sample invalid";
    default: return "unknown";
  }
}

const char* link_name(SensorLink link) noexcept {
  switch (link) {
    case SensorLink::kIdle: return "idle";
    case SensorLink::kStarting: return "starting";
    case SensorLink::kStreaming: return "streaming";
    case SensorLink::kSilent: return "silent, requesting the stream again";
    case SensorLink::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace

Recorder::Recorder(SpscQueue<CycleRecord>& queue, RecorderOptions options)
    : queue_(queue),
      options_(std::move(options)),
      buffer_(kBufferSize),
      latency_(kBins + 1, 0),
      processing_(kBins + 1, 0) {
  if (!options_.csv_path.empty()) {
    file_ = std::fopen(options_.csv_path.c_str(), "wb");
    if (file_ == nullptr)
      throw std::runtime_error(options_.csv_path + ": cannot open for writing: " +
                               std::strerror(errno));
    std::string header = "t,px,py,pz,qw,qx,qy,qz";
    auto column = [&header](std::string_view a, std::string_view b = {}) {
      header.append(",").append(a).append(b);
    };
    for (const auto axis : kAxes) column(axis);
    for (const char* name : {"vx", "vy", "vz", "ax", "ay", "az", "wx", "wy", "wz", "dwx", "dwy", "dwz"})
      column(name);
    for (const auto group : kContactGroups)
      for (const auto axis : kAxes) column(group, std::string("_").append(axis));
    column("saturated"), column("offset_ready");
    for (const char* name : {"ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz",
                             "twist_vx", "twist_vy", "twist_vz", "twist_wx", "twist_wy", "twist_wz",
                             "cmd_px", "cmd_py", "cmd_pz", "cmd_qw", "cmd_qx", "cmd_qy", "cmd_qz",
                             "clamped", "wrench_given", "faults", "latched", "ready", "phase",
                             "samples", "health", "sensor_status", "link", "late_replies",
                             "skipped", "wrench_age", "t_received", "latency", "processing"})
      column(name);
    for (const char* pose : {"prog0_", "prog_"})
      for (const char* name : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) column(pose, name);
    header += "\n";
    std::memcpy(buffer_.data(), header.data(), header.size());
    used_ = header.size();
  }
  thread_ = std::thread([this] { loop(); });
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (...) {
  }
}

void Recorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (file_ != nullptr) {
    flush();
    write_error_ = std::fclose(file_) != 0 || write_error_;
    file_ = nullptr;
    if (write_error_) throw std::runtime_error(options_.csv_path + ": write error");
  }
}

void Recorder::loop() {
  CycleRecord r;
  for (;;) {
    bool any = false;
    while (queue_.pop(r)) {
      handle(r);
      any = true;
    }
    if (!any) {
      if (stop_.load()) {
        while (queue_.pop(r)) handle(r);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

LatencySummary Recorder::summarize(const std::vector<std::uint32_t>& h) noexcept {
  LatencySummary s;
  for (const std::uint32_t n : h) s.cycles += n;
  if (s.cycles == 0) return s;
  const std::uint64_t half = (s.cycles + 1) / 2;
  const std::uint64_t p99 = static_cast<std::uint64_t>(std::ceil(0.99 * static_cast<double>(s.cycles)));
  std::uint64_t seen = 0;
  bool have_median = false, have_p99 = false;
  for (std::size_t bin = 0; bin < h.size(); ++bin) {
    if (h[bin] == 0) continue;
    seen += h[bin];
    const double t = (static_cast<double>(bin) + 0.5) * 1e-6;  // bin centre
    if (!have_median && seen >= half) s.median = t, have_median = true;
    if (!have_p99 && seen >= p99) s.p99 = t, have_p99 = true;
    s.max = t;
  }
  return s;
}

void Recorder::handle(const CycleRecord& r) {
  auto bin = [](double seconds) {
    const double us = std::max(0.0, seconds * 1e6);
    return static_cast<std::size_t>(std::min(us, static_cast<double>(kBins)));
  };
  ++latency_[bin(r.t_replied - r.t_received)];
  ++processing_[bin(r.t_replied - r.t_read)];
  if (file_ != nullptr) write_row(r);
  if (options_.console != nullptr) events(r);
  previous_ = r;
  have_previous_ = true;
  ++rows_;
}

void Recorder::flush() {
  if (file_ == nullptr || used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) write_error_ = true;
  used_ = 0;
}

void Recorder::write_row(const CycleRecord& r) {
  if (buffer_.size() - used_ < kMaxRowSize) flush();
  char* p = buffer_.data() + used_;
  char* const end = buffer_.data() + buffer_.size();
  bool first = true;
  auto number = [&](double x) {
    if (!first) *p++ = ',';
    first = false;
    if (std::isnan(x)) {
      std::memcpy(p, "nan", 3);
      p += 3;
      return;
    }
    p = std::to_chars(p, end, x).ptr;
  };
  auto integer = [&](long long x) {
    *p++ = ',';
    p = std::to_chars(p, end, x).ptr;
  };
  auto pose = [&](const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
    for (int i = 0; i < 3; ++i) number(t(i));
    number(q.w()), number(q.x()), number(q.y()), number(q.z());
  };
  auto six = [&](const Vector6d& v) {
    for (int i = 0; i < 6; ++i) number(v(i));
  };
  auto three = [&](const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) number(v(i));
  };
  number(r.t);
  pose(r.pose.p_base_flange, r.pose.q_base_flange);
  if (r.wrench_fresh) six(r.wrench.reading_sensor);
  else six(Vector6d::Constant(std::numeric_limits<double>::quiet_NaN()));
  three(r.estimate.v_base_sensor), three(r.estimate.a_base_sensor);
  three(r.estimate.omega_sensor), three(r.estimate.domega_sensor);
  six(r.contact.nc), six(r.contact.contact), six(r.contact.filtered), six(r.contact.threshold);
  six(r.contact.human);
  integer(r.contact.saturated), integer(r.contact.offset_ready);
  pose(r.base_flange_ref.p, r.base_flange_ref.q);
  six(r.twist);
  pose(r.commanded.p, r.commanded.q);
  integer(r.clamped), integer(r.wrench_given), integer(r.faults), integer(r.latched);
  integer(r.ready), integer(static_cast<int>(r.phase)), integer(r.samples);
  integer(static_cast<int>(r.health)), integer(r.sensor_status), integer(static_cast<int>(r.link));
  integer(r.late_replies), integer(r.skipped);
  number(r.wrench_age), number(r.t_received), number(r.t_replied - r.t_received);
  number(r.t_replied - r.t_read);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Pose none{Eigen::Vector3d::Constant(nan), Eigen::Quaterniond(nan, nan, nan, nan)};
  const Pose& start = r.has_program ? r.program.base_flange_start : none;
  const Pose& now = r.has_program ? r.program.base_flange_now : none;
  pose(start.p, start.q), pose(now.p, now.q);
  *p++ = '\n';
  used_ = static_cast<std::size_t>(p - buffer_.data());
}

void Recorder::events(const CycleRecord& r) {
  std::FILE* out = options_.console;
  const CycleRecord* prev = have_previous_ ? &previous_ : nullptr;
  if (prev == nullptr)
    std::fprintf(out, "[%8.3f] robot: first cycle; holding until the sensor streams and the "
                      "offset is estimated at rest\n", r.t);
  if (prev == nullptr || r.link != prev->link)
    std::fprintf(out, "[%8.3f] sensor: %s\n", r.t, link_name(r.link));
  if (r.contact.offset_ready && (prev == nullptr || !prev->contact.offset_ready))
    std::fprintf(out, "[%8.3f] offset estimated at rest\n", r.t);
  if (r.phase != (prev ? prev->phase : RunPhase::kConnecting)) {
    switch (r.phase) {
      case RunPhase::kRunning: std::fprintf(out, "[%8.3f] motion enabled\n", r.t); break;
      case RunPhase::kStopping:
        std::fprintf(out, "[%8.3f] stopping (%s): decelerating to rest\n", r.t, to_string(r.pending));
        break;
      case RunPhase::kFinishing:
        std::fprintf(out, "[%8.3f] at rest: handing the robot back (stop tag set, or the replies end)\n", r.t);
        break;
      default: break;
    }
  }
  const std::uint32_t new_faults = r.faults & ~(prev ? prev->faults : 0u);
  for (int bit = 0; bit < 32; ++bit)
    if ((new_faults >> bit) & 1u) std::fprintf(out, "[%8.3f] fault: %s\n", r.t, fault_name(bit));
  if (prev != nullptr && prev->latched != r.latched && r.phase == RunPhase::kRunning)
    std::fprintf(out, "[%8.3f] motion %s\n", r.t, r.latched ? "stopped by a fault" : "resumed");
  if (r.clamped && (prev == nullptr || !prev->clamped))
    std::fprintf(out, "[%8.3f] correction clamped at drivers.robot.max_correction\n", r.t);
  if (prev != nullptr && r.late_replies > prev->late_replies && prev->late_replies >= 0)
    std::fprintf(out, "[%8.3f] the robot counted %lld late replies (total %lld)\n", r.t,
                 static_cast<long long>(r.late_replies - prev->late_replies),
                 static_cast<long long>(r.late_replies));
  if (r.skipped > 0)
    std::fprintf(out, "[%8.3f] %u robot cycles not answered\n", r.t, r.skipped);
  if (r.health != ReadingHealth::kOk && (prev == nullptr || prev->health != r.health))
    std::fprintf(out, "[%8.3f] sensor status 0x%08x (%s)\n", r.t, r.sensor_status,
                 r.health == ReadingHealth::kSaturated ? "saturation" : "fault");
  if (r.ready && !have_first_ref_) {
    first_ref_ = r.base_flange_ref.p;
    have_first_ref_ = true;
  }
  if (r.t >= t_status_) {
    t_status_ = r.t + options_.status_period;
    const LatencySummary l = summarize(latency_);
    std::fprintf(out, "[%8.3f] %-9s |f_human| %6.2f N  |p_ref - p_start| %7.1f mm  latency "
                      "median %.0f us, p99 %.0f us\n",
                 r.t, to_string(r.phase), r.contact.human.head<3>().norm(),
                 have_first_ref_ ? 1e3 * (r.base_flange_ref.p - first_ref_).norm() : 0.0,
                 l.median * 1e6, l.p99 * 1e6);
  }
  std::fflush(out);
}

}  // namespace loadcomp::drivers
