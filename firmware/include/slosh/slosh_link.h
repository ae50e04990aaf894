/*
 * slosh_link.h - framed serial link between a host and the controller.
 *
 * Frame (little-endian):
 *   0xA5 0x5A | LEN (payload bytes, <= SLOSH_LINK_MAX_PAYLOAD) | TYPE | SEQ (u16) | payload | CRC (u16)
 * CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over LEN, TYPE, SEQ and the payload.
 *
 * The parser takes one byte at a time into a window of one frame, needs no
 * heap, and never trusts a length before it is bounded: oversized lengths,
 * bad CRCs, unknown types, truncated frames (the line went silent, or a new
 * frame started inside one), repeated and out-of-order sequence numbers are
 * rejected and counted. A rejected candidate gives up only its first byte, so
 * the window is rescanned and a good frame right behind a corrupted one is
 * not lost. Accepted frames wait in a small queue (slosh_link_parser_next).
 * A forward jump of the sequence number (lost frames) is accepted and counted.
 */
#ifndef SLOSH_LINK_H
#define SLOSH_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_LINK_SYNC0 0xA5u
#define SLOSH_LINK_SYNC1 0x5Au
#define SLOSH_LINK_MAX_PAYLOAD 100u
#define SLOSH_LINK_OVERHEAD 8u /* sync 2, len 1, type 1, seq 2, crc 2 */
#define SLOSH_LINK_MAX_FRAME (SLOSH_LINK_MAX_PAYLOAD + SLOSH_LINK_OVERHEAD)

typedef enum {
    SLOSH_LINK_SETPOINT = 1, /* host -> controller: new setpoint (and one tick) */
    SLOSH_LINK_TICK = 2,     /* host -> controller: one tick, no new setpoint */
    SLOSH_LINK_OUTPUT = 3,   /* controller -> host: the tick's output */
    SLOSH_LINK_STATUS_REQUEST = 4, /* host -> controller: report the counters (4-byte token, slosh_hil_status.h) */
    SLOSH_LINK_STATUS = 5,         /* controller -> host: the counters, the token echoed (slosh_hil_status.h) */
    SLOSH_LINK_TEST_STALL = 6,     /* host -> controller, test hook of the HIL image: stop the loop (the watchdog restarts the board) */
    SLOSH_LINK_LAW_START = 7,      /* host -> controller, HIL image: its law, started before a given tick (u32, SLOSH_LINK_LAW_START_SIZE) */
    SLOSH_LINK_LAW_LOAD = 8,       /* host -> controller, HIL image: part of a law image (u32 offset, bytes; slosh_hil_status.h) */
    SLOSH_LINK_LAW_LOAD_END = 9,   /* host -> controller, HIL image: the law image is complete (u32 length) */
    SLOSH_LINK_LAW_LOADED = 10,    /* controller -> host, HIL image: the loaded law's check (i32 status, u32 n_seg) */
    SLOSH_LINK_TIMING = 11         /* controller -> host, HIL image: where its own overruns were, the receive pacing (slosh_hil_status.h) */
} slosh_link_type;

typedef struct {
    uint8_t type;
    uint16_t seq;
    uint8_t len;
    uint8_t payload[SLOSH_LINK_MAX_PAYLOAD];
} slosh_link_frame;

typedef struct {
    uint32_t frames;       /* accepted */
    uint32_t bad_crc;
    uint32_t oversized;    /* LEN above the maximum */
    uint32_t bad_type;
    uint32_t truncated;    /* cut short by silence or by a new sync */
    uint32_t repeated;     /* same SEQ as the last accepted frame */
    uint32_t out_of_order; /* SEQ behind the last accepted frame */
    uint32_t gaps;         /* accepted frames that skipped sequence numbers */
    uint32_t skipped;      /* bytes discarded while looking for a sync */
    uint32_t overrun;      /* bytes dropped because the frame queue was full */
} slosh_link_stats;

#define SLOSH_LINK_QUEUE 4

typedef struct {
    uint8_t buf[SLOSH_LINK_MAX_FRAME]; /* window: bytes not yet consumed */
    size_t pos;
    uint16_t last_seq;
    int have_seq;
    slosh_link_frame queue[SLOSH_LINK_QUEUE];
    int q_head, q_count;
    slosh_link_stats stats;
} slosh_link_parser;

uint16_t slosh_crc16(const uint8_t *data, size_t n, uint16_t crc);

void slosh_link_parser_init(slosh_link_parser *p);

/* Feeds one byte; returns the number of accepted frames waiting. */
int slosh_link_parser_push(slosh_link_parser *p, uint8_t byte);

/* Takes the oldest accepted frame: 1 if *out was filled, 0 if none waits. */
int slosh_link_parser_next(slosh_link_parser *p, slosh_link_frame *out);

/* The line went silent: a frame in progress is dropped (counted as truncated). */
void slosh_link_parser_idle(slosh_link_parser *p);

/* One lockstep slot: feeds n bytes, ends the slot (as idle), and takes the
 * first accepted frame; later frames of the slot are dropped. 1 if *out was filled. */
int slosh_link_parser_take_slot(slosh_link_parser *p, const uint8_t *bytes, size_t n, slosh_link_frame *out);

/* Encodes a frame; returns its size, or 0 if it does not fit or is invalid. */
size_t slosh_link_encode(const slosh_link_frame *f, uint8_t *out, size_t capacity);

/* Payload sizes (the codecs: slosh_link_codec.h, slosh_link_codec_q31.h). */
#define SLOSH_LINK_SETPOINT_SIZE 65u
#define SLOSH_LINK_OUTPUT_SIZE 96u
#define SLOSH_LINK_LAW_START_SIZE 4u

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LINK_H */
