/* Planning in slices (issue 15 item 6; docs/architecture.md, "Planning in
 * slices"): amr_plan_begin / amr_plan_step give amr_plan's answer bit for
 * bit whatever the budget, for several algorithms, modes and seeds; a
 * slice never takes more units than its budget unless it is one step; the
 * mission keeps commanding the motors every period while it plans, and
 * its edge cases (a map change while planning, no path after several
 * slices, a path beyond the trajectory's capacity, a path given while
 * planning, a goal where the robot stands, a replan asked for). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "amr/mission.h"
#include "amr/planner.h"
#include "amr_check.h"
#include "plan_request.h"
#include "hal_host.h"
#include "map_load.h"

static amr_planner_t g_one, g_sliced;
static amr_mission_t g_m;
static hal_ctx_t g_hal;
static float g_hist_a[256], g_hist_b[256];

#define MW 100
#define MH 80
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];

/* 10 x 8 m, a wall at x in [4.5, 5.5) from y = 0 to 6 m. */
static void wall_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
    for (int cy = 0; cy < 60; ++cy)
        for (int cx = 45; cx < 55; ++cx) amr_map_set(m, cx, cy, true);
}

/* Everything of a result but the path pointer, and the path's floats. */
static void same_result(const amr_plan_result_t *a, const amr_plan_result_t *b, const char *what)
{
    ck_assert_msg(a->success == b->success && a->n_points == b->n_points &&
                      memcmp(&a->length, &b->length, sizeof a->length) == 0 &&
                      memcmp(&a->best_cost, &b->best_cost, sizeof a->best_cost) == 0 &&
                      a->best_iteration == b->best_iteration && a->iterations == b->iterations &&
                      a->evaluations == b->evaluations && a->search_checks == b->search_checks &&
                      a->waypoints == b->waypoints && a->proof == b->proof &&
                      a->seed_kind == b->seed_kind && a->corridor == b->corridor &&
                      memcmp(&a->seed_length, &b->seed_length, sizeof a->seed_length) == 0 &&
                      a->cap_kind == b->cap_kind && a->cap_limit == b->cap_limit &&
                      a->cap_need == b->cap_need,
                  "%s: results differ (n %u/%u, evaluations %u/%u)", what, a->n_points,
                  b->n_points, a->evaluations, b->evaluations);
    if (a->n_points > 0 && a->path != NULL && b->path != NULL) {
        ck_assert_msg(memcmp(a->path, b->path, sizeof(float) * 2u * a->n_points) == 0,
                      "%s: paths differ", what);
    }
}

/* req planned at once and in slices of each budget: the same answer,
 * bit for bit (result, path, history); every slice within its budget or a
 * single step; the units add up. Returns the slices of the smallest budget. */
static uint32_t check_sliced(const amr_plan_request_t *req, const char *what)
{
    static const uint32_t budgets[] = {1u, 37u, 500u, 2000u, UINT32_MAX};
    amr_plan_result_t a, b;
    memset(g_hist_a, 0, sizeof g_hist_a);
    amr_err_t ea = amr_plan(&g_one, req, g_hist_a, 256, &a);
    uint32_t slices_min = 0;
    for (unsigned k = 0; k < sizeof budgets / sizeof budgets[0]; ++k) {
        memset(g_hist_b, 0, sizeof g_hist_b);
        amr_err_t eb = amr_plan_begin(&g_sliced, req, g_hist_b, 256, &b);
        uint32_t slices = 0, units = 0;
        while (eb == AMR_MORE) {
            ck_assert(amr_plan_pending(&g_sliced));
            uint32_t used = 0, steps0 = g_sliced.job.steps;
            eb = amr_plan_step(&g_sliced, budgets[k], &used);
            ck_assert_msg(used <= budgets[k] || g_sliced.job.steps - steps0 == 1u,
                          "%s: a slice of %u units over its budget %u in %u steps", what, used,
                          budgets[k], g_sliced.job.steps - steps0);
            ck_assert_uint_gt(used, 0);
            units += used;
            ++slices;
        }
        ck_assert(!amr_plan_pending(&g_sliced));
        ck_assert_msg(ea == eb, "%s, budget %u: %d at once, %d in slices", what, budgets[k], ea, eb);
        ck_assert_uint_eq(units, g_sliced.job.units);
        same_result(&a, &b, what);
        ck_assert_msg(memcmp(g_hist_a, g_hist_b, sizeof g_hist_a) == 0, "%s: history differs", what);
        if (k == 0) slices_min = slices;
    }
    return slices_min;
}

