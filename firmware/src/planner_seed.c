/* The default planner's seeds (stage 2) and corridor (stage 3), and the
 * candidates' bookkeeping (planner_stages.h). */
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"
#include "planner_stages.h"

/* The corridor stage's band: grid points within c + CORRIDOR_BAND_CELLS
 * cells of the seed (docs/equations.md, "The default planner"). */
#define CORRIDOR_BAND_CELLS 3.0f
static float path_cost(const amr_problem_t *prob, const float *xy, uint32_t n)
{
    return prob->objective != NULL ? amr_objective_polyline_cost(prob->objective, prob, xy, n)
                                   : amr_polyline_length(xy, n);
}

/* The candidate (n points in p->cand) replaces the best when it is free
 * and better; returns true then (the old best is then in cand, n_cand
 * points; otherwise cand keeps the candidate, n_cand = n when it is
 * free, else 0). */
bool amr_plan_offer(const amr_problem_t *prob, paths_t *p, uint32_t n, uint32_t *checks)
{
    p->n_cand = 0;
    if (n < 2) {
        return false;
    }
    *checks += n;
    if (!amr_polyline_free(prob->map, p->cand, n, prob->clearance)) {
        return false;
    }
    float cost = path_cost(prob, p->cand, n);
    if (p->n_best >= 2 && !(cost < p->cost_best)) {
        p->n_cand = n;
        return false;
    }
    float *t = p->best;
    p->best = p->cand;
    p->cand = t;
    p->n_cand = p->n_best;
    p->n_best = n;
    p->cost_best = cost;
    return true;
}

static amr_err_t capacity(amr_plan_result_t *out, const paths_t *p, uint32_t limit,
                          uint32_t need)
{
    out->cap_kind = limit == p->cap ? AMR_CAP_PATH_POINTS : AMR_CAP_MAP_CELLS;
    out->cap_limit = limit;
    out->cap_need = need;
    return AMR_ERR_CAPACITY;
}

/* Lazy Theta* (lazy) or A* over the grid workspace, its node and edge
 * tests from the bit planes; where the planes and the segment check
 * disagree by rounding (AMR_ERR_STATE), again with exact checks only. */
static amr_err_t grid_search(amr_grid_ws_t *grid, const amr_problem_t *prob, bool lazy,
                             paths_t *p, uint32_t *n, amr_plan_result_t *out)
{
    amr_err_t err = AMR_ERR_STATE;
    for (int planes = 1; planes >= 0 && err == AMR_ERR_STATE; --planes) {
        uint32_t work = 0;
        grid->use_planes = planes == 1;
        grid->keep_planes = !lazy; /* A* runs second: the map is the same */
        err = lazy ? amr_lazy_theta_plan(grid, prob, p->cand, p->cap, n, &work)
                   : amr_astar_plan(grid, prob, false, true, p->cand, p->cap, n, &work);
        out->search_checks += work;
    }
    grid->use_planes = false;
    grid->keep_planes = false;
    return err;
}

/* Stage 2 with host memory for the map: Lazy Theta* over every cell, its
 * path string-pulled, then grid A*'s pulled path as the second seed. */
amr_err_t amr_plan_seed_grid(amr_grid_ws_t *grid, const amr_problem_t *prob, paths_t *p,
                           amr_plan_result_t *out)
{
    uint32_t checks = 0, n = 0;
    amr_err_t err = grid_search(grid, prob, true, p, &n, out);
    if (err == AMR_ERR_NO_PATH) {
        out->proof = AMR_PROOF_NOT_CONNECTED; /* Theta* exhausted the component */
        return err;
    }
    if (err == AMR_ERR_CAPACITY) {
        return capacity(out, p, grid->cap_limit, grid->cap_need);
    }
    if (err != AMR_OK) {
        return err;
    }
    out->seed_kind = AMR_SEED_GRID;
    if (!amr_plan_offer(prob, p, amr_path_shortcut(prob, p->cand, n), &checks)) {
        return AMR_ERR_STATE; /* never expected: every edge was checked */
    }
    out->seed_length = p->cost_best;
    /* The grid A* path as a second seed for the corridor: its homotopy
     * class is the octile optimum's, which Theta* sometimes leaves. */
    err = grid_search(grid, prob, false, p, &n, out);
    if (err == AMR_OK) {
        amr_plan_offer(prob, p, amr_path_pull(prob, p->cand, n), &checks);
    }
    return AMR_OK;
}

/* Stage 2 in built-in memory, one step: the coarse lattice at one shift
 * (0, then half a block); *next the shift after it (f when none). */
