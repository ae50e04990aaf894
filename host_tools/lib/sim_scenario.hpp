// sim_scenario.hpp - what one run of the LCM simulation does: the
// controller's configuration and timed setpoints, the tray, the arm and the
// plant options. `slosh sim` builds it and writes it as scenario.json into the
// run folder; the simulator node reads it back (exact doubles both ways).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "commanded_motion.hpp"
#include "json.hpp"

namespace slosh {

constexpr int kSimMaxContainers = 8;
constexpr double kSimMaxSeconds = 200000;  // longest run and rest a scenario may ask for [s]

struct SimScenario {
    std::string name;                   // line, planar, 3d, law
    slosh_ctrl_config ctrl{};           // the controller's configuration (SI units)
    std::vector<TimedSetpoint> setpoints;
    int containers = 1;                 // on the tray, in a row along its x axis, 1..8
    double spacing = 0.15;              // centre distance [m]
    std::string plant_model = "pmsd";   // reference liquid: pmsd, pmd or pen
    int plant_modes = 5;                // 1..5
    double rest_seconds = 1.0;          // simulated after the controller is at rest
    double max_seconds = 60.0;          // a run longer than this fails
    int batch = 1;                      // ticks per step message (1: per-tick lockstep)
    bool realtime = false;              // pace the ticks to the wall clock
    double answer_timeout = 2.0;        // wall seconds the simulator waits for the controller
    double workspace_origin[3] = {1.0, 0.0, 0.4};  // the controller's origin in the robot base frame [m]
    double servo_bandwidth_hz = 10.0;   // joint position loops (natural frequency)
    int servo_delay_ticks = 3;          // transport delay of the joint commands
    double servo_accel_time = 0.1;      // s from rest to the published joint speed at the acceleration limit
    std::string law;                    // a planner law.csv the controller plays from tick 1 (empty: none)
};

// The tilt paper's experiment `path` (line, planar, 3d) in table row `row`
// (1..4, fastest first) as a run, compensated about the pendulum mass (tilt on, pivot at pendulum),
// about the base centre (tilt on, pivot off) or uncompensated (tilt off).
SimScenario tilt_paper_sim_scenario(const std::string &path, bool tilt, bool pivot_at_pendulum, int row = 1);

// A planned law (a `slosh plan` folder: law.csv and plan.json) as a run: the
// controller turns tilt compensation off at rest on tick 0 and plays the law
// from tick 1, uncompensated (the planner plans
// upright containers), its limits and workspace just wider than the law's
// bounds. The plan's container is used; a plan for several containers or
// with a tray offset is refused (InputError), as is a law that does not fit.
SimScenario law_sim_scenario(const std::string &plan_dir);

// The same for a law.csv and the one container it was planned for (at the
// tray origin), e.g. the MCU images' built-in law.
SimScenario law_sim_scenario(const std::string &law_path, const slosh_container &c);

// Where the arm reaches a 0.5 x 0.5 x 0.3 m box with the tray level at any
// rotation about the vertical (robot base frame) [m].
constexpr double kSimWorkspaceCentre[3] = {0.925, 0.0, 0.70};

// Places the controller's origin so that the box around its initial position
// and targets is centred on kSimWorkspaceCentre.
void centre_workspace(SimScenario &s);

// Container offsets in the tray frame, relative to the controlled container
// (the first, at the tray origin): i * spacing along x.
std::vector<std::array<double, 3>> sim_container_offsets(const SimScenario &s);

Json sim_scenario_json(const SimScenario &s);
// Throws InputError (naming `name` and the key) on a missing, mistyped or out-of-range member.
SimScenario sim_scenario_from_json(const Json &j, const std::string &name);

}  // namespace slosh
