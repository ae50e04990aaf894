// bench_robot.cpp - prints inverse-kinematics and forward-motion solves per
// second of the Smart-Six on random reachable poses (figures, not a test).
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "smart_six.hpp"

using namespace slosh::robot;

int main()
{
    SmartSix arm = SmartSix::standard();
    std::mt19937_64 rng(7);
    std::vector<Joints> qs(2000);
    for (Joints &q : qs)
        for (int i = 0; i < 6; ++i) {
            const auto &l = arm.limits()[i];
            const double lo = std::max(l.lo, -3.0), hi = std::min(l.hi, 3.0);
            q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
        }
    std::vector<Pose> poses;
    for (const Joints &q : qs) poses.push_back(arm.forward(q));

    using clock = std::chrono::steady_clock;
    const int reps = 50;
    double sink = 0;
    auto t0 = clock::now();
    for (int r = 0; r < reps; ++r)
        for (size_t i = 0; i < poses.size(); ++i) sink += arm.inverse(poses[i], qs[i]).q[0];
    const double t_ik = std::chrono::duration<double>(clock::now() - t0).count();
    t0 = clock::now();
    for (int r = 0; r < reps; ++r)
        for (size_t i = 0; i < qs.size(); ++i) sink += arm.forward_motion(qs[i], qs[i], qs[i]).a.x();
    const double t_fm = std::chrono::duration<double>(clock::now() - t0).count();
    const double n = static_cast<double>(reps) * static_cast<double>(poses.size());
    std::printf("inverse (nearest of 8 branches): %.0f solves/s (%.2f us each)\n", n / t_ik, 1e6 * t_ik / n);
    std::printf("forward_motion:                  %.0f calls/s (%.2f us each)\n", n / t_fm, 1e6 * t_fm / n);
    std::printf("(checksum %.3f)\n", sink);
    return 0;
}
