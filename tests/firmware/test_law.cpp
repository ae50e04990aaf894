// Law player (slosh_law) and its tick integration (slosh_ctrl_play_law), in
// the build this program is linked with: test_law (double) and test_law_f32
// (float, the MCU build). The reference is an analytic law (sums of sines:
// every derivative in closed form), tabulated at the knots from its exact
// values; tolerances come from the quintic Hermite remainder (Peano kernel of
// the interpolation error, computed here independently of the firmware) plus
// a rounding allowance for the type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_law.h"
#include "slosh/slosh_law_image.h"

namespace {

constexpr bool kDouble = sizeof(slosh_real) == sizeof(double);
constexpr double kPi = 3.14159265358979323846;

// f(t) = c + l t + sum_i A_i sin(w_i t + phi_i), with any derivative exactly.
struct Coord {
    double c = 0, l = 0;
    std::vector<double> A, w, phi;
    double d(int n, double t) const
    {
        double v = n == 0 ? c + l * t : (n == 1 ? l : 0.0);
        for (size_t i = 0; i < A.size(); ++i) v += A[i] * std::pow(w[i], n) * std::sin(w[i] * t + phi[i] + n * kPi / 2);
        return v;
    }
    double m6() const
    {
        double m = 0;
        for (size_t i = 0; i < A.size(); ++i) m += std::fabs(A[i]) * std::pow(w[i], 6);
        return m;
    }
};

// Rest to rest on [0, T]: x a cycloid, y a bump out and back, z a small
// cycloid, gamma a cycloid; starting at `start`.
struct Analytic {
    double T;
    Coord c[4];
    Analytic(double T_, const double start[4], double X, double Y, double Z, double G) : T(T_)
    {
        const double w = 2 * kPi / T;
        const double amp[4] = {X, 0, Z, G};
        for (int i : {0, 2, 3}) {
            c[i].c = start[i];
            c[i].l = amp[i] / T;
            c[i].A = {-amp[i] / (2 * kPi)};
            c[i].w = {w};
            c[i].phi = {0};
        }
        // Y (1 - cos wt)^2 / 4 = Y (3/8 - cos(wt)/2 + cos(2wt)/8)
        c[1].c = start[1] + 3 * Y / 8;
        c[1].A = {-Y / 2, Y / 8};
        c[1].w = {w, 2 * w};
        c[1].phi = {kPi / 2, kPi / 2};
    }
    double d(int coord, int n, double t) const
    {
        if (t >= T) return n == 0 ? c[coord].d(0, T) : 0.0;
        return c[coord].d(n, t);
    }
};

struct Table {
    std::vector<slosh_law_knot> knots;
    slosh_law law{};
    double h = 0;
};

// Knots at k h, h = 10 ticks, n_seg = T / h (T a multiple of h).
Table tabulate(const Analytic &a, double dt, int ticks_per_seg)
{
    Table tb;
    tb.h = ticks_per_seg * dt;
    const int n = static_cast<int>(std::lround(a.T / tb.h));
    tb.knots.resize(n + 1);
    for (int k = 0; k <= n; ++k)
        for (int i = 0; i < 4; ++i) {
            const double t = k * tb.h;
            tb.knots[k].p[i] = static_cast<slosh_real>(a.d(i, 0, t));
            const bool rest = k == 0 || k == n;
            tb.knots[k].v[i] = rest ? 0 : static_cast<slosh_real>(a.d(i, 1, t));
            tb.knots[k].a[i] = rest ? 0 : static_cast<slosh_real>(a.d(i, 2, t));
            tb.knots[k].d[i] = k == n ? 0 : static_cast<slosh_real>(a.d(i, 0, (k + 1) * tb.h) - a.d(i, 0, t));
        }
    tb.law.dt = static_cast<slosh_real>(dt);
    tb.law.seg_sub = ticks_per_seg << SLOSH_LAW_SUB_BITS;
    tb.law.n_seg = n;
    tb.law.knots = tb.knots.data();
    return tb;
}

// Quintic Hermite interpolation on [0, 1] of end values (p, v, a) at 1 only
// (zero at 0): the n-th derivative at tau, from the monomial coefficients.
double hermite_right(double p, double v, double a, double tau, int n)
{
    const double c3 = 10 * p - 4 * v + a / 2, c4 = -15 * p + 7 * v - a, c5 = 6 * p - 3 * v + a / 2;
    const double c[6] = {0, 0, 0, c3, c4, c5};
    double s = 0;
    for (int i = n; i < 6; ++i) {
        double f = 1;
        for (int j = 0; j < n; ++j) f *= i - j;
        s += c[i] * f * std::pow(tau, i - n);
    }
    return s;
}

// Peano constants: sup_tau int_0^1 |d^n/dtau^n K(tau, sigma)| dsigma with
// K = (tau - sigma)_+^5 / 5! minus its Hermite interpolant, so that
// |e^(n)| <= C_n h^(6-n) max|f^(6)| on a segment of length h.
double peano_constant(int n)
{
    double best = 0;
    const int NT = 200, NS = 800;
    for (int it = 0; it <= NT; ++it) {
        const double tau = static_cast<double>(it) / NT;
        double integral = 0;
        for (int is = 0; is < NS; ++is) {
            const double s = (is + 0.5) / NS, u = 1 - s;
            double g = 0;  // n-th derivative of (tau - s)_+^5 / 120
            if (tau > s) {
                double f = 1;
                for (int j = 0; j < n; ++j) f *= 5 - j;
                g = f * std::pow(tau - s, 5 - n) / 120;
            }
            const double k = g - hermite_right(std::pow(u, 5) / 120, std::pow(u, 4) / 24, std::pow(u, 3) / 6, tau, n);
            integral += std::fabs(k) / NS;
        }
        best = std::max(best, integral);
    }
    return best;
}

constexpr double kEps = kDouble ? 1.1e-16 : 6e-8;  // unit roundoff of slosh_real

// Rounding allowance of the n-th derivative: the segment data D, h v, h^2 a
// (|.| <= h vmax + h^2 amax) each carry about one rounding, and the n-th
// tau-derivative sums them with weights whose absolute sum is K_n (from the
// Hermite coefficients c1..c5 in D, V0, V1, A0, A1: 22, 32.5 and 13 for
// c3, c4, c5, times the derivative factors), divided by h^n; positions also
// carry a few ulp of their magnitude.
double rounding(int n, double vmax, double amax, double pmax, double h)
{
    const double K[5] = {8, 263, 783, 1692, 2340};
    return 2 * K[n] * kEps * (vmax * h + amax * h * h) / std::pow(h, n) + (n == 0 ? 4 * kEps * pmax : 0.0);
}

double norm3(const slosh_real *v)
{
    return std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
}

slosh_ctrl_config config()
{
    slosh_container water;
    slosh_container_water(&water, SLOSH_R(0.049), SLOSH_R(0.078));
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, &water);
    cfg.initial_position[0] = SLOSH_R(-0.2);
    cfg.initial_position[1] = SLOSH_R(0.1);
    cfg.initial_position[2] = SLOSH_R(0.3);
    cfg.initial_gamma = SLOSH_R(-1.0);
    return cfg;
}

