// Fixed-point FIR cascade (slosh_fir_q31.h) against the double cascade: SNR of
// every derivative level >= 100 dB on multi-move 3-D and rotation sequences,
// exact rest, and rejected configurations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "slosh/slosh_fir.h"
#include "slosh/slosh_qdesign.h"

namespace {

struct Case {
    const char *name;
    int dim;
    double h;                  // largest move [m or rad]
    std::vector<double> limit; // vel, acc, jerk(, snap)
    double zero_period;        // extra stage [s], 0 for none
    double workspace;          // |level 0| bound
};

struct Snr {
    std::vector<double> db;
    bool rest_exact = false;
};

Snr run_case(const Case &c, unsigned seed)
{
    const double dt = 1e-3;
    const int order = static_cast<int>(c.limit.size());
    double T[SLOSH_FIR_MAX_STAGES];
    EXPECT_EQ(slosh_fir_design(c.h, c.limit.data(), order, T), SLOSH_OK);
    int n = order;
    if (c.zero_period > 0) T[n++] = c.zero_period;
    int len[SLOSH_FIR_MAX_STAGES];
    for (int j = 0; j < n; ++j) len[j] = static_cast<int>(std::ceil(T[j] / dt - 1e-9));
    // Level bounds from the workspace and the limits; a level beyond the
    // limited ones is bounded by the difference it is made of.
    std::vector<double> bound{c.workspace};
    for (int k = 0; k < n; ++k)
        bound.push_back(k < order ? c.limit[static_cast<size_t>(k)] : 2.0 * bound.back() / (len[k] * dt));
    slosh_fir_q31_format fmt;
    EXPECT_EQ(slosh_qdesign_fir(dt, bound.data(), n + 1, &fmt), SLOSH_OK);

    const size_t need = slosh_fir_memory_size(len, n, c.dim);
    std::vector<double> mem_d(need);
    std::vector<int32_t> mem_q(slosh_fir_q31_memory_size(len, n, c.dim));
    EXPECT_EQ(mem_q.size(), need);
    const double x0[3] = {0, 0, 0};
    const int32_t q0[3] = {0, 0, 0};
    slosh_fir fd;
    slosh_fir_q31 fq;
    EXPECT_EQ(slosh_fir_init(&fd, n, c.dim, len, dt, mem_d.data(), need, x0), SLOSH_OK);
    EXPECT_EQ(slosh_fir_q31_init(&fq, n, c.dim, len, &fmt, mem_q.data(), mem_q.size(), q0), SLOSH_OK);

    std::mt19937_64 rng(seed);
    std::normal_distribution<double> nd;
    std::vector<double> sig(static_cast<size_t>(n + 1), 0.0), err(sig.size(), 0.0);
    double target[3] = {0, 0, 0};
    int32_t target_q[3] = {0, 0, 0};
    double total = 0;
    for (int j = 0; j < n; ++j) total += len[j] * dt;
    const int moves = 8, ticks_per_move = static_cast<int>(std::ceil(total / dt)) + 50;
    for (int mv = 0; mv < moves; ++mv) {
        // A new target within c.h of the current one (the designed move size),
        // the last move returning to a point the format holds exactly.
        double d[3] = {nd(rng), c.dim > 1 ? nd(rng) : 0, c.dim > 2 ? nd(rng) : 0};
        const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double len_mv = c.h * (0.3 + 0.7 * std::uniform_real_distribution<double>(0, 1)(rng));
        for (int i = 0; i < c.dim; ++i) {
            target[i] = std::clamp(target[i] + d[i] / norm * len_mv, -0.9 * c.workspace, 0.9 * c.workspace);
            target_q[i] = slosh_qdesign_quantize(target[i], fmt.level_shift[0]);
            target[i] = std::ldexp(static_cast<double>(target_q[i]), -fmt.level_shift[0]);  // same input to both
        }
        for (int k = 0; k < ticks_per_move; ++k) {
            EXPECT_EQ(slosh_fir_step(&fd, target), SLOSH_OK);
            EXPECT_EQ(slosh_fir_q31_step(&fq, target_q), SLOSH_OK);
            for (int l = 0; l <= n; ++l)
                for (int i = 0; i < c.dim; ++i) {
                    const double ref = fd.out[l][i];
                    const double got = std::ldexp(static_cast<double>(fq.out[l][i]), -fmt.level_shift[l]);
                    sig[static_cast<size_t>(l)] += ref * ref;
                    err[static_cast<size_t>(l)] += (got - ref) * (got - ref);
                }
        }
    }
    Snr s;
    for (int l = 0; l <= n; ++l)
        s.db.push_back(10.0 * std::log10(sig[static_cast<size_t>(l)] / std::max(err[static_cast<size_t>(l)], 1e-300)));
    s.rest_exact = slosh_fir_q31_at_rest(&fq) != 0;
    for (int i = 0; i < c.dim; ++i) {
        s.rest_exact = s.rest_exact && fq.out[0][i] == target_q[i];
        for (int l = 1; l <= n; ++l) s.rest_exact = s.rest_exact && fq.out[l][i] == 0;
    }
    return s;
}

}  // namespace

