/* slosh_hil_status.c - STATUS and STATUS_REQUEST payloads of the HIL image (see header). */
#include "slosh/slosh_hil_status.h"

#include <stddef.h>

#include "slosh/slosh_link_bytes.h"

/* The words in wire order. */
#define WORDS(X)                                                                                  \
    X(token) X(protocol) X(boots) X(boot_cause) X(tick) X(frames) X(bad_crc) X(oversized) X(bad_type) \
    X(truncated) X(repeated) X(out_of_order) X(gaps) X(skipped) X(rx_overrun) X(tx_overrun)          \
    X(deadline_overruns) X(missed_periods) X(worst_tick_cycles) X(core_hz) X(timeouts)               \
    X(rejected_setpoints) X(bad_frames) X(late_start_overruns) X(stopped)

void slosh_hil_put_status(const slosh_hil_status *s, slosh_link_frame *f)
{
    if (s == NULL || f == NULL) return;
    f->type = SLOSH_LINK_STATUS;
    f->len = (uint8_t)SLOSH_HIL_STATUS_SIZE;
    uint8_t *p = f->payload;
#define PUT(name)                         \
    slosh_link_put_u32(p, s->name); \
    p += 4;
    WORDS(PUT)
#undef PUT
}

slosh_status slosh_hil_get_status(const slosh_link_frame *f, slosh_hil_status *s)
{
    if (s == NULL || f == NULL) return SLOSH_E_NULL;
    const uint32_t version = slosh_hil_status_protocol(f);
    if (version != SLOSH_HIL_PROTOCOL || f->len != SLOSH_HIL_STATUS_SIZE) {
        const slosh_hil_status zero = {0};
        *s = zero;
        s->protocol = version;
        return SLOSH_E_RANGE;
    }
    const uint8_t *p = f->payload;
#define GET(name)                      \
    s->name = slosh_link_get_u32(p); \
    p += 4;
    WORDS(GET)
#undef GET
    return SLOSH_OK;
}

uint32_t slosh_hil_status_protocol(const slosh_link_frame *f)
{
    if (f == NULL || f->type != SLOSH_LINK_STATUS) return 0u;
    if (f->len == 24u * 4u) return 1u;
    if (f->len < 8u) return 0u;
    return slosh_link_get_u32(f->payload + 4);
}

void slosh_hil_put_request(uint32_t token, slosh_link_frame *f)
{
    if (f == NULL) return;
    f->type = SLOSH_LINK_STATUS_REQUEST;
    f->len = (uint8_t)SLOSH_HIL_REQUEST_SIZE;
    slosh_link_put_u32(f->payload, token);
}

slosh_status slosh_hil_get_request(const slosh_link_frame *f, uint32_t *token)
{
    if (f == NULL || token == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_STATUS_REQUEST || f->len != SLOSH_HIL_REQUEST_SIZE) return SLOSH_E_RANGE;
    *token = slosh_link_get_u32(f->payload);
    return SLOSH_OK;
}

void slosh_hil_put_law_start(uint32_t start_tick, slosh_link_frame *f)
{
    if (f == NULL) return;
    f->type = SLOSH_LINK_LAW_START;
    f->len = (uint8_t)SLOSH_LINK_LAW_START_SIZE;
    slosh_link_put_u32(f->payload, start_tick);
}

slosh_status slosh_hil_get_law_start(const slosh_link_frame *f, uint32_t *start_tick)
{
    if (f == NULL || start_tick == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_LAW_START || f->len != SLOSH_LINK_LAW_START_SIZE) return SLOSH_E_RANGE;
    *start_tick = slosh_link_get_u32(f->payload);
    return SLOSH_OK;
}

uint32_t slosh_hil_frames_bad(const slosh_hil_status *s)
{
    return s->bad_crc + s->oversized + s->bad_type + s->truncated + s->repeated + s->out_of_order;
}

slosh_status slosh_hil_put_law_load(uint32_t offset, const uint8_t *bytes, uint32_t n, slosh_link_frame *f)
{
    if (f == NULL || (bytes == NULL && n > 0u)) return SLOSH_E_NULL;
    if (n == 0u || n > SLOSH_HIL_LAW_LOAD_CHUNK) return SLOSH_E_RANGE;
    f->type = SLOSH_LINK_LAW_LOAD;
    f->len = (uint8_t)(4u + n);
    slosh_link_put_u32(f->payload, offset);
    for (uint32_t i = 0; i < n; ++i) f->payload[4u + i] = bytes[i];
    return SLOSH_OK;
}

slosh_status slosh_hil_get_law_load(const slosh_link_frame *f, uint32_t *offset, const uint8_t **bytes, uint32_t *n)
{
    if (f == NULL || offset == NULL || bytes == NULL || n == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_LAW_LOAD || f->len <= 4u || f->len > 4u + SLOSH_HIL_LAW_LOAD_CHUNK) return SLOSH_E_RANGE;
    *offset = slosh_link_get_u32(f->payload);
    *bytes = f->payload + 4;
    *n = f->len - 4u;
    return SLOSH_OK;
}

