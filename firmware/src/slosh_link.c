/* slosh_link.c - frame encoder, byte-wise parser and payload codecs (see header). */
#include "slosh/slosh_link.h"

#include <string.h>

uint16_t slosh_crc16(const uint8_t *data, size_t n, uint16_t crc)
{
    for (size_t i = 0; i < n; ++i) {
        crc = (uint16_t)(crc ^ (uint16_t)((uint16_t)data[i] << 8));
        for (int b = 0; b < 8; ++b)
            crc = (uint16_t)((crc & 0x8000u) ? ((unsigned)crc << 1) ^ 0x1021u : (unsigned)crc << 1);
    }
    return crc;
}

void slosh_link_parser_init(slosh_link_parser *p)
{
    if (p == NULL) return;
    memset(p, 0, sizeof *p);
}

void slosh_link_parser_idle(slosh_link_parser *p)
{
    if (p == NULL) return;
    if (p->pos > 0 && p->buf[0] == SLOSH_LINK_SYNC0) p->stats.truncated++;
    else p->stats.skipped += (uint32_t)p->pos;
    p->pos = 0;
}

static int valid_type(uint8_t t)
{
    return t >= SLOSH_LINK_SETPOINT && t <= SLOSH_LINK_TIMING;
}

/* Removes the first n bytes of the window. */
static void consume(slosh_link_parser *p, size_t n)
{
    memmove(p->buf, p->buf + n, p->pos - n);
    p->pos -= n;
}

/* Examines the window until it needs more bytes or the queue is full. */
static void scan(slosh_link_parser *p)
{
    while (p->pos > 0 && p->q_count < SLOSH_LINK_QUEUE) {
        if (p->buf[0] != SLOSH_LINK_SYNC0) {
            p->stats.skipped++;
            consume(p, 1);
            continue;
        }
        if (p->pos < 2) return;
        if (p->buf[1] != SLOSH_LINK_SYNC1) {
            p->stats.skipped++;
            consume(p, 1);
            continue;
        }
        if (p->pos < 3) return;
        const size_t len = p->buf[2];
        if (len > SLOSH_LINK_MAX_PAYLOAD) {
            p->stats.oversized++;
            consume(p, 1);
            continue;
        }
        if (p->pos < 4) return;
        if (!valid_type(p->buf[3])) {
            p->stats.bad_type++;
            consume(p, 1);
            continue;
        }
        const size_t n = len + SLOSH_LINK_OVERHEAD;
        if (p->pos < n) return;
        const uint16_t crc = (uint16_t)(p->buf[6 + len] | (p->buf[7 + len] << 8));
        if (slosh_crc16(p->buf + 2, 4 + len, 0xFFFFu) != crc) {
            /* A sync inside suggests the frame was cut short by the next one. */
            int sync_inside = 0;
            for (size_t i = 2; i + 1 < n; ++i)
                if (p->buf[i] == SLOSH_LINK_SYNC0 && p->buf[i + 1] == SLOSH_LINK_SYNC1) sync_inside = 1;
            if (sync_inside) p->stats.truncated++;
            else p->stats.bad_crc++;
            consume(p, 1);
            continue;
        }
        const uint16_t seq = (uint16_t)(p->buf[4] | (p->buf[5] << 8));
        const uint16_t d = (uint16_t)(seq - p->last_seq);
        if (p->have_seq && d == 0u) {
            p->stats.repeated++;
        } else if (p->have_seq && d >= 0x8000u) {
            p->stats.out_of_order++;
        } else {
            if (p->have_seq && d > 1u) p->stats.gaps++;
            p->have_seq = 1;
            p->last_seq = seq;
            slosh_link_frame *f = &p->queue[(p->q_head + p->q_count) % SLOSH_LINK_QUEUE];
            f->len = (uint8_t)len;
            f->type = p->buf[3];
            f->seq = seq;
            memcpy(f->payload, p->buf + 6, len);
            p->q_count++;
            p->stats.frames++;
        }
        consume(p, n);
    }
}

int slosh_link_parser_push(slosh_link_parser *p, uint8_t byte)
{
    if (p == NULL) return 0;
    if (p->pos == sizeof p->buf) { /* only when the queue is full */
        p->stats.overrun++;
        return p->q_count;
    }
    p->buf[p->pos++] = byte;
    scan(p);
    return p->q_count;
}

int slosh_link_parser_next(slosh_link_parser *p, slosh_link_frame *out)
{
    if (p == NULL || out == NULL || p->q_count == 0) return 0;
    *out = p->queue[p->q_head];
    p->q_head = (p->q_head + 1) % SLOSH_LINK_QUEUE;
    p->q_count--;
    scan(p); /* room again: bytes held back may complete frames */
    return 1;
}

int slosh_link_parser_take_slot(slosh_link_parser *p, const uint8_t *bytes, size_t n, slosh_link_frame *out)
{
    if (p == NULL || bytes == NULL || out == NULL) return 0;
    for (size_t i = 0; i < n; ++i) slosh_link_parser_push(p, bytes[i]);
    slosh_link_parser_idle(p);
    const int have = slosh_link_parser_next(p, out);
    slosh_link_frame extra;
    while (slosh_link_parser_next(p, &extra)) {
    }
    return have;
}

size_t slosh_link_encode(const slosh_link_frame *f, uint8_t *out, size_t capacity)
{
    if (f == NULL || out == NULL || f->len > SLOSH_LINK_MAX_PAYLOAD || !valid_type(f->type)) return 0;
    const size_t n = (size_t)f->len + SLOSH_LINK_OVERHEAD;
    if (capacity < n) return 0;
    out[0] = SLOSH_LINK_SYNC0;
    out[1] = SLOSH_LINK_SYNC1;
    out[2] = f->len;
    out[3] = f->type;
    out[4] = (uint8_t)(f->seq & 0xFFu);
    out[5] = (uint8_t)(f->seq >> 8);
    memcpy(out + 6, f->payload, f->len);
    const uint16_t crc = slosh_crc16(out + 2, 4u + f->len, 0xFFFFu);
    out[6 + f->len] = (uint8_t)(crc & 0xFFu);
    out[7 + f->len] = (uint8_t)(crc >> 8);
    return n;
}
