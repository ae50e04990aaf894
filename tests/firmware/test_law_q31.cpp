// Fixed-point law player (slosh_law_q31) and the fixed tick playing a law,
// against the double build: the same table designed by slosh_qdesign_law.
// Tolerances from the quantisation: knot positions 2^-(s0 + 8), velocities
// 2^-s1, accelerations 2^-s2, spread over a segment by the Hermite weights
// (K_n, as in test_law.cpp) and divided by h^n, plus 2 LSB of the output level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <memory>
#include <vector>

#include "slosh/slosh_law_image.h"
#include "slosh/slosh_law_image_q31.h"
#include "slosh/slosh_qdesign.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// x, z, gamma cycloids and a y bump, rest to rest on [0, T] from `start`.
double law_d(int coord, int n, double t, double T, const double start[4], const double amp[4])
{
    const double w = 2 * kPi / T;
    if (t >= T) t = T;
    if (coord == 1) {  // amp (1 - cos wt)^2 / 4
        const double Y = amp[1];
        double v = (n == 0 ? start[1] + 3 * Y / 8 : 0.0);
        v += -Y / 2 * std::pow(w, n) * std::cos(w * t + n * kPi / 2);
        v += Y / 8 * std::pow(2 * w, n) * std::cos(2 * w * t + n * kPi / 2);
        return t >= T && n > 0 ? 0.0 : v;
    }
    const double X = amp[coord];
    double v = n == 0 ? start[coord] + X * t / T : (n == 1 ? X / T : 0.0);
    v += -X / (2 * kPi) * std::pow(w, n) * std::sin(w * t + n * kPi / 2);
    return t >= T && n > 0 ? 0.0 : v;
}

const double kStart[4] = {-0.2, 0.1, 0.3, -1.0};
const double kAmp[4] = {0.4, 0.05, 0.05, 2.0};

struct Tables {
    std::vector<slosh_law_knot> knots;
    slosh_law law{};
    std::vector<slosh_law_q31_knot> qknots;
    slosh_law_q31 qlaw{};
};

slosh_ctrl_config config()
{
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, &water);
    for (int i = 0; i < 3; ++i) cfg.initial_position[i] = kStart[i];
    cfg.initial_gamma = kStart[3];
    return cfg;
}

void make(Tables &tb, double T, const slosh_ctrl_config &cfg, const slosh_ctrl_q31_config &q,
          const double *amp = kAmp)
{
    const double *kAmp = amp;
    const double h = 0.01;
    const int n = static_cast<int>(std::lround(T / h));
    tb.knots.resize(n + 1);
    for (int k = 0; k <= n; ++k)
        for (int i = 0; i < 4; ++i) {
            const bool rest = k == 0 || k == n;
            tb.knots[k].p[i] = law_d(i, 0, k * h, T, kStart, kAmp);
            tb.knots[k].v[i] = rest ? 0 : law_d(i, 1, k * h, T, kStart, kAmp);
            tb.knots[k].a[i] = rest ? 0 : law_d(i, 2, k * h, T, kStart, kAmp);
            tb.knots[k].d[i] = k == n ? 0 : law_d(i, 0, (k + 1) * h, T, kStart, kAmp) - tb.knots[k].p[i];
        }
    tb.law = {cfg.dt, 10 << SLOSH_LAW_SUB_BITS, n, tb.knots.data()};
    tb.qknots.resize(n + 1);
    ASSERT_EQ(slosh_qdesign_law(&tb.law, &q, &cfg.lin, &cfg.rot, &tb.qlaw, tb.qknots.data(), tb.qknots.size()),
              SLOSH_OK);
}

// Tolerance of derivative n of coordinate c (translation 0..2, gamma 3) in SI.
double tolerance(int n, int c, const slosh_ctrl_q31_config &q)
{
    const int *S = c < 3 ? q.lin_fmt.level_shift : q.rot_fmt.level_shift;
    const double h = 0.01, K[5] = {8, 263, 783, 1692, 2340};
    const double data = 2 * std::ldexp(1.0, -(S[0] + SLOSH_LAW_Q31_FINE)) + h * std::ldexp(1.0, -S[1]) +
                        h * h * std::ldexp(1.0, -S[2]);
    return K[n] * data / std::pow(h, n) + 2 * std::ldexp(1.0, -S[n]);
}

}  // namespace