static amr_plan_request_t request(const amr_map_t *m, float sx, float sy, float gx, float gy,
                                  float c, amr_algo_t algo, uint32_t seed)
{
    amr_plan_request_t r = plan_request(m, sx, sy, gx, gy, c);
    r.algo = algo;
    r.seed = seed;
    return r;
}

START_TEST(sliced_plan_is_the_one_shot_plan)
{
    amr_host_map_t hm;
    char msg[256];
    ck_assert_int_eq(amr_host_map_load(AMR_SOURCE_DIR "/maps/case_a.yaml", &hm, msg, sizeof msg), AMR_OK);
    static const amr_algo_t algos[] = {AMR_ALGO_PSO, AMR_ALGO_CPSO, AMR_ALGO_MCPSO, AMR_ALGO_FA,
                                       AMR_ALGO_HFAMCPSO, AMR_ALGO_GA};
    for (unsigned i = 0; i < sizeof algos / sizeof algos[0]; ++i) {
        for (uint32_t seed = 1; seed <= 2; ++seed) {
            amr_plan_request_t r = request(&hm.map, 0.75f, 7.5f, 4.7f, 3.0f, 0.15f, algos[i], seed);
            char what[64];
            snprintf(what, sizeof what, "case_a default %s seed %u", amr_algo_name(algos[i]), seed);
            ck_assert_uint_gt(check_sliced(&r, what), 5u); /* the pipeline's steps */
            r.polish = true; /* the swarm runs: a slice per iteration at budget 1 */
            r.iterations = 30;
            snprintf(what, sizeof what, "case_a polish %s seed %u", amr_algo_name(algos[i]), seed);
            ck_assert_uint_gt(check_sliced(&r, what), 30u);
            if (algos[i] != AMR_ALGO_GA) {
                r.polish = false;
                r.paper = true;
                r.particles = 20;
                snprintf(what, sizeof what, "case_a paper %s seed %u", amr_algo_name(algos[i]), seed);
                ck_assert_uint_eq(check_sliced(&r, what), 31u); /* init + 30 iterations */
            }
        }
    }
    amr_host_map_free(&hm);
}
END_TEST

/* The flood's slices (the maze: the lattice loses the corridor), its proof
 * of no path, a blocked start, a request error, the straight line. */
