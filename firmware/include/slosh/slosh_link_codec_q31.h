/*
 * slosh_link_codec_q31.h - payloads of the fixed build's link frames: the
 * layout of slosh_link_codec.h with each word holding the raw int32 of the
 * fixed tick (formats in slosh_ctrl_q31.h; tilt as a binary angle). The host
 * converts with the configuration the image was built with.
 */
#ifndef SLOSH_LINK_CODEC_Q31_H
#define SLOSH_LINK_CODEC_Q31_H

#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_link.h"

#ifdef __cplusplus
extern "C" {
#endif

void slosh_link_q31_put_setpoint(const slosh_setpoint_q31 *sp, slosh_link_frame *f);
slosh_status slosh_link_q31_get_setpoint(const slosh_link_frame *f, slosh_setpoint_q31 *sp);
void slosh_link_q31_put_output(const slosh_ctrl_q31_output *o, uint32_t tick, slosh_link_frame *f);
slosh_status slosh_link_q31_get_output(const slosh_link_frame *f, slosh_ctrl_q31_output *o, uint32_t *tick);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LINK_CODEC_Q31_H */
