/* The resolution graph's bit planes (amr/flood.h, docs/equations.md,
 * "Completeness"), shared by the flood and the grid searches: a plane of
 * the cells whose centre keeps the clearance (amr_point_free: the nodes),
 * and one of the grid points where two diagonal nodes meet and which keep
 * it too (the diagonal edges). Rows run along the map's longer side,
 * each padded to whole 32-bit words; (u, v) is (x, y), or (y, x) when the
 * map is taller than wide (transposed). Built by dilating the occupancy
 * bits by the offsets within the clearance; the checker itself
 * (amr_point_free) decides the points within rounding of it, so the planes
 * hold exactly the checker's answers. */
#ifndef AMR_PLANES_H
#define AMR_PLANES_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/cost.h"

typedef struct {
    const amr_problem_t *prob;
    uint32_t nu, nv;      /* bits per row (the longer side), rows (the shorter) */
    uint32_t wpr;         /* words per row */
    uint8_t transposed;   /* 1: u is the map's y, v its x */
    uint32_t *node;       /* nv * wpr words each */
    uint32_t *corner;     /* bit (u, v): grid point (u, v) free, where diagonal nodes meet */
    uint32_t checks;      /* exact point checks made */
} amr_planes_t;

/* Words each plane of a width x height map takes. */
uint32_t amr_planes_words(uint32_t width, uint32_t height);

/* Sets the geometry of p for prob's map (no planes built). */
void amr_planes_setup(amr_planes_t *p, const amr_problem_t *prob);

/* Builds the node and corner planes over the caller's arrays (each at
 * least amr_planes_words words), with scratch_a and scratch_b of the same
 * size (left zeroed). p must be set up. */
void amr_planes_build(amr_planes_t *p, uint32_t *node, uint32_t *corner, uint32_t *scratch_a,
                      uint32_t *scratch_b);

static inline uint32_t amr_planes_widx(const amr_planes_t *p, uint32_t u, uint32_t v)
{
    return v * p->wpr + (u >> 5);
}
static inline bool amr_planes_bit(const amr_planes_t *p, const uint32_t *plane, uint32_t u,
                                  uint32_t v)
{
    return (plane[amr_planes_widx(p, u, v)] >> (u & 31u)) & 1u;
}
static inline void amr_planes_set(const amr_planes_t *p, uint32_t *plane, uint32_t u, uint32_t v)
{
    plane[amr_planes_widx(p, u, v)] |= 1u << (u & 31u);
}
/* Map cell (x, y) or grid point (x, y) to (u, v), and back. */
static inline void amr_planes_uv(const amr_planes_t *p, uint32_t x, uint32_t y, uint32_t *u,
                                 uint32_t *v)
{
    *u = p->transposed ? y : x;
    *v = p->transposed ? x : y;
}
static inline void amr_planes_xy(const amr_planes_t *p, uint32_t u, uint32_t v, uint32_t *x,
                                 uint32_t *y)
{
    *x = p->transposed ? v : u;
    *y = p->transposed ? u : v;
}
/* Is cell (x, y) a node; is grid point (x, y) a free diagonal crossing? */
static inline bool amr_planes_node(const amr_planes_t *p, uint32_t x, uint32_t y)
{
    uint32_t u, v;
    amr_planes_uv(p, x, y, &u, &v);
    return amr_planes_bit(p, p->node, u, v);
}
static inline bool amr_planes_corner(const amr_planes_t *p, uint32_t x, uint32_t y)
{
    uint32_t u, v;
    amr_planes_uv(p, x, y, &u, &v);
    return u < p->nu && v < p->nv && amr_planes_bit(p, p->corner, u, v);
}

#endif
