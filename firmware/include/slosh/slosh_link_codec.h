/*
 * slosh_link_codec.h - payloads of the float build's link frames.
 *
 * Setpoint (65 bytes): target x, y, z, gamma, lin vel, acc, jerk, snap, rot
 * vel, acc, jerk, snap, four reserved words, then the tilt byte. Output (96
 * bytes): position (3), quaternion (4), velocity (3), acceleration (3), omega
 * (3), domega (3), eta_pmd, eta_pen, tilt, flags (u32), tick (u32). Every
 * value is a little-endian 32-bit word; here IEEE-754 single precision in SI
 * units (the fixed build puts its raw integers in the same words,
 * slosh_link_codec_q31.h).
 */
#ifndef SLOSH_LINK_CODEC_H
#define SLOSH_LINK_CODEC_H

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_link.h"

#ifdef __cplusplus
extern "C" {
#endif

void slosh_link_put_setpoint(const slosh_setpoint *sp, slosh_link_frame *f);
/* SLOSH_E_RANGE for a wrong length; the values themselves are checked by the controller. */
slosh_status slosh_link_get_setpoint(const slosh_link_frame *f, slosh_setpoint *sp);
void slosh_link_put_output(const slosh_ctrl_output *o, uint32_t tick, slosh_link_frame *f);
slosh_status slosh_link_get_output(const slosh_link_frame *f, slosh_ctrl_output *o, uint32_t *tick);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LINK_CODEC_H */
