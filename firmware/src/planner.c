#include "amr/planner.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"
#include "amr/refine.h"

#define PAPER_WAYPOINTS 6u
#define DEFAULT_PARTICLES 50u
#define DEFAULT_ITERATIONS 100u

static amr_err_t check_request(const amr_plan_request_t *req)
{
    const amr_map_t *m = req->map;
    const float v[] = {req->start[0], req->start[1], req->goal[0], req->goal[1], req->clearance};
    for (unsigned i = 0; i < 5; ++i) {
        if (!amr_isfinitef(v[i])) {
            return AMR_ERR_ARG;
        }
    }
    if (req->clearance < 0.0f || (unsigned)req->algo >= AMR_ALGO_COUNT ||
        req->particles > AMR_MAX_PARTICLES || req->particles == 1 ||
        req->iterations > AMR_MAX_ITERATIONS || req->waypoints > AMR_MAX_WAYPOINTS ||
        (req->objective != NULL && amr_objective_check(req->objective) != AMR_OK)) {
        return AMR_ERR_ARG;
    }
    for (unsigned i = 0; i < 2; ++i) {
        const float *p = i == 0 ? req->start : req->goal;
        if (p[0] < m->origin_x || p[0] > m->origin_x + amr_map_width_m(m) ||
            p[1] < m->origin_y || p[1] > m->origin_y + amr_map_height_m(m)) {
            return AMR_ERR_RANGE;
        }
        if (!amr_point_free(m, p[0], p[1], req->clearance)) {
            return AMR_ERR_BLOCKED;
        }
    }
    return AMR_OK;
}

static void set_result_path(amr_plan_result_t *out, const amr_problem_t *prob,
                            const float *wp, uint16_t k)
{
    out->path[0] = prob->start[0];
    out->path[1] = prob->start[1];
    memcpy(&out->path[2], wp, sizeof(float) * 2u * k);
    out->path[2 * (k + 1u)] = prob->goal[0];
    out->path[2 * (k + 1u) + 1] = prob->goal[1];
    out->n_points = k + 2u;
}

static void finish(amr_plan_result_t *out, const amr_problem_t *prob)
{
    out->length = amr_polyline_length(out->path, out->n_points);
    out->success = amr_polyline_free(prob->map, out->path, out->n_points, prob->clearance);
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

/* Runs the request's optimizer (a swarm, or the GA baseline) and copies
 * its best path and bookkeeping into out. */
static amr_err_t run_optimizer(amr_planner_t *pl, const amr_problem_t *prob,
                               const amr_swarm_params_t *par, float *history,
                               uint32_t history_cap, amr_plan_result_t *out)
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
        set_result_path(out, prob, g->best, prob->waypoints);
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
        set_result_path(out, prob, s->gbest, prob->waypoints);
        out->best_cost = s->gcost;
        out->best_iteration = s->best_iteration;
        out->iterations = s->iter;
        out->evaluations = s->evaluations;
    }
    out->waypoints = prob->waypoints;
    return AMR_OK;
}

