/* slosh_link_bytes.h - little-endian 32-bit words of link payloads (shared by the codecs). */
#ifndef SLOSH_LINK_BYTES_H
#define SLOSH_LINK_BYTES_H

#include <stdint.h>

static inline void slosh_link_put_u32(uint8_t *p, uint32_t u)
{
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
    p[3] = (uint8_t)(u >> 24);
}

static inline uint32_t slosh_link_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

#endif /* SLOSH_LINK_BYTES_H */
