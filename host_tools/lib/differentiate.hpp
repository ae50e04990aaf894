// differentiate.hpp - first and second time derivatives of a sampled signal.
//
// Method: at each sample, a cubic polynomial is fitted by least squares to
// the samples within +/- half_width seconds (at least 7 samples; the window
// slides inward at the ends), and its derivatives at that sample are taken.
// This is a Savitzky-Golay filter generalised to non-uniform time steps: exact
// for cubics, and it suppresses noise with period shorter than the window.
#pragma once

#include <vector>

namespace slosh {

// t strictly increasing, same size as x, size >= 7.
void differentiate(const std::vector<double> &t, const std::vector<double> &x, double half_width,
                   std::vector<double> *dx, std::vector<double> *ddx);

}  // namespace slosh
