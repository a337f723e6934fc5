#include "amr/map.h"

#include <string.h>

#include "amr/config.h"

static bool finitef(float v)
{
    return v == v && v - v == 0.0f;
}

static amr_err_t map_setup(amr_map_t *map, uint16_t width, uint16_t height,
                           float resolution, float origin_x, float origin_y,
                           const uint8_t *buf, size_t buf_bytes)
{
    if (map == NULL || buf == NULL || width == 0 || height == 0) {
        return AMR_ERR_ARG;
    }
    /* The ranges and why (map.h); written so that NaN fails them. */
    if (!(resolution >= AMR_MAP_MIN_RESOLUTION && resolution <= AMR_MAP_MAX_RESOLUTION)) {
        return AMR_ERR_ARG;
    }
    const float lim = AMR_MAP_MAX_ORIGIN_CELLS * resolution; /* exact: a power of two */
    if (!(origin_x >= -lim && origin_x <= lim && origin_y >= -lim && origin_y <= lim)) {
        return AMR_ERR_ARG;
    }
    if (width > AMR_MAP_MAX_SIDE || height > AMR_MAP_MAX_SIDE) {
        return AMR_ERR_CAPACITY;
    }
    if (buf_bytes < AMR_MAP_BYTES(width, height)) {
        return AMR_ERR_CAPACITY;
    }
    /* Extent must stay finite. */
    if (!finitef((float)width * resolution) || !finitef((float)height * resolution)) {
        return AMR_ERR_ARG;
    }
    map->width = width;
    map->height = height;
    map->resolution = resolution;
    map->origin_x = origin_x;
    map->origin_y = origin_y;
    map->bits = buf;
    map->wbits = NULL;
    map->blocks = NULL;
    map->field = NULL;
    return AMR_OK;
}

amr_err_t amr_map_init(amr_map_t *map, uint16_t width, uint16_t height,
                       float resolution, float origin_x, float origin_y,
                       uint8_t *buf, size_t buf_bytes)
{
    amr_err_t e = map_setup(map, width, height, resolution, origin_x, origin_y, buf, buf_bytes);
    if (e == AMR_OK) {
        map->wbits = buf;
        memset(buf, 0, AMR_MAP_BYTES(width, height));
    }
    return e;
}

amr_err_t amr_map_init_rom(amr_map_t *map, uint16_t width, uint16_t height,
                           float resolution, float origin_x, float origin_y,
                           const uint8_t *bits, size_t bytes)
{
    return map_setup(map, width, height, resolution, origin_x, origin_y, bits, bytes);
}

static bool cell_bit(const amr_map_t *map, uint32_t cx, uint32_t cy)
{
    uint32_t i = cy * map->width + cx;
    return (map->bits[i >> 3] >> (i & 7u)) & 1u;
}

/* Does row cy hold an occupied cell within block column bx? */
static bool block_row_occupied(const amr_map_t *map, uint32_t bx, uint32_t cy)
{
    uint32_t x0 = bx << AMR_MAP_BLOCK_SHIFT, x1 = x0 + AMR_MAP_BLOCK;
    x1 = x1 < map->width ? x1 : map->width;
    for (uint32_t cx = x0; cx < x1; ++cx) {
        if (cell_bit(map, cx, cy)) {
            return true;
        }
    }
    return false;
}

/* The rows of block (bx, by) that hold an occupied cell (bit j: row j). */
static uint8_t block_rows(const amr_map_t *map, uint32_t bx, uint32_t by)
{
    uint32_t y0 = by << AMR_MAP_BLOCK_SHIFT, y1 = y0 + AMR_MAP_BLOCK;
    y1 = y1 < map->height ? y1 : map->height;
    uint8_t rows = 0;
    for (uint32_t cy = y0; cy < y1; ++cy) {
        if (block_row_occupied(map, bx, cy)) {
            rows |= (uint8_t)(1u << (cy - y0));
        }
    }
    return rows;
}

amr_err_t amr_map_attach_blocks(amr_map_t *map, uint8_t *buf, size_t bytes)
{
    if (map == NULL || buf == NULL || map->bits == NULL) {
        return AMR_ERR_ARG;
    }
    if (bytes < AMR_MAP_BLOCK_BYTES(map->width, map->height)) {
        return AMR_ERR_CAPACITY;
    }
    uint32_t bw = (uint32_t)AMR_MAP_BLOCKS(map->width), bh = (uint32_t)AMR_MAP_BLOCKS(map->height);
    for (uint32_t by = 0; by < bh; ++by) {
        for (uint32_t bx = 0; bx < bw; ++bx) {
            buf[by * bw + bx] = block_rows(map, bx, by);
        }
    }
    map->blocks = buf;
    return AMR_OK;
}

