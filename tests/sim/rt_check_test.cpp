// sim::run_rt_check on a short loop: every cycle is counted, the pipeline starts on the simulated
// stream without a fault, the percentiles are ordered; invalid options are named. (Timing values
// depend on the machine and are not checked.)

#include "loadcomp/sim/rt_check.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "loadcomp/io/config.hpp"

namespace loadcomp::sim {
namespace {

void expect_ordered(const Percentiles& p) {
  EXPECT_GE(p.p50, 0.0);
  EXPECT_LE(p.p50, p.p90);
  EXPECT_LE(p.p90, p.p99);
  EXPECT_LE(p.p99, p.p999);
  EXPECT_LE(p.p999, p.max);
}

TEST(RtCheck, ShortLoopStartsThePipelineWithoutFaults) {
  RtCheckOptions options;
  options.rate = 500.0;
  options.seconds = 1.0;  // the offset window (0.5 s) and the start-up fit in it
  options.pipeline = io::Config{}.pipeline_params();  // the default configuration's load
  const RtCheckReport report = run_rt_check(options);
  EXPECT_EQ(report.cycles, 500);
  EXPECT_TRUE(report.ready);
  EXPECT_EQ(report.fault_cycles, 0);
  EXPECT_GE(report.overruns, 0);
  EXPECT_GT(report.cycle_time.max, 0.0);
  expect_ordered(report.cycle_time);
  expect_ordered(report.wakeup_jitter);
  std::ostringstream text;
  print_rt_check_report(report, text);
  EXPECT_EQ(text.str().rfind("rt-check: 500 Hz, 500 cycles (1 s), simulated hand guiding\n", 0), 0u)
      << text.str();
}

TEST(RtCheck, InvalidOptionsAreNamed) {
  for (const auto& [field, options] :
       {std::pair{std::string("rate"), RtCheckOptions{0.0, 1.0, 80, {}}},
        std::pair{std::string("seconds"), RtCheckOptions{500.0, -1.0, 80, {}}},
        std::pair{std::string("priority"), RtCheckOptions{500.0, 1.0, 0, {}}}}) {
    try {
      options.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace loadcomp::sim
