// arm_sim_node.hpp - slosh-arm-sim: the simulated Smart-Six with its tray and
// the reference liquid plant behind LCM, owner of the lockstep clock.
//
// Start handshake: wait for the controller's hello (node_status_t HELLO),
// send the configuration (ctrl_config_t, again every 100 ms) until it answers
// READY with the run id. Every step: publish the arm state of the first tick,
// the setpoints due in the step's ticks, then step_t(tick, count); wait for
// the controller's outputs (one ctrl_output_t, or a ctrl_output_batch_t);
// apply each to the arm (IK, servo, FK of the actual joints) and advance the
// plant at the actual tray motion. The run ends when every setpoint was
// issued and the controller has been at rest for rest_seconds; then step_t
// with finish = 1 and the controller's DONE.
//
// Everything the simulation publishes or receives is also written to the run's
// LCM log (file:// provider) in simulation order with simulation times only,
// so two runs of a scenario give the same decoded message sequence.
// A controller that does not answer within answer_timeout (wall seconds) is
// reported with its tick and the arm is braked (joint commands held at the
// actual joints) while the plant runs on; the node then exits 4.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "sim_scenario.hpp"

namespace slosh::sim {

struct ContainerFigures {
    double plant_peak = 0, plant_peak_t = 0;          // reference liquid [m], [s]
    double predicted_peak = 0, predicted_peak_t = 0;  // the controller's prediction [m]
    double max_difference = 0;                        // max |plant - predicted| over the run [m]
    double plant_residual = 0;                        // plant peak after the controller came to rest [m]
};

struct LatencyFigures {
    double median = 0, p99 = 0, max = 0;  // step published -> outputs received [s]
    long samples = 0;
};

struct SimReport {
    long ticks = 0;
    double wall_seconds = 0, ticks_per_second = 0;
    double motion_end = 0;  // simulated time the controller came to rest [s]
    LatencyFigures round_trip;
    long deadline_misses = 0;  // realtime: ticks that started late by more than one period
    std::vector<ContainerFigures> containers;
    double max_tracking_m = 0, rms_tracking_m = 0, max_tracking_rad = 0;
    std::array<double, 6> min_position_margin{}, min_speed_margin{};  // rad, rad/s (negative: violated)
    // First tick of each event, -1: none.
    long first_unreachable = -1, first_singular = -1, first_joint_limit = -1, first_speed_over = -1,
         first_servo_saturation = -1;
    int joint_limit_joint = 0, speed_over_joint = 0;
    double speed_over_value = 0;
    std::string ik_detail;
    long rejected_messages = 0;  // received messages that failed validation
    long ctrl_setpoints_rejected = 0, ctrl_timeouts = 0, ctrl_rejected = 0;
    long controller_silent_tick = -1;  // tick at which the controller stopped answering
    long arm_stop_ticks = 0;           // ticks the arm took to stop after that
    double arm_stop_max_speed = 0;     // max joint speed while braking [rad/s]
    std::string failure;               // empty on success
    int exit_code = 0;                 // 0 ok, 3 handshake/config, 4 controller silent, 5 connection, 6 plant or arm
};

struct SimNodeOptions {
    double start_timeout = 30;  // wall seconds for the handshake
    long vanish_at_tick = -1;   // fault: stop (exit without finishing) at this tick
    long freeze_ctrl_at_tick = -1;  // fault: SIGSTOP the controller process at this tick
    int ctrl_pid = 0;
};

// Runs one simulation on lcm (tcpq or memq). `log` (may be null) receives every
// message in simulation order. `idle` is called while waiting (in-process
// nodes on memq run from it). Throws nothing: failures are in the report.
SimReport run_arm_sim(lcm_t *lcm, lcm_t *log, const SimScenario &scenario, const SimNodeOptions &opt,
                      const std::function<void()> &idle = {});

Json sim_report_json(const SimReport &r);

}  // namespace slosh::sim
