// trace_output.hpp - height traces to CSV (t,eta,eta_1..eta_N in metres, out_of_range 0/1) and PNG.
#pragma once

#include <ostream>
#include <string>

#include "plot.hpp"
#include "estimate_run.hpp"

namespace slosh {

void write_trace_csv(std::ostream &out, const HeightTrace &tr);

// Plot of eta(t) in mm (total and each mode), with the motion end marked.
PlotSpec trace_plot(const HeightTrace &tr, const std::string &title, bool per_mode);

// Writes the CSV and, if png_file is not empty, the PNG (both typically
// staged by an OutputTransaction the caller commits).
void write_trace_outputs(const HeightTrace &tr, std::ostream &csv, const std::string &png_file,
                         const std::string &title);

}  // namespace slosh
