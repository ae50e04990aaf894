// tilt_experiments.hpp - the three experiments of the slosh-free tilt
// compensation paper (Tables II-IV), rebuilt for the controller tick.
//
//   line:   the rotation centre moves 0.5 m along x while the container turns 180 deg about z.
//   planar: a pick-and-place path with a rounded corner: target (0.3, 0, 0), then, at 60 % of
//           that leg's duration, target (0.3, 0.3, 0) together with a 90 deg turn (the FIR
//           superposition rounds the corner, and the turn happens around it, as with a tool
//           x axis kept tangent to the path).
//   3d:     the planar path with +0.25 m in z on the second leg.
// The paper gives only durations and peak accelerations, so the leg lengths
// and the corner timing are a reconstruction. For each row the limits are
// calibrated on the planners alone so that the peak |acceleration| and the
// peak rotation acceleration match the table and the duration comes as close
// to T_e as that allows (the acceleration and jerk stages have equal length).
// The 0.33 s stage at 2 pi/omega_1 makes the shortest rows last longer than
// the paper's T_e at the table's accelerations; the achieved duration is
// reported beside it.
#pragma once

#include <string>
#include <vector>

#include "commanded_motion.hpp"
#include "slosh/slosh_ctrl.h"

namespace slosh {

struct TiltExperiment {
    std::string path;  // line, planar, 3d
    double duration;   // T_e [s]
    double table_acc;  // ||r_dd||max [m/s^2]
    double table_rot;  // rotation acceleration max [rad/s^2]
    double table_eta_nc, table_eta_c;  // measured peaks [mm] without / with compensation
};

std::vector<TiltExperiment> tilt_paper_experiments();

struct TiltResult {
    TiltExperiment exp;
    slosh_limits lin, rot;           // calibrated
    double duration = 0;             // achieved move duration [s]
    double peak_acc = 0, peak_rot = 0;
    // [0] uncompensated, [1] compensated about the pendulum mass, [2] compensated about the base centre
    double pmd_peak[3] = {0, 0, 0}, pen_peak[3] = {0, 0, 0};
    double pmd_residual[3] = {0, 0, 0}, pen_residual[3] = {0, 0, 0};
    double max_tilt = 0;
};

// Uncompensated, compensated about the pendulum mass, compensated about the base centre.
enum class TiltMode { off = 0, pendulum = 1, base = 2 };

// One experiment's calibrated controller configuration and its timed
// setpoints in one of the three modes (what run_tilt_experiment runs).
struct TiltScenario {
    slosh_ctrl_config cfg;
    std::vector<TimedSetpoint> setpoints;
};
TiltScenario tilt_experiment_scenario(const TiltExperiment &e, const slosh_container &container, TiltMode mode);

// Runs one experiment for a container (liquid and geometry, e.g. slosh_container_water).
TiltResult run_tilt_experiment(const TiltExperiment &e, const slosh_container &container);

}  // namespace slosh
