/* One entry point for every planner in the core.
 *
 * Paper mode (--paper): the chosen optimizer as the paper describes it:
 * K waypoints initialised uniformly in the map, Table 2 parameters, pure
 * length cost with the collision penalty, 50 x 100 by default, and the
 * paper's values of the named parameters (amr_tuning_t: no velocity
 * clamp, no walls, alpha constant; docs/equations.md "Named parameters").
 *
 * Default mode (the best planner we can make, same budget bound; the
 * reasons are in docs/equations.md, "The default planner"):
 *   1. the straight line if it is free;
 *   2. a seed from a complete search of the map's resolution graph (cell
 *      centres free at c, 8-neighbour edges free at c): Theta* over every
 *      cell when the caller attached a grid workspace for the map (the
 *      host), else the coarse Lazy Theta* lattice of amr/search.h on two
 *      shifted lattices, and where both lose the path the breadth-first
 *      flood of amr/flood.h, which finds one whenever the graph holds one;
 *      when neither search connects start and goal that is a proof
 *      (out->proof), and the only way the planner answers "no path";
 *   3. string pulling, then the corridor stage: the visibility graph of the
 *      obstacle corners (clearance arcs at c > 0) near the seed, which
 *      gives the shortest path through the corridor, kept when shorter;
 *   4. the chosen swarm on K = min(2m + 1, AMR_MAX_WAYPOINTS) waypoints
 *      (the m corners and the midpoints between them), particle 0 being the
 *      best path so far and the others noisy copies of it (the GA baseline
 *      is seeded the same way), when it can add something: a --cost
 *      objective, or a path the corridor stage could not straighten;
 *   5. local refinement (amr/refine.h), which keeps feasibility at every
 *      step.
 * Every stage's path is a candidate; the answer is the best feasible one
 * (shortest, or of the lowest objective), so it is never worse than the
 * seed. In both modes the answer is checked with the exact collision
 * checker before success is reported. */
#ifndef AMR_PLANNER_H
#define AMR_PLANNER_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/baselines.h"
#include "amr/config.h"
#include "amr/cost.h"
#include "amr/err.h"
#include "amr/flood.h"
#include "amr/schedule.h"
#include "amr/search.h"
#include "amr/swarm.h"

/* Points of a path the swarms' encoding holds (start, K waypoints, goal). */
#define AMR_MAX_PATH_POINTS (AMR_MAX_WAYPOINTS + 2)

typedef struct {
    const amr_map_t *map;
    float start[2];
    float goal[2];
    float clearance;     /* metres, >= 0 */
    amr_algo_t algo;
    uint32_t seed;
    uint16_t particles;  /* 0: default (50, AMR_DEFAULT_PARTICLES) */
    uint16_t iterations; /* 0: default (100) */
    uint16_t waypoints;  /* 0: default (paper: 6; default mode: adaptive) */
    bool paper;
    /* Default mode: run the swarm on the best path even where the corridor
     * stage left it nothing to gain (length-only cost), e.g. to show its
     * convergence. false: only where it can add something. */
    bool polish;
    /* NULL or length-only: Eq. 6 (the default). Otherwise the optimizer
     * minimises this objective (amr/objective.h) and the final refinement,
     * which shortens, is kept only when it lowers the objective. */
    const struct amr_objective *objective;
    /* NULL: the mode's values of the named parameters (amr_tuning_default:
     * the paper's with paper, else ours). Otherwise every one of them, as
     * given; caller-owned, read during amr_plan (the penalty weights also
     * by amr_plan_merge_bends' problem, which checks no cost). */
    const amr_tuning_t *tuning;
} amr_plan_request_t;

/* What a "no path" answer of the default planner rests on. */
typedef enum {
    AMR_PROOF_NONE = 0,       /* no claim (paper mode: the budget ran out) */
    AMR_PROOF_START_BLOCKED,  /* the start is not point-free at c */
    AMR_PROOF_GOAL_BLOCKED,   /* the goal is not point-free at c */
    AMR_PROOF_NOT_CONNECTED   /* start and goal are not connected through the
                                 map's free cells at c (the resolution graph,
                                 searched exhaustively) */
} amr_proof_t;

