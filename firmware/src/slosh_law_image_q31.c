/* slosh_law_image_q31.c - a fixed-point law and its configuration as one byte image (see header). */
#include "slosh/slosh_law_image_q31.h"

#include <stddef.h>
#include <string.h>

#include "slosh/slosh_link_bytes.h"

/* 4-aligned structs of 32-bit members have no padding and one layout on every
 * 32- and 64-bit target; the knot is 8-aligned with 64 bytes on both. */
_Static_assert(_Alignof(slosh_ctrl_q31_config) == 4 && sizeof(slosh_ctrl_q31_config) % 4 == 0,
               "slosh_ctrl_q31_config must hold 32-bit members only");
_Static_assert(offsetof(slosh_law_q31, brake_rot) + sizeof(slosh_limits_q31) <= offsetof(slosh_law_q31, knots) &&
                   _Alignof(slosh_limits_q31) == 4,
               "slosh_law_q31's header: 32-bit members, brake_rot last before the knots");
_Static_assert(sizeof(slosh_model_kind) == 4 && sizeof(slosh_height_formula) == 4 && sizeof(slosh_ctrl_estimator) == 4 &&
                   sizeof(slosh_liquid_rotation) == 4,
               "32-bit enums in the configuration");
_Static_assert(sizeof(slosh_law_q31_knot) == 64, "slosh_law_q31_knot: 4 int64 and 8 int32");
_Static_assert(sizeof(int) == 4, "32-bit int");

#define HEADER_BYTES 20u /* magic, three sizes, n_seg */
#define CFG_BYTES ((uint32_t)sizeof(slosh_ctrl_q31_config))
/* The header's members (the knot pointer's padding differs between targets). */
#define LAW_BYTES ((uint32_t)(offsetof(slosh_law_q31, brake_rot) + sizeof(slosh_limits_q31)))
#define KNOT_BYTES ((uint32_t)sizeof(slosh_law_q31_knot))

static int little_endian(void)
{
    const uint32_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1;
}

uint32_t slosh_law_q31_image_size(int32_t n_seg)
{
    if (n_seg < 1 || n_seg > SLOSH_LAW_MAX_SEGMENTS) return 0;
    return HEADER_BYTES + CFG_BYTES + LAW_BYTES + (uint32_t)(n_seg + 1) * KNOT_BYTES;
}

slosh_status slosh_law_q31_put_image(const slosh_ctrl_q31_config *cfg, const slosh_law_q31 *law, uint8_t *buf,
                                     uint32_t cap, uint32_t *len)
{
    if (cfg == NULL || law == NULL || law->knots == NULL || buf == NULL || len == NULL) return SLOSH_E_NULL;
    const uint32_t size = slosh_law_q31_image_size(law->n_seg);
    if (size == 0 || size > cap || !little_endian()) return SLOSH_E_RANGE;
    slosh_link_put_u32(buf, SLOSH_LAW_IMAGE_Q31_MAGIC);
    slosh_link_put_u32(buf + 4, CFG_BYTES);
    slosh_link_put_u32(buf + 8, LAW_BYTES);
    slosh_link_put_u32(buf + 12, KNOT_BYTES);
    slosh_link_put_u32(buf + 16, (uint32_t)law->n_seg);
    uint8_t *p = buf + HEADER_BYTES;
    memcpy(p, cfg, CFG_BYTES);
    p += CFG_BYTES;
    memcpy(p, law, LAW_BYTES);
    p += LAW_BYTES;
    memcpy(p, law->knots, (size_t)(law->n_seg + 1) * KNOT_BYTES);
    *len = size;
    return SLOSH_OK;
}

slosh_status slosh_law_q31_get_image(const uint8_t *buf, uint32_t len, slosh_ctrl_q31_config *cfg,
                                     slosh_law_q31 *law, slosh_law_q31_knot *knots, int32_t max_knots)
{
    if (buf == NULL || cfg == NULL || law == NULL || knots == NULL) return SLOSH_E_NULL;
    if (len < HEADER_BYTES || !little_endian() || slosh_link_get_u32(buf) != SLOSH_LAW_IMAGE_Q31_MAGIC ||
        slosh_link_get_u32(buf + 4) != CFG_BYTES || slosh_link_get_u32(buf + 8) != LAW_BYTES ||
        slosh_link_get_u32(buf + 12) != KNOT_BYTES)
        return SLOSH_E_RANGE;
    const int32_t n_seg = (int32_t)slosh_link_get_u32(buf + 16);
    if (slosh_law_q31_image_size(n_seg) != len || n_seg >= max_knots) return SLOSH_E_RANGE;
    slosh_law_q31 l;
    const uint8_t *p = buf + HEADER_BYTES;
    memcpy(&l, p + CFG_BYTES, LAW_BYTES);
    if (l.n_seg != n_seg) return SLOSH_E_RANGE;
    memcpy(cfg, p, CFG_BYTES);
    /* memmove: the knots may be decoded into the image's own memory */
    memmove(knots, p + CFG_BYTES + LAW_BYTES, (size_t)(n_seg + 1) * KNOT_BYTES);
    l.knots = knots;
    *law = l;
    return SLOSH_OK;
}
