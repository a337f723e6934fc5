/* Independent references for the telemetry frames (amr/frame.h), shared by
 * tests/test_frame.c and the libFuzzer harness tests/fuzz/fuzz_uart_frame.c:
 * the CRC bit by bit as it is defined, and the decoding rule read directly
 * (no streaming), with a sink that flattens delivered frames for
 * comparison. */
#ifndef AMR_FRAME_REF_H
#define AMR_FRAME_REF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "amr/frame.h"

/* Bit by bit, as the CRC is defined (poly 0x1021, MSB first). */
static uint16_t crc_ref(const uint8_t *d, size_t n)
{
    uint16_t crc = 0xFFFFu;
    for (size_t i = 0; i < n; ++i) {
        for (int b = 7; b >= 0; --b) {
            int in = (d[i] >> b) & 1;
            int top = (crc >> 15) & 1;
            crc = (uint16_t)(crc << 1);
            if (in ^ top) {
                crc ^= 0x1021u;
            }
        }
    }
    return crc;
}

/* What the decoder delivered, flattened for comparison. */
typedef struct {
    uint8_t bytes[1u << 16];
    size_t n;
    uint32_t frames;
    bool overflow;
} sink_t;

static void sink_put(sink_t *s, int64_t utime, const char *ch, size_t cl, const uint8_t *p,
                     uint32_t len)
{
    if (s->n + 8 + 1 + cl + 2 + len > sizeof s->bytes) {
        s->overflow = true;
        return;
    }
    memcpy(s->bytes + s->n, &utime, 8);
    s->n += 8;
    s->bytes[s->n++] = (uint8_t)cl;
    memcpy(s->bytes + s->n, ch, cl);
    s->n += cl;
    s->bytes[s->n++] = (uint8_t)(len & 0xFF);
    s->bytes[s->n++] = (uint8_t)(len >> 8);
    memcpy(s->bytes + s->n, p, len);
    s->n += len;
    s->frames++;
}

static void frame_ref_on_frame(void *user, const amr_frame_t *f)
{
    /* the channel as a user of the decoder sees it: up to its NUL */
    sink_put((sink_t *)user, f->utime, f->channel, strlen(f->channel), f->payload, f->len);
}

/* The rule read directly: at each position a frame is taken if a whole,
 * valid one starts there, else the position moves on by one. */
static void decode_ref(const uint8_t *d, size_t n, sink_t *s)
{
    size_t i = 0;
    while (i < n) {
        size_t left = n - i;
        if (left >= 14 && d[i] == 0xA5 && d[i + 1] == 0x5A && d[i + 2] == 1 && d[i + 3] >= 1 &&
            d[i + 3] <= AMR_FRAME_MAX_CHANNEL) {
            size_t cl = d[i + 3], pl = (size_t)(d[i + 4] | (d[i + 5] << 8));
            size_t total = 14 + cl + pl + 2;
            bool printable = true;
            for (size_t c = 0; c < cl && left >= 14 + cl; ++c) {
                printable = printable && d[i + 14 + c] >= 0x21 && d[i + 14 + c] <= 0x7E;
            }
            if (pl <= AMR_FRAME_MAX_PAYLOAD && left >= total && printable &&
                crc_ref(d + i + 2, total - 4) == (uint16_t)(d[i + total - 2] | (d[i + total - 1] << 8))) {
                int64_t ut;
                memcpy(&ut, d + i + 6, 8); /* little-endian host */
                /* the channel's bytes as they are in the stream */
                sink_put(s, ut, (const char *)(d + i + 14), cl, d + i + 14 + cl, (uint32_t)pl);
                i += total;
                continue;
            }
        }
        ++i;
    }
}

#endif
