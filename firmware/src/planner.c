#include "amr/planner.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"
#include "amr/refine.h"
#include "planner_stages.h"

#define PAPER_WAYPOINTS 6u
#define DEFAULT_PARTICLES ((uint16_t)AMR_DEFAULT_PARTICLES)
#define DEFAULT_ITERATIONS 100u
/* At most this many corridor rounds, each around the last one's path, while
 * a round shortens the path by more than CORRIDOR_GAIN of its length. */
#define CORRIDOR_ROUNDS 5u
#define CORRIDOR_GAIN 1e-4f

amr_err_t amr_planner_attach(amr_planner_t *pl, const amr_planner_ext_t *ext)
{
    if (pl == NULL) {
        return AMR_ERR_ARG;
    }
    pl->job.stage = 0; /* abandons a plan in progress: its memory may change */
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

/* The request's optimizer (a swarm, or the GA baseline): its initial
 * population (one step). */
static amr_err_t opt_init(amr_planner_t *pl, const amr_problem_t *prob,
                          const amr_swarm_params_t *par, float *history, uint32_t history_cap)
{
    if (par->algo == AMR_ALGO_GA) {
        amr_ga_params_t gp;
        amr_ga_params_default(&gp);
        gp.population = par->particles;
        gp.iterations = par->iterations;
        gp.seed = par->seed;
        gp.init_path = par->init_path;
        gp.init_spread = par->init_spread;
        return amr_ga_init(&pl->ws.ga, prob, &gp, history, history_cap);
    }
    return amr_swarm_init(&pl->ws.swarm, prob, par, history, history_cap);
}

/* One iteration of the optimizer; true while iterations remain. */
static bool opt_step(amr_planner_t *pl, amr_algo_t algo)
{
    return algo == AMR_ALGO_GA ? amr_ga_step(&pl->ws.ga) : amr_swarm_step(&pl->ws.swarm);
}

/* The optimizer's best path into xy and its bookkeeping into out. */
static void opt_finish(amr_planner_t *pl, const amr_problem_t *prob, amr_algo_t algo, float *xy,
                       amr_plan_result_t *out)
{
    if (algo == AMR_ALGO_GA) {
        const amr_ga_t *g = &pl->ws.ga;
        set_path(xy, prob, g->best, prob->waypoints);
        out->best_cost = g->best_cost;
        out->best_iteration = g->best_iteration;
        out->iterations = g->iter;
        out->evaluations = g->evaluations;
    } else {
        const amr_swarm_t *s = &pl->ws.swarm;
        set_path(xy, prob, s->gbest, prob->waypoints);
        out->best_cost = s->gcost;
        out->best_iteration = s->best_iteration;
        out->iterations = s->iter;
        out->evaluations = s->evaluations;
    }
    out->waypoints = prob->waypoints;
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

/* Stage 1: the straight line, offered as the first candidate. */
static bool straight_line(const amr_problem_t *prob, paths_t *p, uint32_t *checks)
{
    p->cand[0] = prob->start[0];
    p->cand[1] = prob->start[1];
    p->cand[2] = prob->goal[0];
    p->cand[3] = prob->goal[1];
    return amr_plan_offer(prob, p, 2, checks);
}

/* Stage 5: local refinement of the best (it keeps feasibility; kept when it
 * lowers the cost), with steps of half the seed's spacing. */
static void refine_stage(const amr_problem_t *prob, paths_t *p, float spread, uint32_t *checks)
{
    memcpy(p->cand, p->best, sizeof(float) * 2u * p->n_best);
    uint32_t n = amr_path_refine(prob, p->cand, p->n_best, p->steps, 0.5f * spread, 1e-4f, 200,
                                 checks);
    amr_plan_offer(prob, p, n, checks);
}

/* --- the plan in steps (amr_plan_begin, amr_plan_step) ----------------- */

enum {
    ST_IDLE = 0, /* no plan in progress */
    ST_LINE,     /* 1: the straight line */
    ST_GRID,     /* 2: the full-resolution seeds (host memory) */
    ST_LATTICE,  /* 2: a lattice search at job.shift */
    ST_FLOOD,    /* 2: the flood begun (its planes) */
    ST_FLOOD_RUN, /* 2: its wavefront, AMR_PLAN_FLOOD_LAYERS a step; its path */
    ST_CORRIDOR, /* 3: a corridor round */
    ST_OPT_INIT, /* 4, and paper mode: the optimizer's initial population */
    ST_OPT_ITER, /* an iteration of it */
    ST_FINISH    /* 5: the refinement, and the answer */
};

/* The optimizer's parameters for req: the mode's named parameters unless
 * given. */
static void make_params(const amr_plan_request_t *req, amr_swarm_params_t *par)
{
    amr_swarm_params_default(par, req->algo);
    par->seed = req->seed;
    par->particles = req->particles ? req->particles : DEFAULT_PARTICLES;
    par->iterations = req->iterations ? req->iterations : (uint16_t)DEFAULT_ITERATIONS;
    amr_tuning_t tuning;
    if (req->tuning == NULL) {
        amr_tuning_default(&tuning, req->paper);
    }
    amr_swarm_params_tune(par, req->tuning != NULL ? req->tuning : &tuning);
}

static amr_err_t answer(amr_plan_job_t *j, amr_err_t err)
{
    j->err = err;
    j->stage = ST_IDLE;
    return err;
}

/* Whether the last step refines (5; a corridor path at c = 0 bends only
 * at obstacle corners and is the shortest through them: nothing to refine). */
static bool refines(const amr_planner_t *pl)
{
    const amr_plan_job_t *j = &pl->job;
    const bool exact = j->out->corridor && !j->swarm && pl->prob.clearance <= AMR_COLLIDE_TOL;
    return !j->line && !exact && j->p.n_best > 2;
}

/* The weight in work units of the step the plan takes next. */
static uint32_t step_units(const amr_planner_t *pl)
{
    const amr_plan_job_t *j = &pl->job;
    switch (j->stage) {
    case ST_LINE:
        return 1u;
    case ST_OPT_INIT:
    case ST_OPT_ITER:
        return j->req.particles ? j->req.particles : DEFAULT_PARTICLES;
    case ST_FINISH:
        return refines(pl) ? AMR_PLAN_STAGE_UNITS : 1u;
    default:
        return AMR_PLAN_STAGE_UNITS;
    }
}

/* After the line or stage 3: the optimizer (4), or the end. */
static void to_optimizer(amr_plan_job_t *j)
{
    j->out->best_cost = j->p.cost_best;
    j->stage = j->line ? ST_FINISH : ST_OPT_INIT;
}

static void step_line(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    const amr_map_t *m = j->req.map;
    j->line = straight_line(&pl->prob, &j->p, &j->checks);
    if (j->line) {
        j->out->seed_kind = AMR_SEED_LINE;
        j->out->seed_length = j->p.cost_best;
        to_optimizer(j);
    } else if (amr_plan_seed_on_grid(pl, m)) {
        j->stage = ST_GRID;
    } else {
        uint16_t f = amr_search_block_side(m);
        j->spread = (float)f * m->resolution;
        j->shift = 0;
        j->stage = f > 0 ? ST_LATTICE : ST_FLOOD;
    }
}

/* Stage 2's steps: the grid's seeds, a lattice search, the flood. */
static void step_seed(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    amr_err_t err;
    if (j->stage == ST_GRID) {
        err = amr_plan_seed_grid(pl->ext.grid, &pl->prob, &j->p, j->out);
    } else if (j->stage == ST_LATTICE) {
        uint16_t next = 0;
        err = amr_plan_seed_lattice(pl, &pl->prob, &j->p, j->out, j->shift, &next);
        j->shift = next;
        if (err == AMR_OK && next < amr_search_block_side(j->req.map)) {
            return; /* the shifted lattice next */
        }
    } else {
        err = amr_plan_seed_flood(pl, &pl->prob, &j->p, j->out, &j->spread,
                                  j->stage == ST_FLOOD);
        if (err == AMR_MORE) {
            j->stage = ST_FLOOD_RUN;
            return; /* more of the wavefront, or its path, next */
        }
    }
    if (err != AMR_OK) {
        answer(j, err);
        return;
    }
    j->stage = j->stage == ST_LATTICE ? ST_FLOOD : ST_CORRIDOR;
    j->rounds = 0;
}

/* Stage 3, one round: the corridor again around each better path while
 * that gains more than CORRIDOR_GAIN of the length (out->corridor: it
 * gained), CORRIDOR_ROUNDS at most. */
static void step_corridor(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    float before = j->p.cost_best;
    bool again = amr_plan_corridor(pl, &pl->prob, &j->p, &j->checks);
    if (again) {
        j->out->corridor = true;
        j->p.n_cand = 0;
        again = j->p.cost_best < before * (1.0f - CORRIDOR_GAIN);
    }
    j->rounds++;
    if (!again || j->rounds >= CORRIDOR_ROUNDS) {
        to_optimizer(j);
    }
}

/* Stage 4's start: the swarm, where it can add something (a --cost
 * objective, a path the corridor stage could not straighten, or polish),
 * started from the best path (job.swarm: it runs). Its encoding holds
 * AMR_MAX_WAYPOINTS / 2 corners: a path with more (the polygons the
 * corridor stage wraps round clearance arcs) starts it from the path with
 * each arc's run of vertices merged into one. Paper mode: the optimizer
 * alone on K waypoints (default 6), initialised uniformly. */
static void step_opt_init(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    const amr_plan_request_t *req = &j->req;
    amr_problem_t *prob = &pl->prob;
    paths_t *p = &j->p;
    amr_swarm_params_t par;
    make_params(req, &par);
    float wp[2 * AMR_MAX_WAYPOINTS];
    if (req->paper) {
        prob->waypoints = req->waypoints ? req->waypoints : PAPER_WAYPOINTS;
    } else {
        bool swarm = prob->objective != NULL || !j->out->corridor || req->polish;
        const float *from = p->best;
        uint32_t n_from = p->n_best;
        if (swarm && req->waypoints == 0 && n_from - 2u > AMR_MAX_WAYPOINTS / 2u) {
            memcpy(p->cand, p->best, sizeof(float) * 2u * n_from);
            n_from = amr_path_merge_bends(prob, p->cand, n_from,
                                          prob->clearance + 0.5f * req->map->resolution);
            from = p->cand;
        }
        j->swarm = swarm && (req->waypoints != 0 || n_from - 2u <= AMR_MAX_WAYPOINTS / 2u);
        if (!j->swarm) {
            j->stage = ST_FINISH;
            return;
        }
        uint16_t k = req->waypoints;
        if (k == 0) {
            k = densify(from, n_from, wp);
        } else {
            resample(from, n_from, k, wp);
        }
        prob->waypoints = k;
        par.init_path = wp; /* read by the initialisation only */
        par.init_spread = j->spread;
    }
    amr_err_t err = opt_init(pl, prob, &par, j->history, j->history_cap);
    if (err != AMR_OK) {
        answer(j, err);
        return;
    }
    j->stage = ST_OPT_ITER;
}

/* An iteration of the optimizer; after the last, its path (paper mode: the
 * answer; else a candidate). */
static void step_opt_iter(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    amr_problem_t *prob = &pl->prob;
    if (opt_step(pl, j->req.algo)) {
        return;
    }
    if (j->req.paper) {
        opt_finish(pl, prob, j->req.algo, j->p.best, j->out);
        answer(j, report(prob, j->p.best, prob->waypoints + 2u, j->out));
        return;
    }
    opt_finish(pl, prob, j->req.algo, j->p.cand, j->out);
    amr_plan_offer(prob, &j->p, prob->waypoints + 2u, &j->checks);
    j->stage = ST_FINISH;
}

/* Stage 5 and the answer, checked with the exact collision checker. */
static void step_finish(amr_planner_t *pl)
{
    amr_plan_job_t *j = &pl->job;
    for (uint32_t i = 0; !j->swarm && i < j->history_cap; ++i) {
        j->history[i] = j->p.cost_best; /* no swarm: the best cost throughout */
    }
    if (refines(pl)) {
        refine_stage(&pl->prob, &j->p, j->spread, &j->checks);
    }
    j->out->evaluations += j->checks;
    if (!j->swarm) {
        j->out->best_cost = j->p.cost_best;
    }
    answer(j, report(&pl->prob, j->p.best, j->p.n_best, j->out));
}

static void take_step(amr_planner_t *pl)
{
    switch (pl->job.stage) {
    case ST_LINE:
        step_line(pl);
        break;
    case ST_GRID:
    case ST_LATTICE:
    case ST_FLOOD:
    case ST_FLOOD_RUN:
        step_seed(pl);
        break;
    case ST_CORRIDOR:
        step_corridor(pl);
        break;
    case ST_OPT_INIT:
        step_opt_init(pl);
        break;
    case ST_OPT_ITER:
        step_opt_iter(pl);
        break;
    default:
        step_finish(pl);
        break;
    }
}

amr_err_t amr_plan_begin(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                         uint32_t history_cap, amr_plan_result_t *out)
{
    if (pl == NULL || req == NULL || req->map == NULL || out == NULL) {
        return AMR_ERR_ARG;
    }
    amr_plan_job_t *j = &pl->job;
    memset(j, 0, sizeof *j); /* abandons a plan in progress */
    memset(out, 0, sizeof *out);
    paths_init(pl, &j->p);
    out->path = j->p.best;
    amr_err_t err = check_request(req, &out->proof);
    if (err != AMR_OK) {
        return err;
    }
    j->req = *req;
    j->out = out;
    j->history = history;
    j->history_cap = history_cap;
    j->spread = req->map->resolution;
    set_problem(&pl->prob, &j->req);
    j->stage = req->paper ? ST_OPT_INIT : ST_LINE;
    return AMR_MORE;
}

amr_err_t amr_plan_step(amr_planner_t *pl, uint32_t budget, uint32_t *used)
{
    uint32_t u = 0;
    if (used != NULL) {
        *used = 0;
    }
    if (pl == NULL) {
        return AMR_ERR_ARG;
    }
    amr_plan_job_t *j = &pl->job;
    if (j->stage == ST_IDLE) {
        return AMR_ERR_STATE;
    }
    do {
        uint32_t w = step_units(pl);
        u += w;
        j->units += w;
        j->steps++;
        take_step(pl);
    } while (j->stage != ST_IDLE && u <= budget && step_units(pl) <= budget - u);
    if (used != NULL) {
        *used = u;
    }
    return j->stage == ST_IDLE ? j->err : AMR_MORE;
}

bool amr_plan_pending(const amr_planner_t *pl) { return pl != NULL && pl->job.stage != ST_IDLE; }

void amr_plan_cancel(amr_planner_t *pl)
{
    if (pl != NULL) {
        pl->job.stage = ST_IDLE;
    }
}

amr_err_t amr_plan(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                   uint32_t history_cap, amr_plan_result_t *out)
{
    amr_err_t err = amr_plan_begin(pl, req, history, history_cap, out);
    while (err == AMR_MORE) {
        err = amr_plan_step(pl, UINT32_MAX, NULL);
    }
    return err;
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
