/* slosh_link_codec_q31.c - fixed-point payloads of the link (see header). */
#include "slosh/slosh_link_codec_q31.h"

#include <stddef.h>

#include "slosh/slosh_link_bytes.h"

/* int32 <-> two's-complement word, without implementation-defined conversions. */
static void put_i32(uint8_t *p, int32_t v) { slosh_link_put_u32(p, (uint32_t)v); }

static int32_t get_i32(const uint8_t *p)
{
    const uint32_t u = slosh_link_get_u32(p);
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : (int32_t)((int64_t)u - ((int64_t)1 << 32));
}

void slosh_link_q31_put_setpoint(const slosh_setpoint_q31 *sp, slosh_link_frame *f)
{
    uint8_t *p = f->payload;
    const int32_t v[16] = {sp->target[0], sp->target[1], sp->target[2], sp->gamma,    sp->lin.vel, sp->lin.acc,
                           sp->lin.jerk,  sp->lin.snap,  sp->rot.vel,   sp->rot.acc,  sp->rot.jerk, sp->rot.snap,
                           0,             0,             0,             0};
    for (int i = 0; i < 16; ++i) put_i32(p + 4 * i, v[i]);
    p[64] = (uint8_t)(sp->tilt == 0 ? 0 : (sp->tilt == 1 ? 1 : 0xFF));
    f->type = SLOSH_LINK_SETPOINT;
    f->len = SLOSH_LINK_SETPOINT_SIZE;
}

slosh_status slosh_link_q31_get_setpoint(const slosh_link_frame *f, slosh_setpoint_q31 *sp)
{
    if (f == NULL || sp == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_SETPOINT || f->len != SLOSH_LINK_SETPOINT_SIZE) return SLOSH_E_RANGE;
    const uint8_t *p = f->payload;
    int32_t *dst[12] = {&sp->target[0], &sp->target[1], &sp->target[2], &sp->gamma,    &sp->lin.vel, &sp->lin.acc,
                        &sp->lin.jerk,  &sp->lin.snap,  &sp->rot.vel,   &sp->rot.acc,  &sp->rot.jerk, &sp->rot.snap};
    for (int i = 0; i < 12; ++i) *dst[i] = get_i32(p + 4 * i);
    sp->tilt = p[64] == 0 ? 0 : (p[64] == 1 ? 1 : 2); /* 2: invalid, rejected by the controller */
    return SLOSH_OK;
}

void slosh_link_q31_put_output(const slosh_ctrl_q31_output *o, uint32_t tick, slosh_link_frame *f)
{
    uint8_t *p = f->payload;
    const int32_t v[22] = {o->position[0], o->position[1], o->position[2], o->quat[0],         o->quat[1],
                           o->quat[2],     o->quat[3],     o->velocity[0], o->velocity[1],     o->velocity[2],
                           o->acceleration[0], o->acceleration[1], o->acceleration[2], o->omega[0], o->omega[1],
                           o->omega[2],    o->domega[0],   o->domega[1],   o->domega[2],       o->eta_pmd,
                           o->eta_pen,     o->tilt};
    for (int i = 0; i < 22; ++i) put_i32(p + 4 * i, v[i]);
    slosh_link_put_u32(p + 88, o->flags);
    slosh_link_put_u32(p + 92, tick);
    f->type = SLOSH_LINK_OUTPUT;
    f->len = SLOSH_LINK_OUTPUT_SIZE;
}

slosh_status slosh_link_q31_get_output(const slosh_link_frame *f, slosh_ctrl_q31_output *o, uint32_t *tick)
{
    if (f == NULL || o == NULL || tick == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_OUTPUT || f->len != SLOSH_LINK_OUTPUT_SIZE) return SLOSH_E_RANGE;
    const uint8_t *p = f->payload;
    int32_t *dst[22] = {&o->position[0], &o->position[1], &o->position[2], &o->quat[0],   &o->quat[1],
                        &o->quat[2],     &o->quat[3],     &o->velocity[0], &o->velocity[1], &o->velocity[2],
                        &o->acceleration[0], &o->acceleration[1], &o->acceleration[2], &o->omega[0],
                        &o->omega[1],    &o->omega[2],    &o->domega[0],   &o->domega[1], &o->domega[2],
                        &o->eta_pmd,     &o->eta_pen,     &o->tilt};
    for (int i = 0; i < 22; ++i) *dst[i] = get_i32(p + 4 * i);
    o->flags = slosh_link_get_u32(p + 88);
    *tick = slosh_link_get_u32(p + 92);
    return SLOSH_OK;
}
