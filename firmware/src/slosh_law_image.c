/* slosh_law_image.c - a law and its configuration as one byte image (see header). */
#include "slosh/slosh_law_image.h"

#include <stddef.h>
#include <string.h>

#include "slosh/slosh_link_bytes.h"

/* Every member of slosh_ctrl_config is in the image: a new member must be added here. */
_Static_assert(sizeof(slosh_ctrl_config) == (sizeof(slosh_real) == 8 ? 248u : 128u),
               "slosh_ctrl_config changed: add its new members to the law image");

#define HEADER_WORDS 2u /* magic, configuration word count */
#define LAW_WORDS 3u    /* dt, seg_sub, n_seg */

static void put_real(uint8_t **p, slosh_real v)
{
    const float f = (float)v;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    slosh_link_put_u32(*p, u);
    *p += 4;
}

static void put_int(uint8_t **p, int32_t v)
{
    slosh_link_put_u32(*p, (uint32_t)v);
    *p += 4;
}

static slosh_real get_real(const uint8_t **p)
{
    const uint32_t u = slosh_link_get_u32(*p);
    float f;
    memcpy(&f, &u, sizeof f);
    *p += 4;
    return (slosh_real)f;
}

static int32_t get_int(const uint8_t **p)
{
    const uint32_t u = slosh_link_get_u32(*p);
    *p += 4;
    return (int32_t)u;
}

uint32_t slosh_law_image_size(int32_t n_seg)
{
    if (n_seg < 1 || n_seg > SLOSH_LAW_MAX_SEGMENTS) return 0;
    return 4u * (HEADER_WORDS + SLOSH_LAW_IMAGE_CONFIG_WORDS + LAW_WORDS +
                 (uint32_t)(n_seg + 1) * SLOSH_LAW_IMAGE_KNOT_WORDS);
}

slosh_status slosh_law_put_image(const slosh_ctrl_config *cfg, const slosh_law *law, uint8_t *buf, uint32_t cap,
                                 uint32_t *len)
{
    if (cfg == NULL || law == NULL || law->knots == NULL || buf == NULL || len == NULL) return SLOSH_E_NULL;
    const uint32_t size = slosh_law_image_size(law->n_seg);
    if (size == 0 || size > cap) return SLOSH_E_RANGE;
    uint8_t *p = buf;
    slosh_link_put_u32(p, SLOSH_LAW_IMAGE_MAGIC);
    slosh_link_put_u32(p + 4, SLOSH_LAW_IMAGE_CONFIG_WORDS);
    p += 8;
    put_real(&p, cfg->dt);
    put_real(&p, cfg->container.radius);
    put_real(&p, cfg->container.fill_height);
    put_real(&p, cfg->container.density);
    put_real(&p, cfg->container.kinematic_viscosity);
    put_real(&p, cfg->container.gravity);
    for (int i = 0; i < 3; ++i) put_real(&p, cfg->workspace_min[i]);
    for (int i = 0; i < 3; ++i) put_real(&p, cfg->workspace_max[i]);
    put_real(&p, cfg->gamma_max);
    put_real(&p, cfg->tilt_max);
    put_int(&p, cfg->zero_mode_periods);
    put_int(&p, cfg->lin_order);
    put_int(&p, cfg->centre_at_pendulum);
    put_real(&p, cfg->centre_height);
    put_real(&p, cfg->rim_height);
    for (int i = 0; i < 3; ++i) put_real(&p, cfg->initial_position[i]);
    put_real(&p, cfg->initial_gamma);
    const slosh_limits *lim[2] = {&cfg->lin, &cfg->rot};
    for (int i = 0; i < 2; ++i) {
        put_real(&p, lim[i]->vel);
        put_real(&p, lim[i]->acc);
        put_real(&p, lim[i]->jerk);
        put_real(&p, lim[i]->snap);
    }
    put_int(&p, (int32_t)cfg->estimator);
    put_real(&p, law->dt);
    put_int(&p, law->seg_sub);
    put_int(&p, law->n_seg);
    for (int32_t k = 0; k <= law->n_seg; ++k) {
        const slosh_law_knot *n = &law->knots[k];
        for (int c = 0; c < 4; ++c) put_real(&p, n->p[c]);
        for (int c = 0; c < 4; ++c) put_real(&p, n->v[c]);
        for (int c = 0; c < 4; ++c) put_real(&p, n->a[c]);
        for (int c = 0; c < 4; ++c) put_real(&p, n->d[c]);
    }
    *len = size;
    return SLOSH_OK;
}