void slosh_hil_put_law_load_end(uint32_t length, slosh_link_frame *f)
{
    if (f == NULL) return;
    f->type = SLOSH_LINK_LAW_LOAD_END;
    f->len = 4u;
    slosh_link_put_u32(f->payload, length);
}

slosh_status slosh_hil_get_law_load_end(const slosh_link_frame *f, uint32_t *length)
{
    if (f == NULL || length == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_LAW_LOAD_END || f->len != 4u) return SLOSH_E_RANGE;
    *length = slosh_link_get_u32(f->payload);
    return SLOSH_OK;
}

void slosh_hil_put_law_loaded(slosh_status st, uint32_t n_seg, slosh_link_frame *f)
{
    if (f == NULL) return;
    f->type = SLOSH_LINK_LAW_LOADED;
    f->len = (uint8_t)SLOSH_HIL_LAW_LOADED_SIZE;
    slosh_link_put_u32(f->payload, (uint32_t)(int32_t)st);
    slosh_link_put_u32(f->payload + 4, n_seg);
}

slosh_status slosh_hil_get_law_loaded(const slosh_link_frame *f, slosh_status *st, uint32_t *n_seg)
{
    if (f == NULL || st == NULL || n_seg == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_LAW_LOADED || f->len != SLOSH_HIL_LAW_LOADED_SIZE) return SLOSH_E_RANGE;
    *st = (slosh_status)(int32_t)slosh_link_get_u32(f->payload);
    *n_seg = slosh_link_get_u32(f->payload + 4);
    return SLOSH_OK;
}

void slosh_hil_timing_record(slosh_hil_timing *t, uint32_t tick, uint32_t rx_bytes, uint32_t late)
{
    if (t == NULL) return;
    /* The records are a ring kept in place: record n goes to slot n % SLOSH_HIL_TIMING_RECORDS. */
    const uint32_t slot = t->own_overruns % SLOSH_HIL_TIMING_RECORDS;
    t->own_tick[slot] = tick;
    t->own_rx_bytes[slot] = rx_bytes;
    t->own_late[slot] = late;
    t->own_overruns++;
}

void slosh_hil_put_timing(const slosh_hil_timing *t, slosh_link_frame *f)
{
    if (t == NULL || f == NULL) return;
    f->type = SLOSH_LINK_TIMING;
    f->len = (uint8_t)SLOSH_HIL_TIMING_SIZE;
    uint8_t *p = f->payload;
    slosh_link_put_u32(p, t->token);
    slosh_link_put_u32(p + 4, t->rx_bytes_worst);
    slosh_link_put_u32(p + 8, t->rx_paced_periods);
    slosh_link_put_u32(p + 12, t->own_overruns);
    slosh_link_put_u32(p + 16, t->config_overruns);
    p += 20;
    /* Oldest first: with n records, the oldest sits at slot n % SLOSH_HIL_TIMING_RECORDS once the ring is full. */
    const uint32_t n = t->own_overruns;
    const uint32_t first = n > SLOSH_HIL_TIMING_RECORDS ? n % SLOSH_HIL_TIMING_RECORDS : 0u;
    for (uint32_t i = 0; i < SLOSH_HIL_TIMING_RECORDS; ++i) {
        const uint32_t k = (first + i) % SLOSH_HIL_TIMING_RECORDS;
        slosh_link_put_u32(p + 4u * i, t->own_tick[k]);
        slosh_link_put_u32(p + 4u * (SLOSH_HIL_TIMING_RECORDS + i), t->own_rx_bytes[k]);
        slosh_link_put_u32(p + 4u * (2u * SLOSH_HIL_TIMING_RECORDS + i), t->own_late[k]);
    }
}

slosh_status slosh_hil_get_timing(const slosh_link_frame *f, slosh_hil_timing *t)
{
    if (f == NULL || t == NULL) return SLOSH_E_NULL;
    if (f->type != SLOSH_LINK_TIMING || f->len != SLOSH_HIL_TIMING_SIZE) return SLOSH_E_RANGE;
    const uint8_t *p = f->payload;
    t->token = slosh_link_get_u32(p);
    t->rx_bytes_worst = slosh_link_get_u32(p + 4);
    t->rx_paced_periods = slosh_link_get_u32(p + 8);
    t->own_overruns = slosh_link_get_u32(p + 12);
    t->config_overruns = slosh_link_get_u32(p + 16);
    p += 20;
    for (uint32_t i = 0; i < SLOSH_HIL_TIMING_RECORDS; ++i) {
        t->own_tick[i] = slosh_link_get_u32(p + 4u * i);
        t->own_rx_bytes[i] = slosh_link_get_u32(p + 4u * (SLOSH_HIL_TIMING_RECORDS + i));
        t->own_late[i] = slosh_link_get_u32(p + 4u * (2u * SLOSH_HIL_TIMING_RECORDS + i));
    }
    return SLOSH_OK;
}
