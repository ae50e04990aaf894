// bench_sim.cpp - where the simulation's time goes: the same scenario (the
// tilt paper's straight line, compensated about the pendulum mass) run
//   (1) without messages: the double controller tick, the arm (IK, servo, FK)
//       and the plant (PMSD N = 5, adaptive) called directly, each timed;
//   (2) in one process over memq:// with the controller node's own code
//       (per-tick lockstep, and batches of 100 ticks).
// Prints ticks per wall second; figures, not a test. Over tcpq between
// processes see `slosh sim` (its summary prints ticks/s and round trips).
#include <chrono>
#include <cstdio>
#include <memory>

#include "arm_sim.hpp"
#include "arm_sim_node.hpp"
#include "ctrl_node.h"
#include "liquid_plant.hpp"
#include "node_common.h"

using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void direct(const slosh::SimScenario &s)
{
    auto ctrl = std::make_unique<slosh_ctrl>();
    slosh_ctrl_init(ctrl.get(), &s.ctrl);
    slosh_ctrl_output o;
    slosh_ctrl_rest_output(ctrl.get(), &o);
    slosh::robot::Pose start;
    start.p = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]);
    slosh::sim::ArmSim arm(slosh::robot::SmartSix::standard(), slosh::sim::arm_config(s), start);
    slosh::sim::PlantConfig pc;
    slosh::sim::LiquidPlant plant(pc);
    plant.reset(slosh::sim::tray_kinematics(arm.last().tray, 0));
    const long n = 3000;
    double t_ctrl = 0, t_arm = 0, t_plant = 0;
    size_t next = 0;
    const auto t0 = Clock::now();
    for (long k = 0; k < n; ++k) {
        auto a = Clock::now();
        const slosh_setpoint *sp = nullptr;
        if (next < s.setpoints.size() && s.setpoints[next].tick == k) sp = &s.setpoints[next++].sp;
        slosh_ctrl_step(ctrl.get(), sp, &o);
        auto b = Clock::now();
        slosh::robot::Pose cmd;
        cmd.p = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]);
        cmd.R = Eigen::Quaterniond(o.quat[0], o.quat[1], o.quat[2], o.quat[3]).normalized().toRotationMatrix();
        const auto &tick = arm.step(cmd);
        auto c = Clock::now();
        plant.advance(slosh::sim::tray_kinematics(tick.tray, static_cast<double>(k + 1) * s.ctrl.dt));
        auto d = Clock::now();
        t_ctrl += std::chrono::duration<double>(b - a).count();
        t_arm += std::chrono::duration<double>(c - b).count();
        t_plant += std::chrono::duration<double>(d - c).count();
    }
    const double total = seconds_since(t0);
    std::printf("direct calls (no messages): %8.0f ticks/s   per tick: controller %.2f us, arm %.2f us, plant %.2f us\n",
                static_cast<double>(n) / total, 1e6 * t_ctrl / n, 1e6 * t_arm / n, 1e6 * t_plant / n);
}

void memq(slosh::SimScenario s, int batch)
{
    s.batch = batch;
    lcm_t *lcm = slosh_node_lcm_create("memq://", nullptr, 0);
    slosh_ctrl_node *node = slosh_ctrl_node_create(lcm, 5.0, nullptr, 0);
    const slosh::sim::SimReport r = slosh::sim::run_arm_sim(lcm, nullptr, s, slosh::sim::SimNodeOptions(),
                                                            [&] { slosh_ctrl_node_idle(node, slosh_node_now()); });
    std::printf("memq, one process, batch %3d: %8.0f ticks/s   (%ld ticks, %s)\n", batch, r.ticks_per_second, r.ticks,
                r.failure.empty() ? "ok" : r.failure.c_str());
    slosh_ctrl_node_destroy(node);
    lcm_destroy(lcm);
}

}  // namespace

int main()
{
    const slosh::SimScenario s = slosh::tilt_paper_sim_scenario("line", true, true);
    for (int rep = 0; rep < 2; ++rep) {
        direct(s);
        memq(s, 1);
        memq(s, 100);
    }
    return 0;
}
