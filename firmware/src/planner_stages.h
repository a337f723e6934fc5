/* Internal to the planner (planner.c, planner_seed.c): what the two
 * files share. planner.c holds the request, the plan's steps and the
 * optimizer (amr/planner.h); planner_seed.c the candidates' bookkeeping,
 * the seed searches (stage 2) and the corridor (stage 3). */
#ifndef AMR_PLANNER_STAGES_H
#define AMR_PLANNER_STAGES_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/planner.h"

typedef amr_plan_paths_t paths_t;

/* The candidate (n points in p->cand) replaces the best when it is free
 * and better; returns true then (the old best is then in cand, n_cand
 * points; otherwise cand keeps the candidate, n_cand = n when it is
 * free, else 0). */
bool amr_plan_offer(const amr_problem_t *prob, paths_t *p, uint32_t n, uint32_t *checks);

/* Stage 2 with host memory for the map (both its seeds). */
amr_err_t amr_plan_seed_grid(amr_grid_ws_t *grid, const amr_problem_t *prob, paths_t *p,
                             amr_plan_result_t *out);

/* Stage 2 in built-in memory: one lattice search, at shift (*next: the
 * shift after it, the block side when none); then the flood: begun (the
 * planes built), then AMR_PLAN_FLOOD_LAYERS wavefront steps a call, then
 * the walk back (AMR_MORE until the answer). */
amr_err_t amr_plan_seed_lattice(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                                amr_plan_result_t *out, uint16_t shift, uint16_t *next);
amr_err_t amr_plan_seed_flood(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                              amr_plan_result_t *out, float *spread, bool begin);

/* Whether stage 2 runs on the full-resolution grid (host memory). */
bool amr_plan_seed_on_grid(const amr_planner_t *pl, const amr_map_t *m);

/* Stage 3, one corridor: true when it gave a better path. */
bool amr_plan_corridor(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p, uint32_t *checks);

#endif
