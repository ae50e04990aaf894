// paper_paths.hpp - the six 4D paths of the sloshing paper's Table 3
// (Se, Sc, Sg: SCARA; Te, Tc, Tg: tilting), driven by the modified
// trapezoidal law over a duration T.
//
// Kept exactly as Table 3 prints them (constants overridable). The executed
// robot motions differ (z sign of Se/Te, b = 1.5 for Sc/Tc, two tilt periods
// for Te/Tc; see README and tests/data/validation/README.md); validation uses
// the executed motions from the data files instead.
#pragma once

#include <string>
#include <vector>

#include "motion.hpp"
#include "motion_law.hpp"

namespace slosh {

struct PathConstants {
    double a = 0.5;            // eight-shaped path size [m]
    double b = 1.0;            // z-scaling / x-translation [m]
    double d = 0.3;            // rotation-axis distance [m]
    double tilt = 3.14159265358979323846 / 6.0;  // tilt amplitude [rad]
};

enum class PaperPath { Se, Sc, Sg, Te, Tc, Tg };

// "Se" ... "Tg" (case-sensitive); false if unknown.
bool paper_path_from_name(const std::string &name, PaperPath *out);
const char *paper_path_name(PaperPath p);
std::vector<PaperPath> all_paper_paths();
// Duration used in the experiments (Table 4).
double paper_path_duration(PaperPath p);
RotationKind paper_path_kind(PaperPath p);
// The constants a path's geometry uses (Se: a, b; Te: a, b, tilt; Sc, Sg: b, d;
// Tc, Tg: b, d, tilt); the others have no effect on it.
enum class PathConstant { A, B, D, Tilt };
std::vector<PathConstant> paper_path_constants(PaperPath p);

class PaperPathMotion {
public:
    PaperPathMotion(PaperPath path, double duration, const PathConstants &k = PathConstants());
    RotationKind kind() const { return paper_path_kind(path_); }
    double duration() const { return law_.duration(); }
    // Exact sample at any time (rest before 0 and after T).
    MotionSample at(double t) const;
    // Samples at t = i/rate for t in [0, t_end]; EstimateError beyond
    // kMaxSamples (checked_sample_count).
    Motion sample(double rate_hz, double t_end) const;

private:
    PaperPath path_;
    ModifiedTrapezoid law_;
    PathConstants k_;
};

}  // namespace slosh
