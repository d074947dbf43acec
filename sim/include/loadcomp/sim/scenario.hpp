#pragma once
/// @file Simulation scenarios as YAML (sim/scenarios/*.yaml; reference: the comments in
/// sim/scenarios/hand_guiding.yaml).

#include <memory>
#include <string>
#include <vector>

#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

/// A named, ready-to-run configuration of ClosedLoop.
struct Scenario {
  std::string name;
  std::string description;
  ClosedLoopParams loop;
  std::shared_ptr<const trajectory::Trajectory> trajectory;  ///< the script; required in open loop, else null
};

/// Parses YAML text. Keys left out keep ClosedLoopParams' defaults. Throws
/// std::invalid_argument "source:line: dotted.key: what" for unknown keys, wrong types or
/// sizes, out-of-range numbers; what ClosedLoopParams::validate() rejects is reported as
/// "source: field: what".
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name = "<string>");
/// Reads and parses a file; a missing file also throws std::invalid_argument.
Scenario load_scenario(const std::string& path);

/// The built-in scenarios, embedded at build time from sim/scenarios/*.yaml:
/// estimator_comparison, free_motion, thresholds, hand_guiding.
std::vector<std::string> builtin_scenario_names();
/// The YAML text of a built-in scenario; throws std::invalid_argument for an unknown name.
std::string builtin_scenario_text(const std::string& name);
/// parse_scenario(builtin_scenario_text(name), name + ".yaml").
Scenario builtin_scenario(const std::string& name);

/// ClosedLoop(scenario.loop, scenario.trajectory).
ClosedLoop make_closed_loop(const Scenario& scenario);

}  // namespace loadcomp::sim
