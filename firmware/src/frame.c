/* Telemetry frames (amr/frame.h). */
#include "amr/frame.h"

#include <stdbool.h>
#include <string.h>

/* CRC-16/CCITT-FALSE, one table lookup per byte (the table is the CRC of
 * each byte value; 512 B of flash). */
static const uint16_t k_crc_table[256] = {
    0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50a5, 0x60c6, 0x70e7, 0x8108, 0x9129, 0xa14a,
    0xb16b, 0xc18c, 0xd1ad, 0xe1ce, 0xf1ef, 0x1231, 0x0210, 0x3273, 0x2252, 0x52b5, 0x4294,
    0x72f7, 0x62d6, 0x9339, 0x8318, 0xb37b, 0xa35a, 0xd3bd, 0xc39c, 0xf3ff, 0xe3de, 0x2462,
    0x3443, 0x0420, 0x1401, 0x64e6, 0x74c7, 0x44a4, 0x5485, 0xa56a, 0xb54b, 0x8528, 0x9509,
    0xe5ee, 0xf5cf, 0xc5ac, 0xd58d, 0x3653, 0x2672, 0x1611, 0x0630, 0x76d7, 0x66f6, 0x5695,
    0x46b4, 0xb75b, 0xa77a, 0x9719, 0x8738, 0xf7df, 0xe7fe, 0xd79d, 0xc7bc, 0x48c4, 0x58e5,
    0x6886, 0x78a7, 0x0840, 0x1861, 0x2802, 0x3823, 0xc9cc, 0xd9ed, 0xe98e, 0xf9af, 0x8948,
    0x9969, 0xa90a, 0xb92b, 0x5af5, 0x4ad4, 0x7ab7, 0x6a96, 0x1a71, 0x0a50, 0x3a33, 0x2a12,
    0xdbfd, 0xcbdc, 0xfbbf, 0xeb9e, 0x9b79, 0x8b58, 0xbb3b, 0xab1a, 0x6ca6, 0x7c87, 0x4ce4,
    0x5cc5, 0x2c22, 0x3c03, 0x0c60, 0x1c41, 0xedae, 0xfd8f, 0xcdec, 0xddcd, 0xad2a, 0xbd0b,
    0x8d68, 0x9d49, 0x7e97, 0x6eb6, 0x5ed5, 0x4ef4, 0x3e13, 0x2e32, 0x1e51, 0x0e70, 0xff9f,
    0xefbe, 0xdfdd, 0xcffc, 0xbf1b, 0xaf3a, 0x9f59, 0x8f78, 0x9188, 0x81a9, 0xb1ca, 0xa1eb,
    0xd10c, 0xc12d, 0xf14e, 0xe16f, 0x1080, 0x00a1, 0x30c2, 0x20e3, 0x5004, 0x4025, 0x7046,
    0x6067, 0x83b9, 0x9398, 0xa3fb, 0xb3da, 0xc33d, 0xd31c, 0xe37f, 0xf35e, 0x02b1, 0x1290,
    0x22f3, 0x32d2, 0x4235, 0x5214, 0x6277, 0x7256, 0xb5ea, 0xa5cb, 0x95a8, 0x8589, 0xf56e,
    0xe54f, 0xd52c, 0xc50d, 0x34e2, 0x24c3, 0x14a0, 0x0481, 0x7466, 0x6447, 0x5424, 0x4405,
    0xa7db, 0xb7fa, 0x8799, 0x97b8, 0xe75f, 0xf77e, 0xc71d, 0xd73c, 0x26d3, 0x36f2, 0x0691,
    0x16b0, 0x6657, 0x7676, 0x4615, 0x5634, 0xd94c, 0xc96d, 0xf90e, 0xe92f, 0x99c8, 0x89e9,
    0xb98a, 0xa9ab, 0x5844, 0x4865, 0x7806, 0x6827, 0x18c0, 0x08e1, 0x3882, 0x28a3, 0xcb7d,
    0xdb5c, 0xeb3f, 0xfb1e, 0x8bf9, 0x9bd8, 0xabbb, 0xbb9a, 0x4a75, 0x5a54, 0x6a37, 0x7a16,
    0x0af1, 0x1ad0, 0x2ab3, 0x3a92, 0xfd2e, 0xed0f, 0xdd6c, 0xcd4d, 0xbdaa, 0xad8b, 0x9de8,
    0x8dc9, 0x7c26, 0x6c07, 0x5c64, 0x4c45, 0x3ca2, 0x2c83, 0x1ce0, 0x0cc1, 0xef1f, 0xff3e,
    0xcf5d, 0xdf7c, 0xaf9b, 0xbfba, 0x8fd9, 0x9ff8, 0x6e17, 0x7e36, 0x4e55, 0x5e74, 0x2e93,
    0x3eb2, 0x0ed1, 0x1ef0};

uint16_t amr_crc16(uint16_t crc, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        crc = (uint16_t)((crc << 8) ^ k_crc_table[((crc >> 8) ^ data[i]) & 0xFFu]);
    }
    return crc;
}

/* Channel names are printable ASCII without spaces (LCM channels). */
static bool channel_ok(const uint8_t *c, uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i) {
        if (c[i] < 0x21u || c[i] > 0x7Eu) {
            return false;
        }
    }
    return true;
}

