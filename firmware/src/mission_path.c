/* The path a mission drives: planned with the tracking margin
 * (amr_mission_plan_path, which `amr_sim plan --tracking-margin` calls
 * too, so that both give the same path), or given by the caller
 * (amr_mission_set_path, checked here and taken by the next plan step). */
#include "amr/mission.h"

#include <stddef.h>
#include <stdint.h>

#include "amr/collide.h"
#include "amr/cost.h"
#include "amr/mathf.h"

/* The tries from i on (err: the answer when none is made): the first that gets under way (AMR_MORE), or
 * the answer (a request that is neither blocked nor without a path at
 * some try, or the last try's). */
static amr_err_t try_from(amr_path_job_t *j, amr_planner_t *pl, uint8_t i,
                          const amr_plan_request_t *req, float *history, uint32_t history_cap,
                          amr_plan_result_t *res, amr_err_t err)
{
    amr_plan_request_t r = *req; /* req may be the planner's own copy */
    for (; i < 3u; ++i) {
        if (i > 0 && !(j->tries[i] < j->tries[i - 1])) {
            continue;
        }
        r.clearance = j->tries[i];
        j->i = i;
        err = amr_plan_begin(pl, &r, history, history_cap, res);
        j->plan_c = j->tries[i];
        j->traj_c = i == 0 ? j->tries[1] : j->tries[i];
        if (err == AMR_MORE || (err != AMR_ERR_BLOCKED && err != AMR_ERR_NO_PATH)) {
            break;
        }
    }
    return err;
}

/* A try's answer: the next try where it found none, else the path's bends
 * merged. */
static amr_err_t try_done(amr_path_job_t *j, amr_planner_t *pl, amr_err_t err)
{
    amr_plan_result_t *res = pl->job.out;
    if ((err == AMR_ERR_BLOCKED || err == AMR_ERR_NO_PATH) && j->i < 2u) {
        return try_from(j, pl, (uint8_t)(j->i + 1u), &pl->job.req, pl->job.history,
                        pl->job.history_cap, res, err);
    }
    if (err == AMR_OK) {
        /* The trajectory's fillets in place of the arcs the planner wraps
         * round corners (runs of segments shorter than the wheel base): the
         * path the robot drives. */
        amr_plan_merge_bends(pl, res, j->max_seg);
        if (res->n_points > AMR_TRAJ_MAX_POINTS) {
            err = AMR_ERR_CAPACITY; /* more corners than the trajectory takes */
        }
    }
    return err;
}

amr_err_t amr_mission_path_begin(amr_path_job_t *j, amr_planner_t *pl, const amr_plan_request_t *req,
                                 float margin, float max_seg, float *history, uint32_t history_cap,
                                 amr_plan_result_t *res)
{
    /* Plan with the tracking margin so that the driven path keeps the
     * clearance, and AMR_MISSION_FILLET_SLACK more so that the trajectory's
     * fillets (built at clearance + margin) have room at corners the path
     * wraps tightly; where that does not fit (start or goal near a wall, a
     * passage only just wide enough) plan at clearance + margin, then at
     * the clearance itself. */
    const float c = req->clearance;
    j->tries[0] = c + margin + AMR_MISSION_FILLET_SLACK;
    j->tries[1] = c + margin;
    j->tries[2] = c;
    j->max_seg = max_seg;
    j->plan_c = c;
    j->traj_c = c;
    amr_err_t err = try_from(j, pl, 0, req, history, history_cap, res, AMR_ERR_NO_PATH);
    if (err == AMR_MORE) {
        return err;
    }
    /* no try got under way: its answer (an argument error, or the last
     * try's) */
    return err == AMR_OK ? try_done(j, pl, err) : err;
}

amr_err_t amr_mission_path_step(amr_path_job_t *j, amr_planner_t *pl, uint32_t budget,
                                uint32_t *used)
{
    amr_err_t err = amr_plan_step(pl, budget, used);
    return err == AMR_MORE || err == AMR_ERR_STATE ? err : try_done(j, pl, err);
}