const double kStart[4] = {-0.2, 0.1, 0.3, -1.0};

}  // namespace

// The Hermite remainder constant for position is 1/46080 exactly ((1/2)^6 / 6!);
// the numerical Peano constant must reproduce it (checks the kernel code).
TEST(Law, PeanoConstantOfPositionIsTheClosedForm)
{
    EXPECT_NEAR(peano_constant(0), 1.0 / 46080, 0.01 / 46080);
}

// Every derivative of the played law against the analytic one on a dense grid
// of law times (every tick and between ticks), within C_n h^(6-n) M6 plus rounding.
TEST(Law, MatchesTheAnalyticLawWithinTheInterpolationBound)
{
    const double dt = 1e-3;
    const Analytic a(1.23, kStart, 0.4, 0.15, 0.05, 2.0);
    const Table tb = tabulate(a, dt, 10);
    slosh_law_bounds b;
    ASSERT_EQ(slosh_law_check(&tb.law, &b), SLOSH_OK);
    double vmax[4] = {0, 0, 0, 0}, amax[4] = {0, 0, 0, 0}, pmax[4] = {0, 0, 0, 0};
    for (int q = 0; q <= 2000; ++q)
        for (int i = 0; i < 4; ++i) {
            const double t = a.T * q / 2000;
            pmax[i] = std::max(pmax[i], std::fabs(a.d(i, 0, t)));
            vmax[i] = std::max(vmax[i], std::fabs(a.d(i, 1, t)));
            amax[i] = std::max(amax[i], std::fabs(a.d(i, 2, t)));
        }
    double C[5];
    for (int n = 0; n < 5; ++n) C[n] = 1.05 * peano_constant(n);  // 5 % for the quadrature of the kernel
    double worst[5] = {0, 0, 0, 0, 0}, ratio[5] = {0, 0, 0, 0, 0};
    const int64_t end = slosh_law_end(&tb.law);
    for (int64_t sub = 0; sub <= end + 65536; sub += 65536 / 4) {
        slosh_law_sample s;
        slosh_law_eval(&tb.law, sub, nullptr, &s);
        const double t = static_cast<double>(sub) / 65536.0 * dt;
        const slosh_real *got[5] = {s.p, s.v, s.a, s.j, s.s};
        for (int n = 0; n < 5; ++n) {
            if (t >= a.T && n >= 3) continue;  // past the end: rest, the table's jerk/snap end there too
            for (int i = 0; i < 4; ++i) {
                const double ref = a.d(i, n, std::min(t, a.T));
                const double err = std::fabs(double(got[n][i]) - ref);
                worst[n] = std::max(worst[n], err);
                const double round = rounding(n, vmax[i], amax[i], pmax[i], tb.h);
                const double tol = C[n] * std::pow(tb.h, 6 - n) * a.c[i].m6() + round;
                ratio[n] = std::max(ratio[n], err / tol);
                ASSERT_LE(err, tol) << "coordinate " << i << " derivative " << n << " t " << t;
            }
        }
    }
    std::printf("worst |error| p %.2e m, v %.2e, a %.2e, j %.2e, s %.2e (worst error / tolerance %.2f %.2f %.2f %.2f %.2f)\n",
                worst[0], worst[1], worst[2], worst[3], worst[4], ratio[0], ratio[1], ratio[2], ratio[3], ratio[4]);
    if (!kDouble) {
        EXPECT_LT(worst[0], 1e-6);  // the float build plays the law to 1 um
    }
}

