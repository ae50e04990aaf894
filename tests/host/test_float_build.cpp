// The float (MCU) build of the estimator against the double (host) build on
// the six paper paths (published models and the liquid-rotation models viscous
// and none). Tolerance: peak height within 1e-3 %, whole trace within
// 0.01 % of the peak (measured: about 1e-4 % and 1e-3 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

#include "paper_paths.hpp"
#include "estimate_run.hpp"
#include "slosh/slosh_ctrl.h"
#include <memory>

using namespace slosh;

TEST(FloatBuild, AgreesWithDoubleBuildOnPaperPaths)
{
    ASSERT_EQ(sizeof(slosh_real), sizeof(double));  // this binary links the double build
    struct Cfg {
        slosh_model_kind m;
        slosh_height_formula f;
        int modes;
        slosh_liquid_config liquid;
    };
    // the published models, and the liquid-rotation models (viscous with a 2 s spin-up, none)
    const Cfg cfgs[] = {{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3, {SLOSH_LIQUID_CONTAINER, 0}},
                        {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 1, {SLOSH_LIQUID_CONTAINER, 0}},
                        {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3, {SLOSH_LIQUID_VISCOUS, 2.0}},
                        {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 1, {SLOSH_LIQUID_NONE, 0}}};
    const std::string dir = ::testing::TempDir();
    double worst_peak = 0, worst_trace = 0;
    for (const Cfg &c : cfgs)
        for (PaperPath path : all_paper_paths()) {
            const double T = paper_path_duration(path);
            const PaperPathMotion m(path, T);
            const std::string tag = std::to_string(static_cast<long>(::getpid()));
            const std::string in = dir + "/float_in_" + tag + ".txt", out = dir + "/float_out_" + tag + ".txt";
            std::vector<double> ref;
            {
                slosh_container ct;
                slosh_container_water(&ct, 0.049, 0.078);
                slosh_params p;
                slosh_params_compute(&ct, c.modes, &p);
                const slosh_estimator_config cfg{c.m, c.f, 0, 1};
                std::ofstream f(in);
                f.precision(17);
                slosh_estimator est;
                for (int k = 0; k <= static_cast<int>(1.5 * T * 1000); ++k) {
                    const double t = k * 1e-3;
                    slosh_excitation e;
                    motion_excitation(m.kind(), t <= T ? m.at(t) : rest_of(m.at(T)), SLOSH_G0, &e);
                    for (int i = 0; i < 3; ++i) f << e.f[i] << ' ';
                    for (int i = 0; i < 3; ++i) f << e.w[i] << ' ';
                    for (int i = 0; i < 3; ++i) f << e.dw[i] << ' ';
                    f << '\n';
                    ASSERT_EQ(k == 0 ? slosh_estimator_init(&est, &p, &cfg, 1e-3, &e) : slosh_estimator_step(&est, &e),
                              SLOSH_OK);
                    if (k == 0) {
                        ASSERT_EQ(slosh_estimator_set_liquid(&est, &c.liquid), SLOSH_OK);
                    }
                    double eta;
                    slosh_estimator_height(&est, &eta, nullptr);
                    ref.push_back(eta);
                }
            }
            const std::string cmd = std::string(SLOSH_FLOAT_DUMP_PATH) + " " + std::to_string(c.m) + " " +
                                    std::to_string(c.f) + " " + std::to_string(c.modes) + " 0.049 0.078 1000 " + in +
                                    " " + out + " " + std::to_string(c.liquid.rotation) + " " +
                                    std::to_string(c.liquid.spin_up_time);
            ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
            std::ifstream f(out);
            double v, peak_f = 0, peak_d = 0, err = 0;
            size_t k = 0;
            while (f >> v) {
                ASSERT_LT(k, ref.size());
                peak_f = std::max(peak_f, v);
                peak_d = std::max(peak_d, ref[k]);
                err = std::max(err, std::fabs(v - ref[k]));
                ++k;
            }
            ASSERT_EQ(k, ref.size());
            const double pe = std::fabs(peak_f - peak_d) / peak_d, te = err / peak_d;
            std::printf("(liquid %d) %s %s: float peak %.4f mm, double %.4f mm, peak diff %.3e %%, trace diff %.3e %% of peak\n",
                        c.liquid.rotation, c.m == SLOSH_MODEL_PMD ? "PMD N=3" : "PEN-tan", paper_path_name(path), peak_f * 1e3,
                        peak_d * 1e3, pe * 100, te * 100);
            EXPECT_LT(pe, 1e-5);
            EXPECT_LT(te, 1e-4);
            worst_peak = std::max(worst_peak, pe);
            worst_trace = std::max(worst_trace, te);
        }
    std::printf("worst: peak %.3e %%, trace %.3e %% of peak\n", worst_peak * 100, worst_trace * 100);
}

