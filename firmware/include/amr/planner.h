/* One entry point for every planner in the core.
 *
 * Paper mode (--paper): the chosen optimizer as the paper describes it:
 * K waypoints initialised uniformly in the map, Table 2 parameters, pure
 * length cost with the collision penalty, 50 x 100 by default.
 *
 * Default mode (the best planner we can make, same budget bound):
 *   1. straight line if it is free;
 *   2. a coarse Lazy Theta* on a free-point lattice, and again on the
 *      lattice shifted by half a block, give feasible seeds; each is
 *      string-pulled and refined, and the shorter (m corners) is kept;
 *   3. K = min(2m + 1, AMR_MAX_WAYPOINTS) waypoints (the seed's corners and
 *      the midpoints between) are optimised by the chosen swarm, particle 0
 *      being the seed itself and the others noisy copies of it (the GA
 *      baseline is seeded the same way);
 *   4. local refinement (amr/refine.h) of the swarm's best, which keeps
 *      feasibility at every step.
 * In both modes the answer is checked with the exact collision checker
 * before success is reported. */
#ifndef AMR_PLANNER_H
#define AMR_PLANNER_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/baselines.h"
#include "amr/config.h"
#include "amr/cost.h"
#include "amr/err.h"
#include "amr/search.h"
#include "amr/swarm.h"

#define AMR_MAX_PATH_POINTS (AMR_MAX_WAYPOINTS + 2)

typedef struct {
    const amr_map_t *map;
    float start[2];
    float goal[2];
    float clearance;     /* metres, >= 0 */
    amr_algo_t algo;
    uint32_t seed;
    uint16_t particles;  /* 0: default (50) */
    uint16_t iterations; /* 0: default (100) */
    uint16_t waypoints;  /* 0: default (paper: 6; default mode: adaptive) */
    bool paper;
    /* NULL or length-only: Eq. 6 (the default). Otherwise the optimizer
     * minimises this objective (amr/objective.h) and the final refinement,
     * which shortens, is kept only when it lowers the objective. */
    const struct amr_objective *objective;
} amr_plan_request_t;

typedef struct {
    bool success;
    float length;                        /* of path, metres */
    float path[2 * AMR_MAX_PATH_POINTS]; /* start, waypoints, goal */
    uint32_t n_points;
    float best_cost;                     /* optimizer's best (incl. penalty) */
    uint32_t best_iteration;             /* Table 3 "Best No. of Iterations" */
    uint32_t iterations;
    uint32_t evaluations;                /* cost evaluations + refinement checks */
    uint32_t search_checks;              /* segment checks of the coarse search */
    uint16_t waypoints;                  /* K the optimizer used */
} amr_plan_result_t;

typedef struct {
    union {
        amr_swarm_t swarm;
        amr_ga_t ga;
        amr_search_t search;
    } ws;
    amr_problem_t prob;
    float seed_path[2 * AMR_SEARCH_MAX_PATH];
    float alt_path[2 * AMR_SEARCH_MAX_PATH];
} amr_planner_t;

/* Plans. Returns AMR_OK with out->success true when a verified path was
 * found; AMR_ERR_NO_PATH (out->success false) when none was; AMR_ERR_ARG,
 * AMR_ERR_RANGE (start/goal outside the map) or AMR_ERR_BLOCKED (inside
 * an obstacle's clearance) for bad requests. history (may be NULL) gets the
 * best cost after each iteration. */
amr_err_t amr_plan(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                   uint32_t history_cap, amr_plan_result_t *out);

#endif
