/*
 * slosh_law_image_q31.h - fixed-point twin of slosh_law_image.h: a designed
 * fixed-point law (slosh_qdesign_law) and the designed configuration it plays
 * under (slosh_qdesign_ctrl) as one byte image.
 *
 * Little-endian: the magic "SLQ2", the byte sizes of the configuration, of
 * the law's header (its members before `knots`, without padding) and of a knot, and n_seg
 * (32-bit words each); then the configuration's, the header's and the
 * knots' bytes as they lie in memory. Every member of these structs is a
 * 32-bit integer (configuration, header) or 64- and 32-bit integers in an
 * 8-aligned knot, so their layout is the same on the host and on a
 * little-endian Cortex-M (checked at compile time here, and at load by the
 * three sizes the image carries).
 */
#ifndef SLOSH_LAW_IMAGE_Q31_H
#define SLOSH_LAW_IMAGE_Q31_H

#include <stdint.h>

#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_law_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

/* "SLQ2": version 2, the configuration with the estimator preset and its designed
 * liquid rotation and calibration; "SLQ1" images are refused. */
#define SLOSH_LAW_IMAGE_Q31_MAGIC 0x32514C53u /* "SLQ2" */

uint32_t slosh_law_q31_image_size(int32_t n_seg);

/* As slosh_law_put_image. */
slosh_status slosh_law_q31_put_image(const slosh_ctrl_q31_config *cfg, const slosh_law_q31 *law, uint8_t *buf,
                                     uint32_t cap, uint32_t *len);

/* As slosh_law_get_image (the knots may also be decoded into the image's own
 * memory); also SLOSH_E_RANGE when the image's sizes are not
 * this build's (another layout). The values are checked by slosh_ctrl_q31_init
 * and slosh_law_q31_check. */
slosh_status slosh_law_q31_get_image(const uint8_t *buf, uint32_t len, slosh_ctrl_q31_config *cfg,
                                     slosh_law_q31 *law, slosh_law_q31_knot *knots, int32_t max_knots);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LAW_IMAGE_Q31_H */
