/*
 * fuzz_link_parser.c - libFuzzer target for the link frame parser.
 *
 * The input is a byte stream; a 0x00 0xFF 0x00 pattern stands for the line
 * going silent (slosh_link_parser_idle). Invariants checked on every input:
 * every accepted frame re-encodes to a frame with a valid CRC and a bounded
 * length, the payload codecs never read out of bounds, and the counters
 * account for every frame accepted.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "slosh/slosh_link_codec.h"
#include "slosh/slosh_link_codec_q31.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    slosh_link_parser p;
    slosh_link_parser_init(&p);
    uint32_t accepted = 0;
    for (size_t i = 0; i < size; ++i) {
        if (i + 2 < size && data[i] == 0x00 && data[i + 1] == 0xFF && data[i + 2] == 0x00) slosh_link_parser_idle(&p);
        slosh_link_parser_push(&p, data[i]);
        slosh_link_frame f;
        while (slosh_link_parser_next(&p, &f)) {
            ++accepted;
            if (f.len > SLOSH_LINK_MAX_PAYLOAD) abort();
            uint8_t out[SLOSH_LINK_MAX_FRAME];
            const size_t n = slosh_link_encode(&f, out, sizeof out);
            if (n != (size_t)f.len + SLOSH_LINK_OVERHEAD) abort();
            const uint16_t crc = (uint16_t)(out[n - 2] | (out[n - 1] << 8));
            if (slosh_crc16(out + 2, n - 4, 0xFFFFu) != crc) abort();
            slosh_setpoint sp;
            slosh_ctrl_output o;
            uint32_t tick;
            if (slosh_link_get_setpoint(&f, &sp) == SLOSH_OK && f.len != SLOSH_LINK_SETPOINT_SIZE) abort();
            if (slosh_link_get_output(&f, &o, &tick) == SLOSH_OK && f.len != SLOSH_LINK_OUTPUT_SIZE) abort();
            slosh_setpoint_q31 spq;
            slosh_ctrl_q31_output oq;
            if (slosh_link_q31_get_setpoint(&f, &spq) == SLOSH_OK && f.len != SLOSH_LINK_SETPOINT_SIZE) abort();
            if (slosh_link_q31_get_output(&f, &oq, &tick) == SLOSH_OK && f.len != SLOSH_LINK_OUTPUT_SIZE) abort();
        }
    }
    if (accepted != p.stats.frames) abort();
    return 0;
}