// Every level of every coordinate at every tick of the law and between ticks.
void matches_the_double_build(double T, const double *amp)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, T, cfg, q, amp);
    slosh_law_q31_bounds qb;
    ASSERT_EQ(slosh_law_q31_check(&tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift, &qb), SLOSH_OK);
    double worst[5] = {0, 0, 0, 0, 0}, ratio[5] = {0, 0, 0, 0, 0};
    for (int64_t sub = 0; sub <= slosh_law_end(&tb.law); sub += 65536 / 8) {
        slosh_law_sample d, f;
        slosh_law_q31_sample s;
        slosh_law_eval(&tb.law, sub, nullptr, &d);
        slosh_law_q31_eval(&tb.qlaw, sub, nullptr, &s);
        slosh_qdesign_law_sample_to_real(&q, &s, &f);
        const double *a[5] = {d.p, d.v, d.a, d.j, d.s}, *b[5] = {f.p, f.v, f.a, f.j, f.s};
        for (int n = 0; n < 5; ++n)
            for (int c = 0; c < (n == 4 ? 3 : 4); ++c) {
                const double err = std::fabs(a[n][c] - b[n][c]), tol = tolerance(n, c, q);
                worst[n] = std::max(worst[n], err);
                ratio[n] = std::max(ratio[n], err / tol);
                ASSERT_LE(err, tol) << "derivative " << n << " coordinate " << c << " sub " << sub;
            }
    }
    std::printf("fixed vs double: p %.2e m, v %.2e, a %.2e, j %.2e, s %.2e (worst / tolerance %.2f %.2f %.2f %.2f %.2f)\n",
                worst[0], worst[1], worst[2], worst[3], worst[4], ratio[0], ratio[1], ratio[2], ratio[3], ratio[4]);
}

TEST(LawQ31, MatchesTheDoubleBuildWithinItsQuantisation) { matches_the_double_build(1.23, kAmp); }

// A fast turn: gamma at up to 10 rad/s, so that h v in fine units (2^-35 rad
// with the rotation's level 0 in Q27) exceeds 32 bits on 10 ms segments.
TEST(LawQ31, SegmentIncrementsBeyond32Bits)
{
    const double amp[4] = {0.05, 0.005, 0.02, 2.0};  // translation small: its snap stays within level 4
    matches_the_double_build(0.4, amp);
}

// The fixed tick plays the law as the double tick does: equal flags on every
// tick, centre and gamma within the quantisation, the same brake length, and
// the stop setpoint brakes both to rest on the same tick within the limits.
TEST(LawQ31, TickPlaysAndBrakesLikeTheDoubleTick)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 3.0, cfg, q);
    for (long stop_at : {-1L, 1400L}) {
        auto c = std::make_unique<slosh_ctrl>();
        auto x = std::make_unique<slosh_ctrl_q31>();
        ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_q31_init(x.get(), &q), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_play_law(c.get(), &tb.law), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_q31_play_law(x.get(), &tb.qlaw), SLOSH_OK);
        EXPECT_EQ(c->law.brake_ticks, tb.qlaw.brake_ticks);
        double worst = 0, max_acc = 0;
        long rest_c = -1, rest_x = -1;
        for (long k = 1; k <= 3100; ++k) {
            slosh_setpoint sp;
            slosh_setpoint_q31 qs;
            const bool stop = k == stop_at;
            if (stop) {
                ASSERT_EQ(slosh_ctrl_stop_setpoint(c.get(), &sp), SLOSH_OK);
                ASSERT_EQ(slosh_ctrl_q31_stop_setpoint(x.get(), &qs), SLOSH_OK);
            }
            slosh_ctrl_output o;
            slosh_ctrl_q31_output qo;
            slosh_ctrl_output r;
            ASSERT_EQ(slosh_ctrl_step(c.get(), stop ? &sp : nullptr, &o), SLOSH_OK);
            ASSERT_EQ(slosh_ctrl_q31_step(x.get(), stop ? &qs : nullptr, &qo), SLOSH_OK);
            slosh_qdesign_output_to_real(&q, &qo, &r);
            EXPECT_EQ(o.flags & (SLOSH_CTRL_LAW | SLOSH_CTRL_MOVING), qo.flags & (SLOSH_CTRL_LAW | SLOSH_CTRL_MOVING))
                << k;
            for (int i = 0; i < 3; ++i) worst = std::max(worst, std::fabs(o.centre[i] - r.centre[i]));
            worst = std::max(worst, std::fabs(o.gamma - r.gamma));
            max_acc = std::max(max_acc, std::sqrt(r.centre_acc[0] * r.centre_acc[0] + r.centre_acc[1] * r.centre_acc[1] +
                                                  r.centre_acc[2] * r.centre_acc[2]));
            if (rest_c < 0 && !(o.flags & SLOSH_CTRL_MOVING)) rest_c = k;
            if (rest_x < 0 && !(qo.flags & SLOSH_CTRL_MOVING)) rest_x = k;
        }
        std::printf("stop at %ld: fixed tick vs double tick, centre and gamma %.2e; rest at %ld / %ld; |a| %.3f\n",
                    stop_at, worst, rest_c, rest_x, max_acc);
        EXPECT_LT(worst, tolerance(0, 0, q) + tolerance(0, 3, q));
        EXPECT_EQ(rest_c, rest_x);
        EXPECT_LE(max_acc, cfg.lin.acc * (1 + 1e-4));
    }
}

