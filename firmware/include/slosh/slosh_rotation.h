/*
 * slosh_rotation.h - rotation helpers shared by the tilt law, the excitation
 * and the host tools.
 */
#ifndef SLOSH_ROTATION_H
#define SLOSH_ROTATION_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Rotation matrix (row-major, body -> world) of the unit quaternion q = (w, x, y, z). */
void slosh_rotation_from_quat(const slosh_real q[4], slosh_real rot[9]);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_ROTATION_H */
