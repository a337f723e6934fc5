#include "amr/planner.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"
#include "amr/refine.h"

#define PAPER_WAYPOINTS 6u
#define DEFAULT_PARTICLES ((uint16_t)AMR_DEFAULT_PARTICLES)
#define DEFAULT_ITERATIONS 100u
/* The corridor stage's band: grid points within c + CORRIDOR_BAND_CELLS
 * cells of the seed (docs/equations.md, "The default planner"). */
#define CORRIDOR_BAND_CELLS 3.0f
/* At most this many corridor rounds, each around the last one's path, while
 * a round shortens the path by more than CORRIDOR_GAIN of its length. */
#define CORRIDOR_ROUNDS 5u
#define CORRIDOR_GAIN 1e-4f

amr_err_t amr_planner_attach(amr_planner_t *pl, const amr_planner_ext_t *ext)
{
    if (pl == NULL) {
        return AMR_ERR_ARG;
    }
    if (ext == NULL) {
        memset(&pl->ext, 0, sizeof pl->ext);
        return AMR_OK;
    }
    if (ext->path_cap > 0 &&
        (ext->path_a == NULL || ext->path_b == NULL || ext->steps == NULL ||
         ext->path_cap < AMR_MAX_PATH_POINTS)) {
        return AMR_ERR_ARG;
    }
    pl->ext = *ext;
    return AMR_OK;
}

/* Path memory of this plan: the host's when attached, else built-in. */
typedef struct {
    float *best, *cand; /* swapped as candidates win */
    float *steps;
    uint32_t cap;
    uint32_t n_best;
    uint32_t n_cand;    /* a second seed kept in cand (0: none) */
    float cost_best;
} paths_t;

static void paths_init(amr_planner_t *pl, paths_t *p)
{
    if (pl->ext.path_cap > 0) {
        p->best = pl->ext.path_a;
        p->cand = pl->ext.path_b;
        p->steps = pl->ext.steps;
        p->cap = pl->ext.path_cap;
    } else {
        p->best = pl->path_a;
        p->cand = pl->path_b;
        p->steps = pl->steps;
        p->cap = AMR_PLAN_MAX_POINTS;
    }
    p->n_best = 0;
    p->n_cand = 0;
    p->cost_best = 0.0f;
}

static float path_cost(const amr_problem_t *prob, const float *xy, uint32_t n)
{
    return prob->objective != NULL ? amr_objective_polyline_cost(prob->objective, prob, xy, n)
                                   : amr_polyline_length(xy, n);
}

/* The candidate (n points in p->cand) replaces the best when it is free
 * and better; returns true then (the old best is then in cand, n_cand
 * points; otherwise cand keeps the candidate, n_cand = n when it is
 * free, else 0). */
static bool offer(const amr_problem_t *prob, paths_t *p, uint32_t n, uint32_t *checks)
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

/* The request's own limits (AMR_ERR_ARG), then the checks every planner
 * makes (amr_baseline_check: AMR_ERR_ARG, AMR_ERR_RANGE, AMR_ERR_BLOCKED),
 * a blocked endpoint with its proof. All the AMR_ERR_ARG cases come first
 * either way, so the order within them does not change an answer. */
static amr_err_t check_request(const amr_plan_request_t *req, amr_proof_t *proof)
{
    if ((unsigned)req->algo >= AMR_ALGO_COUNT || req->particles > AMR_MAX_PARTICLES ||
        req->particles == 1 || req->iterations > AMR_MAX_ITERATIONS ||
        req->waypoints > AMR_MAX_WAYPOINTS ||
        (req->objective != NULL && amr_objective_check(req->objective) != AMR_OK) ||
        (req->tuning != NULL && !amr_tuning_ok(req->tuning))) {
        return AMR_ERR_ARG;
    }
    const amr_problem_t q = {req->map, {req->start[0], req->start[1]},
                             {req->goal[0], req->goal[1]}, req->clearance, 0u, NULL, NULL};
    amr_err_t err = amr_baseline_check(&q);
    if (err == AMR_ERR_BLOCKED) {
        /* amr_baseline_check tries the start first */
        *proof = amr_point_free(req->map, req->start[0], req->start[1], req->clearance)
                     ? AMR_PROOF_GOAL_BLOCKED : AMR_PROOF_START_BLOCKED;
    }
    return err;
}