// The Bernstein bounds contain every sampled value and are close to the sampled maxima.
TEST(Law, BoundsContainTheLaw)
{
    const Analytic a(1.23, kStart, 0.4, 0.15, 0.05, 2.0);
    const Table tb = tabulate(a, 1e-3, 10);
    slosh_law_bounds b;
    ASSERT_EQ(slosh_law_check(&tb.law, &b), SLOSH_OK);
    double m[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
    double lo[4], hi[4];
    for (int i = 0; i < 4; ++i) lo[i] = hi[i] = kStart[i];
    for (int64_t sub = 0; sub <= slosh_law_end(&tb.law); sub += 4096) {
        slosh_law_sample s;
        slosh_law_eval(&tb.law, sub, nullptr, &s);
        const slosh_real *d[4] = {s.v, s.a, s.j, s.s};
        for (int k = 0; k < 4; ++k) {
            m[0][k] = std::max(m[0][k], norm3(d[k]));
            m[1][k] = std::max(m[1][k], std::fabs(double(d[k][3])));
        }
        for (int i = 0; i < 4; ++i) {
            lo[i] = std::min(lo[i], double(s.p[i]));
            hi[i] = std::max(hi[i], double(s.p[i]));
        }
    }
    const double rel = kDouble ? 1e-12 : 1e-5;
    for (int part = 0; part < 2; ++part) {
        const double bk[4] = {b.vel[part], b.acc[part], b.jerk[part], b.snap[part]};
        const double vmax = m[part][0], amax = m[part][1];
        for (int k = 0; k < 4; ++k) {
            // the sampled values carry the evaluation's rounding (sqrt 3 for the norm)
            EXPECT_GE(bk[k] * (1 + rel) + 2 * rounding(k + 1, vmax, amax, 0, 0.01), m[part][k]) << part << " " << k;
            EXPECT_LE(bk[k], 1.05 * m[part][k] + 1e-9) << part << " " << k;  // tight at 10 ms segments
        }
    }
    for (int i = 0; i < 4; ++i) {
        EXPECT_LE(double(b.lo[i]), lo[i] + rel);
        EXPECT_GE(double(b.hi[i]), hi[i] - rel);
    }
}

// Bad tables: the status of each, and the bounds left untouched.
TEST(Law, BadTablesAreRejectedAndChangeNothing)
{
    const Analytic a(0.5, kStart, 0.1, 0.0, 0.0, 0.5);
    Table tb = tabulate(a, 1e-3, 10);
    slosh_law_bounds b, before;
    std::memset(&b, 0x5a, sizeof b);
    before = b;
    auto expect = [&](const slosh_law &law, slosh_status st) {
        EXPECT_EQ(slosh_law_check(&law, &b), st);
        EXPECT_EQ(std::memcmp(&b, &before, sizeof b), 0);
    };
    EXPECT_EQ(slosh_law_check(nullptr, &b), SLOSH_E_NULL);
    slosh_law l = tb.law;
    l.knots = nullptr;
    expect(l, SLOSH_E_NULL);
    l = tb.law;
    l.dt = 0;
    expect(l, SLOSH_E_RANGE);
    l.dt = SLOSH_R(NAN);
    expect(l, SLOSH_E_NONFINITE);
    l = tb.law;
    l.seg_sub = 65535;
    expect(l, SLOSH_E_RANGE);
    l.seg_sub = (1 << 24) + 1;
    expect(l, SLOSH_E_RANGE);
    l = tb.law;
    l.n_seg = 0;
    expect(l, SLOSH_E_RANGE);
    std::vector<slosh_law_knot> k = tb.knots;
    l = tb.law;
    l.knots = k.data();
    k[3].a[2] = SLOSH_R(INFINITY);
    expect(l, SLOSH_E_NONFINITE);
    k = tb.knots;
    k[0].v[0] = SLOSH_R(1e-3);
    expect(l, SLOSH_E_STATE);
    k = tb.knots;
    k.back().a[3] = SLOSH_R(1e-3);
    expect(l, SLOSH_E_STATE);
    k = tb.knots;
    k[4].d[1] += SLOSH_R(1e-4);  // a step between segments
    expect(l, SLOSH_E_RANGE);
    k = tb.knots;
    k.back().d[0] = SLOSH_R(1e-3);
    expect(l, SLOSH_E_RANGE);
    k = tb.knots;
    const slosh_real big = std::numeric_limits<slosh_real>::max() / 4;
    k[2].p[1] = big;  // finite, but the bounds overflow
    k[1].d[1] = big - k[1].p[1];
    k[2].d[1] = k[3].p[1] - big;
    expect(l, SLOSH_E_NONFINITE);
}

// The tick plays the law: the planned rotation-centre path and gamma are the
// law's samples at t = k dt, flagged LAW and MOVING; at the end the planners
// rest there and the next setpoint starts from that point.
TEST(Law, TickPlaysTheLawAndRestartsThePlannersAtItsEnd)
{
    const slosh_ctrl_config cfg = config();
    const Analytic a(1.23, kStart, 0.4, 0.05, 0.05, 2.0);
    const Table tb = tabulate(a, double(cfg.dt), 10);
    auto c = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_E_STATE);  // one at a time
    const long n = 1230;
    double worst = 0;
    slosh_ctrl_output o;
    for (long k = 1; k <= n; ++k) {
        ASSERT_EQ(slosh_ctrl_step(c.get(), nullptr, &o), SLOSH_OK);
        const double t = k * 1e-3;
        for (int i = 0; i < 3; ++i) worst = std::max(worst, std::fabs(double(o.centre[i]) - a.d(i, 0, t)));
        worst = std::max(worst, std::fabs(double(o.gamma) - a.d(3, 0, t)));
        EXPECT_TRUE(o.flags & SLOSH_CTRL_LAW) << k;
        EXPECT_EQ((o.flags & SLOSH_CTRL_MOVING) != 0, k < n) << k;
        EXPECT_TRUE(std::isfinite(double(o.eta_pmd)) && std::isfinite(double(o.eta_pen)));
    }
    std::printf("tick: played rotation-centre path and gamma vs the analytic law: %.2e\n", worst);
    EXPECT_LT(worst, kDouble ? 1e-9 : 1e-6);
    EXPECT_EQ(double(o.centre_vel[0]), 0.0);
    ASSERT_EQ(slosh_ctrl_step(c.get(), nullptr, &o), SLOSH_OK);
    EXPECT_FALSE(o.flags & (SLOSH_CTRL_LAW | SLOSH_CTRL_MOVING));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(double(o.centre[i]), a.d(i, 0, a.T), kDouble ? 1e-12 : 1e-6);
    // The next move starts from the end point.
    slosh_setpoint sp{{o.centre[0], o.centre[1], SLOSH_R(0.2)}, o.gamma, cfg.lin, cfg.rot, 1};
    ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    EXPECT_LT(std::fabs(double(o.centre[2]) - a.d(2, 0, a.T)), 1e-6);
    EXPECT_NEAR(double(o.centre[0]), a.d(0, 0, a.T), 1e-6);
}