TEST(FirQ31, EveryLevelHasSnrAbove100dB)
{
    const Case cases[] = {
        {"translation order 3", 3, 0.5, {1.0, 4.0, 50.0}, 0.0, 2.0},
        {"translation order 4 + zero stage", 3, 0.5, {1.0, 4.0, 50.0, 1500.0}, 0.33, 2.0},
        {"translation slow", 3, 0.1, {0.2, 0.5, 5.0}, 0.0, 2.0},
        {"rotation", 1, 3.14159, {3.0, 15.0, 150.0}, 0.0, 7.0},
    };
    double worst = 1e9;
    for (const Case &c : cases) {
        const Snr s = run_case(c, 42);
        std::printf("%-34s SNR per level [dB]:", c.name);
        for (double db : s.db) std::printf(" %6.1f", db);
        std::printf("\n");
        for (size_t l = 0; l < s.db.size(); ++l) {
            EXPECT_GE(s.db[l], 100.0) << c.name << " level " << l;
            worst = std::min(worst, s.db[l]);
        }
        EXPECT_TRUE(s.rest_exact) << c.name;
    }
    std::printf("worst FIR level SNR: %.1f dB (bound 100 dB)\n", worst);
    // Regression guard: measured 159.3 dB (order 4 + zero stage, level 4); 150 dB is 3 x that error in amplitude.
    EXPECT_GE(worst, 150.0);
}

TEST(FirQ31, RejectsBadConfiguration)
{
    slosh_fir_q31_format fmt;
    const double bound[4] = {2.0, 1.0, 4.0, 50.0};
    ASSERT_EQ(slosh_qdesign_fir(1e-3, bound, 4, &fmt), SLOSH_OK);
    std::vector<int32_t> mem(700);
    const int32_t x0[3] = {0, 0, 0};
    slosh_fir_q31 f;
    const int len_ok[3] = {100, 50, 20};
    EXPECT_EQ(slosh_fir_q31_init(&f, 3, 3, len_ok, &fmt, mem.data(), mem.size(), x0), SLOSH_E_RANGE);  // needs 300 + 300 + 180
    std::vector<int32_t> big(slosh_fir_q31_memory_size(len_ok, 3, 3));
    EXPECT_EQ(slosh_fir_q31_init(&f, 3, 3, len_ok, &fmt, big.data(), big.size(), x0), SLOSH_OK);
    const int len_bad[3] = {100, 0, 20};
    EXPECT_EQ(slosh_fir_q31_init(&f, 3, 3, len_bad, &fmt, big.data(), big.size(), x0), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_fir_q31_init(&f, 7, 3, len_ok, &fmt, big.data(), big.size(), x0), SLOSH_E_RANGE);
    slosh_fir_q31_format bad = fmt;
    bad.rate_mul = 0;
    EXPECT_EQ(slosh_fir_q31_init(&f, 3, 3, len_ok, &bad, big.data(), big.size(), x0), SLOSH_E_RANGE);
    bad = fmt;
    bad.level_shift[1] = 60;
    EXPECT_EQ(slosh_fir_q31_init(&f, 3, 3, len_ok, &bad, big.data(), big.size(), x0), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_fir_q31_init(nullptr, 3, 3, len_ok, &fmt, big.data(), big.size(), x0), SLOSH_E_NULL);
    const double neg[2] = {1.0, -1.0};
    EXPECT_EQ(slosh_qdesign_fir(1e-3, neg, 2, &fmt), SLOSH_E_RANGE);
    const double tiny[1] = {1e-30};
    EXPECT_EQ(slosh_qdesign_fir(1e-3, tiny, 1, &fmt), SLOSH_E_RANGE);
    f.ready = 0;
    EXPECT_EQ(slosh_fir_q31_step(&f, x0), SLOSH_E_STATE);
}

