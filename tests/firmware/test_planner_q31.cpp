// Fixed-point online planner (slosh_planner_q31.h) against the double planner:
// designed stage lengths, whole output sequences with mid-motion retargets
// (SNR per level), the limits, exact rest, rejected targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "slosh/slosh_planner.h"
#include "slosh/slosh_fx.h"
#include "slosh/slosh_planner_q31.h"
#include "slosh/slosh_qdesign.h"

namespace {

constexpr double kDt = 1e-3;

struct Pair {
    slosh_planner fd;
    slosh_planner_q31 fq;
    std::vector<double> mem_d;
    std::vector<int32_t> mem_q;
    slosh_fir_q31_format fmt;
    slosh_limits lim;
    slosh_limits_q31 limq;
    int dim;
};

slosh_limits_q31 to_q(const slosh_limits &l, const slosh_fir_q31_format &f)
{
    return {slosh_qdesign_quantize(l.vel, f.level_shift[1]), slosh_qdesign_quantize(l.acc, f.level_shift[2]),
            slosh_qdesign_quantize(l.jerk, f.level_shift[3]), slosh_qdesign_quantize(l.snap, f.level_shift[4])};
}

// Limits as the fixed planner sees them (quantized), for both planners.
slosh_limits from_q(const slosh_limits_q31 &l, const slosh_fir_q31_format &f)
{
    return {std::ldexp(l.vel, -f.level_shift[1]), std::ldexp(l.acc, -f.level_shift[2]),
            std::ldexp(l.jerk, -f.level_shift[3]), std::ldexp(l.snap, -f.level_shift[4])};
}

void make(Pair &p, int dim, int order, double zero_period, const slosh_limits &lim)
{
    p.dim = dim;
    const double bound[6] = {5.2, lim.vel, lim.acc + 9.81, lim.jerk, std::max(lim.snap, 1000.0), 1e5};
    ASSERT_EQ(slosh_qdesign_fir(kDt, bound, 6, &p.fmt), SLOSH_OK);
    p.limq = to_q(lim, p.fmt);
    p.lim = from_q(p.limq, p.fmt);
    p.mem_d.assign(20000, 0.0);
    p.mem_q.assign(20000, 0);
    const slosh_planner_config cd{dim, order, kDt, zero_period, p.mem_d.data(), p.mem_d.size()};
    const int zero_len = zero_period > 0 ? static_cast<int>(std::ceil(zero_period / kDt - 1e-4)) : 0;
    const slosh_planner_q31_config cq{dim, order, p.fmt, zero_len, 1 << 30, p.mem_q.data(), p.mem_q.size()};
    const double x0[3] = {0, 0, 0};
    const int32_t q0[3] = {0, 0, 0};
    ASSERT_EQ(slosh_planner_init(&p.fd, &cd, x0, &p.lim), SLOSH_OK);
    ASSERT_EQ(slosh_planner_q31_init(&p.fq, &cq, q0, &p.limq), SLOSH_OK);
}

}  // namespace

TEST(PlannerQ31, DesignedLengthsMatchTheFloatRule)
{
    Pair p;
    make(p, 3, 4, 0.0, {1.0, 3.0, 40.0, 800.0});
    std::mt19937_64 rng(3);
    int differ = 0, total = 0;
    for (int k = 0; k < 3000; ++k) {
        const double h = std::exp(std::uniform_real_distribution<double>(std::log(1e-4), std::log(3.0))(rng));
        const uint32_t hq = static_cast<uint32_t>(std::llround(std::ldexp(h, p.fmt.level_shift[0])));
        const double hd = std::ldexp(static_cast<double>(hq), -p.fmt.level_shift[0]);
        const double L[4] = {p.lim.vel, p.lim.acc, p.lim.jerk, p.lim.snap};
        double T[6];
        ASSERT_EQ(slosh_fir_design(hd, L, 4, T), SLOSH_OK);
        std::vector<int> ref;
        for (int j = 0; j < 4; ++j) {
            const double s = T[j] / kDt;
            int N = static_cast<int>(s - 1e-4);
            if (N < s - 1e-4) ++N;
            ref.push_back(std::max(N, 1));
        }
        std::sort(ref.rbegin(), ref.rend());
        int len[6], n;
        ASSERT_EQ(slosh_planner_q31_lengths(&p.fq.cfg, hq, &p.limq, len, &n), SLOSH_OK);
        ASSERT_EQ(n, 4);
        for (int j = 0; j < 4; ++j) {
            ++total;
            if (len[j] != ref[static_cast<size_t>(j)]) ++differ;
            ASSERT_LE(std::abs(len[j] - ref[static_cast<size_t>(j)]), 1) << "h " << hd << " stage " << j;
        }
    }
    std::printf("stage lengths: %d of %d differ from the float rule, by one sample\n", differ, total);
    // Requirement: at most one sample apart (checked above); regression guard: none differ (measured 0 of 12 000).
    EXPECT_EQ(differ, 0);
}