static uint32_t min_u(uint32_t a, uint32_t b) { return a < b ? a : b; }

/* One row of a pass: row[x] = min(row[x], row[x - dir] + 1, min of
 * near[x - 1 .. x + 1] + 1) for x from the first to the last in the pass's
 * order (dir = +1: x0 .. x1; dir = -1: x1 .. x0); near is NULL for the
 * first row of the pass. Locals carry the values, so the stores into row
 * cannot slow down the loads. */
static void field_row(uint8_t *row, const uint8_t *near, int32_t x0, int32_t x1, int32_t dir)
{
    int32_t x = dir > 0 ? x0 : x1, end = dir > 0 ? x1 : x0;
    uint32_t prev = 255u; /* no neighbour before the first: at least the cap + 1 */
    if (near == NULL) {
        for (; x != end + dir; x += dir) {
            prev = min_u(row[x], prev + 1u);
            row[x] = (uint8_t)prev;
        }
        return;
    }
    uint32_t nb = 255u, nc = near[x]; /* near[x - dir], near[x] */
    for (; x != end; x += dir) {
        uint32_t na = near[x + dir];
        prev = min_u(min_u(row[x], prev + 1u), min_u(min_u(nb, nc), na) + 1u);
        row[x] = (uint8_t)prev;
        nb = nc;
        nc = na;
    }
    row[x] = (uint8_t)min_u(min_u(row[x], prev + 1u), min_u(nb, nc) + 1u);
}

/* The clearance field (map.h): F(q) = min(CAP, min over occupied o of
 * cheb(o, q)), cheb the Chebyshev distance between cell indices.
 *
 * field_passes runs the two raster passes of the chessboard distance
 * transform (Rosenfeld and Pfaltz) over the rectangle [x0, x1] x [y0, y1]:
 * forward (rows up, x rising) each cell takes the minimum of itself and of
 * its neighbours (x-1, y), (x-1, y-1), (x, y-1), (x+1, y-1) plus one, then
 * backward the mirror image. Every cell ends with min over p in the
 * rectangle of v(p) + cheb(p, q), v the values on entry: a shortest king's
 * path from p to q inside the rectangle (inside the bounding box of p and
 * q) can be ordered as moves of the forward mask followed by moves of the
 * backward one, and each pass carries a value along its own moves. Values
 * stay <= the largest on entry (<= CAP < 255). */
static void field_passes(uint8_t *f, uint32_t w, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
    for (int32_t y = y0; y <= y1; ++y) {
        uint8_t *row = f + (uint32_t)y * w;
        field_row(row, y > y0 ? row - w : NULL, x0, x1, 1);
    }
    for (int32_t y = y1; y >= y0; --y) {
        uint8_t *row = f + (uint32_t)y * w;
        field_row(row, y < y1 ? row + w : NULL, x0, x1, -1);
    }
}

/* Seeds of the transform over [x0, x1] x [y0, y1]: 0 on occupied cells,
 * the cap elsewhere (every true value is at most the cap). */
static void field_seed(const amr_map_t *map, uint8_t *f, int32_t x0, int32_t y0, int32_t x1,
                       int32_t y1)
{
    for (int32_t y = y0; y <= y1; ++y) {
        uint32_t i = (uint32_t)y * map->width + (uint32_t)x0;
        uint8_t *out = f + i;
        for (int32_t x = x0; x <= x1; ++x, ++i) {
            uint32_t bit = ((uint32_t)map->bits[i >> 3] >> (i & 7u)) & 1u;
            *out++ = (uint8_t)((bit - 1u) & AMR_MAP_FIELD_CAP); /* 0 when occupied */
        }
    }
}

amr_err_t amr_map_attach_field(amr_map_t *map, uint8_t *buf, size_t bytes)
{
    if (map == NULL || buf == NULL || map->bits == NULL) {
        return AMR_ERR_ARG;
    }
    if (bytes < AMR_MAP_FIELD_BYTES(map->width, map->height)) {
        return AMR_ERR_CAPACITY;
    }
    int32_t xm = (int32_t)map->width - 1, ym = (int32_t)map->height - 1;
    field_seed(map, buf, 0, 0, xm, ym);
    field_passes(buf, map->width, 0, 0, xm, ym);
    map->field = buf;
    return AMR_OK;
}