// What play_law refuses leaves the controller byte for byte as it was.
TEST(Law, PlayRefusalsChangeNothing)
{
    slosh_ctrl_config cfg = config();
    const Analytic a(1.23, kStart, 0.4, 0.05, 0.05, 2.0);
    const Table tb = tabulate(a, double(cfg.dt), 10);
    auto c = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    auto snapshot = std::make_unique<slosh_ctrl>();
    std::memcpy(snapshot.get(), c.get(), sizeof(slosh_ctrl));
    auto same = [&] { return std::memcmp(snapshot.get(), c.get(), sizeof(slosh_ctrl)) == 0; };
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), nullptr), SLOSH_E_NULL);
    Table moved = tb;  // starts elsewhere
    for (auto &k : moved.knots) k.p[0] += SLOSH_R(0.01);
    moved.law.knots = moved.knots.data();
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &moved.law), SLOSH_E_RANGE);
    EXPECT_TRUE(same());
    const Analytic wide(1.23, kStart, 1.8, 0, 0, 0.5);  // leaves the workspace (x up to 1.6 m)
    Table w = tabulate(wide, 1e-3, 10);
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &w.law), SLOSH_E_RANGE);
    const Analytic fast(0.3, kStart, 0.4, 0, 0, 0.5);  // acceleration 28 m/s^2 > 3
    Table f = tabulate(fast, 1e-3, 10);
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &f.law), SLOSH_E_RANGE);
    Table other_dt = tb;
    other_dt.law.dt = SLOSH_R(2e-3);
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &other_dt.law), SLOSH_E_RANGE);
    Table bad = tb;
    bad.knots[5].v[1] = SLOSH_R(NAN);
    bad.law.knots = bad.knots.data();
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &bad.law), SLOSH_E_NONFINITE);
    EXPECT_TRUE(same());
    // Mid-motion: refused.
    slosh_setpoint sp{{SLOSH_R(0), SLOSH_R(0.1), SLOSH_R(0.3)}, SLOSH_R(-1.0), cfg.lin, cfg.rot, 1};
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    std::memcpy(snapshot.get(), c.get(), sizeof(slosh_ctrl));
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_E_STATE);
    EXPECT_TRUE(same());
}

