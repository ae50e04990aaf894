// motion.cpp - motion sample helpers.
#include "motion.hpp"

namespace slosh {

const char *rotation_kind_name(RotationKind k)
{
    switch (k) {
    case RotationKind::Scara: return "scara";
    case RotationKind::Tilt: return "tilt";
    case RotationKind::Pose: return "6dof";
    }
    return "?";
}

slosh_status motion_excitation(RotationKind kind, const MotionSample &s, double g, slosh_excitation *e)
{
    switch (kind) {
    case RotationKind::Scara: return slosh_excitation_scara(e, s.acc.data(), s.angle, s.rate, s.accel, g);
    case RotationKind::Tilt: return slosh_excitation_tilt(e, s.acc.data(), s.angle, s.rate, s.accel, g);
    case RotationKind::Pose:
        return slosh_excitation_6dof(e, s.acc.data(), s.quat.data(), s.w.data(), s.dw.data(), g);
    }
    return SLOSH_E_UNSUPPORTED;
}

MotionSample rest_of(const MotionSample &s)
{
    MotionSample r = s;
    r.vel = r.acc = Vec3{};
    r.rate = r.accel = 0;
    r.w = r.dw = Vec3{};
    return r;
}

}  // namespace slosh