START_TEST(sliced_flood_proof_and_errors)
{
    amr_host_map_t hm;
    char msg[256];
    ck_assert_int_eq(amr_host_map_load(AMR_SOURCE_DIR "/maps/fallback_maze.yaml", &hm, msg, sizeof msg),
                     AMR_OK);
    amr_plan_request_t r = request(&hm.map, 0.35f, 0.35f, 1.15f, 4.15f, 0.0f, AMR_ALGO_HFAMCPSO, 1);
    check_sliced(&r, "maze flood");
    r.goal[0] = 2.15f; /* walled off: proved not connected */
    r.goal[1] = 3.15f;
    amr_plan_result_t out;
    ck_assert_int_eq(amr_plan(&g_one, &r, NULL, 0, &out), AMR_ERR_NO_PATH);
    ck_assert_int_eq(out.proof, AMR_PROOF_NOT_CONNECTED);
    ck_assert_uint_gt(check_sliced(&r, "maze not connected"), 3u);
    r.clearance = 0.3f; /* the start inside the clearance: at once */
    ck_assert_int_eq(amr_plan_begin(&g_sliced, &r, NULL, 0, &out), AMR_ERR_BLOCKED);
    ck_assert(!amr_plan_pending(&g_sliced));
    ck_assert_int_eq(amr_plan_step(&g_sliced, 100, NULL), AMR_ERR_STATE);
    check_sliced(&r, "maze blocked");
    r.clearance = 0.0f;
    r.particles = 1; /* bad request */
    ck_assert_int_eq(amr_plan_begin(&g_sliced, &r, NULL, 0, &out), AMR_ERR_ARG);
    ck_assert_int_eq(amr_plan_begin(NULL, &r, NULL, 0, &out), AMR_ERR_ARG);
    ck_assert_int_eq(amr_plan_step(NULL, 1, NULL), AMR_ERR_ARG);
    amr_host_map_free(&hm);
    amr_map_t m;
    wall_map(&m);
    r = request(&m, 1.0f, 7.0f, 9.0f, 7.0f, 0.15f, AMR_ALGO_HFAMCPSO, 1); /* the line is free */
    ck_assert_uint_eq(check_sliced(&r, "straight line"), 2u);
    r = request(&m, 2.0f, 2.0f, 8.0f, 2.0f, 0.15f, AMR_ALGO_HFAMCPSO, 3);
    check_sliced(&r, "wall");
    /* begun and abandoned: the next plan is unaffected */
    ck_assert_int_eq(amr_plan_begin(&g_sliced, &r, NULL, 0, &out), AMR_MORE);
    ck_assert_int_eq(amr_plan_step(&g_sliced, 1, NULL), AMR_MORE);
    amr_plan_cancel(&g_sliced);
    ck_assert(!amr_plan_pending(&g_sliced));
    ck_assert_int_eq(amr_plan_step(&g_sliced, 1, NULL), AMR_ERR_STATE);
    check_sliced(&r, "wall after a cancel");
}
END_TEST

/* The tracking margin's tries in slices give amr_mission_plan_path's
 * answer, including where the first try finds no path. */
START_TEST(mission_path_sliced_is_plan_path)
{
    amr_map_t m;
    wall_map(&m);
    const float starts[][2] = {{2.0f, 2.0f}, {0.18f, 0.3f}};
    for (unsigned i = 0; i < 2; ++i) {
        amr_plan_request_t r = request(&m, starts[i][0], starts[i][1], 8.0f, 2.0f, 0.15f,
                                       AMR_ALGO_HFAMCPSO, 1);
        amr_plan_result_t a, b;
        float pa, ta;
        amr_err_t ea = amr_mission_plan_path(&g_one, &r, 0.05f, 0.25f, NULL, 0, &a, &pa, &ta);
        amr_path_job_t j;
        amr_err_t eb = amr_mission_path_begin(&j, &g_sliced, &r, 0.05f, 0.25f, NULL, 0, &b);
        uint32_t slices = 0;
        while (eb == AMR_MORE) {
            eb = amr_mission_path_step(&j, &g_sliced, 1, NULL);
            ++slices;
        }
        ck_assert_int_eq(ea, eb);
        ck_assert(memcmp(&pa, &j.plan_c, sizeof pa) == 0 && memcmp(&ta, &j.traj_c, sizeof ta) == 0);
        same_result(&a, &b, "mission path");
        ck_assert_uint_gt(slices, 1u);
    }
    /* the second start is within c + margin of the border: the last try */
    ck_assert_float_eq(g_one.job.req.clearance, 0.15f);
    ck_assert_float_eq(g_sliced.job.req.clearance, 0.15f);
}
END_TEST

/* --- the mission ------------------------------------------------------- */

typedef struct {
    amr_mission_state_t st;
    uint32_t ticks, plan_periods, commands_missing, replans;
    float final_error;
} run_t;

/* A mission from (sx, sy) to (gx, gy) on m with plan_units (UINT32_MAX:
 * the default); per step, whether a step in PLAN commanded the motors;
 * before step ask_at (0: never) a replan is asked for (it brakes to rest
 * first), before the first step from change_at on (0: never) that has a
 * plan in progress the map is reported changed. */