int32_t amr_frame_header(uint8_t hdr[AMR_FRAME_HEADER], int64_t utime, const char *channel,
                         size_t len)
{
    if (hdr == NULL || channel == NULL) {
        return AMR_ERR_ARG;
    }
    size_t cl = 0;
    while (cl <= AMR_FRAME_MAX_CHANNEL && channel[cl] != '\0') {
        ++cl;
    }
    if (cl == 0u || (cl <= AMR_FRAME_MAX_CHANNEL && !channel_ok((const uint8_t *)channel, (uint32_t)cl))) {
        return AMR_ERR_ARG;
    }
    if (cl > AMR_FRAME_MAX_CHANNEL || len > AMR_FRAME_MAX_PAYLOAD) {
        return AMR_ERR_CAPACITY;
    }
    uint64_t ut = (uint64_t)utime;
    hdr[0] = AMR_FRAME_SYNC0;
    hdr[1] = AMR_FRAME_SYNC1;
    hdr[2] = AMR_FRAME_VERSION;
    hdr[3] = (uint8_t)cl;
    hdr[4] = (uint8_t)(len & 0xFFu);
    hdr[5] = (uint8_t)(len >> 8);
    for (int i = 0; i < 8; ++i) {
        hdr[6 + i] = (uint8_t)(ut >> (8 * i));
    }
    return (int32_t)cl;
}

int32_t amr_frame_encode(uint8_t *out, size_t cap, int64_t utime, const char *channel,
                         const uint8_t *payload, size_t len)
{
    if (out == NULL || (payload == NULL && len > 0u)) {
        return AMR_ERR_ARG;
    }
    uint8_t hdr[AMR_FRAME_HEADER];
    int32_t cl = amr_frame_header(hdr, utime, channel, len);
    if (cl < 0) {
        return cl;
    }
    size_t total = AMR_FRAME_HEADER + (size_t)cl + len + AMR_FRAME_TRAILER;
    if (cap < total) {
        return AMR_ERR_CAPACITY;
    }
    memcpy(out, hdr, AMR_FRAME_HEADER);
    memcpy(out + AMR_FRAME_HEADER, channel, (size_t)cl);
    if (len > 0u) {
        memcpy(out + AMR_FRAME_HEADER + cl, payload, len);
    }
    uint16_t crc = amr_crc16(0xFFFFu, out + 2, AMR_FRAME_HEADER - 2u + (size_t)cl + len);
    out[total - 2u] = (uint8_t)(crc & 0xFFu);
    out[total - 1u] = (uint8_t)(crc >> 8);
    return (int32_t)total;
}

void amr_frame_decoder_init(amr_frame_decoder_t *d)
{
    memset(d, 0, sizeof *d);
}

/* Forgets the first k held bytes (the buffer is compacted only when a new
 * byte would not fit behind the held ones: amortised O(1) per byte). */
static void drop(amr_frame_decoder_t *d, uint32_t k)
{
    d->head += k;
    d->n -= k;
    if (d->n == 0u) {
        d->head = 0;
    }
}

/* Examines the held bytes from the front: delivers a frame, skips a byte
 * that cannot start one, or stops when more bytes are needed. */
static void process(amr_frame_decoder_t *d, amr_frame_fn fn, void *user)
{
    while (d->n > 0u) {
        const uint8_t *b = d->buf + d->head;
        if (b[0] != AMR_FRAME_SYNC0 || (d->n >= 2u && b[1] != AMR_FRAME_SYNC1) ||
            (d->n >= 3u && b[2] != AMR_FRAME_VERSION) ||
            (d->n >= 4u && (b[3] == 0u || b[3] > AMR_FRAME_MAX_CHANNEL)) ||
            (d->n >= 6u && (uint32_t)(b[4] | (b[5] << 8)) > AMR_FRAME_MAX_PAYLOAD)) {
            d->skipped++;
            drop(d, 1u);
            continue;
        }
        if (d->n < AMR_FRAME_HEADER) {
            return;
        }
        uint32_t cl = b[3];
        uint32_t len = (uint32_t)(b[4] | (b[5] << 8));
        uint32_t total = AMR_FRAME_HEADER + cl + len + AMR_FRAME_TRAILER;
        if (d->n < total) {
            return;
        }
        if (!channel_ok(b + AMR_FRAME_HEADER, cl)) {
            d->skipped++;
            drop(d, 1u);
            continue;
        }
        uint16_t crc = amr_crc16(0xFFFFu, b + 2, total - 4u);
        if ((uint16_t)(b[total - 2u] | (b[total - 1u] << 8)) != crc) {
            d->crc_errors++;
            d->skipped++;
            drop(d, 1u);
            continue;
        }
        uint64_t ut = 0;
        for (int i = 7; i >= 0; --i) {
            ut = (ut << 8) | b[6 + i];
        }
        memcpy(d->channel, b + AMR_FRAME_HEADER, cl);
        d->channel[cl] = '\0';
        amr_frame_t f;
        f.utime = (int64_t)ut;
        f.channel = d->channel;
        f.payload = b + AMR_FRAME_HEADER + cl;
        f.len = len;
        d->frames++;
        if (fn != NULL) {
            fn(user, &f);
        }
        drop(d, total);
    }
}

void amr_frame_feed(amr_frame_decoder_t *d, const uint8_t *data, size_t n, amr_frame_fn fn,
                    void *user)
{
    if (d == NULL || (data == NULL && n > 0u)) {
        return;
    }
    for (size_t i = 0; i < n; ++i) {
        /* d->n < AMR_FRAME_MAX_BYTES here: a full frame is always consumed
         * or its first byte dropped by process() */
        if (d->head + d->n == sizeof d->buf) {
            memmove(d->buf, d->buf + d->head, d->n);
            d->head = 0;
        }
        d->buf[d->head + d->n++] = data[i];
        process(d, fn, user);
    }
}

void amr_frame_flush(amr_frame_decoder_t *d, amr_frame_fn fn, void *user)
{
    if (d == NULL) {
        return;
    }
    /* the held bytes start an incomplete candidate: at the end of the
     * stream it cannot complete, so move on by one byte, as the rule does */
    while (d->n > 0u) {
        d->skipped++;
        drop(d, 1u);
        process(d, fn, user);
    }
}