// Bad fixed tables: each status, nothing changed in the checker's output or the tick.
TEST(LawQ31, BadTablesAreRejectedAndChangeNothing)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 1.23, cfg, q);
    const int *L = q.lin_fmt.level_shift, *G = q.rot_fmt.level_shift;
    slosh_law_q31_bounds b, before;
    std::memset(&b, 0x5a, sizeof b);
    before = b;
    auto expect = [&](const slosh_law_q31 &l, slosh_status st) {
        EXPECT_EQ(slosh_law_q31_check(&l, L, G, &b), st);
        EXPECT_EQ(std::memcmp(&b, &before, sizeof b), 0);
    };
    slosh_law_q31 l = tb.qlaw;
    l.knots = nullptr;
    expect(l, SLOSH_E_NULL);
    l = tb.qlaw;
    l.lin_shift[2] += 1;  // designed for other formats
    expect(l, SLOSH_E_RANGE);
    l = tb.qlaw;
    l.out_shift[0][1] = 70;
    expect(l, SLOSH_E_RANGE);
    l = tb.qlaw;
    l.brake_rho = 0;
    expect(l, SLOSH_E_RANGE);
    l = tb.qlaw;
    l.n_seg = 0;
    expect(l, SLOSH_E_RANGE);
    std::vector<slosh_law_q31_knot> k = tb.qknots;
    l = tb.qlaw;
    l.knots = k.data();
    k[0].a[1] = 1;
    expect(l, SLOSH_E_STATE);
    k = tb.qknots;
    k[7].p[0] += (int64_t)1 << 50;  // a jump no segment's format holds
    expect(l, SLOSH_E_RANGE);
    // The tick: refusals leave it byte for byte as it was.
    auto x = std::make_unique<slosh_ctrl_q31>();
    ASSERT_EQ(slosh_ctrl_q31_init(x.get(), &q), SLOSH_OK);
    auto snap = std::make_unique<slosh_ctrl_q31>();
    std::memcpy(snap.get(), x.get(), sizeof *x);
    EXPECT_EQ(slosh_ctrl_q31_play_law(x.get(), &l), SLOSH_E_RANGE);
    slosh_ctrl_q31_config low = q;  // active limits below the law's bounds
    low.lin.acc = low.lin.acc / 4;
    auto y = std::make_unique<slosh_ctrl_q31>();
    ASSERT_EQ(slosh_ctrl_q31_init(y.get(), &low), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_play_law(y.get(), &tb.qlaw), SLOSH_E_RANGE);
    EXPECT_EQ(std::memcmp(snap.get(), x.get(), sizeof *x), 0);
}