static run_t run_mission(const amr_map_t *m, float sx, float sy, float gx, float gy, float c,
                         uint32_t plan_units, uint32_t ask_at, uint32_t change_at)
{
    ck_assert_int_eq(hal_host_init(&g_hal, sx, sy, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 3000), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, m);
    cfg.plan.clearance = c;
    if (plan_units != UINT32_MAX) cfg.plan_units = plan_units;
    ck_assert_int_eq(amr_mission_init(&g_m, &g_hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_replan(&g_m), AMR_ERR_STATE); /* not tracking */
    ck_assert_int_eq(amr_mission_set_goal(&g_m, gx, gy), AMR_OK);
    run_t r = {AMR_MISSION_PLAN, 0, 0, 0, 0, 0.0f};
    for (uint32_t step = 1; step < 3000; ++step) {
        if (step == ask_at) (void)amr_mission_replan(&g_m);
        if (change_at > 0 && step >= change_at && g_m.state == AMR_MISSION_PLAN &&
            g_m.plan_phase == AMR_MISSION_PLAN_PATH) {
            hal_host_map_changed(&g_hal); /* once, while a plan is in progress */
            change_at = 0;
        }
        amr_mission_state_t before = g_m.state;
        uint32_t calls = g_hal.motor_calls;
        r.st = amr_mission_step(&g_m);
        if (before == AMR_MISSION_PLAN && g_hal.motor_calls == calls) r.commands_missing++;
        if (r.st != AMR_MISSION_PLAN && r.st != AMR_MISSION_TRACK) break;
        ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    }
    r.ticks = (uint32_t)g_hal.ticks;
    r.plan_periods = g_m.plan_periods;
    r.replans = g_m.replans;
    r.final_error = hypotf(g_hal.pose.x - gx, g_hal.pose.y - gy);
    return r;
}

/* Sliced, the robot holds (a command every period) while it plans, then
 * drives the same path as the one-period plan: it arrives later by the
 * extra planning periods, no more. */
START_TEST(mission_commands_every_period_while_planning)
{
    amr_map_t m;
    wall_map(&m);
    run_t once = run_mission(&m, 2.0f, 2.0f, 8.0f, 2.0f, 0.15f, 0u, 0, 0);
    float path[2 * AMR_TRAJ_MAX_POINTS];
    uint32_t n = g_m.plan.n_points;
    memcpy(path, g_m.plan.path, sizeof(float) * 2u * n);
    run_t sliced = run_mission(&m, 2.0f, 2.0f, 8.0f, 2.0f, 0.15f, UINT32_MAX, 0, 0);
    ck_assert_int_eq(once.st, AMR_MISSION_ARRIVED);
    ck_assert_int_eq(sliced.st, AMR_MISSION_ARRIVED);
    ck_assert_uint_eq(once.plan_periods, 1);
    ck_assert_uint_gt(sliced.plan_periods, 3);
    ck_assert_uint_eq(sliced.commands_missing, 0);
    ck_assert_uint_eq(once.commands_missing, 0);
    ck_assert_uint_eq(g_m.plan.n_points, n);
    ck_assert(memcmp(path, g_m.plan.path, sizeof(float) * 2u * n) == 0);
    ck_assert_uint_eq(sliced.ticks - once.ticks, sliced.plan_periods - once.plan_periods);
    ck_assert(memcmp(&once.final_error, &sliced.final_error, sizeof once.final_error) == 0);
}
END_TEST

/* A replan asked for while tracking, then a map change while it plans:
 * the plan begins again (plan_restarts), commands never stop, arrives. */
START_TEST(mission_replan_and_map_change_while_planning)
{
    amr_map_t m;
    wall_map(&m);
    run_t r = run_mission(&m, 2.0f, 2.0f, 8.0f, 2.0f, 0.15f, UINT32_MAX, 30, 33);
    ck_assert_int_eq(r.st, AMR_MISSION_ARRIVED);
    ck_assert_uint_eq(r.replans, 1);
    ck_assert_uint_eq(g_m.plan_restarts, 1);
    ck_assert_uint_eq(r.commands_missing, 0);
    ck_assert_float_le(r.final_error, 0.02f);
    run_t a = run_mission(&m, 2.0f, 2.0f, 8.0f, 2.0f, 0.15f, UINT32_MAX, 30, 0);
    ck_assert_uint_eq(g_m.plan_restarts, 0);
    ck_assert_uint_gt(r.plan_periods, a.plan_periods); /* the restart's periods */
}
END_TEST

/* No path, found only after several slices (the flood's proof), and a path
 * beyond the trajectory's capacity: FAULT, having held every period. */
START_TEST(mission_no_path_and_capacity_after_slices)
{
    amr_host_map_t hm;
    char msg[256];
    ck_assert_int_eq(amr_host_map_load(AMR_SOURCE_DIR "/maps/fallback_maze.yaml", &hm, msg, sizeof msg),
                     AMR_OK);
    run_t r = run_mission(&hm.map, 0.35f, 0.35f, 2.15f, 3.15f, 0.0f, UINT32_MAX, 0, 0);
    ck_assert_int_eq(r.st, AMR_MISSION_FAULT);
    ck_assert_int_eq(g_m.fault, AMR_ERR_NO_PATH);
    ck_assert_uint_gt(r.plan_periods, 3);
    ck_assert_uint_eq(r.commands_missing, 0);
    r = run_mission(&hm.map, 0.15f, 6.15f, 1.15f, 4.15f, 0.0f, UINT32_MAX, 0, 0);
    ck_assert_int_eq(r.st, AMR_MISSION_FAULT);
    ck_assert_int_eq(g_m.fault, AMR_ERR_CAPACITY);
    ck_assert_uint_gt(r.plan_periods, 1);
    ck_assert_uint_eq(r.commands_missing, 0);
    amr_host_map_free(&hm);
}
END_TEST

/* A path given while a plan is in progress replaces it; a goal where the
 * robot stands arrives. */
START_TEST(mission_given_path_while_planning_and_goal_here)
{
    amr_map_t m;
    wall_map(&m);
    ck_assert_int_eq(hal_host_init(&g_hal, 2.0f, 2.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 3000), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    ck_assert_int_eq(amr_mission_init(&g_m, &g_hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 8.0f, 2.0f), AMR_OK);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_PLAN);
    ck_assert(amr_plan_pending(&g_m.planner));
    const float xy[] = {2.0f, 2.0f, 2.0f, 7.0f, 8.0f, 7.0f, 8.0f, 2.0f};
    ck_assert_int_eq(amr_mission_set_path(&g_m, xy, 4, NULL), AMR_OK);
    ck_assert(!amr_plan_pending(&g_m.planner));
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_TRACK); /* built at once */
    ck_assert_uint_eq(g_m.plan.n_points, 4);
    ck_assert_float_eq(g_m.plan.path[3], 7.0f);
    run_t r = run_mission(&m, 2.0f, 2.0f, 2.0f, 2.0f, 0.15f, UINT32_MAX, 0, 0);
    ck_assert_int_eq(r.st, AMR_MISSION_ARRIVED);
    ck_assert_uint_eq(r.commands_missing, 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("slices");
    TCase *tp = tcase_create("planner");
    tcase_set_timeout(tp, 120);
    tcase_add_test(tp, sliced_plan_is_the_one_shot_plan);
    tcase_add_test(tp, sliced_flood_proof_and_errors);
    tcase_add_test(tp, mission_path_sliced_is_plan_path);
    suite_add_tcase(s, tp);
    TCase *tm = tcase_create("mission");
    tcase_set_timeout(tm, 120);
    tcase_add_test(tm, mission_commands_every_period_while_planning);
    tcase_add_test(tm, mission_replan_and_map_change_while_planning);
    tcase_add_test(tm, mission_no_path_and_capacity_after_slices);
    tcase_add_test(tm, mission_given_path_while_planning_and_goal_here);
    suite_add_tcase(s, tm);
    return s;
}

AMR_CHECK_MAIN(suite)
