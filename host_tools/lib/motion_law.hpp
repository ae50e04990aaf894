// motion_law.hpp - the "modified trapezoidal law with 6 segments" of the
// 4D sloshing paper, as the authors' code implements it:
// raised-cosine acceleration ramps of T/8 and flats of T/4,
//   s''(tau) = A (1 - cos 8 pi tau)/2 on [0, 1/8] and [3/8, 1/2], A on [1/8, 3/8],
//   s''(tau) = -s''(tau - 1/2) on [1/2, 1],     A = 16/3 (unit displacement),
// with tau = t/T. Clamped to rest (s = 0 or 1) outside [0, T].
#pragma once

namespace slosh {

struct LawSample {
    double s = 0, ds = 0, dds = 0;  // value and time derivatives (1/s, 1/s^2)
};

class ModifiedTrapezoid {
public:
    // duration > 0 (checked by the caller).
    explicit ModifiedTrapezoid(double duration) : T_(duration) {}
    double duration() const { return T_; }
    LawSample at(double t) const;
    static constexpr double kPeak = 16.0 / 3.0;  // peak of d2s/dtau2

private:
    double T_;
};

}  // namespace slosh
