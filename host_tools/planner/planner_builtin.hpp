// planner_builtin.hpp - the built-in planned law the MCU images carry
// (firmware/generated/slosh_builtin_law_*.c, `slosh law --builtin`): its one
// definition, planned afresh wherever it is needed (the generator, the PIL
// bridge's comparison with the plan, the currency test).
#pragma once

#include <string>

#include "planner.hpp"

namespace slosh {
namespace planner {

// One container of the images' scenario (R 49 mm, fill 78 mm) at the tray
// origin on the straight line 0.5 m along x while the tray turns 180 deg,
// eta_lim 20 mm, nonlinear PMD planning model (N = 3), k = 1e-4.
PlanSpec builtin_law_spec();

// The plan and its law.csv text (1 kHz, as `slosh plan` writes it).
struct BuiltinLaw {
    PlanSpec spec;
    PlanResult result;
    std::string law_csv;
};
BuiltinLaw builtin_law();

// The command that writes the images' files from it.
extern const char *const kBuiltinLawCommand;

}  // namespace planner
}  // namespace slosh