amr_err_t amr_mission_plan_path(amr_planner_t *pl, const amr_plan_request_t *req, float margin,
                                float max_seg, float *history, uint32_t history_cap,
                                amr_plan_result_t *res, float *plan_c, float *traj_c)
{
    amr_path_job_t j;
    amr_err_t err = amr_mission_path_begin(&j, pl, req, margin, max_seg, history, history_cap, res);
    while (err == AMR_MORE) {
        err = amr_mission_path_step(&j, pl, UINT32_MAX, NULL);
    }
    *plan_c = j.plan_c;
    *traj_c = j.traj_c;
    return err;
}

/* Whether every segment of xy[0..n) is free at c; *bad the first point
 * of the first that is not. */
static bool polyline_free(const amr_map_t *map, const float *xy, uint32_t n, float c, uint32_t *bad)
{
    for (uint32_t i = 0; i + 1 < n; ++i) {
        if (!amr_segment_free(map, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3], c)) {
            *bad = i;
            return false;
        }
    }
    return true;
}

amr_err_t amr_mission_set_path(amr_mission_t *m, const float *xy, uint32_t n, uint32_t *bad)
{
    uint32_t none = 0;
    bad = bad != NULL ? bad : &none;
    *bad = 0;
    if (m == NULL || xy == NULL || n < 2) {
        return AMR_ERR_ARG;
    }
    if (n > AMR_TRAJ_MAX_POINTS) {
        *bad = n;
        return AMR_ERR_CAPACITY;
    }
    for (uint32_t i = 0; i < n; ++i) {
        if (!amr_isfinitef(xy[2 * i]) || !amr_isfinitef(xy[2 * i + 1])) {
            *bad = i;
            return AMR_ERR_ARG;
        }
        if (i > 0 && xy[2 * i] == xy[2 * i - 2] && xy[2 * i + 1] == xy[2 * i - 1]) {
            *bad = i; /* a repeated point: a segment of no direction */
            return AMR_ERR_ARG;
        }
    }
    if (!polyline_free(m->cfg.plan.map, xy, n, m->cfg.plan.clearance, bad)) {
        return AMR_ERR_BLOCKED;
    }
    if (m->state == AMR_MISSION_TRACK) {
        return AMR_ERR_STATE;
    }
    if (m->state == AMR_MISSION_PLAN) {
        amr_plan_cancel(&m->planner); /* its path memory is the given path's */
        m->plan_phase = AMR_MISSION_PLAN_NONE;
        m->goal[0] = xy[2 * n - 2]; /* in place of the plan not yet made */
        m->goal[1] = xy[2 * n - 1];
    } else {
        amr_err_t err = amr_mission_set_goal(m, xy[2 * n - 2], xy[2 * n - 1]);
        if (err != AMR_OK) {
            return err;
        }
    }
    float *buf = m->planner.path_a; /* the planner's, free until it plans */
    for (uint32_t i = 0; i < 2 * n; ++i) {
        buf[i] = xy[i];
    }
    amr_plan_result_t *r = &m->plan;
    *r = (amr_plan_result_t){0};
    r->success = true;
    r->path = buf;
    r->n_points = n;
    r->length = amr_polyline_length(buf, n);
    r->best_cost = r->length;
    m->path_given = true;
    return AMR_OK;
}

amr_err_t amr_mission_given_path(amr_mission_t *m, float x, float y, float *traj_c)
{
    const amr_mission_config_t *cfg = &m->cfg;
    float *buf = m->planner.path_a;
    uint32_t bad = 0, n = m->plan.n_points;
    m->path_given = false;
    if (m->plan.path != buf || n < 2 ||
        amr_distf(x, y, buf[0], buf[1]) > cfg->goal_tolerance) {
        return AMR_ERR_ARG; /* the path does not start where the robot is */
    }
    buf[0] = x;
    buf[1] = y;
    if (!polyline_free(cfg->plan.map, buf, n, cfg->plan.clearance, &bad)) {
        return AMR_ERR_BLOCKED;
    }
    m->plan.length = amr_polyline_length(buf, n);
    /* the fillets at clearance + margin, as for a planned path, where the
     * path keeps it */
    float cm = cfg->plan.clearance + cfg->tracking_margin;
    *traj_c = polyline_free(cfg->plan.map, buf, n, cm, &bad) ? cm : cfg->plan.clearance;
    return AMR_OK;
}