// The check in parts gives the whole check's bounds bit for bit, whatever the
// part size, and the same error on a table with one defect.
TEST(Law, CheckInPartsEqualsTheWholeCheck)
{
    const Analytic a(1.23, kStart, 0.4, 0.05, 0.05, 2.0);
    const Table tb = tabulate(a, 1e-3, 10);
    slosh_law_bounds whole;
    ASSERT_EQ(slosh_law_check(&tb.law, &whole), SLOSH_OK);
    for (int32_t part : {1, 2, 7, 50, tb.law.n_seg, tb.law.n_seg + 5}) {
        slosh_law_checker ck;
        ASSERT_EQ(slosh_law_checker_start(&ck, &tb.law), SLOSH_OK);
        slosh_law_bounds b;
        int st, calls = 0;
        while ((st = slosh_law_checker_run(&ck, part, &b)) == 1) ++calls;
        ASSERT_EQ(st, SLOSH_OK) << part;
        EXPECT_EQ(calls + 1, (tb.law.n_seg + part - 1) / part) << part;
        EXPECT_EQ(std::memcmp(&b, &whole, sizeof b), 0) << part;
        EXPECT_EQ(slosh_law_checker_run(&ck, part, &b), SLOSH_E_NULL);  // idle after the end
    }
    Table bad = tb;
    bad.knots[40].p[2] += SLOSH_R(0.01);  // a jump between knots 39 and 40
    bad.law.knots = bad.knots.data();
    EXPECT_EQ(slosh_law_check(&bad.law, nullptr), SLOSH_E_RANGE);
    slosh_law_checker ck;
    ASSERT_EQ(slosh_law_checker_start(&ck, &bad.law), SLOSH_OK);
    EXPECT_EQ(slosh_law_checker_run(&ck, 39, nullptr), 1);  // segments 0..38 pass
    EXPECT_EQ(slosh_law_checker_run(&ck, 1, nullptr), SLOSH_E_RANGE);
    bad = tb;
    bad.knots[tb.law.n_seg].v[0] = SLOSH_R(0.1);  // does not end at rest: seen at the start
    bad.law.knots = bad.knots.data();
    EXPECT_EQ(slosh_law_checker_start(&ck, &bad.law), SLOSH_E_STATE);
    EXPECT_EQ(slosh_law_checker_start(&ck, nullptr), SLOSH_E_NULL);
}

