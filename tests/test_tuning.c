/* The named parameters (amr_tuning_t, `--set`): one test per parameter,
 * each failing when the parameter is ignored. References are the
 * equations written out by hand in double (Eqs. 7, 13, 14, 18, 21 and
 * the penalty), with the random numbers, where a step draws any, taken
 * from a second generator seeded like the swarm's and advanced past the
 * draws of the initialisation. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "amr/planner.h"
#include "amr/rng.h"
#include "amr/swarm.h"
#include "amr_check.h"

#define MW 100
#define MH 80
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_map_t g_map;
static amr_problem_t g_prob;
static amr_swarm_t g_sw;

/* 10 x 8 m at 0.1 m, start (1, 1), goal (9, 7), K = 1, c = 0: the bounds
 * are [0, 10] x [0, 8], the FA / hybrid distance scale 10 m. */
static void setup(bool wall)
{
    ck_assert_int_eq(amr_map_init(&g_map, MW, MH, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
    for (int cy = 0; wall && cy < 60; ++cy)
        for (int cx = 45; cx < 55; ++cx) amr_map_set(&g_map, cx, cy, true);
    memset(&g_prob, 0, sizeof g_prob);
    g_prob.map = &g_map;
    g_prob.start[0] = g_prob.start[1] = 1.0f;
    g_prob.goal[0] = 9.0f;
    g_prob.goal[1] = 7.0f;
    g_prob.waypoints = 1;
}

/* ours, then the swarm's params for algo with t over them */
static amr_swarm_params_t params(amr_algo_t algo, const amr_tuning_t *t)
{
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, algo);
    amr_swarm_params_tune(&p, t);
    p.particles = 2;
    p.iterations = 10;
    return p;
}

/* Two particles by hand: 0 at (3, 6), 1 at g; pbest = x, v = 0, gbest = g. */
static void start2(const amr_swarm_params_t *p, float gx, float gy)
{
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, p, NULL, 0), AMR_OK);
    const float xy[2][2] = {{3.0f, 6.0f}, {gx, gy}};
    for (int i = 0; i < 2; ++i) {
        memcpy(g_sw.x[i], xy[i], sizeof xy[i]);
        memcpy(g_sw.pbest[i], xy[i], sizeof xy[i]);
        g_sw.cost[i] = g_sw.pcost[i] = amr_path_cost(&g_prob, g_sw.x[i], 1, NULL);
        g_sw.v[i][0] = g_sw.v[i][1] = 0.0f;
    }
    ck_assert(g_sw.cost[1] < g_sw.cost[0]);
    g_sw.gcost = g_sw.cost[1];
    memcpy(g_sw.gbest, xy[1], sizeof xy[1]);
}

static amr_tuning_t ours(void)
{
    amr_tuning_t t;
    amr_tuning_default(&t, false);
    t.r1 = t.r2 = 0.9f; /* the text's fixed value: no draws in Eq. 13 */
    return t;
}

/* vmax: v = 1.8 (gbest - x) = (3.6, -3.6); 0.2 clamps to (2, 1.6). */
START_TEST(vmax_clamps_or_not)
{
    setup(false);
    const float fr[] = {0.0f, 0.2f, 0.1f};
    const double want[][2] = {{6.6, 2.4}, {5.0, 4.4}, {4.0, 5.2}};
    for (int i = 0; i < 3; ++i) {
        amr_tuning_t t = ours();
        t.vmax = fr[i];
        amr_swarm_params_t p = params(AMR_ALGO_PSO, &t);
        start2(&p, 5.0f, 4.0f);
        amr_swarm_step(&g_sw);
        ck_assert_double_eq_tol(g_sw.x[0][0], want[i][0], 1e-5);
        ck_assert_double_eq_tol(g_sw.x[0][1], want[i][1], 1e-5);
    }
}
END_TEST