slosh_status slosh_law_get_image(const uint8_t *buf, uint32_t len, slosh_ctrl_config *cfg, slosh_law *law,
                                 slosh_law_knot *knots, int32_t max_knots)
{
    if (buf == NULL || cfg == NULL || law == NULL || knots == NULL) return SLOSH_E_NULL;
    const uint32_t fixed = 4u * (HEADER_WORDS + SLOSH_LAW_IMAGE_CONFIG_WORDS + LAW_WORDS);
    if (len < fixed || slosh_link_get_u32(buf) != SLOSH_LAW_IMAGE_MAGIC ||
        slosh_link_get_u32(buf + 4) != SLOSH_LAW_IMAGE_CONFIG_WORDS)
        return SLOSH_E_RANGE;
    const int32_t n_seg = (int32_t)slosh_link_get_u32(buf + fixed - 4);
    if (slosh_law_image_size(n_seg) != len || n_seg >= max_knots) return SLOSH_E_RANGE;
    const uint8_t *p = buf + 8;
    slosh_ctrl_config c;
    memset(&c, 0, sizeof c);
    c.dt = get_real(&p);
    c.container.radius = get_real(&p);
    c.container.fill_height = get_real(&p);
    c.container.density = get_real(&p);
    c.container.kinematic_viscosity = get_real(&p);
    c.container.gravity = get_real(&p);
    for (int i = 0; i < 3; ++i) c.workspace_min[i] = get_real(&p);
    for (int i = 0; i < 3; ++i) c.workspace_max[i] = get_real(&p);
    c.gamma_max = get_real(&p);
    c.tilt_max = get_real(&p);
    c.zero_mode_periods = get_int(&p);
    c.lin_order = get_int(&p);
    c.centre_at_pendulum = get_int(&p);
    c.centre_height = get_real(&p);
    c.rim_height = get_real(&p);
    for (int i = 0; i < 3; ++i) c.initial_position[i] = get_real(&p);
    c.initial_gamma = get_real(&p);
    slosh_limits *lim[2] = {&c.lin, &c.rot};
    for (int i = 0; i < 2; ++i) {
        lim[i]->vel = get_real(&p);
        lim[i]->acc = get_real(&p);
        lim[i]->jerk = get_real(&p);
        lim[i]->snap = get_real(&p);
    }
    c.estimator = (slosh_ctrl_estimator)get_int(&p); /* checked by slosh_ctrl_init */
    slosh_law l;
    l.dt = get_real(&p);
    l.seg_sub = get_int(&p);
    l.n_seg = get_int(&p);
    *cfg = c; /* before the knots: cfg and law may not live in the image, the knots may */
    l.knots = knots;
    *law = l;
    for (int32_t k = 0; k <= n_seg; ++k) {
        slosh_law_knot n; /* read whole, then written: in place, knot k lands before byte p */
        for (int i = 0; i < 4; ++i) n.p[i] = get_real(&p);
        for (int i = 0; i < 4; ++i) n.v[i] = get_real(&p);
        for (int i = 0; i < 4; ++i) n.a[i] = get_real(&p);
        for (int i = 0; i < 4; ++i) n.d[i] = get_real(&p);
        knots[k] = n;
    }
    return SLOSH_OK;
}