/* Which search gave the default planner's seed. */
typedef enum {
    AMR_SEED_NONE = 0,
    AMR_SEED_LINE,     /* the straight line */
    AMR_SEED_GRID,     /* full-resolution Theta* (an attached grid workspace) */
    AMR_SEED_LATTICE,  /* the coarse lattice (built-in memory) */
    AMR_SEED_FLOOD     /* the breadth-first flood, after the lattice lost the path */
} amr_seed_kind_t;

/* Which capacity an AMR_ERR_CAPACITY answer exceeded. */
typedef enum {
    AMR_CAP_NONE = 0,
    AMR_CAP_PATH_POINTS, /* the path has more points than the planner's memory */
    AMR_CAP_MAP_CELLS    /* the map has more cells than its searches take */
} amr_cap_kind_t;

typedef struct {
    bool success;
    float length;                        /* of path, metres */
    const float *path;                   /* n_points points, start .. goal: the
                                            planner's memory, valid until its
                                            next amr_plan */
    uint32_t n_points;
    float best_cost;                     /* optimizer's best (incl. penalty) */
    uint32_t best_iteration;             /* Table 3 "Best No. of Iterations" */
    uint32_t iterations;
    uint32_t evaluations;                /* cost evaluations + refinement checks */
    uint32_t search_checks;              /* segment checks of the coarse search */
    uint16_t waypoints;                  /* K the optimizer used (0: no swarm ran) */
    amr_proof_t proof;                   /* with AMR_ERR_NO_PATH / AMR_ERR_BLOCKED */
    amr_seed_kind_t seed_kind;           /* default mode: the seed's search */
    float seed_length;                   /* default mode: the seed, string-pulled */
    bool corridor;                       /* the corridor stage gave a shorter path */
    /* after AMR_ERR_CAPACITY: what was exceeded, the limit and the need */
    amr_cap_kind_t cap_kind;
    uint32_t cap_limit, cap_need;
} amr_plan_result_t;

/* Memory a host gives the planner beyond its built-in (fixed) memory, all
 * caller-owned (amr_planner_attach). Any member may be NULL / 0. */
typedef struct {
    amr_grid_ws_t *grid;         /* the full-resolution seed search, for maps
                                    of up to grid->max_cells cells */
    amr_visgraph_ws_t *corridor; /* the corridor stage's nodes */
    float *path_a, *path_b;      /* 2 * path_cap floats each */
    float *steps;                /* path_cap floats */
    uint32_t path_cap;           /* points */
} amr_planner_ext_t;

/* Path memory of a plan: the host's when attached, else built-in. */
typedef struct {
    float *best, *cand; /* swapped as candidates win */
    float *steps;
    uint32_t cap;
    uint32_t n_best;
    uint32_t n_cand;    /* a second seed kept in cand (0: none) */
    float cost_best;
} amr_plan_paths_t;

/* What a plan in progress hands from one step to the next (amr_plan_begin,
 * amr_plan_step); every array lives in the planner's workspace. */
typedef struct {
    amr_plan_request_t req;      /* a copy: the caller's request may go */
    amr_plan_result_t *out;      /* the caller's, written as the plan goes */
    float *history;              /* the caller's, as amr_plan's */
    uint32_t history_cap;
    amr_plan_paths_t p;
    float spread;                /* the seed's lattice spacing */
    uint32_t checks;             /* evaluations of the default pipeline */
    uint32_t steps;              /* steps taken so far */
    uint32_t units;              /* work units taken so far */
    uint16_t shift;              /* the next lattice shift */
    uint8_t stage;               /* the next step (planner.c) */
    uint8_t rounds;              /* corridor rounds taken */
    bool line, swarm;            /* the straight line is the path; the swarm ran */
    amr_err_t err;               /* the answer, once done */
} amr_plan_job_t;

