// validation.cpp - runs the estimator on measured experiments (see header).
#include "validation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "json.hpp"
#include "motion_csv.hpp"

namespace slosh {

namespace fs = std::filesystem;

std::vector<std::string> list_validation_runs(const std::string &dir)
{
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw CsvError(dir + ": not a directory");
    std::vector<std::string> runs;
    for (const auto &e : fs::directory_iterator(dir, ec))
        if (e.is_directory() && fs::exists(e.path() / "meta.json")) runs.push_back(e.path().string());
    if (ec) throw CsvError(dir + ": cannot list: " + ec.message());
    if (runs.empty()) throw CsvError(dir + ": no experiment folders (sub-folders with meta.json)");
    std::sort(runs.begin(), runs.end());
    return runs;
}

namespace {

double interp(const HeightTrace &tr, double t)
{
    if (tr.t.empty()) return 0;
    if (t <= tr.t.front()) return tr.t.front() - t < 1e-12 ? tr.eta.front() : 0.0;  // at rest before
    if (t >= tr.t.back()) return tr.eta.back();
    const size_t j = static_cast<size_t>(std::upper_bound(tr.t.begin(), tr.t.end(), t) - tr.t.begin());
    const size_t i = j - 1;
    const double s = (t - tr.t[i]) / (tr.t[j] - tr.t[i]);
    return tr.eta[i] + s * (tr.eta[j] - tr.eta[i]);
}

// Trapezoid rule over [a, b] on the grid t (clipped at the ends); g(x, k)
// evaluates the integrand at x inside the segment [t[k], t[k+1]].
template <class F>
double integrate(const std::vector<double> &t, F g, double a, double b)
{
    double sum = 0;
    for (size_t k = 0; k + 1 < t.size(); ++k) {
        const double t0 = std::max(a, t[k]), t1 = std::min(b, t[k + 1]);
        if (t1 <= t0) continue;
        sum += 0.5 * (g(t0, k) + g(t1, k)) * (t1 - t0);
    }
    return sum;
}

}  // namespace

AccuracyIndices accuracy_indices(const HeightTrace &model, const std::vector<double> &mt,
                                 const std::vector<double> &me, double T)
{
    AccuracyIndices r;
    for (size_t i = 0; i < model.t.size(); ++i)
        if (model.t[i] >= 0 && model.t[i] <= T) r.peak_model = std::max(r.peak_model, model.eta[i]);
    for (size_t i = 0; i < mt.size(); ++i)
        if (mt[i] >= 0 && mt[i] <= T) r.peak_measured = std::max(r.peak_measured, me[i]);
    if (!(r.peak_measured > 0)) throw CsvError("measured data: no positive height during the motion");
    r.eps = (r.peak_model - r.peak_measured) / r.peak_measured * 100.0;
    auto meas = [&](double t, size_t k) {  // measured, linear inside segment k
        return me[k] + (t - mt[k]) / (mt[k + 1] - mt[k]) * (me[k + 1] - me[k]);
    };
    const double den = integrate(mt, meas, 0.0, T);
    const double num =
        integrate(mt, [&](double t, size_t k) { return interp(model, t) - meas(t, k); }, T, 1.5 * T);
    if (!(den > 0)) throw CsvError("measured data: zero integral during the motion");
    r.lambda = num / den * (T / (0.5 * T)) * 100.0;
    return r;
}

ValidationRun validate_run(const std::string &run_dir, const ValidationConfig &cfg)
{
    const fs::path dir(run_dir);
    ValidationRun run;
    run.name = dir.filename().string();
    const Json meta = parse_json(read_text_file((dir / "meta.json").string()), (dir / "meta.json").string());
    try {
        run.kind = json_string_at(meta, "kind");
        run.duration = json_number_at(meta, "duration");
        run.radius = json_number_at(meta, "radius");
        run.height = json_number_at(meta, "height");
    } catch (const JsonError &e) {
        throw CsvError((dir / "meta.json").string() + ": " + e.what());
    }
    if (!(run.duration > 0)) throw CsvError((dir / "meta.json").string() + ": duration must be positive");
    const Motion motion = read_motion_csv((dir / "motion.csv").string());
    const CsvTable meas = parse_numeric_csv(read_text_file((dir / "measured.csv").string()),
                                            (dir / "measured.csv").string());
    const int it = meas.column("t"), ie = meas.column("eta");
    if (it < 0 || ie < 0) throw CsvError((dir / "measured.csv").string() + ": needs columns t,eta");
    for (const auto &row : meas.rows) {
        if (!run.meas_t.empty() && !(row[it] > run.meas_t.back()))
            throw CsvError((dir / "measured.csv").string() + ": time not strictly increasing");
        run.meas_t.push_back(row[it]);
        run.meas_eta.push_back(std::fabs(row[ie]));
    }
    slosh_container c;
    slosh_container_water(&c, run.radius, run.height);
    slosh_params p;
    const slosh_status st = slosh_params_compute(&c, cfg.n_modes, &p);
    if (st < 0) throw CsvError((dir / "meta.json").string() + ": container parameters: " + slosh_status_str(st));
    EstimateSettings s = cfg.settings;
    const double t_last = motion.samples.back().t;
    s.rest = std::max(0.0, 1.5 * run.duration - t_last) + 0.01;
    try {
        run.trace = estimate_motion(motion, p, s);
    } catch (const EstimateError &e) {
        std::ostringstream os;
        os << run_dir << " (duration " << run.duration << " s in meta.json): " << e.what();
        throw EstimateError(os.str());
    }
    run.idx = accuracy_indices(run.trace, run.meas_t, run.meas_eta, run.duration);
    return run;
}

std::vector<ValidationConfig> standard_validation_configs()
{
    std::vector<ValidationConfig> v;
    for (int n = 1; n <= 3; ++n) {
        ValidationConfig c;
        c.label = "PMD N=" + std::to_string(n);
        c.n_modes = n;
        c.settings.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
        v.push_back(c);
    }
    ValidationConfig pen;
    pen.label = "PEN-tan";
    pen.n_modes = 1;
    pen.settings.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1};
    v.push_back(pen);
    ValidationConfig penxy = pen;
    penxy.label = "PEN-tan-xy";
    penxy.settings.config.formula = SLOSH_HEIGHT_PEN_TAN_XY;
    v.push_back(penxy);
    return v;
}

}  // namespace slosh
