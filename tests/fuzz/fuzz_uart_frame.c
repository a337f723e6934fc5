/* libFuzzer harness: the UART telemetry frame decoder (amr/frame.h).
 *
 * The input is a byte stream as a UART would deliver it. It is fed to the
 * streaming decoder in chunks whose sizes come from the input's first byte
 * (so libFuzzer explores the chunking too), and what it delivers must equal,
 * frame for frame and byte for byte, the decoding rule applied directly to
 * the whole stream (tests/frame_ref.h): the channel as the decoder's user
 * sees it (up to its NUL) against the channel's bytes in the stream, so a
 * frame that would not re-encode to the stream's bytes is a difference.
 * Any difference aborts. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/frame.h"
#include "frame_ref.h"

static sink_t g_stream_sink, g_ref_sink;
static amr_frame_decoder_t g_dec;

/* Also checks, per frame, what the reference cannot: the delivered
 * frame is well-formed as the header says. */
static void check_frame(void *user, const amr_frame_t *f)
{
    (void)user;
    size_t cl = strlen(f->channel);
    if (cl == 0u || cl > AMR_FRAME_MAX_CHANNEL || f->len > AMR_FRAME_MAX_PAYLOAD) {
        fprintf(stderr, "delivered frame has channel length %u, payload %u\n", (unsigned)cl,
                (unsigned)f->len);
        abort();
    }
    frame_ref_on_frame(&g_stream_sink, f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) {
        return 0;
    }
    uint32_t lcg = data[0] * 2654435761u + 1u;
    const uint8_t *bytes = data + 1;
    size_t n = size - 1;
    g_stream_sink.n = g_ref_sink.n = 0;
    g_stream_sink.frames = g_ref_sink.frames = 0;
    g_stream_sink.overflow = g_ref_sink.overflow = false;
    amr_frame_decoder_init(&g_dec);
    size_t i = 0;
    while (i < n) {
        lcg = lcg * 1664525u + 1013904223u;
        size_t k = 1u + (lcg >> 24) % 64u;
        if (k > n - i) {
            k = n - i;
        }
        amr_frame_feed(&g_dec, bytes + i, k, check_frame, NULL);
        i += k;
    }
    amr_frame_flush(&g_dec, check_frame, NULL);
    decode_ref(bytes, n, &g_ref_sink);
    if (g_stream_sink.overflow || g_ref_sink.overflow) {
        return 0; /* more output than the sinks hold: not comparable */
    }
    if (g_stream_sink.frames != g_ref_sink.frames || g_stream_sink.n != g_ref_sink.n ||
        memcmp(g_stream_sink.bytes, g_ref_sink.bytes, g_ref_sink.n) != 0) {
        fprintf(stderr, "streaming decoder: %u frames, rule: %u frames\n",
                (unsigned)g_stream_sink.frames, (unsigned)g_ref_sink.frames);
        abort();
    }
    if (g_dec.frames != g_stream_sink.frames || g_dec.n != 0u) {
        fprintf(stderr, "decoder counters inconsistent\n");
        abort();
    }
    return 0;
}