// The step has separate code paths for one, three and other component counts
// (unrolled for 1 and 3): a cascade of any width must give, component by
// component, exactly what a one-component cascade gives on that component,
// in both builds. Components are multiples of one signal, so every component
// rests (and the stages' sums reset) on the same ticks; a stage of one sample
// makes the newest slot the written one.
TEST(FirQ31, EveryComponentCountGivesTheOneComponentCascadeExactly)
{
    const double dt = 1e-3;
    const int len[3] = {9, 4, 1}, n = 3;
    const double bound[4] = {4.0, 40.0, 2000.0, 2e5};
    slosh_fir_q31_format fmt;
    ASSERT_EQ(slosh_qdesign_fir(dt, bound, n + 1, &fmt), SLOSH_OK);
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> ud(-1.0, 1.0);
    // s(t): holds longer than the cascade (rest), ramps, and noise.
    std::vector<double> s;
    double v = 0;
    for (int seg = 0; seg < 12; ++seg) {
        const int kind = seg % 3, ticks = 10 + seg * 3;
        const double to = ud(rng);
        for (int k = 0; k < ticks; ++k) {
            if (kind == 1) v += (to - v) / (ticks - k);
            if (kind == 2) v = to + 0.1 * ud(rng);
            s.push_back(v);
        }
    }
    for (int dim = 1; dim <= 3; ++dim) {
        const size_t need = slosh_fir_memory_size(len, n, dim), need1 = slosh_fir_memory_size(len, n, 1);
        std::vector<double> mem(need), mem1[3];
        std::vector<int32_t> memq(need), memq1[3];
        const double x0[3] = {0, 0, 0};
        const int32_t q0[3] = {0, 0, 0};
        slosh_fir f, f1[3];
        slosh_fir_q31 q, q1[3];
        ASSERT_EQ(slosh_fir_init(&f, n, dim, len, dt, mem.data(), need, x0), SLOSH_OK);
        ASSERT_EQ(slosh_fir_q31_init(&q, n, dim, len, &fmt, memq.data(), need, q0), SLOSH_OK);
        for (int c = 0; c < dim; ++c) {
            mem1[c].resize(need1);
            memq1[c].resize(need1);
            ASSERT_EQ(slosh_fir_init(&f1[c], n, 1, len, dt, mem1[c].data(), need1, x0), SLOSH_OK);
            ASSERT_EQ(slosh_fir_q31_init(&q1[c], n, 1, len, &fmt, memq1[c].data(), need1, q0), SLOSH_OK);
        }
        int moving = 0, resting = 0;
        for (size_t k = 0; k < s.size(); ++k) {
            double in[3];
            int32_t inq[3];
            for (int c = 0; c < dim; ++c) {
                inq[c] = slosh_qdesign_quantize(s[k], fmt.level_shift[0]) * (c + 1);
                in[c] = std::ldexp(static_cast<double>(inq[c]), -fmt.level_shift[0]);
            }
            ASSERT_EQ(slosh_fir_step(&f, in), SLOSH_OK);
            ASSERT_EQ(slosh_fir_q31_step(&q, inq), SLOSH_OK);
            for (int c = 0; c < dim; ++c) {
                ASSERT_EQ(slosh_fir_step(&f1[c], &in[c]), SLOSH_OK);
                ASSERT_EQ(slosh_fir_q31_step(&q1[c], &inq[c]), SLOSH_OK);
                for (int l = 0; l <= n; ++l) {
                    ASSERT_EQ(f.out[l][c], f1[c].out[l][0]) << "dim " << dim << " tick " << k << " level " << l;
                    ASSERT_EQ(q.out[l][c], q1[c].out[l][0]) << "dim " << dim << " tick " << k << " level " << l;
                }
            }
            (slosh_fir_at_rest(&f) ? resting : moving)++;
        }
        EXPECT_GT(moving, 100);  // the sequence exercises both the moving and the resting paths
        EXPECT_GT(resting, 10);
    }
}