// The float build decodes a law image in place, as the HIL image does: the
// knots land in the image's own memory, equal to the table's (exact: the image
// holds single precision, which is this build's). The double build's knots
// are twice as wide and decode into a separate table.
TEST(Law, ImageDecodesInPlaceInTheFloatBuild)
{
    const slosh_ctrl_config cfg = config();
    const Analytic a(1.23, kStart, 0.4, 0.05, 0.05, 2.0);
    const Table tb = tabulate(a, double(cfg.dt), 10);
    const uint32_t size = slosh_law_image_size(tb.law.n_seg);
    union InPlace {
        uint8_t bytes[32768];
        slosh_law_knot knots[32768 / sizeof(slosh_law_knot)];
    };
    auto u = std::make_unique<InPlace>();
    ASSERT_LE(size, sizeof u->bytes);
    uint32_t len = 0;
    ASSERT_EQ(slosh_law_put_image(&cfg, &tb.law, u->bytes, sizeof u->bytes, &len), SLOSH_OK);
    slosh_ctrl_config c;
    slosh_law l;
    std::vector<slosh_law_knot> separate(tb.knots.size());
    ASSERT_EQ(slosh_law_get_image(u->bytes, len, &c, &l, separate.data(), int32_t(separate.size())), SLOSH_OK);
    if (kDouble) return;  // the double build's knots do not fit their image bytes
    ASSERT_EQ(slosh_law_get_image(u->bytes, len, &c, &l, u->knots, 512), SLOSH_OK);
    EXPECT_EQ(l.knots, u->knots);
    EXPECT_EQ(std::memcmp(u->knots, tb.knots.data(), tb.knots.size() * sizeof(slosh_law_knot)), 0);
    EXPECT_EQ(std::memcmp(separate.data(), tb.knots.data(), tb.knots.size() * sizeof(slosh_law_knot)), 0);
    EXPECT_EQ(c.dt, cfg.dt);
}

