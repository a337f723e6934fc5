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
    if (!finitef(resolution) || resolution <= 0.0f || !finitef(origin_x) || !finitef(origin_y)) {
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

/* Is any cell of block (bx, by) occupied? */
static bool block_occupied(const amr_map_t *map, uint32_t bx, uint32_t by)
{
    uint32_t x0 = bx << AMR_MAP_BLOCK_SHIFT, y0 = by << AMR_MAP_BLOCK_SHIFT;
    uint32_t x1 = x0 + AMR_MAP_BLOCK, y1 = y0 + AMR_MAP_BLOCK;
    x1 = x1 < map->width ? x1 : map->width;
    y1 = y1 < map->height ? y1 : map->height;
    for (uint32_t cy = y0; cy < y1; ++cy) {
        for (uint32_t cx = x0; cx < x1; ++cx) {
            if (cell_bit(map, cx, cy)) {
                return true;
            }
        }
    }
    return false;
}

static void block_store(uint8_t *blocks, uint32_t i, bool occupied)
{
    uint8_t mask = (uint8_t)(1u << (i & 7u));
    if (occupied) {
        blocks[i >> 3] |= mask;
    } else {
        blocks[i >> 3] &= (uint8_t)~mask;
    }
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
    memset(buf, 0, AMR_MAP_BLOCK_BYTES(map->width, map->height));
    for (uint32_t by = 0; by < bh; ++by) {
        for (uint32_t bx = 0; bx < bw; ++bx) {
            block_store(buf, by * bw + bx, block_occupied(map, bx, by));
        }
    }
    map->blocks = buf;
    return AMR_OK;
}

void amr_map_set(amr_map_t *map, int32_t cx, int32_t cy, bool occupied)
{
    if (map->wbits == NULL || cx < 0 || cy < 0 || cx >= (int32_t)map->width ||
        cy >= (int32_t)map->height) {
        return;
    }
    uint32_t i = (uint32_t)cy * map->width + (uint32_t)cx;
    uint8_t mask = (uint8_t)(1u << (i & 7u));
    if (occupied) {
        map->wbits[i >> 3] |= mask;
    } else {
        map->wbits[i >> 3] &= (uint8_t)~mask;
    }
    if (map->blocks != NULL) {
        uint32_t bx = (uint32_t)cx >> AMR_MAP_BLOCK_SHIFT, by = (uint32_t)cy >> AMR_MAP_BLOCK_SHIFT;
        block_store(map->blocks, by * (uint32_t)AMR_MAP_BLOCKS(map->width) + bx,
                    occupied || block_occupied(map, bx, by));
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
