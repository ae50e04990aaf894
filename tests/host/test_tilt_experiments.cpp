// The tilt paper's experiments rebuilt for the controller: calibration hits
// the tables' peak accelerations, and compensation about the first-mode
// pendulum mass cancels the first mode and beats compensation about the base.
#include <gtest/gtest.h>

#include <cstdio>

#include "tilt_experiments.hpp"

using namespace slosh;

TEST(TiltExperiments, CalibrationAndCompensation)
{
    double worst_pmd = 0;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    for (const TiltExperiment &e : tilt_paper_experiments()) {
        const TiltResult r = run_tilt_experiment(e, water);
        SCOPED_TRACE(e.path + " " + std::to_string(e.duration));
        EXPECT_NEAR(r.peak_acc, e.table_acc, 0.10 * e.table_acc);
        EXPECT_NEAR(r.peak_rot, e.table_rot, 0.10 * e.table_rot);
        const double pmd = r.pmd_peak[1] / r.pmd_peak[0], pen = r.pen_peak[1] / r.pen_peak[0];
        std::printf("%-6s T_e %.2f: acc %.2f (table %.1f), rot acc %.2f (table %.1f); compensated/uncompensated peak "
                    "PMD %.1f %% (base centre %.1f %%), PEN-tan %.3f %% (base centre %.1f %%)\n",
                    e.path.c_str(), e.duration, r.peak_acc, e.table_acc, r.peak_rot, e.table_rot, 100 * pmd,
                    100 * r.pmd_peak[2] / r.pmd_peak[0], 100 * pen, 100 * r.pen_peak[2] / r.pen_peak[0]);
        EXPECT_LT(pen, 1e-3);                        // the first mode is cancelled
        EXPECT_LT(r.pmd_peak[1], r.pmd_peak[2]);     // about the mass beats about the base
        EXPECT_LT(r.pen_peak[1], r.pen_peak[2]);
        EXPECT_LT(r.pmd_residual[1], r.pmd_residual[0] + 1e-4);
        worst_pmd = std::max(worst_pmd, pmd);
    }
    std::printf("worst PMD N=3 compensated/uncompensated peak (centre at the pendulum mass): %.1f %%\n", 100 * worst_pmd);
}
