// The stage timer every ground method and the runtime share: a stage's wall-clock time in
// milliseconds, as StageTimes and the tables of Chapter 5 give it.
#pragma once

#include <chrono>

namespace vwc::core {

using StageClock = std::chrono::steady_clock;

// Milliseconds from `start` to now.
inline double MsSince(StageClock::time_point start) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - start).count();
}

}  // namespace vwc::core