// The fixed check in parts gives the whole check's bounds, whatever the part size.
TEST(LawQ31, CheckInPartsEqualsTheWholeCheck)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 3.0, cfg, q);
    slosh_law_q31_bounds whole;
    ASSERT_EQ(slosh_law_q31_check(&tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift, &whole), SLOSH_OK);
    for (int32_t part : {1, 3, 64, tb.qlaw.n_seg}) {
        slosh_law_q31_checker ck;
        ASSERT_EQ(slosh_law_q31_checker_start(&ck, &tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift), SLOSH_OK);
        slosh_law_q31_bounds b;
        int st, calls = 0;
        while ((st = slosh_law_q31_checker_run(&ck, part, &b)) == 1) ++calls;
        ASSERT_EQ(st, SLOSH_OK) << part;
        EXPECT_EQ(calls + 1, (tb.qlaw.n_seg + part - 1) / part) << part;
        EXPECT_EQ(std::memcmp(&b, &whole, sizeof b), 0) << part;
    }
    // Half a segment per step: two steps a segment, the same bounds; steps
    // and runs mixed (a run completes a half-checked segment first).
    for (int mix : {0, 1}) {
        slosh_law_q31_checker ck;
        ASSERT_EQ(slosh_law_q31_checker_start(&ck, &tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift), SLOSH_OK);
        slosh_law_q31_bounds b;
        int st, calls = 0;
        for (;;) {
            st = mix && calls % 3 == 2 ? slosh_law_q31_checker_run(&ck, 2, &b) : slosh_law_q31_checker_step(&ck, &b);
            if (st != 1) break;
            ++calls;
        }
        ASSERT_EQ(st, SLOSH_OK) << mix;
        if (!mix) {
            EXPECT_EQ(calls + 1, 2 * tb.qlaw.n_seg);
        }
        EXPECT_EQ(std::memcmp(&b, &whole, sizeof b), 0) << mix;
        EXPECT_EQ(slosh_law_q31_checker_step(&ck, &b), SLOSH_E_NULL) << "idle after its end";
    }
    std::vector<slosh_law_q31_knot> k = tb.qknots;
    slosh_law_q31 l = tb.qlaw;
    l.knots = k.data();
    k[7].p[0] += (int64_t)1 << 50;  // a jump no segment's format holds: segment 6
    slosh_law_q31_checker ck;
    ASSERT_EQ(slosh_law_q31_checker_start(&ck, &l, q.lin_fmt.level_shift, q.rot_fmt.level_shift), SLOSH_OK);
    EXPECT_EQ(slosh_law_q31_checker_run(&ck, 6, nullptr), 1);
    EXPECT_EQ(slosh_law_q31_checker_run(&ck, 1, nullptr), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_law_q31_checker_start(&ck, &l, q.lin_fmt.level_shift, q.rot_fmt.level_shift), SLOSH_OK);
    for (int i = 0; i < 12; ++i) ASSERT_EQ(slosh_law_q31_checker_step(&ck, nullptr), 1) << i;
    EXPECT_EQ(slosh_law_q31_checker_step(&ck, nullptr), SLOSH_E_RANGE) << "the points of segment 6, the 13th step";
    EXPECT_EQ(slosh_law_q31_checker_step(&ck, nullptr), SLOSH_E_NULL);
}

// The checked start (bounds from a check at configuration) leaves the fixed
// tick byte for byte as play_law's own check does, and refuses what does not
// depend on the table.
TEST(LawQ31, CheckedStartEqualsTheCheckingStart)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 3.0, cfg, q);
    slosh_law_q31_bounds b;
    ASSERT_EQ(slosh_law_q31_check(&tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift, &b), SLOSH_OK);
    auto x = std::make_unique<slosh_ctrl_q31>();
    auto y = std::make_unique<slosh_ctrl_q31>();
    std::memset(x.get(), 0, sizeof *x);
    std::memset(y.get(), 0, sizeof *y);
    ASSERT_EQ(slosh_ctrl_q31_init(x.get(), &q), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_q31_init(y.get(), &q), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_play_checked_law(y.get(), &tb.qlaw, nullptr), SLOSH_E_NULL);
    slosh_law_q31_bounds fast = b;
    fast.jerk[1] = q.rot.jerk + 1;
    EXPECT_EQ(slosh_ctrl_q31_play_checked_law(y.get(), &tb.qlaw, &fast), SLOSH_E_RANGE);
    slosh_law_q31_bounds out = b;
    out.lo[2] = q.workspace_min[2] - 1;
    EXPECT_EQ(slosh_ctrl_q31_play_checked_law(y.get(), &tb.qlaw, &out), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_ctrl_q31_play_law(x.get(), &tb.qlaw), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_q31_play_checked_law(y.get(), &tb.qlaw, &b), SLOSH_OK);
    EXPECT_EQ(std::memcmp(&x->law.bounds, &y->law.bounds, sizeof b), 0);
    EXPECT_EQ(slosh_ctrl_q31_play_checked_law(y.get(), &tb.qlaw, &b), SLOSH_E_STATE);
    long differ = 0;
    for (long k = 1; k <= 3100; ++k) {
        slosh_ctrl_q31_output o, p;
        ASSERT_EQ(slosh_ctrl_q31_step(x.get(), nullptr, &o), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_q31_step(y.get(), nullptr, &p), SLOSH_OK);
        differ += std::memcmp(o.centre, p.centre, sizeof o.centre) != 0 || o.gamma != p.gamma ||
                  o.eta_pmd != p.eta_pmd || o.eta_pen != p.eta_pen || o.flags != p.flags;
    }
    EXPECT_EQ(differ, 0);
}

