#pragma once
/// @file The `--json` summaries of replay, identify, identify-servo, rt-check and demo: one JSON object on
/// stdout, SI units (the keys say which: `_s` seconds, `_us` microseconds), arrays in the text
/// summaries' order. apps/loadcomp/README.md lists the keys.

#include <ostream>
#include <string>

#include "loadcomp/demo/report.hpp"
#include "loadcomp/identification/log_identification.hpp"
#include "loadcomp/identification/servo_identification.hpp"
#include "loadcomp/io/replay.hpp"
#include "loadcomp/sim/rt_check.hpp"

namespace loadcomp::cli {

void write_json(const io::ReplayReport& report, std::ostream& out);
/// out_path: where the load section was written, empty when it was not.
void write_json(const identification::IdentifyReport& report, const std::string& out_path,
                std::ostream& out);
/// out_path: where the differentiator section was written, empty when it was not.
void write_json(const identification::ServoFitReport& report, const std::string& out_path,
                std::ostream& out);
void write_json(const sim::RtCheckReport& report, std::ostream& out);
void write_json(const demo::ReportResult& result, std::ostream& out);

}  // namespace loadcomp::cli
