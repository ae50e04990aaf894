// cmd_bench.cpp - `slosh bench`: estimator throughput on one core.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "paper_paths.hpp"
#include "simulate.hpp"

namespace slosh {

const char *const kBenchHelp =
    "usage: slosh bench [--repeat K] [--seconds S]\n"
    "\n"
    "Times the estimator (double build, RK4 at 1 kHz) on the Se path padded with rest to\n"
    "S seconds (default 10), best of K runs (default 20), and prints mode-steps per second\n"
    "and the time for the whole motion for PMD and PEN with N = 1 and 3.\n"
    "Only the estimator loop is timed (excitations are precomputed).\n";

int cmd_bench(const std::vector<std::string> &argv)
{
    const Args a(argv, {"repeat", "seconds"}, {});
    const int repeat = a.integer("repeat", 20, 1, 100000);
    const double seconds = a.number("seconds", 10.0, true);
    const double rate = 1000.0;
    const PaperPathMotion path(PaperPath::Se, 5.0);
    const long n = static_cast<long>(seconds * rate);
    std::vector<slosh_excitation> exc(static_cast<size_t>(n + 1));
    for (long k = 0; k <= n; ++k) motion_excitation(path.kind(), path.at(static_cast<double>(k) / rate), SLOSH_G0, &exc[static_cast<size_t>(k)]);

    struct Case {
        const char *name;
        slosh_model_kind model;
        slosh_height_formula formula;
        int modes;
    };
    const Case cases[] = {{"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 1},
                          {"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3},
                          {"PEN", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 1},
                          {"PEN", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 3}};
    std::printf("estimator throughput, %s build, %.0f s motion at %.0f Hz, best of %d\n",
                sizeof(slosh_real) == 8 ? "double" : "float", seconds, rate, repeat);
    std::printf("%-5s %2s %14s %16s %14s\n", "model", "N", "motion [ms]", "mode-steps/s", "ns/mode-step");
    volatile double sink = 0;
    for (const Case &c : cases) {
        slosh_container ct;
        slosh_container_water(&ct, 0.049, 0.078);
        slosh_params p;
        slosh_params_compute(&ct, c.modes, &p);
        const slosh_estimator_config cfg{c.model, c.formula, 0.0, 1};
        double best = 1e300;
        for (int r = 0; r < repeat; ++r) {
            slosh_estimator est;
            slosh_estimator_init(&est, &p, &cfg, 1.0 / rate, &exc[0]);
            const auto t0 = std::chrono::steady_clock::now();
            double acc = 0;
            for (long k = 1; k <= n; ++k) {
                slosh_estimator_step(&est, &exc[static_cast<size_t>(k)]);
                double eta;
                slosh_estimator_height(&est, &eta, nullptr);
                acc += eta;
            }
            const auto t1 = std::chrono::steady_clock::now();
            sink = sink + acc;
            best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
        }
        const double mode_steps = static_cast<double>(n) * c.modes;
        std::printf("%-5s %2d %14.3f %16.3e %14.1f\n", c.name, c.modes, best * 1e3, mode_steps / best,
                    best / mode_steps * 1e9);
    }
    return 0;
}

}  // namespace slosh
