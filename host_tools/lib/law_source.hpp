// law_source.hpp - a planned law as the MCU images' built-in law: the
// controller configuration it is played under, its fixed-point design, and
// the generated C sources (firmware/generated/slosh_builtin_law_f32.c and
// slosh_builtin_law_q31.c, declared in slosh_builtin_law_{f32,q31}.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "law_table.hpp"
#include "slosh/slosh_qdesign.h"

namespace slosh {

// A plan of one container at the tray origin: its container and its law.
struct LawPlan {
    slosh_container container;
    LawTable table;
};

// The container of a plan.json (`slosh plan`) whose problem is one container
// at the tray origin: radius, fill height and, where the plan records them,
// density, kinematic viscosity and gravity (water and g0 otherwise). Throws
// InputError (naming the file) for any other plan.
slosh_container read_plan_container(const std::string &plan_path);

// DIR/plan.json (read_plan_container) and DIR/law.csv.
LawPlan read_law_plan(const std::string &dir, int seg_ticks = 10);

// The controller configuration a law plays under: the table's dt, rotation
// centre at the container's base centre (d = 0, the planner's tray origin),
// three translation stages, no zero-placing stage, starting where the law
// starts, limits 5 % above the law's Bernstein bounds (at least 0.05 m/s,
// 0.1 m/s^2, 1 m/s^3, and in rad for the rotation), the workspace and
// gamma_max widened to hold the law. Throws InputError for a table
// slosh_law_check refuses.
slosh_ctrl_config law_ctrl_config(const LawTable &t, const slosh_container &c);

// The setpoint a host sends at rest before the law: target and gamma where
// the controller rests, the configured limits, tilt compensation off (the
// planner plans upright containers).
slosh_setpoint law_rest_setpoint(const slosh_ctrl_config &c);

// The fixed-point twin of a law and of its configuration (slosh_qdesign_ctrl
// with the default ceilings, slosh_qdesign_law with the brake designed for the
// configured limits). `law.knots` points into `knots`. Throws
// std::runtime_error if a design fails.
struct LawQ31 {
    slosh_ctrl_q31_config cfg;
    slosh_law_q31 law;
    std::vector<slosh_law_q31_knot> knots;
};
std::unique_ptr<LawQ31> design_law_q31(const LawTable &t, const slosh_ctrl_config &cfg);

// The C source of the float images' built-in law (slosh_builtin_law_f32.h):
// the configuration and the knot table, every real written as
// SLOSH_R(%.17g) (exact in the double build). `how` is the command that
// regenerates it (written into the "do not edit" header comment).
std::string law_f32_source(const slosh_ctrl_config &c, const LawTable &t, const std::string &how);

// The C source of the fixed images' built-in law (slosh_builtin_law_q31.h).
std::string law_q31_source(const LawQ31 &q, const std::string &how);

}  // namespace slosh