typedef struct {
    /* Phase memory: each stage uses one member at a time. */
    union {
        amr_swarm_t swarm;
        amr_ga_t ga;
        amr_search_t search;
        amr_flood_t flood;
        amr_sched_ws_t sched; /* the mission's, between plans (amr/schedule.h) */
        struct {
            float x[AMR_CORRIDOR_MAX_NODES], y[AMR_CORRIDOR_MAX_NODES];
            float nx[AMR_CORRIDOR_MAX_NODES], ny[AMR_CORRIDOR_MAX_NODES];
            float h[AMR_CORRIDOR_MAX_NODES], g[AMR_CORRIDOR_MAX_NODES];
            uint32_t parent[AMR_CORRIDOR_MAX_NODES], heap[AMR_CORRIDOR_MAX_NODES];
            uint32_t pos[AMR_CORRIDOR_MAX_NODES];
            uint8_t kind[AMR_CORRIDOR_MAX_NODES];
        } vg;
    } ws;
    amr_problem_t prob;
    amr_visgraph_ws_t vgws;      /* the corridor stage's header */
    /* Built-in path memory: two path buffers (the best so far and a
     * candidate) and the refinement's per-vertex steps. */
    float path_a[2 * AMR_PLAN_MAX_POINTS];
    float path_b[2 * AMR_PLAN_MAX_POINTS];
    float steps[AMR_PLAN_MAX_POINTS];
    amr_planner_ext_t ext;       /* zero: built-in memory only */
    amr_plan_job_t job;          /* the plan in progress (amr_plan_step) */
} amr_planner_t;

/* Gives the planner host memory (copied; the arrays stay the caller's);
 * a plan in progress is abandoned.
 * NULL ext, or a zeroed one, returns to built-in memory only. AMR_ERR_ARG
 * when path_cap > 0 but a path array is missing, or path_cap < 2. */
amr_err_t amr_planner_attach(amr_planner_t *pl, const amr_planner_ext_t *ext);

/* Plans (amr_plan_begin, then amr_plan_step until the answer). Returns AMR_OK with out->success true when a verified path was
 * found; AMR_ERR_NO_PATH (out->success false) when none was, out->proof
 * saying what the answer rests on (default mode: always a proof);
 * AMR_ERR_BLOCKED when start or goal is inside an obstacle's clearance
 * (out->proof: which); AMR_ERR_ARG, AMR_ERR_RANGE (start/goal outside the
 * map) for bad requests; AMR_ERR_CAPACITY when a path needs more points
 * than the planner's memory holds or the map more cells than its searches
 * take (out->cap_limit, out->cap_need). history (may be NULL) gets the best
 * cost after each iteration. */
amr_err_t amr_plan(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                   uint32_t history_cap, amr_plan_result_t *out);

/* The same plan in slices (docs/architecture.md, "Planning in slices"):
 * amr_plan_begin checks the request and starts it (nothing else), each
 * amr_plan_step goes on with it for at most budget work units and returns
 * AMR_MORE while work remains, then amr_plan's answer (out, history and
 * the path exactly as amr_plan gives them, bit for bit, whatever the
 * budgets). A step is the planner's unit of resumption: the straight line,
 * each lattice search, the flood, each corridor round, the refinement, the
 * optimizer's initialisation and each of its iterations. Its weight in
 * units is known before it runs: one per cost evaluation for the
 * optimizer (its population), AMR_PLAN_STAGE_UNITS for a search stage
 * (amr/config.h). A slice takes steps while their weights fit the budget,
 * and at least one, so a step heavier than the budget takes a slice of
 * its own; *used (may be NULL) gets the slice's units. req, history and
 * out are read and written until the answer (req is copied); another
 * amr_plan_begin or amr_plan on pl abandons the plan in progress.
 * amr_plan_step before amr_plan_begin, or after the answer: AMR_ERR_STATE.
 * amr_plan_begin returns AMR_MORE when the request is well-formed (then
 * step), else the answer at once (as amr_plan, with the same out). */
amr_err_t amr_plan_begin(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                         uint32_t history_cap, amr_plan_result_t *out);
amr_err_t amr_plan_step(amr_planner_t *pl, uint32_t budget, uint32_t *used);

/* True while pl has a plan in progress (amr_plan_begin without its answer). */
bool amr_plan_pending(const amr_planner_t *pl);

/* Abandons the plan in progress, if any (its memory is then free). */
void amr_plan_cancel(amr_planner_t *pl);

/* For driving (the mission): merges the arc-wrapping vertex runs of res's
 * path in place (amr_path_merge_bends at res's clearance, runs of segments
 * shorter than max_seg), so that the trajectory's fillets follow the arcs;
 * updates res->n_points and res->length. res must be pl's last successful
 * result. AMR_ERR_ARG otherwise. */
amr_err_t amr_plan_merge_bends(amr_planner_t *pl, amr_plan_result_t *res, float max_seg);

#endif
