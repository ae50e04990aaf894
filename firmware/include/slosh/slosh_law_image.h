/*
 * slosh_law_image.h - a law and the controller configuration it plays under
 * as one byte image, for loading a planned law into a controller over its
 * link (float build; slosh_law_image_q31.h is the fixed-point twin).
 *
 * Little-endian 32-bit words: the magic "SLF2", the configuration (every
 * member of slosh_ctrl_config in declaration order; reals as IEEE-754
 * single precision, integers as int32: SLOSH_LAW_IMAGE_CONFIG_WORDS), the
 * law's dt (single), seg_sub and n_seg, then n_seg + 1 knots of 16 singles
 * (p, v, a, d). The host (double build) writes it, the board (float build)
 * reads it; both round each real to single precision, as the generated C
 * source of a built-in law does.
 */
#ifndef SLOSH_LAW_IMAGE_H
#define SLOSH_LAW_IMAGE_H

#include <stdint.h>

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_law.h"

#ifdef __cplusplus
extern "C" {
#endif

/* "SLF2": version 2 adds the estimator preset (the configuration's last word);
 * "SLF1" images (31 configuration words) are refused. */
#define SLOSH_LAW_IMAGE_MAGIC 0x32464C53u /* "SLF2" */
#define SLOSH_LAW_IMAGE_CONFIG_WORDS 32u
#define SLOSH_LAW_IMAGE_KNOT_WORDS 16u

/* Bytes of the image of a law with n_seg segments (0 for n_seg outside 1..SLOSH_LAW_MAX_SEGMENTS). */
uint32_t slosh_law_image_size(int32_t n_seg);

/* Writes the image into buf (cap bytes), its length into *len: SLOSH_E_NULL,
 * SLOSH_E_RANGE (n_seg out of range, or cap too small). */
slosh_status slosh_law_put_image(const slosh_ctrl_config *cfg, const slosh_law *law, uint8_t *buf, uint32_t cap,
                                 uint32_t *len);

/* Reads an image of exactly `len` bytes: the configuration into *cfg, the
 * law's header into *law with its knots decoded into `knots` (caller-owned,
 * max_knots entries; law->knots points there). SLOSH_E_NULL, SLOSH_E_RANGE
 * (not an image of this build, a length that does not match its n_seg, more
 * knots than max_knots). The values are checked by the caller
 * (slosh_ctrl_init, slosh_law_check). Nothing is written on error. In the
 * float build `knots` may be the image's own memory (a union of bytes and
 * knots): a knot there takes its 64 image bytes, the knots are decoded front
 * to back, each read whole before it is written, so none lands on bytes not
 * yet read (not so in the double build, whose knots take 128 bytes). */
slosh_status slosh_law_get_image(const uint8_t *buf, uint32_t len, slosh_ctrl_config *cfg, slosh_law *law,
                                 slosh_law_knot *knots, int32_t max_knots);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LAW_IMAGE_H */