// A table checked at configuration starts in O(1) into the same controller
// state, byte for byte, as play_law's own check; the checked start keeps the
// rules that do not depend on the table (dt, limits, start point, state).
TEST(Law, CheckedStartEqualsTheCheckingStart)
{
    const slosh_ctrl_config cfg = config();
    const Analytic a(1.23, kStart, 0.4, 0.05, 0.05, 2.0);
    const Table tb = tabulate(a, double(cfg.dt), 10);
    slosh_law_bounds b;
    ASSERT_EQ(slosh_law_check(&tb.law, &b), SLOSH_OK);
    auto c = std::make_unique<slosh_ctrl>();
    auto d = std::make_unique<slosh_ctrl>();
    std::memset(c.get(), 0, sizeof *c);
    std::memset(d.get(), 0, sizeof *d);
    ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_init(d.get(), &cfg), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_play_checked_law(d.get(), &tb.law, nullptr), SLOSH_E_NULL);
    Table other_dt = tb;
    other_dt.law.dt = SLOSH_R(2e-3);
    EXPECT_EQ(slosh_ctrl_play_checked_law(d.get(), &other_dt.law, &b), SLOSH_E_RANGE);
    slosh_law_bounds fast = b;
    fast.acc[0] = cfg.lin.acc * SLOSH_R(1.01);
    EXPECT_EQ(slosh_ctrl_play_checked_law(d.get(), &tb.law, &fast), SLOSH_E_RANGE);
    slosh_law_bounds out = b;
    out.hi[0] = cfg.workspace_max[0] + SLOSH_R(0.01);
    EXPECT_EQ(slosh_ctrl_play_checked_law(d.get(), &tb.law, &out), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_play_checked_law(d.get(), &tb.law, &b), SLOSH_OK);
    EXPECT_EQ(std::memcmp(&c->law.bounds, &d->law.bounds, sizeof b), 0);
    EXPECT_EQ(c->law.brake_ticks, d->law.brake_ticks);
    EXPECT_EQ(slosh_ctrl_play_checked_law(d.get(), &tb.law, &b), SLOSH_E_STATE);  // one at a time
    long differ = 0;
    for (long k = 1; k <= 1300; ++k) {
        slosh_ctrl_output o, p;
        ASSERT_EQ(slosh_ctrl_step(c.get(), nullptr, &o), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_step(d.get(), nullptr, &p), SLOSH_OK);
        differ += std::memcmp(o.centre, p.centre, sizeof o.centre) != 0 || o.gamma != p.gamma ||
                  o.eta_pmd != p.eta_pmd || o.eta_pen != p.eta_pen || o.flags != p.flags;
    }
    EXPECT_EQ(differ, 0);
}

