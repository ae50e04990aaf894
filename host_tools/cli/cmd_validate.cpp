// cmd_validate.cpp - `slosh validate`: estimators against measured heights.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "atomic_file.hpp"
#include "calibration.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "json.hpp"
#include "text_escape.hpp"
#include "trace_output.hpp"
#include "validation.hpp"

namespace slosh {

const char *const kValidateHelp =
    "usage: slosh validate --data DIR [--model M --height-formula F --modes N --alpha A --w W]\n"
    "                      [--liquid-rotation container|viscous|none [--spin-up-time T]]\n"
    "                      [--damping-scale K --height-gain G --vortex-gain C --axis-heights]\n"
    "                      [--spin-damping B --drag-damping D --static-correction --residual-height MM]\n"
    "                      [--standard | --preset calibrated] [--json FILE] [--plot-dir DIR]\n"
    "                      [--worst-plot-dir DIR] [--trace-dir DIR] [--markdown]\n"
    "\n"
    "Runs the estimator on every experiment folder in DIR (motion.csv, measured.csv,\n"
    "meta.json; layout as tests/data/validation) and prints the paper's accuracy indices\n"
    "per run (eqs. 63-64): eps = peak error during the motion [%], lambda = mean error\n"
    "in the rest phase [T, 1.5T] normalised by the mean measured height during the motion [%].\n"
    "  --standard     evaluate the paper's configurations: PMD N=1,2,3, PEN-tan, PEN-tan-xy, then the new ones\n"
    "                 (instead of the one given by --model ...)\n"
    "  --liquid-rotation R  how the liquid turns about the container axis (see slosh estimate)\n"
    "  --damping-scale K    every mode's damping ratio times K (default 1)\n"
    "  --height-gain G      the estimated height times G (default 1)\n"
    "  --vortex-gain C      adds C R^2 w_z^2 / (4 g) to the height (default 0)\n"
    "  --spin-damping B     every zeta_n plus B |w_z| / omega_n (the container spinning under the liquid)\n"
    "  --axis-heights       the height at the wall points on the liquid frame's x and y axes (where\n"
    "                       the cameras see the wall) instead of the largest around it (surface models)\n"
    "  --static-correction  adds the quasi-static height of the modes above N (pmsd height map)\n"
    "  --drag-damping D     every zeta_n plus D |d eta_n/dt| / (omega_n R) (quadratic drag of the waves)\n"
    "  --residual-height MM adds MM [mm] to the height: the records' residual surface motion\n"
    "  --json FILE    write every index and the summary as JSON\n"
    "  --plot-dir D   one PNG per run: model against measured eta(t), <run>_<config>.png\n"
    "                 (created if missing; other files in D are left alone)\n"
    "The JSON file and all plots are written together, only if every run succeeds: a failed\n"
    "run leaves D and the JSON file as they were.\n"
    "  --trace-dir D  one CSV per run: t,eta (model, metres) over the analysed window,\n"
    "                 <run>_<config>.csv (created if missing; written with the plots)\n"
    "  --markdown     print the tables as Markdown\n"
    "  --preset calibrated  the calibrated estimator (host_tools/lib/calibration.cpp) instead of --model ...\n"
    "  --worst-plot-dir D   one PNG per configuration: its worst run (largest |eps|), measured against model\n"
    "With --standard the new models follow the published ones: PMD N=3 with viscous dragging (vd) and\n"
    "with parabolic superposition (p), and the calibrated estimator; a table of the measured decay at\n"
    "rest (mode 1) against the model's damping ratio follows the summary.\n";

namespace {

struct Summary {
    double mean_eps = 0, mean_abs_eps = 0, min_eps = 0, max_eps = 0, mean_lambda = 0, mean_abs_lambda = 0;
    double conservative = 0;  // fraction of runs with eps >= -2 %
};

Summary summarize_runs(const std::vector<ValidationRun> &runs)
{
    Summary s;
    s.min_eps = 1e300;
    s.max_eps = -1e300;
    for (const auto &r : runs) {
        s.mean_eps += r.idx.eps;
        s.mean_abs_eps += std::fabs(r.idx.eps);
        s.mean_lambda += r.idx.lambda;
        s.mean_abs_lambda += std::fabs(r.idx.lambda);
        s.min_eps = std::min(s.min_eps, r.idx.eps);
        s.max_eps = std::max(s.max_eps, r.idx.eps);
        s.conservative += r.idx.eps >= -2.0;
    }
    const double n = static_cast<double>(runs.size());
    s.mean_eps /= n;
    s.mean_abs_eps /= n;
    s.mean_lambda /= n;
    s.mean_abs_lambda /= n;
    s.conservative /= n;
    return s;
}

void plot_run(OutputTransaction &txn, const std::string &dir, const ValidationRun &r, const std::string &label)
{
    PlotSpec p = trace_plot(r.trace, r.name + ": " + label + " against measured", false);
    p.series[0].label = label;
    PlotSeries m{"measured |eta|", r.meas_t, {}, "lines lw 1 lc rgb 'black'"};
    for (double e : r.meas_eta) m.y.push_back(e * 1e3);
    p.series.insert(p.series.begin(), m);
    // Show the analysed window [0, 2T] only.
    PlotSpec clipped = p;
    for (auto &s : clipped.series) {
        PlotSeries c{s.label, {}, {}, s.style};
        for (size_t i = 0; i < s.x.size(); ++i)
            if (s.x[i] >= -0.2 && s.x[i] <= 2.0 * r.duration) c.x.push_back(s.x[i]), c.y.push_back(s.y[i]);
        s = c;
    }
    clipped.vline = r.duration;
    std::string fname = label;
    for (char &c : fname)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    plot_png(txn.file("--plot-dir", (std::filesystem::path(dir) / (r.name + "_" + fname + ".png")).string()), clipped);
}

// The model's trace of a run as CSV t,eta (metres) over [0, 1.5 T].
void write_trace(OutputTransaction &txn, const std::string &dir, const ValidationRun &r, const std::string &label)
{
    std::string fname = label;
    for (char &c : fname)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    std::ostream &os = txn.stream("--trace-dir", (std::filesystem::path(dir) / (r.name + "_" + fname + ".csv")).string());
    os << "t,eta\n";
    char line[64];
    for (size_t i = 0; i < r.trace.t.size(); ++i) {
        std::snprintf(line, sizeof line, "%.4f,%.9g\n", r.trace.t[i], r.trace.eta[i]);
        os << line;
    }
}

}  // namespace

int cmd_validate(const std::vector<std::string> &argv)
{
    CommandLine cl(kValidateHelp);
    const ModelOptions model(cl);
    const LiquidOptions liquid(cl);
    double damping_scale = 1.0, height_gain = 1.0, vortex_gain = 0.0;
    const CLI::Option *opt_ds = cl.number("damping-scale", damping_scale, "K", true);
    const CLI::Option *opt_hg = cl.number("height-gain", height_gain, "G", true);
    const CLI::Option *opt_vg = cl.number("vortex-gain", vortex_gain, "C", false);
    bool axis_heights = false, static_correction = false;
    cl.flag("axis-heights", axis_heights);
    cl.flag("static-correction", static_correction);
    double residual_mm = 0.0;
    const CLI::Option *opt_hf = cl.number("residual-height", residual_mm, "MM", false);
    double drag_damping = 0.0;
    const CLI::Option *opt_dd = cl.number("drag-damping", drag_damping, "D", false);
    double spin_damping = 0.0;
    const CLI::Option *opt_sd = cl.number("spin-damping", spin_damping, "B", false);
    std::string data, json_file, plot_dir, worst_dir, trace_dir, preset;
    bool standard = false, md = false;
    const CLI::Option *opt_preset = cl.text("preset", preset, "P");
    cl.text("worst-plot-dir", worst_dir, "DIR");
    cl.required("data", data, "DIR");
    cl.flag("standard", standard);
    cl.text("json", json_file, "FILE");
    cl.text("plot-dir", plot_dir, "DIR");
    cl.text("trace-dir", trace_dir, "DIR");
    cl.flag("markdown", md);
    cl.parse(argv);
    std::vector<ValidationConfig> configs;
    if (standard) {
        std::string o = model.first_given();
        if (o.empty()) o = liquid.first_given();
        const std::pair<const CLI::Option *, const char *> cal[] = {
            {opt_ds, "--damping-scale"}, {opt_hg, "--height-gain"}, {opt_vg, "--vortex-gain"},
            {opt_sd, "--spin-damping"}, {opt_hf, "--residual-height"}, {opt_dd, "--drag-damping"}};
        for (const auto &x : cal)
            if (o.empty() && given(x.first)) o = x.second;
        if (o.empty() && given(opt_preset)) o = "--preset";
        if (!o.empty()) throw UsageError("--standard fixes the models; drop " + o);
        configs = standard_validation_configs();
        for (const ValidationConfig &c : fidelity_validation_configs()) configs.push_back(c);
    } else if (given(opt_preset)) {
        if (preset != "calibrated") throw UsageError("--preset: unknown '" + printable(preset) + "' (calibrated)");
        std::string o = model.first_given();
        if (o.empty()) o = liquid.first_given();
        const std::pair<const CLI::Option *, const char *> cal[] = {
            {opt_ds, "--damping-scale"}, {opt_hg, "--height-gain"}, {opt_vg, "--vortex-gain"},
            {opt_sd, "--spin-damping"}, {opt_hf, "--residual-height"}, {opt_dd, "--drag-damping"}};
        for (const auto &x : cal)
            if (o.empty() && given(x.first)) o = x.second;
        if (!o.empty()) throw UsageError("--preset fixes the model; drop " + o);
        configs.push_back(calibrated_validation_config());
    } else {
        const ModelChoice mc = model.choice();
        ValidationConfig c;
        c.settings = mc.settings;
        c.settings.liquid = liquid.choice();
        if (vortex_gain < 0) throw UsageError("--vortex-gain: must be >= 0");
        c.settings.damping_scale = damping_scale;
        c.settings.height_gain = height_gain;
        c.settings.vortex_gain = vortex_gain;
        c.settings.axis_heights = axis_heights;
        c.settings.static_correction = static_correction;
        if (!(residual_mm >= 0) || !std::isfinite(residual_mm)) throw UsageError("--residual-height: must be >= 0");
        c.settings.residual_height = 1e-3 * residual_mm;
        if (!(drag_damping >= 0) || !std::isfinite(drag_damping)) throw UsageError("--drag-damping: must be >= 0");
        c.settings.drag_damping = drag_damping;
        if (spin_damping < 0) throw UsageError("--spin-damping: must be >= 0");
        c.settings.spin_damping = spin_damping;
        c.n_modes = mc.n_modes;
        c.label = std::string(model_name(mc.settings.config.model)) + " N=" + std::to_string(mc.n_modes) + " " +
                  height_formula_name(mc.settings.config.formula);
        if (c.settings.liquid.rotation != SLOSH_LIQUID_CONTAINER)
            c.label += std::string(" ") + liquid_rotation_name(c.settings.liquid.rotation);
        configs.push_back(c);
    }
    // Every output (JSON and all plots) is staged and written together at the end.
    OutputTransaction txn;
    check_file_name("--data", data);
    const std::vector<std::string> dirs = list_validation_runs(data);
    for (const auto &d : dirs) {
        check_file_name("--data", d);
        for (const char *f : {"meta.json", "motion.csv", "measured.csv"}) txn.input(d + "/" + f);
    }
    std::ostream *json = json_file.empty() ? nullptr : &txn.stream("--json", json_file);
    if (!plot_dir.empty()) txn.folder("--plot-dir", plot_dir);
    if (!worst_dir.empty()) txn.folder("--worst-plot-dir", worst_dir);
    if (!trace_dir.empty()) txn.folder("--trace-dir", trace_dir);
    std::vector<std::vector<ValidationRun>> results(configs.size());
    for (size_t c = 0; c < configs.size(); ++c)
        for (const auto &d : dirs) {
            ValidationRun r = validate_run(d, configs[c]);
            if (!plot_dir.empty()) plot_run(txn, plot_dir, r, configs[c].label);
            if (!trace_dir.empty()) write_trace(txn, trace_dir, r, configs[c].label);
            r.trace = HeightTrace();  // keep memory bounded
            results[c].push_back(std::move(r));
        }
    // The worst run (largest |eps|) of each configuration, run again for its plot.
    if (!worst_dir.empty())
        for (size_t c = 0; c < configs.size(); ++c) {
            size_t w = 0;
            for (size_t r = 0; r < dirs.size(); ++r)
                if (std::fabs(results[c][r].idx.eps) > std::fabs(results[c][w].idx.eps)) w = r;
            plot_run(txn, worst_dir, validate_run(dirs[w], configs[c]), configs[c].label + " worst");
        }

    int outside = 0;
    double lo = 1e300, hi = 0;
    for (const auto &r : results[0]) {
        const double ratio = r.height / r.radius;
        if (ratio < SLOSH_FILL_RATIO_VALIDATED_MIN || ratio > SLOSH_FILL_RATIO_VALIDATED_MAX) {
            ++outside;
            lo = std::min(lo, ratio);
            hi = std::max(hi, ratio);
        }
    }
    if (outside)
        std::fprintf(stderr, "warning: %d of %zu runs have h/R in %.3f..%.3f, outside the experimentally validated %.1f..%.1f\n",
                     outside, results[0].size(), lo, hi, SLOSH_FILL_RATIO_VALIDATED_MIN, SLOSH_FILL_RATIO_VALIDATED_MAX);
    const char *sep = md ? " | " : "  ";
    auto row_start = [&]() { return md ? "| " : ""; };
    auto row_end = [&]() { return md ? " |" : ""; };
    // Table 1: per-run peaks and eps/lambda for each configuration.
    std::printf("%s%-28s%s%-5s%s%5s%s%9s", row_start(), "run", sep, "kind", sep, "T [s]", sep, "meas [mm]");
    for (const auto &c : configs) std::printf("%s%14s%s%14s", sep, (c.label + " eps").c_str(), sep, (c.label + " lam").c_str());
    std::printf("%s\n", row_end());
    if (md) {
        std::printf("|---|---|---:|---:");
        for (size_t i = 0; i < configs.size(); ++i) std::printf("|---:|---:");
        std::printf("|\n");
    }
    for (size_t r = 0; r < dirs.size(); ++r) {
        const ValidationRun &v = results[0][r];
        std::printf("%s%-28s%s%-5s%s%5.1f%s%9.2f", row_start(), printable(v.name).c_str(), sep, printable(v.kind).c_str(), sep, v.duration, sep,
                    v.idx.peak_measured * 1e3);
        for (size_t c = 0; c < configs.size(); ++c)
            std::printf("%s%14.2f%s%14.2f", sep, results[c][r].idx.eps, sep, results[c][r].idx.lambda);
        std::printf("%s\n", row_end());
    }
    std::printf("\nsummary over %zu runs [%%]:\n", dirs.size());
    std::printf("%s%-16s%s%9s%s%9s%s%9s%s%9s%s%9s%s%9s%s%9s%s\n", row_start(), "config", sep, "mean eps", sep,
                "mean abs eps", sep, "min eps", sep, "max eps", sep, "mean lam", sep, "mean abs lam", sep, "eps>=-2",
                row_end());
    if (md) std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    std::vector<Summary> sums;
    for (size_t c = 0; c < configs.size(); ++c) {
        const Summary s = summarize_runs(results[c]);
        sums.push_back(s);
        std::printf("%s%-16s%s%9.2f%s%9.2f%s%9.2f%s%9.2f%s%9.2f%s%9.2f%s%8.0f%%%s\n", row_start(),
                    configs[c].label.c_str(), sep, s.mean_eps, sep, s.mean_abs_eps, sep, s.min_eps, sep, s.max_eps, sep,
                    s.mean_lambda, sep, s.mean_abs_lambda, sep, 100.0 * s.conservative, row_end());
    }
    // Decay at rest: the measured damping ratio of mode 1 against the model's.
    std::vector<RestDecay> decay;
    std::vector<double> zeta_model;
    if (standard) {
        const double K = calibrated_constants().values.damping_scale;
        std::printf("\ndecay at rest (mode 1, rest phase [T, T + 4 s], windows of one period above 0.5 mm):\n");
        std::printf("%s%-28s%s%7s%s%10s%s%10s%s%10s%s%10s%s\n", row_start(), "run", sep, "windows", sep, "zeta meas",
                    sep, "delta meas", sep, "zeta_1 eq17", sep, "calibrated", row_end());
        if (md) std::printf("|---|---:|---:|---:|---:|---:|\n");
        for (const ValidationRun &v : results[0]) {
            slosh_container ct;
            slosh_container_water(&ct, v.radius, v.height);
            slosh_params p1;
            slosh_params_compute(&ct, 1, &p1);
            const RestDecay d = measured_rest_decay(v, p1.mode[0].omega);
            decay.push_back(d);
            zeta_model.push_back(p1.mode[0].zeta);
            std::printf("%s%-28s%s%7d%s%10.4f%s%10.4f%s%10.4f%s%10.4f%s\n", row_start(), printable(v.name).c_str(), sep,
                        d.windows, sep, d.zeta_measured, sep, d.log_decrement, sep, p1.mode[0].zeta, sep,
                        p1.mode[0].zeta * K, row_end());
        }
    }
    if (json) {
        Json js;
        js["data"] = data;
        js["configs"] = Json::array();
        for (size_t c = 0; c < configs.size(); ++c) {
            const Summary &s = sums[c];
            Json runs = Json::array();
            for (const ValidationRun &v : results[c])
                runs.push_back({{"name", v.name},
                                {"kind", v.kind},
                                {"duration", json_number(v.duration, "duration")},
                                {"peak_measured", json_number(v.idx.peak_measured, "peak_measured")},
                                {"peak_model", json_number(v.idx.peak_model, "peak_model")},
                                {"eps", json_number(v.idx.eps, "eps")},
                                {"lambda", json_number(v.idx.lambda, "lambda")}});
            js["configs"].push_back({{"label", configs[c].label},
                                     {"model", model_name(configs[c].settings.config.model)},
                                     {"height_formula", height_formula_name(configs[c].settings.config.formula)},
                                     {"modes", configs[c].n_modes},
                                     {"summary",
                                      {{"mean_eps", json_number(s.mean_eps, "mean_eps")},
                                       {"mean_abs_eps", json_number(s.mean_abs_eps, "mean_abs_eps")},
                                       {"min_eps", json_number(s.min_eps, "min_eps")},
                                       {"max_eps", json_number(s.max_eps, "max_eps")},
                                       {"mean_lambda", json_number(s.mean_lambda, "mean_lambda")},
                                       {"mean_abs_lambda", json_number(s.mean_abs_lambda, "mean_abs_lambda")},
                                       {"conservative_fraction", json_number(s.conservative, "conservative")}}},
                                     {"runs", std::move(runs)}});
        }
        if (!decay.empty()) {
            js["rest_decay"] = Json::array();
            for (size_t r = 0; r < decay.size(); ++r) {
                Json d = {{"name", results[0][r].name}, {"windows", decay[r].windows},
                          {"zeta_model", json_number(zeta_model[r], "zeta_model")}};
                if (std::isfinite(decay[r].zeta_measured)) {
                    d["zeta_measured"] = json_number(decay[r].zeta_measured, "zeta_measured");
                    d["log_decrement"] = json_number(decay[r].log_decrement, "log_decrement");
                }
                js["rest_decay"].push_back(d);
            }
        }
        *json << json_text(js);
    }
    txn.commit();
    return 0;
}

}  // namespace slosh
