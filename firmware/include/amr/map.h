/* Occupancy-grid map model over caller-owned memory.
 *
 * Cells are bit-packed (1 = occupied, unknown counts as occupied), row-major,
 * with row 0 at the BOTTOM of the map (y = origin_y), x to the right, y up:
 * the ROS map frame. (Image row 0 is the top row: loaders flip.)
 * Cell (cx, cy) is the closed square
 *   [origin_x + cx*res, origin_x + (cx+1)*res] x [origin_y + cy*res, ...].
 */
#ifndef AMR_MAP_H
#define AMR_MAP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "amr/err.h"

/* Bytes a caller must provide for a width x height map. */
#define AMR_MAP_BYTES(w, h) ((((size_t)(w) * (size_t)(h)) + 7u) / 8u)

/* The optional block summary (amr_map_attach_blocks): one byte per block of
 * AMR_MAP_BLOCK x AMR_MAP_BLOCK cells, bit j set when row j of the block
 * (cells y = 8 by + j) has an occupied cell, so 0 for a free block; blocks
 * row-major from the bottom like the cells, the last column and row of
 * blocks cut by the map's sides. It lets the collision checker pass over
 * free blocks, and over the free rows of the others, without reading their
 * cells. */
#define AMR_MAP_BLOCK_SHIFT 3u
#define AMR_MAP_BLOCK (1u << AMR_MAP_BLOCK_SHIFT)
#define AMR_MAP_BLOCKS(n) (((size_t)(n) + AMR_MAP_BLOCK - 1u) >> AMR_MAP_BLOCK_SHIFT)
/* Bytes of the block summary of a width x height map (a 256 x 256 map: 1,024). */
#define AMR_MAP_BLOCK_BYTES(w, h) (AMR_MAP_BLOCKS(w) * AMR_MAP_BLOCKS(h))

/* The optional clearance field (amr_map_attach_field): one byte per cell,
 * row-major like the cells, holding the Chebyshev distance from the cell to
 * the nearest occupied cell, max(|dx|, |dy|) in cells, capped at
 * AMR_MAP_FIELD_CAP: 0 on an occupied cell, 1 beside one, AMR_MAP_FIELD_CAP
 * when there is none nearer. Every point of a cell with value k is at
 * Euclidean distance >= k - 1 cells from every occupied square, which lets
 * the collision checker certify a segment free without its band walk
 * (docs/equations.md). A width x height map needs width * height bytes, so
 * it is meant for the host (a 1024 x 1024 map: 1 MiB); a map without one is
 * checked in the same way, with the same results. */
#define AMR_MAP_FIELD_CAP 32u
#define AMR_MAP_FIELD_BYTES(w, h) ((size_t)(w) * (size_t)(h))

/* The geometry amr_map_init accepts (the host's loaders state the same
 * ranges to the user: docs/architecture.md, "Value ranges"):
 *
 *   resolution in [AMR_MAP_MIN_RESOLUTION, AMR_MAP_MAX_RESOLUTION] =
 *   [1e-3, 100] m per cell, and |origin_x|, |origin_y| <=
 *   AMR_MAP_MAX_ORIGIN_CELLS x resolution (32768 cells).
 *
 * Why these keep the cell arithmetic exact enough (collide.c,
 * collide_band.c, objective.c, search.c, baselines_*.c):
 *  - No int32 overflow. Cell coordinates are u = (x - origin) / res (or
 *    times 1 / res, which is finite: <= 1000; 1e-40 made it inf and the
 *    floor of it overflowed an int32) of points that a check has already
 *    put inside the map (collide.c's disc_inside, the planners' endpoint
 *    checks), so |u| <= side <= 65535, widened by a clearance in cells
 *    that is at most half a side (a larger disc fits nowhere and is
 *    refused before any walk), a band of at most a few metres
 *    (objective.c's 0.3 m: 300 cells at 1 mm) and margins of a few cells:
 *    below 2^18, far inside the int32 range.
 *  - No loss of float precision beyond a fraction of a cell. The extent
 *    side x res <= 65535 x 100 m is finite, and so is every length on the
 *    map. Map-relative coordinates are at most side x res, where a float's
 *    spacing is at most side x 2^-24 res: 1/256 cell for a 65535-cell
 *    side, 1/4096 for the default AMR_MAP_MAX_SIDE of 4096. A world
 *    coordinate on the map is at most (32768 + side) res < 2^17 res in
 *    magnitude, spacing <= res / 64 (< 2^16 res, res / 128, for the
 *    default side): a point can be placed, and the origin subtracted, to
 *    within a small fraction of a cell. (A map 100 m across with its
 *    origin 500 km away, in UTM say, would have centimetre spacing:
 *    refused.) 1e-30 m cells gave length 0 between distinct points, 1e28
 *    an infinite length.
 *  - 1 mm to 100 m covers every map a robot uses (the shipped ones are
 *    0.03 to 1 m per cell) and keeps AMR_COLLIDE_TOL (2e-6 m) below
 *    1/500 of a cell, so the checker's margins, stated in cells, stay
 *    consistent with it. */