amr_err_t amr_plan_seed_lattice(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                              amr_plan_result_t *out, uint16_t shift, uint16_t *next)
{
    uint16_t f = amr_search_block_side(prob->map);
    uint32_t checks = 0, k = 0;
    amr_err_t err = amr_search_plan_shifted(&pl->ws.search, prob, shift, p->cand, p->cap, &k);
    out->search_checks += pl->ws.search.evaluations;
    if (err == AMR_OK) {
        amr_plan_offer(prob, p, amr_path_shortcut(prob, p->cand, k), &checks);
    } else if (err != AMR_ERR_NO_PATH && err != AMR_ERR_CAPACITY) {
        return err;
    }
    *next = f < 2 ? f : (uint16_t)(shift + (f + 1) / 2);
    return AMR_OK;
}

/* Stage 2 in built-in memory, the flood's answer (n points in p->cand):
 * it is complete, a second seed, and the proof when the lattice (the
 * shorter of its two shifts, after string pulling) lost the path. */
static amr_err_t flood_answer(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                              amr_plan_result_t *out, float *spread, amr_err_t err, uint32_t n)
{
    const amr_map_t *m = prob->map;
    uint32_t checks = 0;
    const bool lattice = p->n_best > 0;
    if (lattice) {
        out->seed_kind = AMR_SEED_LATTICE;
    }
    if (err == AMR_OK) {
        if (amr_plan_offer(prob, p, amr_path_shortcut(prob, p->cand, n), &checks) && !lattice) {
            out->seed_kind = AMR_SEED_FLOOD;
            *spread = m->resolution;
        }
    } else if (!lattice) {
        if (err == AMR_ERR_NO_PATH) {
            out->proof = AMR_PROOF_NOT_CONNECTED; /* the flood exhausted the component */
            return err;
        }
        if (err == AMR_ERR_CAPACITY) {
            return capacity(out, p, pl->ws.flood.cap_limit, pl->ws.flood.cap_need);
        }
        return err;
    } else {
        p->n_cand = 0; /* the lattice's path is the only seed */
    }
    if (p->n_best < 2) {
        return AMR_ERR_STATE; /* never expected: a search's path is free */
    }
    out->seed_length = amr_polyline_length(p->best, p->n_best);
    return AMR_OK;
}

amr_err_t amr_plan_seed_flood(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                              amr_plan_result_t *out, float *spread, bool begin)
{
    uint32_t n = 0;
    amr_err_t err = begin ? amr_flood_begin(&pl->ws.flood, prob, p->cand, p->cap, &n)
                          : amr_flood_step(&pl->ws.flood, AMR_PLAN_FLOOD_LAYERS, &n);
    if (err == AMR_MORE) {
        return err;
    }
    out->search_checks += pl->ws.flood.checks;
    return flood_answer(pl, prob, p, out, spread, err, n);
}

/* Whether stage 2 runs on the full-resolution grid (host memory). */
bool amr_plan_seed_on_grid(const amr_planner_t *pl, const amr_map_t *m)
{
    const amr_grid_ws_t *grid = pl->ext.grid;
    return grid != NULL && (uint32_t)m->width * m->height <= grid->max_cells;
}

/* Stage 3: the shortest path through the corridor around the seeds (the
 * best path and the second seed in cand, if any). Returns true when it gave
 * a better path. Where the nodes do not fit, it tries fewer arc pieces,
 * then a narrower band. */
bool amr_plan_corridor(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p, uint32_t *checks)
{
    amr_visgraph_ws_t *vg = pl->ext.corridor;
    if (vg == NULL) {
        vg = &pl->vgws;
        amr_visgraph_ws_attach(vg, AMR_CORRIDOR_MAX_NODES, pl->ws.vg.x, pl->ws.vg.y, pl->ws.vg.nx,
                               pl->ws.vg.ny, pl->ws.vg.h, pl->ws.vg.g, pl->ws.vg.parent,
                               pl->ws.vg.heap, pl->ws.vg.pos, pl->ws.vg.kind);
    }
    const float res = prob->map->resolution;
    const float band = prob->clearance + CORRIDOR_BAND_CELLS * res;
    const struct {
        uint16_t pieces;
        float band;
    } tries[] = {{AMR_VISGRAPH_ARC_PIECES, band}, {4u, band}, {4u, 0.5f * band}};
    amr_polyline_t seeds[2] = {{p->best, p->n_best}, {p->cand, p->n_cand}};
    const uint32_t n_seeds = p->n_cand >= 2 ? 2u : 1u;
    for (unsigned t = 0; t < sizeof tries / sizeof tries[0]; ++t) {
        uint32_t n = 0, work = 0;
        /* the output may overwrite the second seed: it is read first */
        amr_err_t err = amr_visgraph_plan_corridor(vg, prob, tries[t].pieces, seeds, n_seeds,
                                                   tries[t].band, p->cand, p->cap, &n, &work);
        *checks += work;
        if (err == AMR_OK) {
            return amr_plan_offer(prob, p, n, checks);
        }
        if (err != AMR_ERR_CAPACITY || vg->cap_need <= 2u || n > p->cap) {
            return false; /* no path in the corridor, or a path too long */
        }
    }
    return false;
}