// The stage-length search (slosh_planner_q31_samples_for, exp2 with a guard band,
// logarithms only near a whole count) against its definition, by bisection over N
// with slosh_fx_log2 here: the smallest N >= 1 whose Q24 log2 of N 2^20 + 105, less
// 20, reaches the target. Every target within one unit of each count's logarithm
// for N up to 30 000 (where the band is hit), 300 000 random targets over the whole
// range (up to 2^30 samples), the 200 just below 2^30 samples, and -1 from there. Bit for bit: the design it serves is
// the same, so are the fixed traces.
TEST(PlannerQ31, StageLengthSearchEqualsItsDefinition)
{
    constexpr int64_t one = int64_t(1) << SLOSH_LOG2_FRAC;
    auto L = [&](uint32_t N) { return int64_t(slosh_fx_log2((uint64_t(N) << 20) + 105u)) - 20 * one; };
    auto reference = [&](int64_t target) {
        uint32_t lo = 1, hi = uint32_t(1) << 30;
        if (L(lo) >= target) return 1;
        if (target >= 30 * one) return -1;  // the contract: 2^30 samples and beyond are refused
        EXPECT_GE(L(hi), target);
        while (hi - lo > 1) {  // L(lo) < target <= L(hi)
            const uint32_t mid = lo + (hi - lo) / 2;
            (L(mid) >= target ? hi : lo) = mid;
        }
        return int(hi);
    };
    long checked = 0, mismatches = 0;
    auto check = [&](int64_t target) {
        const int want = reference(target), got = slosh_planner_q31_samples_for(target);
        ++checked;
        if (got != want && ++mismatches <= 10) ADD_FAILURE() << "target " << target << ": " << got << ", definition " << want;
    };
    int64_t prev = L(1);
    for (uint32_t N = 1; N <= 30000; ++N) {
        const int64_t l = L(N);
        ASSERT_GE(l, prev) << "log2_count decreasing at N = " << N;
        prev = l;
        for (int64_t d = -1; d <= 1; ++d) check(l + d);
    }
    std::mt19937_64 rng(14);
    std::uniform_int_distribution<int64_t> any(0, 30 * one - 1);
    for (int k = 0; k < 300000; ++k) check(any(rng));
    for (int64_t d = 1; d <= 200; ++d) check(30 * one - d);  // answers near 2^30, where the first estimate is 2^30 + 1
    for (const int64_t t : {30 * one, 30 * one + 1, 31 * one, 40 * one}) EXPECT_EQ(slosh_planner_q31_samples_for(t), -1);
    EXPECT_EQ(slosh_planner_q31_samples_for(INT64_MIN / 2), 1);
    std::printf("stage-length search: %ld targets, %ld differ from the definition\n", checked, mismatches);
    EXPECT_EQ(mismatches, 0);
}

