// The fixed-rate tick runner (host_tools/lib/ctrl_runner.hpp): on the wall
// clock a tick that finishes after its period is counted as a deadline miss;
// on the simulated clock nothing is timed against a deadline, so nothing is
// counted (what `slosh online` prints without --realtime).
#include <gtest/gtest.h>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "ctrl_runner.hpp"

using namespace slosh;

namespace {
// 50 Hz, 30 ticks; ticks 5, 15 and 25 compute for 30 ms, 1.5 periods, so each
// of them finishes about 10 ms after its deadline.
constexpr double kRate = 50, kPeriod = 1 / kRate;
constexpr long kTicks = 30;
bool overrunning_tick(long k)
{
    if (k % 10 == 5) std::this_thread::sleep_for(std::chrono::milliseconds(30));
    return true;
}
double now_s()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);  // the runner's clock
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

// The runner's count is checked against misses the test times itself, so that
// a loaded machine (where other ticks are late too) cannot make it fail: tick k
// is due by D_k = t0 + (k + 2) P, where t0 is the runner's start, between the
// time before the call and the first tick's start minus one period. A tick
// that returned after the latest possible D_k was late; one that returned
// more than 5 ms before the earliest possible D_k was on time (unless the
// runner was held up for those 5 ms between the tick's return and its reading
// of the clock: on-time ticks here return about 20 ms early).
TEST(CtrlRunner, WallClockCountsInjectedDeadlineMisses)
{
    std::vector<double> start, end;
    const double before = now_s();
    const RunnerStats s = run_ticks(ClockMode::WallClock, kRate, kTicks, [&](long k) {
        start.push_back(now_s());
        const bool more = overrunning_tick(k);
        end.push_back(now_s());
        return more;
    });
    ASSERT_EQ(start.size(), static_cast<size_t>(kTicks));
    long surely_late = 0, maybe_late = 0, injected_late = 0;
    for (long k = 0; k < kTicks; ++k) {
        const double latest_due = start[0] - kPeriod + (k + 2) * kPeriod;
        const double earliest_due = before + (k + 2) * kPeriod;
        if (end[static_cast<size_t>(k)] > latest_due) {
            ++surely_late;
            injected_late += k % 10 == 5;
        }
        maybe_late += end[static_cast<size_t>(k)] > earliest_due - 5e-3;
    }
    const std::string line = format_stats(s, ClockMode::WallClock, kRate);
    std::printf("%s\n(timed by the test: %ld ticks surely late, %ld possibly late, %ld of the 3 overruns)\n",
                line.c_str(), surely_late, maybe_late, injected_late);
    EXPECT_EQ(s.ticks, kTicks);
    EXPECT_GE(s.deadline_misses, surely_late);
    EXPECT_LE(s.deadline_misses, maybe_late);
    EXPECT_EQ(injected_late, 3);  // the injected overruns are misses (10 ms past the deadline)
    EXPECT_GE(s.deadline_misses, 3);
    EXPECT_GE(s.max_us, 30000);
    EXPECT_NE(line.find("deadline misses " + std::to_string(s.deadline_misses)), std::string::npos);
}

TEST(CtrlRunner, SimulatedClockCountsNoMisses)
{
    const RunnerStats s = run_ticks(ClockMode::Simulated, kRate, kTicks, overrunning_tick);
    EXPECT_EQ(s.ticks, kTicks);
    EXPECT_EQ(s.deadline_misses, 0);  // not measured, even with the overruns
    EXPECT_GE(s.max_us, 30000);
}

TEST(CtrlRunner, StopsWhenTheTickSaysSo)
{
    const RunnerStats s = run_ticks(ClockMode::Simulated, 1000, 100, [](long k) { return k < 9; });
    EXPECT_EQ(s.ticks, 10);
}
