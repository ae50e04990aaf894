// cmd_estimate.cpp - `slosh estimate`: sloshing height over a motion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "atomic_file.hpp"
#include "calibration.hpp"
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
    "                      [--liquid-rotation container|viscous|none [--spin-up-time T]] [--preset calibrated]\n"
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
    "  --preset calibrated  the calibrated estimator (host_tools/lib/calibration.cpp, fitted to the\n"
    "                  measured runs; see README) instead of --model, --modes, --liquid-rotation...;\n"
    "                  its terms are the firmware estimator's (slosh_calibration), with\n"
    "                  --fixed-point its fixed-point twin's\n"
    "  --modes N       1..5 sloshing modes (default 3)\n"
    "  --liquid-rotation how the liquid turns about the container axis: container (default,\n"
    "                  theta_l = theta_0, the published models), viscous (dragged by a viscous\n"
    "                  torque, spin-up time --spin-up-time T [s], default R^2/nu) or none\n"
    "                  (translation-only equations plus the forced vortex R^2 w_z^2/(4g) in eta)\n"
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
    "Container: --radius R --height H [m] (the papers' container by default), --density, --viscosity,\n"
    "--gravity (see the defaults below).\n"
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

// A number as the user would have typed it.
std::string shown_number(double v)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

int cmd_estimate(const std::vector<std::string> &argv)
{
    CommandLine cl(kEstimateHelp);
    const ContainerOptions container(cl);
    const ModelOptions model(cl);
    const LiquidOptions liquid(cl);
    std::string preset;
    const CLI::Option *opt_preset = cl.text("preset", preset, "P");
    std::string path_name, motion_file, out, png;
    double duration = 0, rate = 1000.0, rest_factor = 0.5, rim = 0;
    bool fixed_point = false;
    PathConstants k;
    double tilt_deg = k.tilt * 180.0 / 3.14159265358979323846;
    MotionCsvOptions mo;
    const CLI::Option *by_path = cl.text("path", path_name, "P");
    const CLI::Option *has_duration = cl.number("duration", duration, "T", true, "the path's (Table 4)");
    const CLI::Option *by_file = cl.text("motion", motion_file, "FILE");
    const CLI::Option *has_smooth = cl.number("smooth-window", mo.smooth_half_width, "S", true);
    cl.required("out", out, "FILE");
    cl.text("plot", png, "FILE");
    cl.number("rate", rate, "HZ", true);
    cl.number("rest", rest_factor, "FACTOR", false);
    cl.flag("fixed-point", fixed_point);
    const CLI::Option *has_rim = cl.number("rim", rim, "H", false, "none");
    // The path constants an override may replace (which ones depends on the path).
    struct Override {
        PathConstant constant;
        const char *name;
        const CLI::Option *option;
    };
    const Override overrides[] = {{PathConstant::A, "--path-a", cl.number("path-a", k.a, "A", true)},
                                  {PathConstant::B, "--path-b", cl.number("path-b", k.b, "B", true)},
                                  {PathConstant::D, "--path-d", cl.number("path-d", k.d, "D", true)},
                                  {PathConstant::Tilt, "--path-tilt-deg",
                                   cl.number("path-tilt-deg", tilt_deg, "DEG", false)}};
    cl.parse(argv);
    ModelChoice mc = model.choice();
    slosh_liquid_config lc = liquid.choice();
    if (given(opt_preset)) {
        if (preset != "calibrated") throw UsageError("--preset: unknown '" + printable(preset) + "' (calibrated)");
        std::string o = model.first_given();
        if (o.empty()) o = liquid.first_given();
        if (!o.empty()) throw UsageError("--preset fixes the model; drop " + o);
        const ValidationConfig vc = calibrated_validation_config();
        mc.settings = vc.settings;
        mc.n_modes = vc.n_modes;
        lc = vc.settings.liquid;
    }
    const slosh_params p = container.params(mc.n_modes);
    EstimateSettings s = mc.settings;
    s.liquid = lc;
    s.rate_hz = rate;
    if (!std::isfinite(1.0 / s.rate_hz))
        throw UsageError("--rate: too small for a finite step 1/rate, got " + shown_number(rate));
    s.fixed_point = fixed_point;
    if (s.fixed_point && s.config.model != SLOSH_MODEL_PMD && s.config.model != SLOSH_MODEL_PEN)
        throw UsageError("--fixed-point: the fixed-point twin covers --model pmd and pen");
    s.rim_height = rim;
    if (given(has_rim) && !(s.rim_height > p.container.fill_height))
        throw UsageError("--rim: the container wall must stand above the liquid (--height)");
    if (rest_factor < 0) throw UsageError("--rest: must be >= 0");

    Motion motion;
    std::string what;
    if (given(by_path) == given(by_file)) throw UsageError("give exactly one of --path or --motion");
    // Outputs are staged before any work and written together at the end.
    OutputTransaction txn;
    if (given(by_file)) {
        check_file_name("--motion", motion_file);
        txn.input(motion_file);
    }
    std::ostream &csv = txn.stream("--out", out);
    const std::string png_file = png.empty() ? "" : txn.file("--plot", png);
    if (given(by_path)) {
        if (given(has_smooth)) throw UsageError("--smooth-window goes with --motion (position-only files)");
        PaperPath path;
        if (!paper_path_from_name(path_name, &path))
            throw UsageError("--path: unknown path '" + printable(path_name) + "' (Se, Sc, Sg, Te, Tc, Tg)");
        // An override the path's geometry does not use would be ignored silently.
        const std::vector<PathConstant> used = paper_path_constants(path);
        auto uses = [&](PathConstant c) { return std::find(used.begin(), used.end(), c) != used.end(); };
        std::string list;
        for (const auto &o : overrides)
            if (uses(o.constant)) list += std::string(list.empty() ? "" : ", ") + o.name;
        for (const auto &o : overrides)
            if (given(o.option) && !uses(o.constant))
                throw UsageError(std::string(o.name) + " does not apply to path " + path_name + " (it uses " + list +
                                 ")");
        const double T = given(has_duration) ? duration : paper_path_duration(path);
        k.tilt = tilt_deg * 3.14159265358979323846 / 180.0;
        motion = PaperPathMotion(path, T, k).sample(s.rate_hz, T);
        what = std::string("path ") + path_name;
    } else {
        bool any_override = given(has_duration);
        for (const auto &o : overrides) any_override = any_override || given(o.option);
        if (any_override) throw UsageError("--duration and --path-* go with --path");
        bool diff = false;
        motion = read_motion_csv(motion_file, mo, &diff);
        what = "motion " + printable(motion_file) + (diff ? " (differentiated)" : "");
    }
    s.rest = rest_factor * motion.duration();
    const HeightTrace tr = estimate_motion(motion, p, s);
    const std::string title = what + (given(opt_preset) ? ", calibrated" : "") + ", " + model_name(s.config.model) + " N=" + std::to_string(mc.n_modes) + ", " +
                              height_formula_name(s.config.formula);
    write_trace_outputs(tr, csv, png_file, title);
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
    if (s.liquid.rotation != SLOSH_LIQUID_CONTAINER)
        std::printf("liquid rotation: %s\n", liquid_rotation_name(s.liquid.rotation));
    if (given(opt_preset))
        std::printf("preset calibrated: damping x %g, height gain %g, spin damping %g, drag damping %g, residual "
                    "height %g mm%s%s\n",
                    s.damping_scale, s.height_gain, s.spin_damping, s.drag_damping, s.residual_height * 1e3,
                    s.axis_heights ? ", heights at the x/y wall points" : "",
                    s.static_correction ? ", static correction" : "");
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
    std::printf("wrote %s%s%s\n", printable(out).c_str(), png.empty() ? "" : " and ", printable(png).c_str());
    return 0;
}

}  // namespace slosh
