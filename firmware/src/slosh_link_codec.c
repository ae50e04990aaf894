/* slosh_link_codec.c - float payloads of the link (see slosh_link_codec.h). */
#include "slosh/slosh_link_codec.h"

#include <string.h>

#include "slosh/slosh_link_bytes.h"

static void put_f32(uint8_t *p, slosh_real v)
{
    const float f = (float)v;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
    p[3] = (uint8_t)(u >> 24);
}

static slosh_real get_f32(const uint8_t *p)
{
    const uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
    float f;
    memcpy(&f, &u, sizeof f);
    return (slosh_real)f;
}

void slosh_link_put_setpoint(const slosh_setpoint *sp, slosh_link_frame *f)
{
    uint8_t *p = f->payload;
    const slosh_real v[16] = {sp->target[0], sp->target[1], sp->target[2], sp->gamma,
                              sp->lin.vel,   sp->lin.acc,   sp->lin.jerk,  sp->lin.snap,
                              sp->rot.vel,   sp->rot.acc,   sp->rot.jerk,  sp->rot.snap,
                              0,             0,             0,             0};
    for (int i = 0; i < 16; ++i) put_f32(p + 4 * i, v[i]);
    p[64] = (uint8_t)(sp->tilt == 0 ? 0 : (sp->tilt == 1 ? 1 : 0xFF));
    f->type = SLOSH_LINK_SETPOINT;
    f->len = SLOSH_LINK_SETPOINT_SIZE;
}

slosh_status slosh_link_get_setpoint(const slosh_link_frame *f, slosh_setpoint *sp)
{
    if (f == NULL || sp == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_SETPOINT || f->len != SLOSH_LINK_SETPOINT_SIZE) return SLOSH_E_RANGE;
    const uint8_t *p = f->payload;
    for (int i = 0; i < 3; ++i) sp->target[i] = get_f32(p + 4 * i);
    sp->gamma = get_f32(p + 12);
    sp->lin.vel = get_f32(p + 16);
    sp->lin.acc = get_f32(p + 20);
    sp->lin.jerk = get_f32(p + 24);
    sp->lin.snap = get_f32(p + 28);
    sp->rot.vel = get_f32(p + 32);
    sp->rot.acc = get_f32(p + 36);
    sp->rot.jerk = get_f32(p + 40);
    sp->rot.snap = get_f32(p + 44);
    sp->tilt = p[64] == 0 ? 0 : (p[64] == 1 ? 1 : 2); /* 2: invalid, rejected by the controller */
    return SLOSH_OK;
}

void slosh_link_put_output(const slosh_ctrl_output *o, uint32_t tick, slosh_link_frame *f)
{
    uint8_t *p = f->payload;
    const slosh_real v[22] = {o->position[0], o->position[1], o->position[2], o->quat[0],         o->quat[1],
                              o->quat[2],     o->quat[3],     o->velocity[0], o->velocity[1],     o->velocity[2],
                              o->acceleration[0], o->acceleration[1], o->acceleration[2], o->omega[0], o->omega[1],
                              o->omega[2],    o->domega[0],   o->domega[1],   o->domega[2],       o->eta_pmd,
                              o->eta_pen,     o->tilt};
    for (int i = 0; i < 22; ++i) put_f32(p + 4 * i, v[i]);
    slosh_link_put_u32(p + 88, o->flags);
    slosh_link_put_u32(p + 92, tick);
    f->type = SLOSH_LINK_OUTPUT;
    f->len = SLOSH_LINK_OUTPUT_SIZE;
}

slosh_status slosh_link_get_output(const slosh_link_frame *f, slosh_ctrl_output *o, uint32_t *tick)
{
    if (f == NULL || o == NULL || tick == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_OUTPUT || f->len != SLOSH_LINK_OUTPUT_SIZE) return SLOSH_E_RANGE;
    const uint8_t *p = f->payload;
    slosh_real *dst[22] = {&o->position[0], &o->position[1], &o->position[2], &o->quat[0],   &o->quat[1],
                           &o->quat[2],     &o->quat[3],     &o->velocity[0], &o->velocity[1], &o->velocity[2],
                           &o->acceleration[0], &o->acceleration[1], &o->acceleration[2], &o->omega[0],
                           &o->omega[1],    &o->omega[2],    &o->domega[0],   &o->domega[1], &o->domega[2],
                           &o->eta_pmd,     &o->eta_pen,     &o->tilt};
    for (int i = 0; i < 22; ++i) *dst[i] = get_f32(p + 4 * i);
    o->flags = slosh_link_get_u32(p + 88);
    *tick = slosh_link_get_u32(p + 92);
    return SLOSH_OK;
}