// The law image of the float build, written and read here by the double build:
// every configuration member and knot value comes back as its single-precision
// rounding, which is what the float build holds; images of another kind,
// length or size are refused and write nothing.
TEST(LawImage, FloatImageCarriesEveryValueInSinglePrecision)
{
    slosh_ctrl_config cfg = config();
    cfg.zero_mode_periods = 2;
    cfg.lin_order = 4;
    cfg.centre_at_pendulum = 1;
    cfg.rim_height = 0.11;
    cfg.lin.snap = 123.456;
    const slosh_ctrl_config base = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&base, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 1.5, base, q);
    const uint32_t size = slosh_law_image_size(tb.law.n_seg);
    ASSERT_EQ(size, 4u * (2 + SLOSH_LAW_IMAGE_CONFIG_WORDS + 3 + (tb.law.n_seg + 1) * SLOSH_LAW_IMAGE_KNOT_WORDS));
    std::vector<uint8_t> img(size);
    uint32_t len = 0;
    EXPECT_EQ(slosh_law_put_image(&cfg, &tb.law, img.data(), size - 1, &len), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_law_put_image(&cfg, &tb.law, img.data(), size, &len), SLOSH_OK);
    ASSERT_EQ(len, size);
    slosh_ctrl_config c;
    slosh_law l;
    std::vector<slosh_law_knot> k(200);
    ASSERT_EQ(slosh_law_get_image(img.data(), len, &c, &l, k.data(), 200), SLOSH_OK);
    auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };
    EXPECT_EQ(c.dt, f(cfg.dt));
    EXPECT_EQ(c.container.radius, f(cfg.container.radius));
    EXPECT_EQ(c.container.kinematic_viscosity, f(cfg.container.kinematic_viscosity));
    EXPECT_EQ(c.container.gravity, f(cfg.container.gravity));
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(c.workspace_min[i], f(cfg.workspace_min[i]));
        EXPECT_EQ(c.workspace_max[i], f(cfg.workspace_max[i]));
        EXPECT_EQ(c.initial_position[i], f(cfg.initial_position[i]));
    }
    EXPECT_EQ(c.gamma_max, f(cfg.gamma_max));
    EXPECT_EQ(c.tilt_max, f(cfg.tilt_max));
    EXPECT_EQ(c.zero_mode_periods, 2);
    EXPECT_EQ(c.lin_order, 4);
    EXPECT_EQ(c.centre_at_pendulum, 1);
    EXPECT_EQ(c.centre_height, f(cfg.centre_height));
    EXPECT_EQ(c.rim_height, f(cfg.rim_height));
    EXPECT_EQ(c.initial_gamma, f(cfg.initial_gamma));
    EXPECT_EQ(c.lin.snap, f(cfg.lin.snap));
    EXPECT_EQ(c.rot.jerk, f(cfg.rot.jerk));
    EXPECT_EQ(l.dt, f(tb.law.dt));
    EXPECT_EQ(l.seg_sub, tb.law.seg_sub);
    ASSERT_EQ(l.n_seg, tb.law.n_seg);
    EXPECT_EQ(l.knots, k.data());
    long differ = 0;
    for (int32_t j = 0; j <= l.n_seg; ++j)
        for (int i = 0; i < 4; ++i)
            differ += k[j].p[i] != f(tb.knots[j].p[i]) || k[j].v[i] != f(tb.knots[j].v[i]) ||
                      k[j].a[i] != f(tb.knots[j].a[i]) || k[j].d[i] != f(tb.knots[j].d[i]);
    EXPECT_EQ(differ, 0);
    // Refusals: too many knots for the caller's table, a cut image, another magic; nothing written.
    slosh_ctrl_config untouched;
    std::memset(&untouched, 0x5A, sizeof untouched);
    slosh_ctrl_config c2 = untouched;
    EXPECT_EQ(slosh_law_get_image(img.data(), len, &c2, &l, k.data(), tb.law.n_seg), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_law_get_image(img.data(), len - 4, &c2, &l, k.data(), 200), SLOSH_E_RANGE);
    std::vector<uint8_t> other = img;
    other[0] ^= 1;
    EXPECT_EQ(slosh_law_get_image(other.data(), len, &c2, &l, k.data(), 200), SLOSH_E_RANGE);
    EXPECT_EQ(std::memcmp(&c2, &untouched, sizeof c2), 0);
    EXPECT_EQ(slosh_law_get_image(nullptr, len, &c2, &l, k.data(), 200), SLOSH_E_NULL);
}