amr_err_t amr_plan(amr_planner_t *pl, const amr_plan_request_t *req, float *history,
                   uint32_t history_cap, amr_plan_result_t *out)
{
    if (pl == NULL || req == NULL || req->map == NULL || out == NULL) {
        return AMR_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    amr_err_t err = check_request(req);
    if (err != AMR_OK) {
        return err;
    }
    amr_problem_t *prob = &pl->prob;
    prob->map = req->map;
    prob->start[0] = req->start[0];
    prob->start[1] = req->start[1];
    prob->goal[0] = req->goal[0];
    prob->goal[1] = req->goal[1];
    prob->clearance = req->clearance;
    /* cost selection: the length-only objective is the plain Eq. 6 path */
    prob->objective = req->objective != NULL && !amr_objective_is_length(req->objective)
                          ? req->objective : NULL;

    amr_swarm_params_t par;
    amr_swarm_params_default(&par, req->algo);
    par.seed = req->seed;
    par.particles = req->particles ? req->particles : DEFAULT_PARTICLES;
    par.iterations = req->iterations ? req->iterations : DEFAULT_ITERATIONS;

    if (req->paper) {
        prob->waypoints = req->waypoints ? req->waypoints : PAPER_WAYPOINTS;
        err = run_optimizer(pl, prob, &par, history, history_cap, out);
        if (err != AMR_OK) {
            return err;
        }
        finish(out, prob);
        return out->success ? AMR_OK : AMR_ERR_NO_PATH;
    }

    /* 1. Straight line. */
    if (amr_segment_free(req->map, req->start[0], req->start[1], req->goal[0], req->goal[1],
                         req->clearance)) {
        out->n_points = 2;
        out->path[0] = req->start[0];
        out->path[1] = req->start[1];
        out->path[2] = req->goal[0];
        out->path[3] = req->goal[1];
        out->evaluations = 1;
        out->best_cost = amr_polyline_length(out->path, 2);
        for (uint32_t i = 0; i < history_cap; ++i) {
            history[i] = out->best_cost;
        }
        finish(out, prob);
        return out->success ? AMR_OK : AMR_ERR_NO_PATH;
    }

    /* 2. Coarse any-angle seeds on two lattices; keep the shorter (with an
     * objective: the one of lower objective). */
    uint16_t f = amr_search_block_side(req->map);
    float lattice = (float)f * req->map->resolution;
    uint32_t checks = 0, n = 0;
    float best_len = 0.0f;
    amr_err_t search_err = AMR_ERR_NO_PATH;
    for (uint16_t shift = 0; shift < f; shift = (uint16_t)(shift + (f + 1) / 2)) {
        uint32_t m = 0;
        float *buf = n == 0 ? pl->seed_path : pl->alt_path;
        err = amr_search_plan_shifted(&pl->ws.search, prob, shift, buf, AMR_SEARCH_MAX_PATH, &m);
        out->search_checks += pl->ws.search.evaluations;
        if (err != AMR_OK) {
            if (err != AMR_ERR_NO_PATH && err != AMR_ERR_CAPACITY) {
                return err;
            }
            continue;
        }
        search_err = AMR_OK;
        m = amr_path_shortcut(prob, buf, m);
        m = amr_path_refine(prob, buf, m, lattice, 1e-3f, 50, &checks);
        float len = prob->objective != NULL
                        ? amr_objective_polyline_cost(prob->objective, prob, buf, m)
                        : amr_polyline_length(buf, m);
        if (n == 0) {
            n = m;
            best_len = len;
        } else if (len < best_len) {
            memcpy(pl->seed_path, pl->alt_path, sizeof(float) * 2u * m);
            n = m;
            best_len = len;
        }
        if (f < 2) {
            break;
        }
    }
    if (search_err != AMR_OK) {
        return AMR_ERR_NO_PATH;
    }
    if (n - 2 > AMR_MAX_WAYPOINTS / 2) {
        /* Too many corners for the swarm's encoding: refine the seed only. */
        if (n > AMR_MAX_PATH_POINTS) {
            return AMR_ERR_NO_PATH;
        }
        memcpy(out->path, pl->seed_path, sizeof(float) * 2u * n);
        out->n_points = n;
        out->evaluations = checks;
        finish(out, prob);
        out->best_cost = out->length;
        return out->success ? AMR_OK : AMR_ERR_NO_PATH;
    }

    /* 3. Swarm around the seed. */
    float wp[2 * AMR_MAX_WAYPOINTS];
    uint16_t k = req->waypoints ? 0 : densify(pl->seed_path, n, wp);
    if (req->waypoints) {
        /* A user-fixed K: resample the seed polyline at K even steps. */
        k = req->waypoints;
        float total = amr_polyline_length(pl->seed_path, n);
        uint32_t seg = 0;
        float acc = 0.0f;
        for (uint16_t i = 0; i < k; ++i) {
            float target = total * (float)(i + 1u) / (float)(k + 1u);
            for (;;) {
                float sl = amr_polyline_length(&pl->seed_path[2 * seg], 2);
                if (acc + sl >= target || seg + 2 >= n) {
                    float t = sl > 0.0f ? (target - acc) / sl : 0.0f;
                    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
                    wp[2 * i] = pl->seed_path[2 * seg] + t * (pl->seed_path[2 * seg + 2] - pl->seed_path[2 * seg]);
                    wp[2 * i + 1] = pl->seed_path[2 * seg + 1] + t * (pl->seed_path[2 * seg + 3] - pl->seed_path[2 * seg + 1]);
                    break;
                }
                acc += sl;
                ++seg;
            }
        }
    }
    prob->waypoints = k;
    par.init_path = wp;
    par.init_spread = lattice;
    uint32_t search_checks = out->search_checks;
    err = run_optimizer(pl, prob, &par, history, history_cap, out);
    if (err != AMR_OK) {
        return err;
    }
    out->search_checks = search_checks;

    /* 4. Local refinement (the swarm's best is feasible: particle 0, the
     * feasible seed, bounds it). */
    if (amr_polyline_free(prob->map, out->path, out->n_points, prob->clearance)) {
        checks += out->n_points;
        float before[2 * AMR_MAX_PATH_POINTS];
        uint32_t n_before = out->n_points;
        memcpy(before, out->path, sizeof(float) * 2u * n_before);
        out->n_points = amr_path_refine(prob, out->path, out->n_points, lattice * 0.5f, 1e-4f,
                                        200, &checks);
        if (prob->objective != NULL) {
            /* refinement shortens: keep it only when it lowers the objective */
            if (amr_objective_polyline_cost(prob->objective, prob, before, n_before) <
                amr_objective_polyline_cost(prob->objective, prob, out->path, out->n_points)) {
                memcpy(out->path, before, sizeof(float) * 2u * n_before);
                out->n_points = n_before;
            }
        }
    }
    out->evaluations += checks;
    finish(out, prob);
    return out->success ? AMR_OK : AMR_ERR_NO_PATH;
}
