#pragma once
// A fixed CPU workload timed in the benchmark's own process, so that a benchmark's time can be
// tracked as a ratio to it (scripts/bench-compare): a slower or busier machine slows both, and
// the ratio moves only when the code does. Half a dependent floating-point chain (latency bound,
// like a solver's row updates), half a pass over 8 MiB (memory bound, like a frame readback).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <vector>

namespace formsim::bench {

// This process's CPU seconds (all its threads).
inline double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One round of the workload; returns a value so that it cannot be optimised away.
inline double calibration_round(std::vector<double>& buffer) {
  double x = 1.0, y = 0.5;
  for (int i = 0; i < 2'000'000; ++i) {  // ~4 ns per iteration: two dependent multiply-adds
    x = x * 0.999999 + y * 1e-6;
    y = y * 0.999998 + x * 2e-6;
  }
  double sum = 0.0;
  for (double v : buffer) sum += v;
  buffer[static_cast<std::size_t>(x * 1e3) % buffer.size()] += 1.0;
  return x + y + sum;
}

// The median CPU nanoseconds of one round over `rounds` rounds.
inline double calibration_ns(int rounds = 9) {
  std::vector<double> buffer(1 << 20, 1.0);  // 8 MiB
  std::vector<double> t;
  volatile double sink = 0.0;
  sink = sink + calibration_round(buffer);  // warm the buffer
  for (int k = 0; k < rounds; ++k) {
    const double t0 = process_cpu_s();
    sink = sink + calibration_round(buffer);
    t.push_back(1e9 * (process_cpu_s() - t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace formsim::bench
