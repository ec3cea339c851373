#pragma once
// Wall-clock time of the trial's stages (summary.json's stage_times): the only place the trial
// reads a clock, and nothing it simulates depends on it.
#include <chrono>

namespace formsim::eval {

using StageClock = std::chrono::steady_clock;

inline double seconds_since(StageClock::time_point t0) {
  return std::chrono::duration<double>(StageClock::now() - t0).count();
}

}  // namespace formsim::eval
