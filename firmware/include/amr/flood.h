/* The default planner's complete search in fixed memory: a breadth-first
 * flood over the map's resolution graph, a bit-parallel wavefront.
 *
 * The resolution graph at clearance c (docs/equations.md, "Completeness"):
 *   - a node per cell whose centre is point-free at c (amr_point_free);
 *   - an edge between 4-neighbour nodes;
 *   - an edge between diagonal nodes when the grid point they share is
 *     point-free at c;
 *   - start and goal joined to the nodes of the 3 x 3 cells around them
 *     that they see (amr_segment_free).
 * The edges are exactly the 8-neighbour segments between centres that are
 * free at c: the distance from such a segment to any occupied square, or
 * to the map's border, is least at an end or, for a diagonal, at the shared
 * grid point (docs/equations.md), so the graph is the one grid A* searches
 * (amr_astar_plan with corner cutting) with its checks done once per cell.
 *
 * Memory: four bit planes (nodes, grid points, and the breadth-first layer
 * modulo 3 in two bits, 0 = not reached) of AMR_FLOOD_WORDS 32-bit words,
 * rows along the map's longer side, each padded to whole words: every map
 * of up to 256 x 256 cells with the default AMR_FLOOD_MAX_CELLS. One wavefront step
 * is a few word operations per word of the frontier's rows; the path is
 * walked back through the layers and string-pulled on the way (exact
 * segment checks). */
#ifndef AMR_FLOOD_H
#define AMR_FLOOD_H

#include <stdint.h>

#include "amr/config.h"
#include "amr/cost.h"
#include "amr/err.h"
#include "amr/planes.h"

#define AMR_FLOOD_WORDS ((AMR_FLOOD_MAX_CELLS + 31u) / 32u)

typedef struct {
    uint32_t node[AMR_FLOOD_WORDS];
    uint32_t corner[AMR_FLOOD_WORDS]; /* bit (u, v): grid point (u, v) free */
    uint32_t lab0[AMR_FLOOD_WORDS];   /* layer code 1 + (layer mod 3); 0 unreached */
    uint32_t lab1[AMR_FLOOD_WORDS];
    amr_planes_t g;       /* the planes' geometry (amr/planes.h) over node, corner */
    uint32_t layers;      /* wavefront steps made */
    uint32_t reached;     /* nodes reached */
    uint32_t checks;      /* exact point and segment checks */
    uint32_t cap_limit, cap_need; /* after AMR_ERR_CAPACITY */
    /* a flood in progress (amr_flood_begin, amr_flood_step) */
    float *path_xy;
    uint32_t cap;
    uint16_t goals[9][2]; /* the goal's ring */
    uint16_t win[4];      /* the last layer's window: rows r0..r1, words k0..k1 */
    uint8_t ng;
    uint8_t hit;          /* the ring's node reached (9: none yet) */
} amr_flood_t;

/* A path from prob->start to prob->goal through the resolution graph, when
 * there is one: written string-pulled into path_xy (*n points, capacity cap,
 * start and goal exact), every segment checked free at c. The path is a
 * fewest-steps path of the graph, not a shortest one. Returns
 *   AMR_OK;
 *   AMR_ERR_NO_PATH: start and goal are not connected in the resolution
 *     graph (the flood reached every node it could: a proof at the map's
 *     resolution);
 *   AMR_ERR_CAPACITY: the map's padded rows need more than AMR_FLOOD_WORDS
 *     words (cap_limit, cap_need: in cells, AMR_FLOOD_MAX_CELLS and the
 *     padded rows' bits), or the path more than cap points;
 *   AMR_ERR_ARG for NULL or cap < 2.
 * Start and goal must be point-free at c (the caller checks). */
amr_err_t amr_flood_plan(amr_flood_t *f, const amr_problem_t *prob, float *path_xy,
                         uint32_t cap, uint32_t *n);

/* The same in slices: amr_flood_begin builds the planes and seeds the
 * start's ring (AMR_MORE, or an answer of amr_flood_plan's at once); each
 * amr_flood_step makes at most max_layers wavefront steps, and once the
 * goal's ring is reached the next one walks the path back and gives
 * amr_flood_plan's answer (*n, the path in path_xy). prob, path_xy are the
 * caller's until then. */
amr_err_t amr_flood_begin(amr_flood_t *f, const amr_problem_t *prob, float *path_xy,
                          uint32_t cap, uint32_t *n);
amr_err_t amr_flood_step(amr_flood_t *f, uint32_t max_layers, uint32_t *n);

#endif
