/* slosh_byte_ring.c - lock-free single-producer single-consumer byte ring (see header). */
#include "slosh/slosh_byte_ring.h"

slosh_status slosh_byte_ring_init(slosh_byte_ring *r, uint8_t *storage, size_t size)
{
    if (r == NULL || storage == NULL) return SLOSH_E_NULL;
    if (size < 2u || size > 0x80000000u || (size & (size - 1u)) != 0u) return SLOSH_E_RANGE;
    r->buf = storage;
    r->mask = (uint32_t)(size - 1u);
    r->head = 0;
    r->tail = 0;
    r->dropped = 0;
    return SLOSH_OK;
}

uint32_t slosh_byte_ring_count(const slosh_byte_ring *r) { return r->head - r->tail; }

uint32_t slosh_byte_ring_space(const slosh_byte_ring *r) { return r->mask + 1u - (r->head - r->tail); }

int slosh_byte_ring_put(slosh_byte_ring *r, uint8_t byte)
{
    const uint32_t h = r->head;
    if (h - r->tail > r->mask) {
        r->dropped++;
        return 0;
    }
    r->buf[h & r->mask] = byte;
    r->head = h + 1u;
    return 1;
}

int slosh_byte_ring_put_all(slosh_byte_ring *r, const uint8_t *bytes, size_t n)
{
    if (n > slosh_byte_ring_space(r)) {
        r->dropped += (uint32_t)n;
        return 0;
    }
    uint32_t h = r->head;
    for (size_t i = 0; i < n; ++i) r->buf[(h + (uint32_t)i) & r->mask] = bytes[i];
    r->head = h + (uint32_t)n;
    return 1;
}

int slosh_byte_ring_take(slosh_byte_ring *r, uint8_t *byte)
{
    const uint32_t t = r->tail;
    if (r->head == t) return 0;
    *byte = r->buf[t & r->mask];
    r->tail = t + 1u;
    return 1;
}
