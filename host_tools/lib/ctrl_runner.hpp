// ctrl_runner.hpp - drives the controller tick at a fixed rate, either on a
// simulated clock (deterministic, as fast as possible) or against the wall
// clock with absolute-deadline sleeps (clock_nanosleep, CLOCK_MONOTONIC,
// TIMER_ABSTIME). Records the compute time of every tick and counts deadline
// misses (a tick that finishes after its period has elapsed).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace slosh {

enum class ClockMode { Simulated, WallClock };

struct RunnerStats {
    long ticks = 0;
    long deadline_misses = 0;
    double mean_us = 0, p50_us = 0, p99_us = 0, max_us = 0;  // compute time per tick
    double wall_s = 0;                                        // elapsed wall time
    bool completed = false;  // tick() returned false; false: stopped at max_ticks
};

// Calls tick(k) for k = 0, 1, ... at rate_hz until it returns false
// (completed) or max_ticks ticks have run (not completed: the caller's run
// did not finish).
RunnerStats run_ticks(ClockMode mode, double rate_hz, long max_ticks, const std::function<bool(long)> &tick);

std::string format_stats(const RunnerStats &s, ClockMode mode, double rate_hz);

}  // namespace slosh