TEST(PlannerQ31, FollowsTheFloatPlannerThroughRetargets)
{
    struct Case {
        const char *name;
        int dim, order;
        double zero;
        slosh_limits lim;
    };
    const Case cases[] = {{"translation, order 3 + zero stage", 3, 3, 0.33, {1.0, 3.0, 40.0, 800.0}},
                          {"translation, order 4", 3, 4, 0.0, {0.8, 2.0, 30.0, 600.0}},
                          {"rotation, order 3", 1, 3, 0.0, {4.0, 20.0, 400.0, 0.0}}};
    double worst_db = 1e9;
    for (const Case &c : cases) {
        Pair p;
        make(p, c.dim, c.order, c.zero, c.lim);
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> u(-1.2, 1.2);
        std::vector<double> sig(8, 0.0), err(8, 0.0);
        double vmax = 0, amax = 0;
        int rejected_same = 0;
        for (int k = 0; k < 40000; ++k) {
            if (k % 1500 == 0 || (k % 1500 == 700 && k % 3000 == 700)) {  // rest-to-rest and mid-motion targets
                double t[3] = {u(rng), c.dim > 1 ? u(rng) : 0, c.dim > 1 ? u(rng) : 0};
                int32_t tq[3];
                for (int i = 0; i < c.dim; ++i) {
                    tq[i] = slosh_qdesign_quantize(t[i], p.fmt.level_shift[0]);
                    t[i] = std::ldexp(tq[i], -p.fmt.level_shift[0]);
                }
                const slosh_status a = slosh_planner_set_target(&p.fd, t, &p.lim);
                const slosh_status b = slosh_planner_q31_set_target(&p.fq, tq, &p.limq);
                ASSERT_EQ(a, b);
                rejected_same += (a != SLOSH_OK);
                for (int j = 0; j < p.fd.n_stages; ++j) EXPECT_EQ(p.fd.fir.stage[j].len, p.fq.fir.stage[j].len);
            }
            ASSERT_EQ(slosh_planner_step(&p.fd), SLOSH_OK);
            ASSERT_EQ(slosh_planner_q31_step(&p.fq), SLOSH_OK);
            const int levels = p.fd.n_stages + 1;
            ASSERT_EQ(p.fd.n_stages, p.fq.n_stages);
            double v2 = 0, a2 = 0;
            for (int l = 0; l < levels; ++l)
                for (int i = 0; i < c.dim; ++i) {
                    const double ref = p.fd.fir.out[l][i];
                    const double got = std::ldexp(p.fq.fir.out[l][i], -p.fmt.level_shift[l]);
                    sig[static_cast<size_t>(l)] += ref * ref;
                    err[static_cast<size_t>(l)] += (got - ref) * (got - ref);
                    if (l == 1) v2 += got * got;
                    if (l == 2) a2 += got * got;
                }
            vmax = std::max(vmax, std::sqrt(v2));
            amax = std::max(amax, std::sqrt(a2));
        }
        for (int k = 0; k < 20000 && (slosh_planner_moving(&p.fd) || slosh_planner_q31_moving(&p.fq)); ++k) {
            ASSERT_EQ(slosh_planner_step(&p.fd), SLOSH_OK);
            ASSERT_EQ(slosh_planner_q31_step(&p.fq), SLOSH_OK);
        }
        std::printf("%-34s SNR per level [dB]:", c.name);
        for (int l = 0; l <= p.fd.n_stages; ++l) {
            const double db = 10 * std::log10(sig[static_cast<size_t>(l)] / std::max(err[static_cast<size_t>(l)], 1e-300));
            std::printf(" %6.1f", db);
            worst_db = std::min(worst_db, db);
            EXPECT_GE(db, 100.0) << c.name << " level " << l;
        }
        std::printf("  |v| max %.6f (limit %.6f), |a| max %.6f (limit %.6f)\n", vmax, p.lim.vel, amax, p.lim.acc);
        EXPECT_LE(vmax, p.lim.vel * (1 + 1e-6) + 1e-8);
        EXPECT_LE(amax, p.lim.acc * (1 + 1e-6) + 1e-6);
        EXPECT_FALSE(slosh_planner_q31_moving(&p.fq));
        for (int i = 0; i < c.dim; ++i) EXPECT_EQ(p.fq.fir.out[0][i], p.fq.target[i]);
        EXPECT_EQ(rejected_same, 0);
    }
    std::printf("planner: worst level SNR %.1f dB\n", worst_db);
    // Regression guard: measured 150.8 dB (order 4, level 4); 141 dB is 3 x that error in amplitude.
    EXPECT_GE(worst_db, 141.0);
}

TEST(PlannerQ31, RejectsBadTargetsAndLimits)
{
    Pair p;
    make(p, 3, 3, 0.0, {1.0, 3.0, 40.0, 0.0});
    const int32_t far[3] = {(1 << 30) + 1, 0, 0};
    const slosh_planner_q31 before = p.fq;
    EXPECT_EQ(slosh_planner_q31_set_target(&p.fq, far, &p.limq), SLOSH_E_RANGE);
    slosh_limits_q31 bad = p.limq;
    bad.acc = 0;
    const int32_t ok[3] = {1000, 0, 0};
    EXPECT_EQ(slosh_planner_q31_set_target(&p.fq, ok, &bad), SLOSH_E_RANGE);
    EXPECT_EQ(p.fq.target[0], before.target[0]);
    EXPECT_EQ(p.fq.n_stages, before.n_stages);
    EXPECT_EQ(slosh_planner_q31_set_target(&p.fq, nullptr, &p.limq), SLOSH_E_NULL);
    slosh_planner_q31 q{};
    EXPECT_EQ(slosh_planner_q31_step(&q), SLOSH_E_STATE);
}
