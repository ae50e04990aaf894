// sim_plots.hpp - the tables and plots of a simulation run, from the CSV
// tables slosh-log-export makes of its LCM log: plant vs predicted height per
// container, tracking error, joint positions against their limits.
#pragma once

#include <array>
#include <string>

#include "atomic_file.hpp"

namespace slosh {

struct JointRange {
    double lo, hi;  // rad
    double vmax;    // rad/s
};

// Stages DIR/heights.csv, tracking.csv, joints.csv (copied from `tables`, a
// folder the exporter wrote) and DIR/heights.png, tracking.png, joints.png.
// Throws CsvError for a damaged table.
void write_sim_plots(OutputTransaction &txn, const std::string &what, const std::string &dir, const std::string &tables,
                     const std::array<JointRange, 6> &limits);

}  // namespace slosh
