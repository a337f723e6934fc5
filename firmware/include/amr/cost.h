/* The planning problem and its cost: Eq. 6 path length plus a penalty that
 * drives colliding paths out of the swarm. */
#ifndef AMR_COST_H
#define AMR_COST_H

#include <stdint.h>

#include "amr/err.h"
#include "amr/map.h"

struct amr_objective; /* amr/objective.h */

/* Weights of the penalty (1, 1: map width + height per colliding segment,
 * the resolution per violation). The paper has no penalty. */
typedef struct {
    float segment;
    float cell;
} amr_penalty_t;

typedef struct {
    const amr_map_t *map;
    float start[2];
    float goal[2];
    float clearance;      /* metres, >= 0 */
    uint16_t waypoints;   /* K intermediate waypoints, 1 .. AMR_MAX_WAYPOINTS */
    const struct amr_objective *objective; /* NULL: Eq. 6 length (the default) */
    const amr_penalty_t *penalty; /* NULL: weights 1, 1 */
} amr_problem_t;

typedef struct {
    float length;            /* Eq. 6 summed over the polyline, metres */
    uint32_t bad_segments;   /* segments that collide */
    uint32_t violations;     /* occupied cells within the clearance (capped per segment) */
} amr_cost_terms_t;

/* Cost of the path start -> wp[0..k) -> goal: length (or, with an
 * objective, amr_objective_path_cost) + penalty, where the
 * penalty is bad_segments * (map width + height) * w_segment + violations *
 * resolution * w_cell (prob->penalty's weights, 1 and 1 without one).
 * terms may be NULL. A path is feasible exactly when the penalty is 0. */
float amr_path_cost(const amr_problem_t *prob, const float *wp, uint16_t k,
                    amr_cost_terms_t *terms);

/* amr_path_cost when that is below bound; otherwise some value v with
 * bound <= v <= amr_path_cost (the pass stops once the cost is proven to
 * reach the bound). For an optimizer that keeps a candidate only when it
 * beats a known cost, the same decisions for less work. bound = INFINITY
 * gives amr_path_cost exactly. */
float amr_path_cost_below(const amr_problem_t *prob, const float *wp, uint16_t k, float bound);

/* Validates a problem for an optimizer over its 2K coordinates and writes
 * each coordinate's bounds (the map shrunk by the clearance, so the robot's
 * disc stays inside): AMR_ERR_CAPACITY for K outside 1 .. max_waypoints,
 * AMR_ERR_ARG for a NULL map, a bad clearance or one larger than half the
 * map. lo and hi hold 2 * max_waypoints floats. */
amr_err_t amr_problem_bounds(const amr_problem_t *prob, uint16_t max_waypoints, float *lo,
                             float *hi);

/* Length of a polyline of n points. */
float amr_polyline_length(const float *xy, uint32_t n);

/* The n points of xy in the opposite order, in place. */
void amr_polyline_reverse(float *xy, uint32_t n);

#endif