/* walls: v = 1.8 ((9, 7.9) - (3, 6)) = (10.8, 3.42) leaves [0, 10] x [0, 8]. */
START_TEST(walls_stop_clamp_none)
{
    setup(false);
    const uint8_t w[] = {AMR_WALLS_STOP, AMR_WALLS_CLAMP, AMR_WALLS_NONE};
    const double want_x[][2] = {{10.0, 8.0}, {10.0, 8.0}, {13.8, 9.42}};
    const double want_v[][2] = {{0.0, 0.0}, {10.8, 3.42}, {10.8, 3.42}};
    for (int i = 0; i < 3; ++i) {
        amr_tuning_t t = ours();
        t.vmax = 0.0f;
        t.walls = w[i];
        amr_swarm_params_t p = params(AMR_ALGO_PSO, &t);
        start2(&p, 9.0f, 7.9f);
        amr_swarm_step(&g_sw);
        for (int d = 0; d < 2; ++d) {
            ck_assert_double_eq_tol(g_sw.x[0][d], want_x[i][d], 1e-5);
            ck_assert_double_eq_tol(g_sw.v[0][d], want_v[i][d], 1e-5);
        }
    }
}
END_TEST

/* r1 and r2 separately: pbest (4, 6), gbest (5, 4), no clamp:
 * v = 2 r1 (1, 0) + 2 r2 (2, -2). */
START_TEST(r1_r2_fixed_each)
{
    setup(false);
    const float r[][2] = {{0.5f, 0.25f}, {0.25f, 0.5f}};
    for (int i = 0; i < 2; ++i) {
        amr_tuning_t t = ours();
        t.vmax = 0.0f;
        t.r1 = r[i][0];
        t.r2 = r[i][1];
        amr_swarm_params_t p = params(AMR_ALGO_PSO, &t);
        start2(&p, 5.0f, 4.0f);
        g_sw.pbest[0][0] = 4.0f;
        amr_swarm_step(&g_sw);
        ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + 2.0 * r[i][0] + 4.0 * r[i][1], 1e-5);
        ck_assert_double_eq_tol(g_sw.x[0][1], 6.0 - 4.0 * r[i][1], 1e-5);
    }
    /* uniform: the draws of a generator seeded like the swarm's */
    amr_tuning_t t = ours();
    t.vmax = 0.0f;
    t.r1 = t.r2 = -1.0f;
    amr_swarm_params_t p = params(AMR_ALGO_PSO, &t);
    start2(&p, 5.0f, 4.0f);
    g_sw.pbest[0][0] = 4.0f;
    amr_rng_t rng;
    amr_rng_seed(&rng, p.seed);
    for (int i = 0; i < 4; ++i) (void)amr_rng_uniform(&rng); /* the initialisation */
    double u[4];
    for (int i = 0; i < 4; ++i) u[i] = amr_rng_uniform(&rng); /* r1, r2 of x, then of y */
    amr_swarm_step(&g_sw);
    ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + 2.0 * u[0] * 1.0 + 2.0 * u[1] * 2.0, 1e-5);
    ck_assert_double_eq_tol(g_sw.x[0][1], 6.0 + 2.0 * u[3] * -2.0, 1e-5);
}
END_TEST

/* FA one step with firefly 1 brighter: x0 + beta s (x1 - x0) + alpha eps
 * unit, s = 1 (corrected) or -1 (Eq. 18 printed), eps from the replica. */
static void fa_check(const amr_tuning_t *t, double unit_x, double unit_y, double s)
{
    amr_swarm_params_t p = params(AMR_ALGO_FA, t);
    start2(&p, 5.0f, 4.0f);
    amr_rng_t rng;
    amr_rng_seed(&rng, p.seed);
    for (int i = 0; i < 4; ++i) (void)amr_rng_uniform(&rng);
    double e0 = amr_rng_uniform(&rng) - 0.5, e1 = amr_rng_uniform(&rng) - 0.5;
    amr_swarm_step(&g_sw);
    double beta = 2.0 * exp(-0.08), a = t->alpha;
    ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + beta * s * 2.0 + a * e0 * unit_x, 1e-5);
    ck_assert_double_eq_tol(g_sw.x[0][1], 6.0 - beta * s * 2.0 + a * e1 * unit_y, 1e-5);
}