/* start, the k waypoints wp, goal into xy. */
static void set_path(float *xy, const amr_problem_t *prob, const float *wp, uint16_t k)
{
    xy[0] = prob->start[0];
    xy[1] = prob->start[1];
    memcpy(&xy[2], wp, sizeof(float) * 2u * k);
    xy[2 * (k + 1u)] = prob->goal[0];
    xy[2 * (k + 1u) + 1] = prob->goal[1];
}

/* Seed of K = 2m + 1 waypoints from a polyline of m + 2 points: each corner
 * and the midpoints of the segments around it (capped at the capacity by
 * dropping midpoints from the end). */
static uint16_t densify(const float *poly, uint32_t n, float *wp)
{
    uint32_t m = n - 2;
    uint32_t budget = AMR_MAX_WAYPOINTS;
    uint32_t mids = m + 1 <= budget - m ? m + 1 : budget - m;
    uint16_t k = 0;
    for (uint32_t i = 0; i + 1 < n; ++i) {
        if (i > 0) {
            wp[2 * k] = poly[2 * i];
            wp[2 * k + 1] = poly[2 * i + 1];
            ++k;
        }
        if (i < mids) {
            wp[2 * k] = 0.5f * (poly[2 * i] + poly[2 * i + 2]);
            wp[2 * k + 1] = 0.5f * (poly[2 * i + 1] + poly[2 * i + 3]);
            ++k;
        }
    }
    return k;
}

/* K waypoints at even steps along the polyline (a user-fixed K). */
static void resample(const float *poly, uint32_t n, uint16_t k, float *wp)
{
    float total = amr_polyline_length(poly, n);
    uint32_t seg = 0;
    float acc = 0.0f;
    for (uint16_t i = 0; i < k; ++i) {
        float target = total * (float)(i + 1u) / (float)(k + 1u);
        for (;;) {
            float sl = amr_polyline_length(&poly[2 * seg], 2);
            if (acc + sl >= target || seg + 2 >= n) {
                float t = sl > 0.0f ? (target - acc) / sl : 0.0f;
                t = amr_clampf(t, 0.0f, 1.0f);
                wp[2 * i] = poly[2 * seg] + t * (poly[2 * seg + 2] - poly[2 * seg]);
                wp[2 * i + 1] = poly[2 * seg + 1] + t * (poly[2 * seg + 3] - poly[2 * seg + 1]);
                break;
            }
            acc += sl;
            ++seg;
        }
    }
}

/* Runs the request's optimizer (a swarm, or the GA baseline), writes its
 * best path into xy and its bookkeeping into out. */
