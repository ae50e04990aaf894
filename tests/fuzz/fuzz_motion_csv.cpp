// fuzz_motion_csv.cpp - libFuzzer target for the motion-CSV parser and the
// estimate pipeline behind `slosh estimate --motion`.
//
// The input is the bytes of a motion file. Every input must either be refused
// with a CsvError, or give a motion whose invariants hold (at least two
// samples, strictly increasing finite times, finite values, unit quaternions);
// that motion then runs through the estimator for every model and height
// formula (double build, and the fixed-point twin for PMD and PEN) on a
// bounded sample count (at most kSamples: the rate is lowered for long
// spans), where it must either be refused with a EstimateError or give a
// trace of the expected length whose heights are all finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "motion_csv.hpp"
#include "estimate_run.hpp"

namespace {

constexpr double kSamples = 400;  // per run, motion and rest

bool finite3(const slosh::Vec3 &v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

void check_motion(const slosh::Motion &m)
{
    if (m.samples.size() < 2) std::abort();
    for (size_t i = 0; i < m.samples.size(); ++i) {
        const slosh::MotionSample &s = m.samples[i];
        if (!std::isfinite(s.t) || (i > 0 && !(s.t > m.samples[i - 1].t))) std::abort();
        if (!finite3(s.pos)) std::abort();
        // Differentiated files may overflow to inf in vel/acc for absurd inputs;
        // the simulation must then refuse them (checked below), so only the
        // values read from the file are required to be finite here.
        if (m.kind == slosh::RotationKind::Pose) {
            const double n2 = s.quat[0] * s.quat[0] + s.quat[1] * s.quat[1] + s.quat[2] * s.quat[2] + s.quat[3] * s.quat[3];
            if (!(std::fabs(std::sqrt(n2) - 1.0) < 1e-3)) std::abort();
        } else if (!std::isfinite(s.angle)) {
            std::abort();
        }
    }
}

struct Case {
    slosh_model_kind model;
    slosh_height_formula formula;
    bool fixed_point;
};

const Case kCases[] = {
    {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, false},     {SLOSH_MODEL_PMD, SLOSH_HEIGHT_L, false},
    {SLOSH_MODEL_PMD, SLOSH_HEIGHT_NL, false},       {SLOSH_MODEL_PMD, SLOSH_HEIGHT_LP, false},
    {SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, false},    {SLOSH_MODEL_LMSD, SLOSH_HEIGHT_PMSD, false},
    {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, false},  {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY, false},
    {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_RAD, false},  {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT, false},
    {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, true},      {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, true},
};

const slosh_params &params()
{
    static const slosh_params p = [] {
        slosh_container c;
        slosh_container_water(&c, 0.049, 0.078);
        slosh_params out;
        if (slosh_params_compute(&c, 2, &out) != SLOSH_OK) std::abort();
        return out;
    }();
    return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    slosh::Motion m;
    try {
        m = slosh::parse_motion_csv(text, "fuzz.csv");
    } catch (const slosh::CsvError &) {
        return 0;
    }
    check_motion(m);
    const double span = m.samples.back().t - m.samples.front().t;
    if (!std::isfinite(span)) return 0;  // t from -1e308 to 1e308: refused by the sample check
    for (const Case &c : kCases) {
        slosh::EstimateSettings s;
        s.config = {c.model, c.formula, c.model == SLOSH_MODEL_PMSD ? 0.58 : 0.0, 2};
        s.fixed_point = c.fixed_point;
        s.rest = 0.25 * span;
        s.rate_hz = std::fmin(1000.0, 0.8 * kSamples / (1.25 * span));
        slosh::HeightTrace tr;
        try {
            tr = slosh::estimate_motion(m, params(), s);
        } catch (const slosh::EstimateError &) {
            continue;
        }
        if (tr.t.empty() || static_cast<double>(tr.t.size()) > kSamples + 2) std::abort();
        if (tr.eta.size() != tr.t.size() || tr.mode.size() != 2) std::abort();
        for (size_t i = 0; i < tr.t.size(); ++i) {
            if (!std::isfinite(tr.eta[i])) std::abort();
            if (tr.mode[0].size() != tr.t.size() || tr.mode[1].size() != tr.t.size()) std::abort();
        }
        (void)slosh::summarize(tr);
    }
    return 0;
}