START_TEST(alpha_and_alpha_scale_move_the_random_step)
{
    setup(false);
    amr_tuning_t t = ours();
    t.walls = AMR_WALLS_NONE;
    const float alphas[] = {0.0f, 0.5f, 1.0f};
    for (int i = 0; i < 3; ++i) {
        t.alpha = alphas[i];
        t.alpha_scale = 0.0f; /* range: 10 m in x, 8 m in y */
        fa_check(&t, 10.0, 8.0, 1.0);
        t.alpha_scale = 1.0f; /* metres */
        fa_check(&t, 1.0, 1.0, 1.0);
        t.alpha_scale = 0.01f; /* the paper's centimetres */
        fa_check(&t, 0.01, 0.01, 1.0);
    }
}
END_TEST

START_TEST(eq18_printed_moves_away)
{
    setup(false);
    amr_tuning_t t = ours();
    t.walls = AMR_WALLS_NONE;
    t.alpha = 0.0f;
    fa_check(&t, 1.0, 1.0, 1.0);
    t.printed = AMR_PRINTED_EQ18;
    fa_check(&t, 1.0, 1.0, -1.0);
}
END_TEST

/* alpha after T_max steps: alpha alpha_final (geometric), or alpha. */
START_TEST(alpha_final_schedule)
{
    setup(false);
    const float fin[] = {1.0f, 0.5f, 1e-4f / 0.9f};
    for (int i = 0; i < 3; ++i) {
        amr_tuning_t t = ours();
        t.alpha_final = fin[i];
        amr_swarm_params_t p = params(AMR_ALGO_HFAMCPSO, &t);
        ck_assert_int_eq(amr_swarm_run(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
        if (fin[i] == 1.0f) {
            ck_assert(g_sw.alpha == 0.5f); /* constant, exactly */
        } else {
            ck_assert_double_eq_tol(g_sw.alpha / (0.5 * fin[i]), 1.0, 1e-4);
        }
    }
}
END_TEST

/* Eq. 7: corrected Z(k+1) = 4 Z (1 - Z); printed 4 Z (1 - Z(0)) = 2.8 Z. */
START_TEST(eq7_printed_grows)
{
    setup(false);
    amr_tuning_t t = ours();
    amr_swarm_params_t p = params(AMR_ALGO_PSO, &t);
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    double z = 0.3;
    for (int k = 1; k <= 5; ++k) {
        amr_swarm_step(&g_sw);
        z = 4.0 * z * (1.0 - z);
        ck_assert_double_eq_tol(g_sw.z, z, 1e-3);
    }
    t.printed = AMR_PRINTED_EQ7;
    p = params(AMR_ALGO_PSO, &t);
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    for (int k = 1; k <= 5; ++k) {
        amr_swarm_step(&g_sw);
        ck_assert_double_eq_tol(g_sw.z / (0.3 * pow(2.8, k)), 1.0, 1e-5);
    }
}
END_TEST

/* Eq. 21 at iteration 1 of 10 with pbest = x and alpha 0: W = (0.7 - 0.03)
 * Z1, C1 = (2 - 0.1) Z1, Z1 = 0.84, damping e^(-(2/10)^2). Corrected:
 * x + W 0 + C1 e (g - x); printed: W x + C1 e (g - x), v stays 0. */
START_TEST(eq21_printed_is_the_position_form)
{
    setup(false);
    amr_tuning_t t = ours();
    t.alpha = 0.0f;
    t.vmax = 0.0f;
    const double w = 0.67 * 0.84, c1 = 1.9 * 0.84, e = exp(-0.04);
    const double x0[2] = {3.0, 6.0}, g[2] = {5.0, 4.0};
    for (int printed = 0; printed < 2; ++printed) {
        t.printed = printed ? AMR_PRINTED_EQ21 : 0;
        amr_swarm_params_t p = params(AMR_ALGO_HFAMCPSO, &t);
        start2(&p, 5.0f, 4.0f);
        amr_swarm_step(&g_sw);
        for (int d = 0; d < 2; ++d) {
            double pull = c1 * e * (g[d] - x0[d]);
            ck_assert_double_eq_tol(g_sw.x[0][d], printed ? w * x0[d] + pull : x0[d] + pull, 1e-5);
            ck_assert_double_eq_tol(g_sw.v[0][d], printed ? 0.0 : pull, 1e-5);
        }
    }
}
END_TEST

/* The penalty: len + bad (W + H) w_seg + viol res w_cell. */
START_TEST(penalty_weights)
{
    setup(true);
    const float wp[2] = {5.0f, 2.0f}; /* inside the wall: both segments collide */
    amr_cost_terms_t terms;
    float plain = amr_path_cost(&g_prob, wp, 1, &terms);
    ck_assert_uint_eq(terms.bad_segments, 2);
    ck_assert_uint_gt(terms.violations, 2);
    const float ws[][2] = {{1.0f, 1.0f}, {3.0f, 7.0f}, {0.0f, 20.0f}, {0.05f, 0.0f}, {0.0f, 0.0f}};
    for (unsigned i = 0; i < sizeof ws / sizeof ws[0]; ++i) {
        amr_penalty_t pen = {ws[i][0], ws[i][1]};
        g_prob.penalty = &pen;
        double want = terms.length + terms.bad_segments * 18.0 * ws[i][0] +
                      terms.violations * 0.1 * ws[i][1];
        ck_assert_double_eq_tol(amr_path_cost(&g_prob, wp, 1, NULL), want, 1e-4 * want);
        ck_assert_double_eq_tol(amr_path_cost_below(&g_prob, wp, 1, INFINITY), want, 1e-4 * want);
        if (i == 0) {
            ck_assert(amr_path_cost(&g_prob, wp, 1, NULL) == plain); /* weights 1: the same bits */
        }
    }
    g_prob.penalty = NULL;
}
END_TEST

/* amr_plan: a tuning given, the paper's defaults given explicitly and no
 * tuning in paper mode are the same plan; a bad tuning is AMR_ERR_ARG. */
START_TEST(plan_takes_the_tuning)
{
    static amr_planner_t pl;
    setup(true);
    amr_plan_request_t req;
    memset(&req, 0, sizeof req);
    req.map = &g_map;
    req.start[0] = 2.0f;
    req.start[1] = 2.0f;
    req.goal[0] = 8.0f;
    req.goal[1] = 2.0f;
    req.paper = true;
    req.particles = 10;
    req.iterations = 20;
    amr_plan_result_t a, b, c;
    amr_plan(&pl, &req, NULL, 0, &a);
    float len_a = a.best_cost;
    amr_tuning_t t;
    amr_tuning_default(&t, true);
    req.tuning = &t;
    amr_plan(&pl, &req, NULL, 0, &b);
    ck_assert(b.best_cost == len_a);
    t.vmax = 0.2f;
    t.walls = AMR_WALLS_STOP;
    amr_plan(&pl, &req, NULL, 0, &c);
    ck_assert(c.best_cost != len_a);
    t.walls = 7;
    ck_assert_int_eq(amr_plan(&pl, &req, NULL, 0, &c), AMR_ERR_ARG);
    t.walls = AMR_WALLS_STOP;
    t.r1 = 1.5f;
    ck_assert_int_eq(amr_plan(&pl, &req, NULL, 0, &c), AMR_ERR_ARG);
    t.r1 = -1.0f;
    t.penalty.cell = NAN;
    ck_assert_int_eq(amr_plan(&pl, &req, NULL, 0, &c), AMR_ERR_ARG);
}
END_TEST

static Suite *tuning_suite(void)
{
    Suite *s = suite_create("tuning");
    TCase *tc = tcase_create("named_parameters");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, vmax_clamps_or_not);
    tcase_add_test(tc, walls_stop_clamp_none);
    tcase_add_test(tc, r1_r2_fixed_each);
    tcase_add_test(tc, alpha_and_alpha_scale_move_the_random_step);
    tcase_add_test(tc, eq18_printed_moves_away);
    tcase_add_test(tc, alpha_final_schedule);
    tcase_add_test(tc, eq7_printed_grows);
    tcase_add_test(tc, eq21_printed_is_the_position_form);
    tcase_add_test(tc, penalty_weights);
    tcase_add_test(tc, plan_takes_the_tuning);
    suite_add_tcase(s, tc);
    return s;
}

AMR_CHECK_MAIN(tuning_suite)
