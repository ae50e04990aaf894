// The modified trapezoidal law and the Table 3 paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "paper_paths.hpp"

using namespace slosh;

TEST(MotionLaw, BoundaryValuesAndPeak)
{
    const ModifiedTrapezoid law(2.8);
    EXPECT_EQ(law.at(-1).s, 0.0);
    EXPECT_NEAR(law.at(0).s, 0.0, 1e-15);
    EXPECT_NEAR(law.at(1.4).s, 0.5, 1e-14);
    EXPECT_NEAR(law.at(2.8).s, 1.0, 1e-14);
    EXPECT_EQ(law.at(3.0).s, 1.0);
    EXPECT_EQ(law.at(3.0).ds, 0.0);
    // Peak acceleration 16/3 / T^2 on the flat [T/8, 3T/8]; peak velocity 3A/8 / T = 2/T at T/2.
    EXPECT_NEAR(law.at(0.25 * 2.8).dds, 16.0 / 3.0 / (2.8 * 2.8), 1e-12);
    EXPECT_NEAR(law.at(1.4).ds, 2.0 / 2.8, 1e-12);
    EXPECT_NEAR(law.at(0.75 * 2.8).dds, -16.0 / 3.0 / (2.8 * 2.8), 1e-12);
}

// Velocity and acceleration are the derivatives of position and velocity
// (central differences), and all three are continuous across the segment joints.
TEST(MotionLaw, DerivativesAreConsistentAndContinuous)
{
    const double T = 5.0, h = 1e-5;
    const ModifiedTrapezoid law(T);
    for (double tau = 0.001; tau < 1.0; tau += 0.00731) {
        const double t = tau * T;
        EXPECT_NEAR((law.at(t + h).s - law.at(t - h).s) / (2 * h), law.at(t).ds, 1e-8);
        EXPECT_NEAR((law.at(t + h).ds - law.at(t - h).ds) / (2 * h), law.at(t).dds, 1e-6);
    }
    for (double joint : {0.125, 0.375, 0.5, 0.625, 0.875}) {
        const double t = joint * T, e = 1e-9;
        EXPECT_NEAR(law.at(t - e).s, law.at(t + e).s, 1e-8);
        EXPECT_NEAR(law.at(t - e).ds, law.at(t + e).ds, 1e-8);
        EXPECT_NEAR(law.at(t - e).dds, law.at(t + e).dds, 1e-6);
    }
}

TEST(PaperPaths, SampleDerivativesMatchFiniteDifferences)
{
    for (PaperPath p : all_paper_paths()) {
        const PaperPathMotion m(p, paper_path_duration(p));
        const double h = 1e-5;
        for (double t = 0.05; t < m.duration(); t += 0.1) {
            const MotionSample a = m.at(t - h), b = m.at(t), c = m.at(t + h);
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR((c.pos[i] - a.pos[i]) / (2 * h), b.vel[i], 1e-6) << paper_path_name(p);
                EXPECT_NEAR((c.vel[i] - a.vel[i]) / (2 * h), b.acc[i], 1e-5) << paper_path_name(p);
            }
            EXPECT_NEAR((c.angle - a.angle) / (2 * h), b.rate, 1e-6);
            EXPECT_NEAR((c.rate - a.rate) / (2 * h), b.accel, 1e-5);
        }
    }
}

// Table 4: peak |S_dd| and angular acceleration. Se, Sg and Tg as Table 3
// prints them reproduce the table (given to two digits: 3 % tolerance); the
// other three were executed with different constants (see README).
TEST(PaperPaths, PeakAccelerationsReproduceTable4)
{
    struct Row {
        PaperPath p;
        double acc, ang;
        bool printed_matches;
    };
    const Row rows[] = {{PaperPath::Se, 7.2, 3.4, true},  {PaperPath::Sc, 5.4, 1.7, false},
                        {PaperPath::Sg, 4.0, 3.2, true},  {PaperPath::Te, 5.0, 8.7, false},
                        {PaperPath::Tc, 5.1, 7.4, false}, {PaperPath::Tg, 5.0, 11.0, true}};
    for (const Row &r : rows) {
        const PaperPathMotion m(r.p, paper_path_duration(r.p));
        double acc = 0, ang = 0;
        for (double t = 0; t <= m.duration(); t += 1e-4) {
            const MotionSample s = m.at(t);
            acc = std::max(acc, std::sqrt(s.acc[0] * s.acc[0] + s.acc[1] * s.acc[1] + s.acc[2] * s.acc[2]));
            ang = std::max(ang, std::fabs(s.accel));
        }
        std::printf("%s: |S_dd|max %.2f m/s^2 (Table 4: %.1f), angular %.2f rad/s^2 (Table 4: %.1f)\n",
                    paper_path_name(r.p), acc, r.acc, ang, r.ang);
        if (r.printed_matches) {
            EXPECT_NEAR(acc, r.acc, 0.03 * r.acc) << paper_path_name(r.p);
            EXPECT_NEAR(ang, r.ang, 0.03 * r.ang) << paper_path_name(r.p);
        }
    }
}

TEST(PaperPaths, Names)
{
    PaperPath p;
    EXPECT_TRUE(paper_path_from_name("Tg", &p));
    EXPECT_EQ(p, PaperPath::Tg);
    EXPECT_FALSE(paper_path_from_name("tg", &p));
    EXPECT_FALSE(paper_path_from_name("", &p));
    EXPECT_EQ(paper_path_kind(PaperPath::Sc), RotationKind::Scara);
    EXPECT_EQ(paper_path_kind(PaperPath::Te), RotationKind::Tilt);
}
