// cmd_estimate.cpp - `slosh estimate`: sloshing height over a motion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "motion_csv.hpp"
#include "limits.hpp"
#include "paper_paths.hpp"
#include "text_escape.hpp"
#include "trace_output.hpp"

namespace slosh {

const char *const kEstimateHelp =
    "usage: slosh estimate (--path Se|Sc|Sg|Te|Tc|Tg [--duration T] | --motion FILE.csv)\n"
    "                      --out eta.csv [--plot eta.png]\n"
    "                      [--radius R] [--height H] [--model pmd|pmsd|lmsd|pen]\n"
    "                      [--height-formula pmsd|pen-tan|pen-tan-xy|pen-rad|pen-vert|l|nl|lp]\n"
    "                      [--modes N] [--alpha A --w W] [--rate HZ] [--rest FACTOR] [--fixed-point]\n"
    "\n"
    "Estimates the sloshing height at the container wall over a container motion.\n"
    "  --path P        one of the paper's Table 3 paths with the modified trapezoidal law;\n"
    "                  --duration T [s] defaults to the experiment's (Table 4);\n"
    "                  --path-a, --path-b, --path-d [m], --path-tilt-deg override the constants\n"
    "                  the path uses (Se: a, b; Te: a, b, tilt; Sc, Sg: b, d; Tc, Tg: b, d, tilt)\n"
    "  --motion F      a motion CSV (see README: t,x,y,z,vx..az + theta/psi/quaternion block,\n"
    "                  or t,x,y,z,theta|psi, differentiated by local cubic least squares\n"
    "                  over +/- --smooth-window seconds, default 0.025, at most 10000 samples\n"
    "                  per window); a regular file of at most 64 MiB, UTF-8 BOM allowed\n"
    "  --model         pmd (default), pmsd (--alpha, default 0.58, --w, default 2), lmsd, pen\n"
    "  --height-formula default pmsd for surface models, pen-tan for pen\n"
    "  --modes N       1..5 sloshing modes (default 3)\n"
    "  --rate HZ       fixed integration rate (default 1000; RK4)\n"
    "  --rest FACTOR   simulated rest after the motion, as a fraction of its duration (default 0.5)\n"
    "                  limit: (motion + rest) x rate at most 1e7 samples (10^4 s at 1 kHz)\n"
    "  --fixed-point   run the integer-only twin (pmd or pen; Q formats designed from the container\n"
    "                  and this motion's largest excitation) instead of the double estimator\n"
    "  --rim H         container wall height above its base [m] (> --height): heights above the\n"
    "                  freeboard H - h are flagged as well as those above h itself\n"
    "  --out F         CSV: t,eta,eta_1..eta_N (metres), out_of_range (1 where eta is above h, or\n"
    "                  above the freeboard: no model stands for it)\n"
    "  --plot F        PNG plot of eta(t)\n"
    "Outputs are written together, only if everything succeeds; an output that is an input,\n"
    "a symbolic link or a folder is refused (exit code 2).\n"
    "Container: --radius R (0.049) --height H (0.078) [m], --density, --viscosity, --gravity.\n"
    "Prints max eta during the motion and max/mean eta at rest.\n";

static_assert(kMaxSamples == 1e7 && kMaxInputBytes == (64u << 20) && kMaxSmoothSamples == 10000,
              "the limits are quoted in kEstimateHelp");

namespace {

// A height in mm for the summary: two decimals, or three significant digits
// in exponent form for the absurd figures of a motion far out of range.
std::string mm(double eta_m)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, std::fabs(eta_m) < 1e3 ? "%.2f" : "%.3e", eta_m * 1e3);
    return buf;
}

}  // namespace

