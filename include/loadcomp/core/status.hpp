#pragma once
/// @file Result of a real-time update: every block returns one instead of throwing.

#include <string_view>

namespace loadcomp {

enum class Status {
  kOk,                ///< the sample was used
  kInitialized,       ///< the sample (re)started the block; estimates are its priors
  kNonFinite,         ///< an input held NaN or infinity; state untouched
  kBadQuaternion,     ///< quaternion norm off by more than the tolerance; state untouched
  kTimeNotIncreasing, ///< timestamp not after the previous one; state untouched
  kSaturated,         ///< an input reached the sensor's range: used, but the result is unreliable
  kNotAtRest,         ///< a rest was required (offset estimation) and the robot was moving
  kNotReady,          ///< the sample was used, but the block has no valid output yet
};

/// True when the block used the sample.
constexpr bool accepted(Status s) noexcept { return s == Status::kOk || s == Status::kInitialized; }

constexpr std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInitialized: return "initialized";
    case Status::kNonFinite: return "non-finite input";
    case Status::kBadQuaternion: return "quaternion not unit";
    case Status::kTimeNotIncreasing: return "time not increasing";
    case Status::kSaturated: return "sensor saturated";
    case Status::kNotAtRest: return "not at rest";
    case Status::kNotReady: return "not ready";
  }
  return "unknown";
}

}  // namespace loadcomp