// The stop setpoint during a law: acceleration and jerk stay within the
// active limits (jerk by differences of the planned acceleration), speed within
// its limit, the centre stays on the law's path, and it comes to rest within the
// brake's duration; rejected setpoints during the law change nothing.
TEST(Law, StopSetpointBrakesWithinTheLimitsOnThePath)
{
    const slosh_ctrl_config cfg = config();
    const Analytic a(3.0, kStart, 0.4, 0.15, 0.05, 2.0);
    const Table tb = tabulate(a, double(cfg.dt), 10);
    const long law_end = 3000;
    for (long stop_at : {200L, 1400L, 2600L, 2950L}) {
        auto c = std::make_unique<slosh_ctrl>();
        ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_OK);
        const int32_t nb = c->law.brake_ticks;
        ASSERT_GT(nb, 0);
        slosh_ctrl_output o, prev;
        slosh_ctrl_rest_output(c.get(), &prev);
        double max_acc = 0, max_jerk = 0, max_racc = 0, max_rjerk = 0, path_dist = 0;
        long k = 1, rest_tick = -1;
        double max_speed_after = 0;
        for (; k <= 4000; ++k) {
            slosh_setpoint sp;
            const slosh_setpoint *spp = nullptr;
            if (k == stop_at - 1) {  // a bad setpoint first: rejected, nothing happens
                slosh_ctrl_stop_setpoint(c.get(), &sp);
                sp.target[0] = SLOSH_R(NAN);
                spp = &sp;
            }
            if (k == stop_at) {
                ASSERT_EQ(slosh_ctrl_stop_setpoint(c.get(), &sp), SLOSH_OK);
                spp = &sp;
            }
            const slosh_status st = slosh_ctrl_step(c.get(), spp, &o);
            if (k == stop_at - 1) {
                EXPECT_EQ(st, SLOSH_E_NONFINITE);
                EXPECT_TRUE(o.flags & SLOSH_CTRL_REJECTED);
                EXPECT_LT(c->law.brake_tick, 0);
            }
            max_acc = std::max(max_acc, norm3(o.centre_acc));
            max_racc = std::max(max_racc, std::fabs(double(o.ddgamma)));
            if (k > 1) {
                double dj[3];
                for (int i = 0; i < 3; ++i) dj[i] = (double(o.centre_acc[i]) - prev.centre_acc[i]) / 1e-3;
                max_jerk = std::max(max_jerk, std::sqrt(dj[0] * dj[0] + dj[1] * dj[1] + dj[2] * dj[2]));
                max_rjerk = std::max(max_rjerk, std::fabs(double(o.ddgamma) - prev.ddgamma) / 1e-3);
            }
            if (k > stop_at) max_speed_after = std::max(max_speed_after, norm3(o.centre_vel));
            // On the path: the nearest analytic point (dense search around the law time).
            const double lt = double(c->law.time) / 65536.0 * 1e-3;
            double best = 1e9;
            for (int q = -40; q <= 40; ++q) {
                const double tt = (k > stop_at ? lt : k * 1e-3) + q * 1e-5;
                double d2 = 0;
                for (int i = 0; i < 3; ++i) d2 += std::pow(double(o.centre[i]) - a.d(i, 0, std::max(0.0, tt)), 2);
                best = std::min(best, std::sqrt(d2));
            }
            if (slosh_law_player_active(&c->law)) path_dist = std::max(path_dist, best);
            prev = o;
            if (!(o.flags & SLOSH_CTRL_MOVING)) {
                rest_tick = k;
                break;
            }
        }
        std::printf("stop at tick %ld: rest at %ld (brake %d ticks), |a| %.3f (limit %.1f), |j| %.2f (%.1f), "
                    "gamma'' %.2f (%.1f), gamma''' %.1f (%.1f), speed after the stop <= %.3f (bound %.3f), off the path %.1e m\n",
                    stop_at, rest_tick, nb, max_acc, double(cfg.lin.acc), max_jerk, double(cfg.lin.jerk), max_racc,
                    double(cfg.rot.acc), max_rjerk, double(cfg.rot.jerk), max_speed_after, double(c->law.bounds.vel[0]),
                    path_dist);
        ASSERT_GT(rest_tick, 0);
        const double rel = 1e-4;
        EXPECT_LE(max_acc, double(cfg.lin.acc) * (1 + rel));
        EXPECT_LE(max_jerk, double(cfg.lin.jerk) * (1 + rel));
        EXPECT_LE(max_racc, double(cfg.rot.acc) * (1 + rel));
        EXPECT_LE(max_rjerk, double(cfg.rot.jerk) * (1 + rel));
        EXPECT_LE(max_speed_after, double(cfg.lin.vel));
        EXPECT_LT(path_dist, kDouble ? 1e-6 : 2e-6);
        // Braking stops sooner than the law would, unless the law ends first.
        EXPECT_LE(rest_tick, std::min(stop_at + nb, law_end));
        // At rest: the planners hold the braked position exactly.
        slosh_ctrl_output r;
        ASSERT_EQ(slosh_ctrl_step(c.get(), nullptr, &r), SLOSH_OK);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(r.centre[i], o.centre[i]);
        EXPECT_EQ(r.gamma, o.gamma);
    }
}