#define AMR_MAP_MIN_RESOLUTION 1e-3f
#define AMR_MAP_MAX_RESOLUTION 100.0f
#define AMR_MAP_MAX_ORIGIN_CELLS 32768.0f

typedef struct {
    uint16_t width;      /* cells along x */
    uint16_t height;     /* cells along y */
    float resolution;    /* metres per cell, > 0 */
    float origin_x;      /* metres: lower-left corner of cell (0, 0) */
    float origin_y;
    const uint8_t *bits; /* caller-owned, AMR_MAP_BYTES(width, height) bytes */
    uint8_t *wbits;      /* the same bytes, writable; NULL for a map in flash */
    uint8_t *blocks;     /* caller-owned block summary, or NULL (none) */
    uint8_t *field;      /* caller-owned clearance field, or NULL (none) */
} amr_map_t;

/* Sets up a map of free cells over buf. AMR_ERR_ARG for a zero size, a
 * resolution outside [AMR_MAP_MIN_RESOLUTION, AMR_MAP_MAX_RESOLUTION] (or
 * NaN), an origin coordinate beyond AMR_MAP_MAX_ORIGIN_CELLS cells of 0
 * (or not finite) or NULL;
 * AMR_ERR_CAPACITY when buf_bytes < AMR_MAP_BYTES(w, h) or a side exceeds
 * AMR_MAP_MAX_SIDE. */
amr_err_t amr_map_init(amr_map_t *map, uint16_t width, uint16_t height,
                       float resolution, float origin_x, float origin_y,
                       uint8_t *buf, size_t buf_bytes);

/* A read-only map over bits the caller keeps, e.g. a const array in flash
 * made by tools/amrtools/map2c.py (same layout as amr_map_init's buffer). Same
 * checks as amr_map_init; the bits are not cleared. */
amr_err_t amr_map_init_rom(amr_map_t *map, uint16_t width, uint16_t height,
                           float resolution, float origin_x, float origin_y,
                           const uint8_t *bits, size_t bytes);

/* Attaches the block summary over buf (caller-owned, RAM) and computes it
 * from the map's cells; amr_map_set keeps it up to date from then on (it is
 * the only writer of the cells). Works on read-only maps too (the summary
 * of a map in flash is built once at start-up). A map without one is
 * checked in the same way, only slower. AMR_ERR_ARG for NULL,
 * AMR_ERR_CAPACITY when bytes < AMR_MAP_BLOCK_BYTES(width, height). */
amr_err_t amr_map_attach_blocks(amr_map_t *map, uint8_t *buf, size_t bytes);

/* Attaches the clearance field over buf (caller-owned, RAM) and computes it
 * from the map's cells (two raster passes); amr_map_set keeps it exact from
 * then on (it is the only writer of the cells). Attach it after the cells
 * are loaded: each amr_map_set costs up to (2 AMR_MAP_FIELD_CAP)^2 cells
 * of work for a cell set and (4 AMR_MAP_FIELD_CAP)^2 for a cell cleared.
 * AMR_ERR_ARG for NULL, AMR_ERR_CAPACITY when
 * bytes < AMR_MAP_FIELD_BYTES(width, height). */
amr_err_t amr_map_attach_field(amr_map_t *map, uint8_t *buf, size_t bytes);

/* Marks one cell (and keeps the block summary and the clearance field, when
 * attached). Out-of-range indices, and read-only maps, are ignored. */
void amr_map_set(amr_map_t *map, int32_t cx, int32_t cy, bool occupied);

/* True when cell (cx, cy) is occupied; cells outside the map count as
 * occupied. */
static inline bool amr_map_occupied(const amr_map_t *map, int32_t cx, int32_t cy)
{
    if (cx < 0 || cy < 0 || cx >= (int32_t)map->width || cy >= (int32_t)map->height) {
        return true;
    }
    uint32_t i = (uint32_t)cy * map->width + (uint32_t)cx;
    return (map->bits[i >> 3] >> (i & 7u)) & 1u;
}

/* World extent of the map (metres). */
static inline float amr_map_width_m(const amr_map_t *map)
{
    return (float)map->width * map->resolution;
}
static inline float amr_map_height_m(const amr_map_t *map)
{
    return (float)map->height * map->resolution;
}

/* Number of occupied cells. */
uint32_t amr_map_count_occupied(const amr_map_t *map);

#endif