static int32_t clamp_i(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* Cell (cx, cy) has just become occupied: only values above cheb(p, q)
 * fall, and only within CAP - 1 of it. */
static void field_set(amr_map_t *map, int32_t cx, int32_t cy)
{
    const int32_t reach = (int32_t)AMR_MAP_FIELD_CAP - 1;
    int32_t xm = (int32_t)map->width - 1, ym = (int32_t)map->height - 1;
    int32_t x0 = clamp_i(cx - reach, 0, xm), x1 = clamp_i(cx + reach, 0, xm);
    int32_t y0 = clamp_i(cy - reach, 0, ym), y1 = clamp_i(cy + reach, 0, ym);
    for (int32_t y = y0; y <= y1; ++y) {
        uint8_t *row = map->field + (uint32_t)y * map->width;
        int32_t dy = y > cy ? y - cy : cy - y;
        for (int32_t x = x0; x <= x1; ++x) {
            int32_t dx = x > cx ? x - cx : cx - x;
            uint32_t d = (uint32_t)(dx > dy ? dx : dy);
            if (d < row[x]) {
                row[x] = (uint8_t)d;
            }
        }
    }
}

/* Cell (cx, cy) has just become free. The values that can rise are those
 * of the cells q within CAP - 1 of it (W1; further out, cheb(p, q) >= CAP
 * never was below the cap). They are seeded afresh and the two passes run
 * over W2, the cells within 2 CAP - 2: for q in W1 the nearest occupied
 * cell o, when cheb(o, q) < CAP, lies in W2 with value 0, and the passes
 * give q at most cheb(o, q); the values of W2 outside W1 were exact and
 * stay so; no cell falls below its true value, which is 1-Lipschitz in
 * cheb. So every cell of W2 ends exact. */
static void field_clear(amr_map_t *map, int32_t cx, int32_t cy)
{
    const int32_t r1 = (int32_t)AMR_MAP_FIELD_CAP - 1, r2 = 2 * r1;
    int32_t xm = (int32_t)map->width - 1, ym = (int32_t)map->height - 1;
    field_seed(map, map->field, clamp_i(cx - r1, 0, xm), clamp_i(cy - r1, 0, ym),
               clamp_i(cx + r1, 0, xm), clamp_i(cy + r1, 0, ym));
    field_passes(map->field, map->width, clamp_i(cx - r2, 0, xm), clamp_i(cy - r2, 0, ym),
                 clamp_i(cx + r2, 0, xm), clamp_i(cy + r2, 0, ym));
}

void amr_map_set(amr_map_t *map, int32_t cx, int32_t cy, bool occupied)
{
    if (map->wbits == NULL || cx < 0 || cy < 0 || cx >= (int32_t)map->width ||
        cy >= (int32_t)map->height) {
        return;
    }
    uint32_t i = (uint32_t)cy * map->width + (uint32_t)cx;
    uint8_t mask = (uint8_t)(1u << (i & 7u));
    bool was = (map->wbits[i >> 3] & mask) != 0u;
    if (occupied) {
        map->wbits[i >> 3] |= mask;
    } else {
        map->wbits[i >> 3] &= (uint8_t)~mask;
    }
    if (map->blocks != NULL && was != occupied) {
        /* Row cy & 7 of the cell's block: occupied, or still so elsewhere. */
        uint32_t bx = (uint32_t)cx >> AMR_MAP_BLOCK_SHIFT, by = (uint32_t)cy >> AMR_MAP_BLOCK_SHIFT;
        uint8_t *b = &map->blocks[by * (uint32_t)AMR_MAP_BLOCKS(map->width) + bx];
        uint8_t bit = (uint8_t)(1u << ((uint32_t)cy & (AMR_MAP_BLOCK - 1u)));
        bool any = occupied || block_row_occupied(map, bx, (uint32_t)cy);
        *b = any ? (uint8_t)(*b | bit) : (uint8_t)(*b & (uint8_t)~bit);
    }
    if (map->field != NULL && was != occupied) {
        if (occupied) {
            field_set(map, cx, cy);
        } else {
            field_clear(map, cx, cy);
        }
    }
}

uint32_t amr_map_count_occupied(const amr_map_t *map)
{
    uint32_t n = 0;
    uint32_t cells = (uint32_t)map->width * map->height;
    for (uint32_t i = 0; i < cells; ++i) {
        n += (map->bits[i >> 3] >> (i & 7u)) & 1u;
    }
    return n;
}
