// differentiate.cpp - local cubic least-squares derivatives (see header).
#include "differentiate.hpp"

#include <Eigen/Dense>
#include <algorithm>

namespace slosh {

void differentiate(const std::vector<double> &t, const std::vector<double> &x, double half_width,
                   std::vector<double> *dx, std::vector<double> *ddx)
{
    const size_t n = t.size();
    constexpr size_t kMinPoints = 7;
    dx->assign(n, 0.0);
    ddx->assign(n, 0.0);
    size_t lo = 0, hi = 0;  // window [lo, hi)
    for (size_t i = 0; i < n; ++i) {
        while (lo < i && t[i] - t[lo] > half_width) ++lo;
        if (hi < i + 1) hi = i + 1;
        while (hi < n && t[hi] - t[i] <= half_width) ++hi;
        size_t a = lo, b = hi;
        while (b - a < kMinPoints && (a > 0 || b < n)) {  // widen at the ends
            if (b < n) ++b;
            if (b - a < kMinPoints && a > 0) --a;
        }
        const double scale = std::max(t[b - 1] - t[i], t[i] - t[a]);
        Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
        Eigen::Vector4d atb = Eigen::Vector4d::Zero();
        for (size_t j = a; j < b; ++j) {
            const double u = (t[j] - t[i]) / scale;
            const Eigen::Vector4d row(1.0, u, u * u, u * u * u);
            ata += row * row.transpose();
            atb += row * x[j];
        }
        const Eigen::Vector4d c = ata.ldlt().solve(atb);
        (*dx)[i] = c[1] / scale;
        (*ddx)[i] = 2.0 * c[2] / (scale * scale);
    }
}

}  // namespace slosh