// The fixed image carries the designed configuration, the law's header and its
// knots bit for bit; an image whose sizes are not this build's is refused.
TEST(LawImage, FixedImageCarriesTheDesignBitForBit)
{
    const slosh_ctrl_config cfg = config();
    slosh_ctrl_q31_config q;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q), SLOSH_OK);
    Tables tb;
    make(tb, 1.5, cfg, q);
    const uint32_t size = slosh_law_q31_image_size(tb.qlaw.n_seg);
    std::vector<uint8_t> img(size);
    uint32_t len = 0;
    ASSERT_EQ(slosh_law_q31_put_image(&q, &tb.qlaw, img.data(), size, &len), SLOSH_OK);
    ASSERT_EQ(len, size);
    auto c = std::make_unique<slosh_ctrl_q31_config>();
    slosh_law_q31 l;
    std::vector<slosh_law_q31_knot> k(200);
    ASSERT_EQ(slosh_law_q31_get_image(img.data(), len, c.get(), &l, k.data(), 200), SLOSH_OK);
    EXPECT_EQ(std::memcmp(c.get(), &q, sizeof q), 0);
    EXPECT_EQ(std::memcmp(&l, &tb.qlaw, offsetof(slosh_law_q31, brake_rot) + sizeof(slosh_limits_q31)), 0);
    EXPECT_EQ(l.knots, k.data());
    EXPECT_EQ(std::memcmp(k.data(), tb.qknots.data(), (tb.qlaw.n_seg + 1) * sizeof(slosh_law_q31_knot)), 0);
    union InPlace {
        uint8_t bytes[16384];
        slosh_law_q31_knot knots[16384 / sizeof(slosh_law_q31_knot)];
    };
    auto u = std::make_unique<InPlace>();
    ASSERT_LE(len, sizeof u->bytes);
    std::memcpy(u->bytes, img.data(), len);
    slosh_law_q31 li;
    ASSERT_EQ(slosh_law_q31_get_image(u->bytes, len, c.get(), &li, u->knots, 256), SLOSH_OK);
    EXPECT_EQ(std::memcmp(u->knots, tb.qknots.data(), (tb.qlaw.n_seg + 1) * sizeof(slosh_law_q31_knot)), 0);
    // The loaded law plays as the original: the same bounds.
    slosh_law_q31_bounds b0, b1;
    ASSERT_EQ(slosh_law_q31_check(&tb.qlaw, q.lin_fmt.level_shift, q.rot_fmt.level_shift, &b0), SLOSH_OK);
    ASSERT_EQ(slosh_law_q31_check(&l, c->lin_fmt.level_shift, c->rot_fmt.level_shift, &b1), SLOSH_OK);
    EXPECT_EQ(std::memcmp(&b0, &b1, sizeof b0), 0);
    for (int word : {1, 2, 3}) {  // another configuration, header or knot size: another layout
        std::vector<uint8_t> other = img;
        other[4 * word] ^= 4;
        EXPECT_EQ(slosh_law_q31_get_image(other.data(), len, c.get(), &l, k.data(), 200), SLOSH_E_RANGE) << word;
    }
    EXPECT_EQ(slosh_law_q31_get_image(img.data(), len + 64, c.get(), &l, k.data(), 200), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_law_q31_get_image(img.data(), len, c.get(), &l, k.data(), tb.qlaw.n_seg), SLOSH_E_RANGE);
}