int cmd_estimate(const std::vector<std::string> &argv)
{
    std::set<std::string> valued = kContainerOptions;
    valued.insert(kModelOptions.begin(), kModelOptions.end());
    for (const char *o : {"path", "duration", "motion", "out", "plot", "rate", "rest", "path-a", "path-b",
                          "path-d", "path-tilt-deg", "smooth-window", "rim"})
        valued.insert(o);
    const Args a(argv, valued, {"fixed-point"});
    const std::string out = a.required("out");
    const ModelChoice mc = model_from_args(a);
    const slosh_params p = params_from_args(a, mc.n_modes);
    EstimateSettings s = mc.settings;
    s.rate_hz = a.number("rate", 1000.0, true);
    if (!std::isfinite(1.0 / s.rate_hz)) throw UsageError("--rate: too small for a finite step 1/rate, got " + a.str("rate", ""));
    s.fixed_point = a.has("fixed-point");
    if (s.fixed_point && s.config.model != SLOSH_MODEL_PMD && s.config.model != SLOSH_MODEL_PEN)
        throw UsageError("--fixed-point: the fixed-point twin covers --model pmd and pen");
    s.rim_height = a.number("rim", 0.0, false);
    if (a.has("rim") && !(s.rim_height > p.container.fill_height))
        throw UsageError("--rim: the container wall must stand above the liquid (--height)");
    const double rest_factor = a.number("rest", 0.5, false);
    if (rest_factor < 0) throw UsageError("--rest: must be >= 0");

    Motion motion;
    std::string what;
    const bool by_path = a.has("path"), by_file = a.has("motion");
    if (by_path == by_file) throw UsageError("give exactly one of --path or --motion");
    // Outputs are staged before any work and written together at the end.
    OutputTransaction txn;
    if (by_file) {
        check_file_name("--motion", a.required("motion"));
        txn.input(a.required("motion"));
    }
    std::ostream &csv = txn.stream("--out", out);
    const std::string png = a.has("plot") ? txn.file("--plot", a.required("plot")) : "";
    if (by_path) {
        if (a.has("smooth-window")) throw UsageError("--smooth-window goes with --motion (position-only files)");
        PaperPath path;
        const std::string name = a.required("path");
        if (!paper_path_from_name(name, &path))
            throw UsageError("--path: unknown path '" + printable(name) + "' (Se, Sc, Sg, Te, Tc, Tg)");
        // An override the path's geometry does not use would be ignored silently.
        const std::vector<PathConstant> used = paper_path_constants(path);
        const std::pair<PathConstant, const char *> options[] = {{PathConstant::A, "path-a"},
                                                                 {PathConstant::B, "path-b"},
                                                                 {PathConstant::D, "path-d"},
                                                                 {PathConstant::Tilt, "path-tilt-deg"}};
        auto uses = [&](PathConstant c) { return std::find(used.begin(), used.end(), c) != used.end(); };
        std::string list;
        for (const auto &o : options)
            if (uses(o.first)) list += std::string(list.empty() ? "--" : ", --") + o.second;
        for (const auto &o : options)
            if (a.has(o.second) && !uses(o.first))
                throw UsageError(std::string("--") + o.second + " does not apply to path " + name + " (it uses " +
                                 list + ")");
        const double T = a.number("duration", paper_path_duration(path), true);
        PathConstants k;
        k.a = a.number("path-a", k.a, true);
        k.b = a.number("path-b", k.b, true);
        k.d = a.number("path-d", k.d, true);
        k.tilt = a.number("path-tilt-deg", k.tilt * 180.0 / 3.14159265358979323846, false) * 3.14159265358979323846 / 180.0;
        motion = PaperPathMotion(path, T, k).sample(s.rate_hz, T);
        what = std::string("path ") + name;
    } else {
        if (a.has("duration") || a.has("path-a") || a.has("path-b") || a.has("path-d") || a.has("path-tilt-deg"))
            throw UsageError("--duration and --path-* go with --path");
        MotionCsvOptions mo;
        mo.smooth_half_width = a.number("smooth-window", mo.smooth_half_width, true);
        bool diff = false;
        motion = read_motion_csv(a.required("motion"), mo, &diff);
        what = "motion " + printable(a.required("motion")) + (diff ? " (differentiated)" : "");
    }
    s.rest = rest_factor * motion.duration();
    const HeightTrace tr = estimate_motion(motion, p, s);
    const std::string title = what + ", " + model_name(s.config.model) + " N=" + std::to_string(mc.n_modes) + ", " +
                              height_formula_name(s.config.formula);
    write_trace_outputs(tr, csv, png, title);
    txn.commit();

    const TraceSummary sum = summarize(tr);
    double t_peak = 0, best = -1;
    for (size_t i = 0; i < tr.t.size(); ++i)
        if (tr.t[i] <= tr.motion_end && tr.eta[i] > best) best = tr.eta[i], t_peak = tr.t[i];
    const slosh_container &c = p.container;
    std::printf("%s: %s motion, %.3f s, %zu samples\n", what.c_str(), rotation_kind_name(motion.kind),
                motion.duration(), motion.samples.size());
    std::printf("container: R = %.1f mm, h = %.1f mm (h/R = %.3f)\n", c.radius * 1e3, c.fill_height * 1e3,
                c.fill_height / c.radius);
    std::printf("model: %s, N = %d, height formula %s, RK4 at %.0f Hz%s, rest %.3f s\n", model_name(s.config.model),
                mc.n_modes, height_formula_name(s.config.formula), s.rate_hz, s.fixed_point ? " (fixed point)" : "",
                s.rest);
    std::printf("max eta during motion: %s mm at t = %.3f s\n", mm(sum.max_motion).c_str(), t_peak);
    std::printf("max eta at rest:       %s mm\n", mm(sum.max_rest).c_str());
    std::printf("mean eta at rest:      %s mm\n", mm(sum.mean_rest).c_str());
    if (sum.beyond > 0) {
        const bool rim = tr.limit < c.fill_height;
        std::printf("out of range: %zu samples above %.2f mm (%s), first at t = %.3f s\n", sum.beyond,
                    tr.limit * 1e3, rim ? "the rim's freeboard" : "the fill height", sum.first_beyond);
        std::fprintf(stderr,
                     "warning: the predicted height exceeds %.2f mm (%s) on %zu samples from t = %.3f s: %s\n",
                     tr.limit * 1e3, rim ? "the rim's freeboard" : "the fill height", sum.beyond, sum.first_beyond,
                     rim ? "the liquid would spill" : "no model here holds there; the figures are not physical");
    }
    std::printf("wrote %s%s%s\n", printable(out).c_str(), a.has("plot") ? " and " : "",
                printable(a.str("plot", "")).c_str());
    return 0;
}

}  // namespace slosh
