// ctrl_runner.cpp - fixed-rate tick loop (see header).
#include "ctrl_runner.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace slosh {

namespace {
double now_s()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

RunnerStats run_ticks(ClockMode mode, double rate_hz, long max_ticks, const std::function<bool(long)> &tick)
{
    RunnerStats s;
    std::vector<double> us;
    us.reserve(static_cast<size_t>(std::min<long>(max_ticks, 10000000)));
    const long period_ns = static_cast<long>(1e9 / rate_hz + 0.5);
    timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    const double t_start = now_s();
    for (long k = 0; k < max_ticks; ++k) {
        if (mode == ClockMode::WallClock) {
            next.tv_nsec += period_ns;
            while (next.tv_nsec >= 1000000000L) {
                next.tv_nsec -= 1000000000L;
                next.tv_sec += 1;
            }
            while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) != 0) {
            }
        }
        const double t0 = now_s();
        const bool more = tick(k);
        const double t1 = now_s();
        us.push_back((t1 - t0) * 1e6);
        ++s.ticks;
        if (mode == ClockMode::WallClock) {
            const double deadline = static_cast<double>(next.tv_sec) + 1e-9 * static_cast<double>(next.tv_nsec) +
                                    1.0 / rate_hz;
            if (t1 > deadline) ++s.deadline_misses;
        }
        if (!more) {
            s.completed = true;
            break;
        }
    }
    s.wall_s = now_s() - t_start;
    if (!us.empty()) {
        double sum = 0;
        for (double u : us) sum += u;
        s.mean_us = sum / static_cast<double>(us.size());
        std::sort(us.begin(), us.end());
        s.p50_us = us[us.size() / 2];
        s.p99_us = us[std::min(us.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(us.size())))];
        s.max_us = us.back();
    }
    return s;
}

std::string format_stats(const RunnerStats &s, ClockMode mode, double rate_hz)
{
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%s clock at %.0f Hz: %ld ticks in %.3f s wall; compute per tick mean %.2f us, median %.2f us, "
                  "p99 %.2f us, max %.2f us; ",
                  mode == ClockMode::Simulated ? "simulated" : "wall", rate_hz, s.ticks, s.wall_s, s.mean_us, s.p50_us,
                  s.p99_us, s.max_us);
    // On the simulated clock no deadline is timed: a count there would say nothing.
    return buf + (mode == ClockMode::Simulated ? std::string("no deadlines (simulated clock; --realtime times them)")
                                               : "deadline misses " + std::to_string(s.deadline_misses));
}

}  // namespace slosh