static amr_err_t run_optimizer(amr_planner_t *pl, const amr_problem_t *prob,
                               const amr_swarm_params_t *par, float *history,
                               uint32_t history_cap, float *xy, amr_plan_result_t *out)
{
    if (par->algo == AMR_ALGO_GA) {
        amr_ga_params_t gp;
        amr_ga_params_default(&gp);
        gp.population = par->particles;
        gp.iterations = par->iterations;
        gp.seed = par->seed;
        gp.init_path = par->init_path;
        gp.init_spread = par->init_spread;
        amr_err_t err = amr_ga_run(&pl->ws.ga, prob, &gp, history, history_cap);
        if (err != AMR_OK) {
            return err;
        }
        const amr_ga_t *g = &pl->ws.ga;
        set_path(xy, prob, g->best, prob->waypoints);
        out->best_cost = g->best_cost;
        out->best_iteration = g->best_iteration;
        out->iterations = g->iter;
        out->evaluations = g->evaluations;
    } else {
        amr_err_t err = amr_swarm_run(&pl->ws.swarm, prob, par, history, history_cap);
        if (err != AMR_OK) {
            return err;
        }
        const amr_swarm_t *s = &pl->ws.swarm;
        set_path(xy, prob, s->gbest, prob->waypoints);
        out->best_cost = s->gcost;
        out->best_iteration = s->best_iteration;
        out->iterations = s->iter;
        out->evaluations = s->evaluations;
    }
    out->waypoints = prob->waypoints;
    return AMR_OK;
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
static amr_err_t seed_grid(amr_grid_ws_t *grid, const amr_problem_t *prob, paths_t *p,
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
    if (!offer(prob, p, amr_path_shortcut(prob, p->cand, n), &checks)) {
        return AMR_ERR_STATE; /* never expected: every edge was checked */
    }
    out->seed_length = p->cost_best;
    /* The grid A* path as a second seed for the corridor: its homotopy
     * class is the octile optimum's, which Theta* sometimes leaves. */
    err = grid_search(grid, prob, false, p, &n, out);
    if (err == AMR_OK) {
        offer(prob, p, amr_path_pull(prob, p->cand, n), &checks);
    }
    return AMR_OK;
}

/* Stage 2 in built-in memory: the coarse lattice, and again shifted by
 * half a block (the shorter after string pulling); then the flood, which
 * is complete, as a second seed and as the proof when the lattice lost
 * the path. */
static amr_err_t seed_builtin(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                              amr_plan_result_t *out, float *spread)
{
    const amr_map_t *m = prob->map;
    uint32_t checks = 0;
    uint16_t f = amr_search_block_side(m);
    *spread = (float)f * m->resolution;
    for (uint16_t shift = 0; shift < f; shift = (uint16_t)(shift + (f + 1) / 2)) {
        uint32_t k = 0;
        amr_err_t err = amr_search_plan_shifted(&pl->ws.search, prob, shift, p->cand, p->cap, &k);
        out->search_checks += pl->ws.search.evaluations;
        if (err == AMR_OK) {
            offer(prob, p, amr_path_shortcut(prob, p->cand, k), &checks);
        } else if (err != AMR_ERR_NO_PATH && err != AMR_ERR_CAPACITY) {
            return err;
        }
        if (f < 2) {
            break;
        }
    }
    const bool lattice = p->n_best > 0;
    if (lattice) {
        out->seed_kind = AMR_SEED_LATTICE;
    }
    uint32_t n = 0;
    amr_err_t err = amr_flood_plan(&pl->ws.flood, prob, p->cand, p->cap, &n);
    out->search_checks += pl->ws.flood.checks;
    if (err == AMR_OK) {
        if (offer(prob, p, amr_path_shortcut(prob, p->cand, n), &checks) && !lattice) {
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

/* Stage 2: seeds from complete searches: the best in p->best, a second
 * one (when there is one) in p->cand (p->n_cand points). AMR_ERR_NO_PATH
 * only with a proof (out->proof). *spread: the seed's lattice spacing. */
static amr_err_t seed(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                      amr_plan_result_t *out, float *spread)
{
    const amr_map_t *m = prob->map;
    *spread = m->resolution;
    amr_grid_ws_t *grid = pl->ext.grid;
    if (grid != NULL && (uint32_t)m->width * m->height <= grid->max_cells) {
        return seed_grid(grid, prob, p, out);
    }
    return seed_builtin(pl, prob, p, out, spread);
}

/* Stage 3: the shortest path through the corridor around the seeds (the
 * best path and the second seed in cand, if any). Returns true when it gave
 * a better path. Where the nodes do not fit, it tries fewer arc pieces,
 * then a narrower band. */
static bool corridor(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p, uint32_t *checks)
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
            return offer(prob, p, n, checks);
        }
        if (err != AMR_ERR_CAPACITY || vg->cap_need <= 2u || n > p->cap) {
            return false; /* no path in the corridor, or a path too long */
        }
    }
    return false;
}

/* The planner's copy of a checked request's problem; the length-only
 * objective is the plain Eq. 6 path (objective NULL). */
static void set_problem(amr_problem_t *prob, const amr_plan_request_t *req)
{
    prob->map = req->map;
    prob->start[0] = req->start[0];
    prob->start[1] = req->start[1];
    prob->goal[0] = req->goal[0];
    prob->goal[1] = req->goal[1];
    prob->clearance = req->clearance;
    prob->objective = req->objective != NULL && !amr_objective_is_length(req->objective)
                          ? req->objective : NULL;
    prob->penalty = req->tuning != NULL ? &req->tuning->penalty : NULL; /* NULL: 1, 1 */
}

/* The path and its checks into out; AMR_OK when it is free. */
static amr_err_t report(const amr_problem_t *prob, const float *xy, uint32_t n,
                        amr_plan_result_t *out)
{
    out->path = xy;
    out->n_points = n;
    out->length = amr_polyline_length(xy, n);
    out->success = amr_polyline_free(prob->map, xy, n, prob->clearance);
    return out->success ? AMR_OK : AMR_ERR_NO_PATH;
}

/* Paper mode: the optimizer alone on K waypoints (default 6). */
static amr_err_t plan_paper(amr_planner_t *pl, const amr_plan_request_t *req,
                            const amr_swarm_params_t *par, float *history, uint32_t history_cap,
                            paths_t *p, amr_plan_result_t *out)
{
    amr_problem_t *prob = &pl->prob;
    prob->waypoints = req->waypoints ? req->waypoints : PAPER_WAYPOINTS;
    amr_err_t err = run_optimizer(pl, prob, par, history, history_cap, p->best, out);
    if (err != AMR_OK) {
        return err;
    }
    return report(prob, p->best, prob->waypoints + 2u, out);
}

/* Stage 1: the straight line, offered as the first candidate. */
static bool straight_line(const amr_problem_t *prob, paths_t *p, uint32_t *checks)
{
    p->cand[0] = prob->start[0];
    p->cand[1] = prob->start[1];
    p->cand[2] = prob->goal[0];
    p->cand[3] = prob->goal[1];
    return offer(prob, p, 2, checks);
}

/* Stage 3: the corridor, again around each better path while that gains
 * more than CORRIDOR_GAIN of the length (out->corridor: it gained). */
static void corridor_rounds(amr_planner_t *pl, const amr_problem_t *prob, paths_t *p,
                            amr_plan_result_t *out, uint32_t *checks)
{
    for (unsigned it = 0; it < CORRIDOR_ROUNDS; ++it) {
        float before = p->cost_best;
        if (!corridor(pl, prob, p, checks)) {
            break;
        }
        out->corridor = true;
        p->n_cand = 0;
        if (!(p->cost_best < before * (1.0f - CORRIDOR_GAIN))) {
            break;
        }
    }
}

/* Stage 4: the swarm, where it can add something (a --cost objective, a
 * path the corridor stage could not straighten, or polish), started from
 * the best path; *ran says whether it did. Its encoding holds
 * AMR_MAX_WAYPOINTS / 2 corners: a path with more (the polygons the
 * corridor stage wraps round clearance arcs) starts it from the path with
 * each arc's run of vertices merged into one. */
static amr_err_t swarm_stage(amr_planner_t *pl, const amr_plan_request_t *req,
                             amr_swarm_params_t *par, float spread, float *history,
                             uint32_t history_cap, paths_t *p, amr_plan_result_t *out,
                             uint32_t *checks, bool *ran)
{
    amr_problem_t *prob = &pl->prob;
    bool swarm = prob->objective != NULL || !out->corridor || req->polish;
    const float *from = p->best;
    uint32_t n_from = p->n_best;
    if (swarm && req->waypoints == 0 && n_from - 2u > AMR_MAX_WAYPOINTS / 2u) {
        memcpy(p->cand, p->best, sizeof(float) * 2u * n_from);
        n_from = amr_path_merge_bends(prob, p->cand, n_from,
                                      prob->clearance + 0.5f * req->map->resolution);
        from = p->cand;
    }
    *ran = swarm && (req->waypoints != 0 || n_from - 2u <= AMR_MAX_WAYPOINTS / 2u);
    if (!*ran) {
        return AMR_OK;
    }
    float wp[2 * AMR_MAX_WAYPOINTS];
    uint16_t k = req->waypoints;
    if (k == 0) {
        k = densify(from, n_from, wp);
    } else {
        resample(from, n_from, k, wp);
    }
    prob->waypoints = k;
    par->init_path = wp;
    par->init_spread = spread;
    amr_err_t err = run_optimizer(pl, prob, par, history, history_cap, p->cand, out);
    par->init_path = NULL; /* wp ends here */
    if (err != AMR_OK) {
        return err;
    }
    offer(prob, p, k + 2u, checks);
    return AMR_OK;
}

/* Stage 5: local refinement of the best (it keeps feasibility; kept when it
 * lowers the cost), with steps of half the seed's spacing. */
static void refine_stage(const amr_problem_t *prob, paths_t *p, float spread, uint32_t *checks)
{
    memcpy(p->cand, p->best, sizeof(float) * 2u * p->n_best);
    uint32_t n = amr_path_refine(prob, p->cand, p->n_best, p->steps, 0.5f * spread, 1e-4f, 200,
                                 checks);
    offer(prob, p, n, checks);
}

amr_err_t amr_plan(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                   uint32_t history_cap, amr_plan_result_t *out)
{
    if (pl == NULL || req == NULL || req->map == NULL || out == NULL) {
        return AMR_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    paths_t p;
    paths_init(pl, &p);
    out->path = p.best;
    amr_err_t err = check_request(req, &out->proof);
    if (err != AMR_OK) {
        return err;
    }
    amr_problem_t *prob = &pl->prob;
    set_problem(prob, req);
    amr_swarm_params_t par;
    amr_swarm_params_default(&par, req->algo);
    par.seed = req->seed;
    par.particles = req->particles ? req->particles : DEFAULT_PARTICLES;
    par.iterations = req->iterations ? req->iterations : DEFAULT_ITERATIONS;
    amr_tuning_t tuning; /* the named parameters: the mode's values unless given */
    if (req->tuning == NULL) {
        amr_tuning_default(&tuning, req->paper);
    }
    amr_swarm_params_tune(&par, req->tuning != NULL ? req->tuning : &tuning);
    if (req->paper) {
        return plan_paper(pl, req, &par, history, history_cap, &p, out);
    }

    uint32_t checks = 0;
    float spread = req->map->resolution;
    bool swarm = false;
    const bool line = straight_line(prob, &p, &checks); /* 1 */
    if (line) {
        out->seed_kind = AMR_SEED_LINE;
        out->seed_length = p.cost_best;
    } else {
        err = seed(pl, prob, &p, out, &spread); /* 2 */
        if (err != AMR_OK) {
            return err;
        }
        corridor_rounds(pl, prob, &p, out, &checks); /* 3 */
    }
    out->best_cost = p.cost_best;
    if (!line) {
        err = swarm_stage(pl, req, &par, spread, history, history_cap, &p, out, &checks,
                          &swarm); /* 4 */
        if (err != AMR_OK) {
            return err;
        }
    }
    for (uint32_t i = 0; !swarm && i < history_cap; ++i) {
        history[i] = p.cost_best; /* no swarm: the best cost throughout */
    }
    /* 5; a corridor path at c = 0 bends only at obstacle corners and is
     * the shortest through them: nothing to refine. */
    const bool exact = out->corridor && !swarm && prob->clearance <= AMR_COLLIDE_TOL;
    if (!line && !exact && p.n_best > 2) {
        refine_stage(prob, &p, spread, &checks);
    }
    out->evaluations += checks;
    if (!swarm) {
        out->best_cost = p.cost_best;
    }
    return report(prob, p.best, p.n_best, out);
}

amr_err_t amr_plan_merge_bends(amr_planner_t *pl, amr_plan_result_t *res, float max_seg)
{
    if (pl == NULL || res == NULL || !res->success || res->path == NULL ||
        !(max_seg >= 0.0f)) {
        return AMR_ERR_ARG;
    }
    float *buf = NULL;
    float *const mine[] = {pl->path_a, pl->path_b, pl->ext.path_a, pl->ext.path_b};
    for (unsigned i = 0; i < 4; ++i) {
        if (mine[i] != NULL && res->path == mine[i]) {
            buf = mine[i];
        }
    }
    if (buf == NULL) {
        return AMR_ERR_ARG;
    }
    res->n_points = amr_path_merge_bends(&pl->prob, buf, res->n_points, max_seg);
    res->length = amr_polyline_length(buf, res->n_points);
    return AMR_OK;
}
