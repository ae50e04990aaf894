/*
 * slosh_byte_ring.h - single-producer single-consumer byte ring for a UART:
 * one side (an interrupt handler) only puts, the other (the main loop) only
 * takes, or the other way round, with no lock and no heap.
 *
 * The caller owns the storage; its size must be a power of two (2..2^31).
 * `head` is written by the producer only and `tail` by the consumer only;
 * both run freely over uint32_t and their difference is the fill level, so
 * the ring holds `size` bytes (not size - 1). A put that does not fit changes
 * nothing and is counted in `dropped` (by the producer). On a single core the
 * volatile indices suffice: the producer writes the byte before it moves
 * head, the consumer reads it before it moves tail.
 */
#ifndef SLOSH_BYTE_RING_H
#define SLOSH_BYTE_RING_H

#include <stddef.h>
#include <stdint.h>

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint8_t *buf;
    uint32_t mask;          /* size - 1 */
    volatile uint32_t head; /* total bytes put */
    volatile uint32_t tail; /* total bytes taken */
    uint32_t dropped;       /* bytes refused because the ring was full */
} slosh_byte_ring;

/* SLOSH_E_NULL, or SLOSH_E_RANGE when size is not a power of two >= 2. */
slosh_status slosh_byte_ring_init(slosh_byte_ring *r, uint8_t *storage, size_t size);

/* Bytes waiting / bytes free. */
uint32_t slosh_byte_ring_count(const slosh_byte_ring *r);
uint32_t slosh_byte_ring_space(const slosh_byte_ring *r);

/* Producer: one byte; 1 if stored, 0 if the ring is full (counted). */
int slosh_byte_ring_put(slosh_byte_ring *r, uint8_t byte);

/* Producer: all n bytes or none (a frame is never sent in part); 1 if stored,
 * 0 if they do not fit (n counted as dropped). */
int slosh_byte_ring_put_all(slosh_byte_ring *r, const uint8_t *bytes, size_t n);

/* Consumer: the oldest byte; 1 if *byte was filled, 0 if empty. */
int slosh_byte_ring_take(slosh_byte_ring *r, uint8_t *byte);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_BYTE_RING_H */