// The controller tick in the float build against the double build on the
// straight line with a 180 deg turn. Tolerances: centre and base positions
// 5 um, quaternion components 1e-5, heights 1 um (measured: 0.8 um, 1.8e-6, 0.1 um).
TEST(FloatBuild, ControllerTickAgreesWithDoubleBuild)
{
    for (int tilt = 0; tilt <= 1; ++tilt)
        for (int centre = 0; centre <= 1; ++centre) {
            const std::string out =
                ::testing::TempDir() + "/float_ctrl_" + std::to_string(static_cast<long>(::getpid())) + ".txt";
            const std::string cmd = std::string(SLOSH_FLOAT_DUMP_PATH) + " ctrl " + std::to_string(tilt) + " " +
                                    std::to_string(centre) + " " + out;
            ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
            slosh_ctrl_config cfg;
            slosh_container water;
            slosh_container_water(&water, 0.049, 0.078);
            slosh_ctrl_config_default(&cfg, &water);
            cfg.centre_at_pendulum = centre;
            auto c = std::make_unique<slosh_ctrl>();
            ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
            const slosh_setpoint sp = {{0.5, 0, 0}, 3.14159265358979, {1.0, 3.0, 30.0, 0}, {6.0, 20.0, 300.0, 0}, tilt};
            std::ifstream f(out);
            double worst_pos = 0, worst_q = 0, worst_eta = 0;
            for (int k = 0; k < 2500; ++k) {
                slosh_ctrl_output o;
                ASSERT_EQ(slosh_ctrl_step(c.get(), k == 0 ? &sp : nullptr, &o), SLOSH_OK);
                double v[12];
                for (double &x : v) ASSERT_TRUE(static_cast<bool>(f >> x)) << "short float output at tick " << k;
                for (int i = 0; i < 3; ++i) {
                    worst_pos = std::max(worst_pos, std::fabs(v[i] - o.centre[i]));
                    worst_pos = std::max(worst_pos, std::fabs(v[3 + i] - o.position[i]));
                }
                double dq_plus = 0, dq_minus = 0;  // q and -q are the same rotation
                for (int i = 0; i < 4; ++i) {
                    dq_plus = std::max(dq_plus, std::fabs(v[6 + i] - o.quat[i]));
                    dq_minus = std::max(dq_minus, std::fabs(v[6 + i] + o.quat[i]));
                }
                worst_q = std::max(worst_q, std::min(dq_plus, dq_minus));
                worst_eta = std::max(worst_eta, std::max(std::fabs(v[10] - o.eta_pmd), std::fabs(v[11] - o.eta_pen)));
            }
            std::printf("tilt %d, centre at pendulum %d: float vs double max diff: position %.2e m, quaternion %.2e, "
                        "height %.2e m\n", tilt, centre, worst_pos, worst_q, worst_eta);
            EXPECT_LT(worst_pos, 5e-6);
            EXPECT_LT(worst_q, 1e-5);
            EXPECT_LT(worst_eta, 1e-6);
        }
}
