// paper_paths.cpp - Table 3 paths: geometry in the path parameter sigma and
// the chain rule S_dd = S'' sigma_d^2 + S' sigma_dd.
#include "paper_paths.hpp"

#include <cmath>

#include "estimate_run.hpp"

namespace slosh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A function of sigma with its first two sigma-derivatives.
struct Jet {
    double v = 0, d = 0, dd = 0;
};

Jet jet_sin(double k, double phase, double sigma, double amp)
{
    return {amp * std::sin(k * sigma + phase), amp * k * std::cos(k * sigma + phase),
            -amp * k * k * std::sin(k * sigma + phase)};
}
Jet jet_cos(double k, double phase, double sigma, double amp)
{
    return {amp * std::cos(k * sigma + phase), -amp * k * std::sin(k * sigma + phase),
            -amp * k * k * std::cos(k * sigma + phase)};
}
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
Jet operator*(double s, Jet a) { return {s * a.v, s * a.d, s * a.dd}; }
Jet sq(Jet a) { return {a.v * a.v, 2 * a.v * a.d, 2 * (a.d * a.d + a.v * a.dd)}; }
Jet constant(double c) { return {c, 0, 0}; }

struct PathJets {
    Jet x, y, z, rot;
};

PathJets geometry(PaperPath p, double s, const PathConstants &k)
{
    PathJets g;
    const double b2 = k.b * k.b;
    switch (p) {
    case PaperPath::Se:
    case PaperPath::Te:
        g.x = jet_cos(2 * kPi, kPi / 2, s, k.a);
        g.y = jet_sin(4 * kPi, kPi, s, -k.a / 2);
        g.z = (1.0 / b2) * (sq(g.y) + (-1.0) * sq(g.x));
        g.rot = (p == PaperPath::Se) ? Jet{5 * kPi * s, 5 * kPi, 0} : jet_sin(2 * kPi, 0, s, -k.tilt);
        break;
    case PaperPath::Sc:
    case PaperPath::Tc: {
        // theta = 4 pi sigma for both (Tc prints the same circle in sigma).
        g.x = jet_cos(4 * kPi, 0, s, k.d) + constant(-k.d);
        g.y = jet_sin(4 * kPi, 0, s, -k.d);
        const Jet yd = g.y + constant(k.d);
        g.z = (1.0 / b2) * (sq(g.x) + (-1.0) * sq(yd)) + constant(-k.d * k.d / b2);
        g.rot = (p == PaperPath::Sc) ? Jet{4 * kPi * s, 4 * kPi, 0} : jet_sin(2 * kPi, 0, s, -k.tilt);
        break;
    }
    case PaperPath::Sg:
    case PaperPath::Tg:
        g.x = jet_cos(1.5 * kPi, 0, s, k.d) + Jet{k.b * s, k.b, 0} + constant(-k.d);
        g.y = jet_sin(1.5 * kPi, 0, s, -k.d);
        // Sg prints (d/2) sin(4/3 theta) with theta = 1.5 pi sigma: the same as Tg's (d/2) sin(2 pi sigma).
        g.z = jet_sin(2 * kPi, 0, s, k.d / 2);
        g.rot = (p == PaperPath::Sg) ? Jet{1.5 * kPi * s, 1.5 * kPi, 0} : jet_sin(2 * kPi, 0, s, k.tilt);
        break;
    }
    return g;
}

void chain(const Jet &j, const LawSample &l, double &v, double &dv, double &ddv)
{
    v = j.v;
    dv = j.d * l.ds;
    ddv = j.dd * l.ds * l.ds + j.d * l.dds;
}

}  // namespace

bool paper_path_from_name(const std::string &name, PaperPath *out)
{
    for (PaperPath p : all_paper_paths())
        if (name == paper_path_name(p)) {
            *out = p;
            return true;
        }
    return false;
}

const char *paper_path_name(PaperPath p)
{
    switch (p) {
    case PaperPath::Se: return "Se";
    case PaperPath::Sc: return "Sc";
    case PaperPath::Sg: return "Sg";
    case PaperPath::Te: return "Te";
    case PaperPath::Tc: return "Tc";
    case PaperPath::Tg: return "Tg";
    }
    return "?";
}

std::vector<PaperPath> all_paper_paths()
{
    return {PaperPath::Se, PaperPath::Sc, PaperPath::Sg, PaperPath::Te, PaperPath::Tc, PaperPath::Tg};
}

double paper_path_duration(PaperPath p)
{
    switch (p) {
    case PaperPath::Se: return 5.0;
    case PaperPath::Sc: return 6.3;
    case PaperPath::Sg: return 2.8;
    case PaperPath::Te: return 6.0;
    case PaperPath::Tc: return 6.5;
    case PaperPath::Tg: return 2.5;
    }
    return 0;
}

std::vector<PathConstant> paper_path_constants(PaperPath p)
{
    switch (p) {
    case PaperPath::Se: return {PathConstant::A, PathConstant::B};
    case PaperPath::Te: return {PathConstant::A, PathConstant::B, PathConstant::Tilt};
    case PaperPath::Sc:
    case PaperPath::Sg: return {PathConstant::B, PathConstant::D};
    case PaperPath::Tc:
    case PaperPath::Tg: return {PathConstant::B, PathConstant::D, PathConstant::Tilt};
    }
    return {};
}

RotationKind paper_path_kind(PaperPath p)
{
    return (p == PaperPath::Se || p == PaperPath::Sc || p == PaperPath::Sg) ? RotationKind::Scara
                                                                            : RotationKind::Tilt;
}

PaperPathMotion::PaperPathMotion(PaperPath path, double duration, const PathConstants &k)
    : path_(path), law_(duration), k_(k)
{
}

MotionSample PaperPathMotion::at(double t) const
{
    const LawSample l = law_.at(t);
    const PathJets g = geometry(path_, l.s, k_);
    MotionSample m;
    m.t = t;
    chain(g.x, l, m.pos[0], m.vel[0], m.acc[0]);
    chain(g.y, l, m.pos[1], m.vel[1], m.acc[1]);
    chain(g.z, l, m.pos[2], m.vel[2], m.acc[2]);
    chain(g.rot, l, m.angle, m.rate, m.accel);
    return m;
}

Motion PaperPathMotion::sample(double rate_hz, double t_end) const
{
    Motion m;
    m.kind = kind();
    const long n = checked_sample_count(t_end, rate_hz, std::string("path ") + paper_path_name(path_));
    m.samples.reserve(static_cast<size_t>(n + 1));
    for (long i = 0; i <= n; ++i) m.samples.push_back(at(static_cast<double>(i) / rate_hz));
    return m;
}

}  // namespace slosh
