/* The five optimizers, the planner pipeline, the PRNG and the float maths.
 * References: hand-derived single steps, analytic shortest paths on maps
 * simple enough to solve by hand, libm in double, and the brute-force
 * geometric reference of ref_geom.h for every path reported as a success. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"
#include "amr/planner.h"
#include "amr/rng.h"
#include "amr/swarm.h"
#include "amr_check.h"
#include "check_loop.h"
#include "ref_geom.h"

#define MW 100
#define MH 80
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_planner_t g_pl;
static amr_swarm_t g_sw;

/* 10 x 8 m at 0.1 m. */
static void empty_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
}

/* A wall at x in [4.5, 5.5] from y = 0 to y = 6 m (cells 45..54, rows 0..59):
 * the shortest path from (2, 2) to (8, 2) at clearance c goes over the top
 * corners (4.5, 6) and (5.5, 6), wrapped by arcs of radius c. */
static void wall_map(amr_map_t *m)
{
    empty_map(m);
    for (int cy = 0; cy < 60; ++cy)
        for (int cx = 45; cx < 55; ++cx) amr_map_set(m, cx, cy, true);
}

/* Analytic L* for wall_map from (2,2) to (8,2): two tangent lines to circles
 * of radius c around the corners, an arc on each, and the straight top. */
static double wall_lstar(double c)
{
    double px = 2.0, py = 2.0, qx = 4.5, qy = 6.0;
    double d = hypot(qx - px, qy - py);
    double tangent = sqrt(d * d - c * c);
    /* angle turned at the corner between the tangent direction and +x */
    double a_center = atan2(qy - py, qx - px);
    double a_tan = a_center + asin(c / d); /* tangent line passes left/above */
    double arc = c * a_tan;                /* turns from a_tan down to 0 */
    return 2.0 * (tangent + arc) + 1.0;
}

/* --- maths --- */
START_TEST(logistic_map_sequence)
{
    double z = 0.3;
    float zf = 0.3f;
    for (int i = 0; i < 8; ++i) {
        z = 4.0 * z * (1.0 - z);
        zf = amr_logistic_next(zf, 4.0f);
        ck_assert_double_eq_tol((double)zf, z, 1e-4 * (i + 1));
    }
    /* 0.84, 0.5376, 0.99434496: the first three by hand */
    zf = amr_logistic_next(0.3f, 4.0f);
    ck_assert_float_eq_tol(zf, 0.84f, 1e-6f);
    /* stalled values are nudged into (0, 1) */
    ck_assert(amr_logistic_next(0.5f, 4.0f) > 0.0f && amr_logistic_next(0.5f, 4.0f) < 1.0f);
    ck_assert(amr_logistic_next(0.75f, 4.0f) != 0.75f);
    ck_assert(amr_logistic_next(0.0f, 4.0f) > 0.0f);
}
END_TEST

START_TEST(linear_decrease_eq8)
{
    ck_assert_float_eq_tol(amr_linear_decrease(0.7f, 0.4f, 100, 0), 0.7f, 1e-7f);
    ck_assert_float_eq_tol(amr_linear_decrease(0.7f, 0.4f, 100, 50), 0.55f, 1e-6f);
    ck_assert_float_eq_tol(amr_linear_decrease(0.7f, 0.4f, 100, 100), 0.4f, 1e-6f);
    ck_assert_float_eq_tol(amr_linear_decrease(2.0f, 1.0f, 100, 25), 1.75f, 1e-6f);
}
END_TEST

START_TEST(expf_logf_against_libm)
{
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int i = -8700; i <= 8800; i += 7) {
        double x = i / 100.0;
        double ref = exp(x);
        double got = (double)amr_expf((float)x);
        LOOP_CHECK(&lc, fabs(got - exp((double)(float)x)) <= 3e-7 * ref, "expf(%g) = %.9g, libm %.9g", x,
                   got, exp((double)(float)x));
    }
    LOOP_ASSERT(&lc);
    ck_assert_float_eq(amr_expf(-200.0f), 0.0f);
    ck_assert(isinf(amr_expf(100.0f)));
    ck_assert(isnan(amr_expf(NAN)));
    for (double x = 1e-30; x < 1e30; x *= 1.37) {
        double got = (double)amr_logf((float)x), ref = log((double)(float)x);
        LOOP_CHECK(&lc, fabs(got - ref) <= 3e-7 * fmax(1.0, fabs(ref)), "logf(%g) = %.9g, libm %.9g", x, got,
                   ref);
    }
    LOOP_ASSERT(&lc);
    ck_assert(isnan(amr_logf(-1.0f)));
    ck_assert(isinf(amr_logf(0.0f)));
    ck_assert_float_eq_tol(amr_logf(1e-40f), (float)log(1e-40), 1e-4f); /* subnormal */
}
END_TEST

static uint32_t bits_of(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

/* amr_expf_batch against amr_expf bit for bit: every 1021st float of [-2, 0]
 * (the range of the vector lanes), in and out of place, then lanes out of
 * that range (NaN, -0, tiny, huge) at every position of a group of four,
 * and every length's tail. */
START_TEST(expf_batch_bit_identical)
{
    static float src[4096], dst[4096], in0[4096];
    uint32_t n = 0, checked = 0;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (uint32_t b = 0x80000000u; b <= 0xC0000000u; b += 1021u) {
        float x;
        memcpy(&x, &b, sizeof x);
        src[n++] = x;
        if (n == 4096u || b + 1021u > 0xC0000000u) {
            amr_expf_batch(dst, src, n);
            for (uint32_t i = 0; i < n; ++i) {
                const float want = amr_expf(src[i]);
                LOOP_CHECK(&lc, bits_of(dst[i]) == bits_of(want), "expf_batch(%a) = %a, want %a",
                           (double)src[i], (double)dst[i], (double)want);
            }
            memcpy(in0, src, sizeof(float) * n);
            amr_expf_batch(src, src, n); /* in place */
            for (uint32_t i = 0; i < n; ++i)
                LOOP_CHECK(&lc, bits_of(src[i]) == bits_of(dst[i]),
                           "in place expf_batch(%a) = %a, out of place %a", (double)in0[i], (double)src[i],
                           (double)dst[i]);
            checked += n;
            n = 0;
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_uint_gt(checked, 1000000u);
    const float odd[] = {NAN, -0.0f, 0.0f, 1e-30f, -1e-30f, -2.0000002f, 0.5f, -3.0f, -87.0f, -100.0f, 88.0f, 100.0f, -1.0f, -2.0f};
    for (uint32_t len = 0; len <= 13u; ++len)
        for (uint32_t k = 0; k < sizeof odd / sizeof odd[0]; ++k)
            for (uint32_t at = 0; at < len; ++at) {
                float in[13], out[13];
                for (uint32_t i = 0; i < len; ++i) in[i] = -0.01f * (float)(i + 1);
                in[at] = odd[k];
                amr_expf_batch(out, in, len);
                for (uint32_t i = 0; i < len; ++i) {
                    const float want = amr_expf(in[i]);
                    LOOP_CHECK(&lc, bits_of(out[i]) == bits_of(want),
                               "len %u, %a at %u: lane %u expf_batch(%a) = %a, want %a", len, (double)odd[k], at,
                               i, (double)in[i], (double)out[i], (double)want);
                }
            }
    LOOP_ASSERT(&lc);
}
END_TEST

START_TEST(rng_deterministic_and_uniform)
{
    amr_rng_t a, b;
    amr_rng_seed(&a, 42);
    amr_rng_seed(&b, 42);
    double sum = 0.0;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int i = 0; i < 100000; ++i) {
        float u = amr_rng_uniform(&a), ub = amr_rng_uniform(&b);
        LOOP_CHECK(&lc, u == ub, "draw %d: %a, the same seed %a", i, (double)u, (double)ub);
        LOOP_CHECK(&lc, u >= 0.0f && u < 1.0f, "draw %d: %a", i, (double)u);
        sum += u;
    }
    LOOP_ASSERT(&lc);
    ck_assert_double_eq_tol(sum / 100000.0, 0.5, 0.005);
    amr_rng_seed(&b, 43);
    ck_assert(amr_rng_u32(&a) != amr_rng_u32(&b));
}
END_TEST

/* --- the bounded cost --- */
static uint32_t g_lcg = 12345u;
static float frand(float lo, float hi)
{
    g_lcg = g_lcg * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(g_lcg >> 8) * (1.0f / 16777216.0f);
}

/* amr_path_cost_below's contract against amr_path_cost: the exact cost when
 * it is below the bound, else a value in [bound, exact]. Random paths (K 1
 * to 8) on the wall map with scattered cells, clearances 0 to 0.3 m, bounds
 * around the exact cost (equal, one ulp either side, a bad segment's
 * penalty above and below), 0, infinity and NaN (exact), with and without
 * an objective. */
START_TEST(path_cost_below_contract)
{
    amr_map_t m;
    wall_map(&m);
    for (int i = 0; i < 300; ++i) amr_map_set(&m, (int)frand(0.0f, MW), (int)frand(0.0f, MH), true);
    amr_objective_t obj;
    amr_objective_default(&obj);
    obj.w_smooth = 0.5f;
    const float clear[] = {0.0f, 0.05f, 0.15f, 0.3f};
    const float penalty = amr_map_width_m(&m) + amr_map_height_m(&m);
    uint32_t pruned = 0, exact_hits = 0;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int trial = 0; trial < 3000; ++trial) {
        amr_problem_t pr;
        memset(&pr, 0, sizeof pr);
        pr.map = &m;
        pr.clearance = clear[trial % 4];
        pr.waypoints = (uint16_t)(1 + trial % 8);
        pr.objective = trial % 5 == 4 ? &obj : NULL;
        float lo = pr.clearance + 1e-3f;
        pr.start[0] = frand(lo, 10.0f - lo);
        pr.start[1] = frand(lo, 8.0f - lo);
        pr.goal[0] = frand(lo, 10.0f - lo);
        pr.goal[1] = frand(lo, 8.0f - lo);
        float wp[16];
        for (uint16_t d = 0; d < 2u * pr.waypoints; ++d) wp[d] = frand(lo, (d & 1u) ? 8.0f - lo : 10.0f - lo);
        amr_cost_terms_t t;
        const float exact = amr_path_cost(&pr, wp, pr.waypoints, &t);
        const float exact_no_terms = amr_path_cost(&pr, wp, pr.waypoints, NULL);
        LOOP_CHECK(&lc, bits_of(exact) == bits_of(exact_no_terms),
                   "trial %d: cost %a with the terms, %a without", trial, (double)exact, (double)exact_no_terms);
        const float bounds[] = {exact, nextafterf(exact, INFINITY), nextafterf(exact, 0.0f),
                                exact - penalty, exact + penalty, exact - 0.5f * penalty,
                                t.length, 0.0f, INFINITY, NAN, frand(0.0f, exact * 1.5f)};
        for (size_t b = 0; b < sizeof bounds / sizeof bounds[0]; ++b) {
            float v = amr_path_cost_below(&pr, wp, pr.waypoints, bounds[b]);
            if (exact < bounds[b] || isnan(bounds[b])) {
                LOOP_CHECK(&lc, bits_of(v) == bits_of(exact), "trial %d bound %zu: %a, exact %a", trial, b,
                           (double)v, (double)exact);
                ++exact_hits;
            } else {
                LOOP_CHECK(&lc, v >= bounds[b] && v <= exact,
                           "trial %d bound %zu (%a): %a not in [bound, %a]", trial, b, (double)bounds[b], (double)v,
                           (double)exact);
                pruned += v != exact;
            }
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_uint_gt(pruned, 1000u); /* the early stop is exercised */
    ck_assert_uint_gt(exact_hits, 1000u);
}
END_TEST

/* Inside real runs, every evaluation of PSO, CPSO, MCPSO and HFAMCPSO
 * after the first keeps the contract against the personal best it was
 * bounded by, so the bests are exact: pcost and gcost equal amr_path_cost
 * of pbest and gbest after every step. FA's costs are exact. */
START_TEST(bounded_evaluations_keep_bests_exact)
{
    amr_map_t m;
    wall_map(&m);
    amr_problem_t pr;
    memset(&pr, 0, sizeof pr);
    pr.map = &m;
    pr.start[0] = 2.0f;
    pr.start[1] = 2.0f;
    pr.goal[0] = 8.0f;
    pr.goal[1] = 2.0f;
    pr.clearance = 0.15f;
    pr.waypoints = 4;
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, (amr_algo_t)_i);
    p.particles = 20;
    p.iterations = 40;
    ck_assert_int_eq(amr_swarm_init(&g_sw, &pr, &p, NULL, 0), AMR_OK);
    static float before[AMR_MAX_PARTICLES];
    uint32_t below = 0, above = 0;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (;;) {
        memcpy(before, g_sw.pcost, sizeof before);
        bool more = amr_swarm_step(&g_sw);
        for (uint16_t i = 0; i < p.particles; ++i) {
            float exact = amr_path_cost(&pr, g_sw.x[i], pr.waypoints, NULL);
            if (exact < before[i] || p.algo == AMR_ALGO_FA) {
                LOOP_CHECK(&lc, bits_of(g_sw.cost[i]) == bits_of(exact),
                           "%s iteration %u particle %u: cost %a, exact %a", amr_algo_name(p.algo),
                           (unsigned)g_sw.iter, (unsigned)i, (double)g_sw.cost[i], (double)exact);
                ++below;
            } else {
                LOOP_CHECK(&lc, g_sw.cost[i] >= before[i] && g_sw.cost[i] <= exact,
                           "%s iteration %u particle %u: cost %a not in [bound %a, exact %a]",
                           amr_algo_name(p.algo), (unsigned)g_sw.iter, (unsigned)i, (double)g_sw.cost[i],
                           (double)before[i], (double)exact);
                ++above;
            }
            const float pexact = amr_path_cost(&pr, g_sw.pbest[i], pr.waypoints, NULL);
            LOOP_CHECK(&lc, bits_of(g_sw.pcost[i]) == bits_of(pexact),
                       "%s iteration %u particle %u: pcost %a, exact %a", amr_algo_name(p.algo),
                       (unsigned)g_sw.iter, (unsigned)i, (double)g_sw.pcost[i], (double)pexact);
        }
        const float gexact = amr_path_cost(&pr, g_sw.gbest, pr.waypoints, NULL);
        LOOP_CHECK(&lc, bits_of(g_sw.gcost) == bits_of(gexact), "%s iteration %u: gcost %a, exact %a",
                   amr_algo_name(p.algo), (unsigned)g_sw.iter, (double)g_sw.gcost, (double)gexact);
        if (!more) break;
    }
    LOOP_ASSERT(&lc);
    ck_assert_uint_gt(below, 0u);
    if (p.algo != AMR_ALGO_FA) ck_assert_uint_gt(above, 0u);
}
END_TEST

/* --- single steps by hand --- */
static amr_problem_t g_prob;

static void setup_problem(amr_map_t *m, uint16_t k)
{
    memset(&g_prob, 0, sizeof g_prob);
    g_prob.map = m;
    g_prob.start[0] = 1.0f;
    g_prob.start[1] = 1.0f;
    g_prob.goal[0] = 9.0f;
    g_prob.goal[1] = 7.0f;
    g_prob.clearance = 0.0f;
    g_prob.waypoints = k;
}

START_TEST(pso_single_step_by_hand)
{
    amr_map_t m;
    empty_map(&m);
    setup_problem(&m, 1);
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, AMR_ALGO_PSO);
    p.particles = 2;
    p.iterations = 10;
    p.r_fixed = p.r2_fixed = 0.9f; /* the text's fixed r1 = r2 */
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    /* Place the particles by hand: particle 1 on the straight line (the
     * optimum), particle 0 off it, zero velocities. */
    g_sw.x[0][0] = 3.0f; g_sw.x[0][1] = 6.0f;
    g_sw.x[1][0] = 5.0f; g_sw.x[1][1] = 4.0f;
    for (int i = 0; i < 2; ++i) {
        g_sw.cost[i] = amr_path_cost(&g_prob, g_sw.x[i], 1, NULL);
        g_sw.pcost[i] = g_sw.cost[i];
        memcpy(g_sw.pbest[i], g_sw.x[i], sizeof(float) * 2);
        g_sw.v[i][0] = g_sw.v[i][1] = 0.0f;
    }
    g_sw.gcost = g_sw.cost[1];
    memcpy(g_sw.gbest, g_sw.x[1], sizeof(float) * 2);
    amr_swarm_step(&g_sw);
    /* v = W*0 + C*0.9*(pbest - x) + C*0.9*(gbest - x) = 1.8 * (gbest - x),
     * clamped to 0.2 * range (range x: 10, y: 8). */
    float vx = 1.8f * 2.0f, vy = 1.8f * -2.0f;
    vx = vx > 2.0f ? 2.0f : vx;
    vy = vy < -1.6f ? -1.6f : vy;
    ck_assert_float_eq_tol(g_sw.x[0][0], 3.0f + vx, 1e-6f);
    ck_assert_float_eq_tol(g_sw.x[0][1], 6.0f + vy, 1e-6f);
    ck_assert_float_eq_tol(g_sw.x[1][0], 5.0f, 1e-6f); /* the best does not move */
    ck_assert_uint_eq(g_sw.evaluations, 4);
}
END_TEST

START_TEST(fa_single_step_by_hand)
{
    amr_map_t m;
    empty_map(&m);
    setup_problem(&m, 1);
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, AMR_ALGO_FA);
    p.particles = 2;
    p.iterations = 10;
    p.alpha = 0.0f; /* no random walk: the attraction alone */
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    g_sw.x[0][0] = 3.0f; g_sw.x[0][1] = 6.0f;
    g_sw.x[1][0] = 5.0f; g_sw.x[1][1] = 4.0f;
    for (int i = 0; i < 2; ++i) g_sw.cost[i] = amr_path_cost(&g_prob, g_sw.x[i], 1, NULL);
    amr_swarm_step(&g_sw);
    /* r^2 in coordinates normalised by the larger side (10 m): (0.2^2 + 0.2^2)
     * beta = 2 exp(-0.08); x0 moves toward x1 (Eq. 18 corrected). */
    double beta = 2.0 * exp(-0.08);
    ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + beta * 2.0, 1e-5);
    ck_assert_double_eq_tol(g_sw.x[0][1], 6.0 - beta * 2.0, 1e-5);
    ck_assert_float_eq_tol(g_sw.x[1][0], 5.0f, 1e-6f);
}
END_TEST

START_TEST(hybrid_single_step_by_hand)
{
    amr_map_t m;
    empty_map(&m);
    setup_problem(&m, 1);
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, AMR_ALGO_HFAMCPSO);
    p.particles = 2;
    p.iterations = 10;
    p.alpha = 0.0f;
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    g_sw.x[0][0] = 3.0f; g_sw.x[0][1] = 6.0f;
    g_sw.x[1][0] = 5.0f; g_sw.x[1][1] = 4.0f;
    for (int i = 0; i < 2; ++i) {
        g_sw.cost[i] = g_sw.pcost[i] = amr_path_cost(&g_prob, g_sw.x[i], 1, NULL);
        memcpy(g_sw.pbest[i], g_sw.x[i], sizeof(float) * 2);
        g_sw.v[i][0] = g_sw.v[i][1] = 0.0f;
    }
    g_sw.gcost = g_sw.cost[1];
    memcpy(g_sw.gbest, g_sw.x[1], sizeof(float) * 2);
    amr_swarm_step(&g_sw);
    /* iteration 1: Z1 = 0.84, C = 2 - 1/100 = 1.99, C1 = C2 = 1.99 * 0.84;
     * pbest = x, so only the gbest term: v = C2 e^(-(2/10)^2) (gbest - x). */
    double c1 = 1.99 * 0.84, damp = exp(-0.04);
    double vx = c1 * damp * 2.0, vy = c1 * damp * -2.0;
    vx = fmin(vx, 2.0);
    vy = fmax(vy, -1.6);
    ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + vx, 1e-5);
    ck_assert_double_eq_tol(g_sw.x[0][1], 6.0 + vy, 1e-5);
}
END_TEST

/* One step of PSO, CPSO, MCPSO and HFAMCPSO at K = 1 .. 11 (2 to 22
 * coordinates: the host's four-lane loops and their scalar tails) against
 * Eqs. 13/14 and 21 written out one coordinate at a time in float, with
 * the same random numbers drawn in the same order: positions and
 * velocities equal bit for bit, walls and velocity clamps included. */
START_TEST(step_lanes_equal_the_scalar_equations)
{
    amr_map_t m;
    wall_map(&m);
    const amr_algo_t algos[] = {AMR_ALGO_PSO, AMR_ALGO_CPSO, AMR_ALGO_MCPSO, AMR_ALGO_HFAMCPSO};
    static float x0[AMR_MAX_PARTICLES][AMR_MAX_DIM], v0[AMR_MAX_PARTICLES][AMR_MAX_DIM];
    loop_check_t lc = LOOP_CHECK_INIT;
    for (uint16_t k = 1; k <= 11; ++k) {
        for (unsigned a = 0; a < 4; ++a) {
            setup_problem(&m, k);
            amr_swarm_params_t p;
            amr_swarm_params_default(&p, algos[a]);
            p.particles = 7;
            p.iterations = 5;
            p.vmax_frac = 0.05f; /* clamps bite */
            ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
            for (int step = 0; step < 3; ++step) {
                memcpy(x0, g_sw.x, sizeof x0);
                memcpy(v0, g_sw.v, sizeof v0);
                amr_rng_t rng = g_sw.rng;
                const uint32_t it = g_sw.iter + 1;
                const float z = amr_logistic_next(g_sw.z, p.mu), alpha = g_sw.alpha;
                float w = amr_linear_decrease(p.w_max, p.w_min, p.iterations, it), c1 = p.c_const;
                if (algos[a] != AMR_ALGO_PSO) w *= z;
                if (algos[a] == AMR_ALGO_MCPSO || algos[a] == AMR_ALGO_HFAMCPSO)
                    c1 = amr_linear_decrease(p.c_max, p.c_min, p.iterations, it) * z;
                float gb[AMR_MAX_DIM];
                memcpy(gb, g_sw.gbest, sizeof gb);
                static float pb[AMR_MAX_PARTICLES][AMR_MAX_DIM];
                memcpy(pb, g_sw.pbest, sizeof pb);
                amr_swarm_step(&g_sw);
                for (uint16_t q = 0; q < p.particles; ++q) {
                    for (uint16_t d = 0; d < 2u * k; ++d) {
                        float lo = g_sw.lo[d], hi = g_sw.hi[d], range = hi - lo, vmax = p.vmax_frac * range;
                        float x = x0[q][d], v;
                        if (algos[a] == AMR_ALGO_HFAMCPSO) {
                            float dp = (pb[q][d] - x) * (1.0f / g_sw.scale), dg = (gb[d] - x) * (1.0f / g_sw.scale);
                            float xi = amr_rng_uniform(&rng) - 0.5f;
                            v = w * v0[q][d] + c1 * amr_expf(-dp * dp) * (pb[q][d] - x) +
                                c1 * amr_expf(-dg * dg) * (gb[d] - x) + alpha * xi * range;
                        } else {
                            float r1 = amr_rng_uniform(&rng), r2 = amr_rng_uniform(&rng);
                            v = w * v0[q][d] + c1 * r1 * (pb[q][d] - x) + c1 * r2 * (gb[d] - x);
                        }
                        v = v < -vmax ? -vmax : (v > vmax ? vmax : v);
                        x = x + v;
                        if (x < lo || x > hi) {
                            x = x < lo ? lo : hi;
                            v = 0.0f;
                        }
                        LOOP_CHECK(&lc,
                                   bits_of(g_sw.x[q][d]) == bits_of(x) && bits_of(g_sw.v[q][d]) == bits_of(v),
                                   "%s K %u step %d particle %u coordinate %u: x %a v %a, want x %a v %a",
                                   amr_algo_name(algos[a]), (unsigned)k, step, (unsigned)q, (unsigned)d,
                                   (double)g_sw.x[q][d], (double)g_sw.v[q][d], (double)x, (double)v);
                    }
                }
            }
        }
    }
    LOOP_ASSERT(&lc);
}
END_TEST

START_TEST(mcpso_coefficients)
{
    /* MCPSO at iteration 1 uses W = (0.7 - 0.003) * Z1 and C1 = C2 =
     * (2 - 0.01) * Z1 with Z1 = 0.84: check through a one-particle-pair
     * step with r = 1 and a nonzero initial velocity. */
    amr_map_t m;
    empty_map(&m);
    setup_problem(&m, 1);
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, AMR_ALGO_MCPSO);
    p.particles = 2;
    p.iterations = 100;
    p.r_fixed = p.r2_fixed = 1.0f;
    ck_assert_int_eq(amr_swarm_init(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
    g_sw.x[0][0] = 3.0f; g_sw.x[0][1] = 3.5f;
    g_sw.x[1][0] = 3.5f; g_sw.x[1][1] = 3.0f;
    for (int i = 0; i < 2; ++i) {
        g_sw.cost[i] = g_sw.pcost[i] = amr_path_cost(&g_prob, g_sw.x[i], 1, NULL);
        memcpy(g_sw.pbest[i], g_sw.x[i], sizeof(float) * 2);
    }
    g_sw.v[0][0] = 0.5f;
    g_sw.v[0][1] = 0.0f;
    int best = g_sw.cost[0] < g_sw.cost[1] ? 0 : 1;
    g_sw.gcost = g_sw.cost[best];
    memcpy(g_sw.gbest, g_sw.x[best], sizeof(float) * 2);
    ck_assert_int_eq(best, 1);
    amr_swarm_step(&g_sw);
    double z = 0.84, w = (0.7 - 0.3 / 100.0) * z, c = (2.0 - 1.0 / 100.0) * z;
    ck_assert_double_eq_tol(g_sw.x[0][0], 3.0 + w * 0.5 + c * 0.5, 1e-5);
    ck_assert_double_eq_tol(g_sw.x[0][1], 3.5 + c * -0.5, 1e-5);
}
END_TEST

/* --- whole runs --- */
static void request(amr_plan_request_t *r, const amr_map_t *m, amr_algo_t a, bool paper)
{
    memset(r, 0, sizeof *r);
    r->map = m;
    r->start[0] = 2.0f;
    r->start[1] = 2.0f;
    r->goal[0] = 8.0f;
    r->goal[1] = 2.0f;
    r->clearance = 0.15f;
    r->algo = a;
    r->paper = paper;
    r->seed = 7;
}

START_TEST(each_optimizer_empty_map_reaches_straight_line)
{
    amr_map_t m;
    empty_map(&m);
    amr_plan_request_t r;
    request(&r, &m, (amr_algo_t)_i, true);
    r.goal[1] = 6.0f;
    /* Paper mode with the usual practice of our named parameters (clamp,
     * walls stop, alpha annealed and range-scaled): the bounds below are
     * this configuration's; the printed algorithm, without them, is
     * measured in docs/equations.md ("Named parameters"). */
    amr_tuning_t practice;
    amr_tuning_default(&practice, false);
    r.tuning = &practice;
    amr_plan_result_t out;
    float hist[100];
    double straight = hypot(6.0, 4.0), mean = 0.0;
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        r.seed = seed;
        ck_assert_int_eq(amr_plan(&g_pl, &r, hist, 100, &out), AMR_OK);
        ck_assert(out.success);
        ck_assert(out.length >= straight - 1e-4);
        mean += out.length / 5.0;
        /* the budget, the record and the best iteration */
        ck_assert_uint_eq(out.evaluations, AMR_DEFAULT_PARTICLES * 101u);
        ck_assert_uint_eq(out.iterations, 100);
        ck_assert_uint_le(out.best_iteration, 100);
        loop_check_t lc = LOOP_CHECK_INIT;
        for (int i = 1; i < 100; ++i)
            LOOP_CHECK(&lc, hist[i] <= hist[i - 1], "%s seed %u: history %a at %d after %a",
                       amr_algo_name(r.algo), seed, (double)hist[i], i, (double)hist[i - 1]);
        LOOP_ASSERT(&lc);
        if (out.best_iteration > 0) {
            ck_assert(hist[out.best_iteration - 1] == out.best_cost);
            if (out.best_iteration > 1) ck_assert(hist[out.best_iteration - 2] > out.best_cost);
        }
    }
    /* Table 2's parameters, K = 6: the PSO family and the hybrid within 10%
     * on average. FA is weaker here (mean 12% over): Table 2's beta0 = 2
     * overshoots the brighter firefly; fa_beta0_one_converges shows the
     * mechanism works with Yang's beta0 = 1 (docs/equations.md). For FA we
     * assert only that it converges a long way from its random start. The
     * bounds are those of Table 2's swarm of 50: a build that holds fewer
     * (a small configuration) checks the bookkeeping above only. */
    if (AMR_DEFAULT_PARTICLES < 50) {
        return;
    }
    if (r.algo != AMR_ALGO_FA) {
        ck_assert_msg(mean <= straight * 1.10, "%s: mean %.4f vs %.4f", amr_algo_name(r.algo),
                      mean, straight);
    } else {
        ck_assert(hist[99] < 0.75f * hist[0]);
        ck_assert_msg(mean <= straight * 1.25, "fa: mean %.4f vs %.4f", mean, straight);
    }
}
END_TEST

START_TEST(fa_beta0_one_converges)
{
    /* With Yang's beta0 = 1 the same FA reaches the straight line within
     * 2%: the overshoot of Table 2's beta0 = 2 is the parameter, not a bug. */
    amr_map_t m;
    empty_map(&m);
    setup_problem(&m, 6);
    g_prob.start[0] = 2.0f;
    g_prob.start[1] = 2.0f;
    g_prob.goal[0] = 8.0f;
    g_prob.goal[1] = 6.0f;
    g_prob.clearance = 0.15f;
    amr_swarm_params_t p;
    amr_swarm_params_default(&p, AMR_ALGO_FA);
    p.beta0 = 1.0f;
    double mean = 0.0;
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        p.seed = seed;
        ck_assert_int_eq(amr_swarm_run(&g_sw, &g_prob, &p, NULL, 0), AMR_OK);
        mean += g_sw.gcost / 5.0;
    }
    ck_assert_double_le(mean, hypot(6.0, 4.0) * 1.02);
}
END_TEST

START_TEST(each_optimizer_wall_map_never_collides)
{
    amr_map_t m;
    wall_map(&m);
    amr_plan_request_t r;
    request(&r, &m, (amr_algo_t)_i, true);
    double lstar = wall_lstar(0.15);
    int ok = 0;
    for (uint32_t seed = 1; seed <= 6; ++seed) {
        r.seed = seed;
        amr_plan_result_t out;
        amr_err_t e = amr_plan(&g_pl, &r, NULL, 0, &out);
        ck_assert(e == AMR_OK || e == AMR_ERR_NO_PATH);
        ck_assert((e == AMR_OK) == out.success);
        if (out.success) {
            ++ok;
            double clr = ref_polyline_clearance(&m, out.path, out.n_points);
            ck_assert_msg(clr >= 0.15 - 1e-5, "%s seed %u: clearance %.7f", amr_algo_name(r.algo),
                          seed, clr);
            ck_assert(out.length >= lstar - 1e-4); /* never shorter than the optimum */
        }
    }
    (void)ok; /* paper-mode success rate is measured in docs, not asserted */
}
END_TEST

START_TEST(default_planner_near_optimal_on_wall)
{
    amr_map_t m;
    wall_map(&m);
    for (int c = 0; c < 2; ++c) {
        amr_plan_request_t r;
        request(&r, &m, AMR_ALGO_HFAMCPSO, false);
        r.clearance = c ? 0.15f : 0.0f;
        double lstar = wall_lstar(r.clearance);
        for (uint32_t seed = 1; seed <= 5; ++seed) {
            r.seed = seed;
            amr_plan_result_t out;
            ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_OK);
            ck_assert(out.success);
            double clr = ref_polyline_clearance(&m, out.path, out.n_points);
            ck_assert(clr >= r.clearance - 1e-5);
            ck_assert_msg(out.length <= lstar * 1.01 && out.length >= lstar - 1e-4,
                          "c=%g: %.5f vs L* %.5f", (double)r.clearance, (double)out.length, lstar);
            ck_assert(out.path[0] == r.start[0] && out.path[1] == r.start[1]);
            ck_assert(out.path[2 * out.n_points - 2] == r.goal[0]);
            ck_assert(out.path[2 * out.n_points - 1] == r.goal[1]);
        }
    }
}
END_TEST

START_TEST(same_seed_same_answer_bit_for_bit)
{
    amr_map_t m;
    wall_map(&m);
    for (int paper = 0; paper < 2; ++paper) {
        amr_plan_request_t r;
        request(&r, &m, (amr_algo_t)_i, paper);
        /* the result's path lives in the planner: keep a copy of each */
        amr_plan_result_t a, b;
        static float pa[2 * AMR_PLAN_MAX_POINTS], pb[2 * AMR_PLAN_MAX_POINTS];
        amr_plan(&g_pl, &r, NULL, 0, &a);
        memcpy(pa, a.path, sizeof(float) * 2u * a.n_points);
        amr_plan(&g_pl, &r, NULL, 0, &b);
        memcpy(pb, b.path, sizeof(float) * 2u * b.n_points);
        ck_assert_uint_eq(a.n_points, b.n_points);
        ck_assert(memcmp(pa, pb, sizeof(float) * 2u * a.n_points) == 0);
        a.path = b.path = NULL;
        ck_assert(memcmp(&a, &b, sizeof a) == 0);
        r.seed = 8;
        amr_plan(&g_pl, &r, NULL, 0, &b);
        if (paper) ck_assert(memcmp(pa, b.path, sizeof(float) * 2u * a.n_points) != 0);
    }
}
END_TEST

START_TEST(unreachable_goal_is_no_path)
{
    amr_map_t m;
    empty_map(&m);
    /* box the goal in: walls around (8, 2) */
    for (int cx = 70; cx < 90; ++cx) { amr_map_set(&m, cx, 0, true); amr_map_set(&m, cx, 40, true); }
    for (int cy = 0; cy <= 40; ++cy) { amr_map_set(&m, 70, cy, true); amr_map_set(&m, 89, cy, true); }
    amr_plan_request_t r;
    request(&r, &m, AMR_ALGO_HFAMCPSO, false);
    amr_plan_result_t out;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_NO_PATH);
    ck_assert(!out.success);
    r.paper = true;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_NO_PATH);
    ck_assert(!out.success);
}
END_TEST

START_TEST(bad_requests)
{
    amr_map_t m;
    wall_map(&m);
    amr_plan_request_t r;
    amr_plan_result_t out;
    request(&r, &m, AMR_ALGO_PSO, true);
    r.start[0] = -1.0f;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_RANGE);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.goal[0] = 5.0f; /* inside the wall */
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_BLOCKED);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.goal[0] = 4.4f; /* free cell but within the clearance */
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_BLOCKED);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.clearance = NAN;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_ARG);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.particles = 1;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_ARG);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.waypoints = AMR_MAX_WAYPOINTS + 1;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_ARG);
    request(&r, &m, AMR_ALGO_PSO, true);
    r.algo = AMR_ALGO_COUNT;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_ARG);
    ck_assert_int_eq(amr_plan(NULL, &r, NULL, 0, &out), AMR_ERR_ARG);
    amr_algo_t a;
    ck_assert_int_eq(amr_algo_parse("hfamcpso", &a), AMR_OK);
    ck_assert_int_eq(a, AMR_ALGO_HFAMCPSO);
    ck_assert_int_eq(amr_algo_parse("HFAMCPSO", &a), AMR_ERR_ARG);
}
END_TEST

/* amr_plan checks a request with amr_baseline_check after its own limits:
 * the same code as the baselines for each of their bad requests, the proof
 * naming the blocked end (the start when both are). */
START_TEST(plan_checks_requests_as_the_baselines)
{
    amr_map_t m;
    wall_map(&m);
    const amr_err_t want[] = {AMR_ERR_BLOCKED, AMR_ERR_BLOCKED, AMR_ERR_RANGE, AMR_ERR_RANGE,
                              AMR_ERR_ARG,     AMR_ERR_ARG,     AMR_ERR_BLOCKED, AMR_ERR_BLOCKED,
                              AMR_ERR_ARG};
    const amr_proof_t proof[] = {AMR_PROOF_GOAL_BLOCKED, AMR_PROOF_START_BLOCKED, AMR_PROOF_NONE,
                                 AMR_PROOF_NONE, AMR_PROOF_NONE, AMR_PROOF_NONE,
                                 AMR_PROOF_START_BLOCKED, AMR_PROOF_START_BLOCKED,
                                 AMR_PROOF_NONE};
    for (int k = 0; k < 9; ++k) {
        amr_plan_request_t r;
        request(&r, &m, AMR_ALGO_HFAMCPSO, false);
        switch (k) {
        case 0: r.goal[0] = 5.0f; break;                     /* inside the wall */
        case 1: r.start[0] = 4.4f; break;                    /* free cell, within c */
        case 2: r.start[0] = -0.01f; break;                  /* outside */
        case 3: r.goal[1] = 8.5f; break;
        case 4: r.clearance = NAN; break;
        case 5: r.clearance = -0.1f; break;
        case 6: r.start[0] = 0.1f; break;                    /* disc leaves the map */
        case 7: r.start[0] = 4.4f; r.goal[0] = 5.0f; break; /* both blocked */
        case 8: r.start[0] = NAN; r.algo = AMR_ALGO_COUNT; break;
        }
        const amr_problem_t q = {r.map, {r.start[0], r.start[1]}, {r.goal[0], r.goal[1]},
                                 r.clearance, 0, NULL, NULL};
        ck_assert_int_eq(amr_baseline_check(&q), want[k]);
        amr_plan_result_t out;
        ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), want[k]);
        ck_assert_int_eq(out.proof, proof[k]);
    }
}
END_TEST

START_TEST(map_init_errors)
{
    amr_map_t m;
    ck_assert_int_eq(amr_map_init(&m, 0, 5, 0.1f, 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, 0.0f, 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, -0.1f, 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, NAN, 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, 0.1f, INFINITY, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    ck_assert_int_eq(amr_map_init(&m, 100, 100, 0.1f, 0, 0, g_buf, sizeof g_buf), AMR_ERR_CAPACITY);
    ck_assert_int_eq(amr_map_init(&m, 9, 9, 0.1f, 0, 0, g_buf, 10), AMR_ERR_CAPACITY);
    ck_assert_int_eq(amr_map_init(&m, 9, 9, 0.1f, 0, 0, g_buf, 11), AMR_OK);
    amr_map_set(&m, 8, 8, true);
    amr_map_set(&m, 9, 9, true); /* ignored */
    ck_assert_uint_eq(amr_map_count_occupied(&m), 1);
    ck_assert(amr_map_occupied(&m, -1, 0) && amr_map_occupied(&m, 9, 0));
}
END_TEST

/* The ranges of map.h: 1e-40 (a subnormal float: 1 / res was inf and a
 * cell index overflowed an int32), 1e-30 (distinct points at length 0) and
 * 1e28 (an infinite length) used to pass; so did an origin 1e30 m away.
 * The bounds themselves pass, the next float beyond each does not, for
 * amr_map_init and amr_map_init_rom alike. */
START_TEST(map_init_rejects_resolution_and_origin_out_of_range_edges)
{
    amr_map_t m;
    const float res_bad[] = {1e-40f, 1e-30f, nextafterf(AMR_MAP_MIN_RESOLUTION, 0.0f),
                             nextafterf(AMR_MAP_MAX_RESOLUTION, INFINITY), 1e28f, INFINITY};
    for (size_t i = 0; i < sizeof res_bad / sizeof res_bad[0]; ++i) {
        ck_assert_int_eq(amr_map_init(&m, 5, 5, res_bad[i], 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
        ck_assert_int_eq(amr_map_init_rom(&m, 5, 5, res_bad[i], 0, 0, g_buf, sizeof g_buf), AMR_ERR_ARG);
    }
    ck_assert_int_eq(amr_map_init(&m, 5, 5, AMR_MAP_MIN_RESOLUTION, 0, 0, g_buf, sizeof g_buf), AMR_OK);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, AMR_MAP_MAX_RESOLUTION, 0, 0, g_buf, sizeof g_buf), AMR_OK);
    const float res = 0.05f, lim = AMR_MAP_MAX_ORIGIN_CELLS * res, over = nextafterf(lim, INFINITY);
    const float origin_bad[][2] = {{over, 0}, {-over, 0}, {0, over}, {0, -over}, {1e30f, 0},
                                   {0, NAN}, {-INFINITY, 0}};
    for (size_t i = 0; i < sizeof origin_bad / sizeof origin_bad[0]; ++i) {
        const float *o = origin_bad[i];
        ck_assert_int_eq(amr_map_init(&m, 5, 5, res, o[0], o[1], g_buf, sizeof g_buf), AMR_ERR_ARG);
        ck_assert_int_eq(amr_map_init_rom(&m, 5, 5, res, o[0], o[1], g_buf, sizeof g_buf), AMR_ERR_ARG);
    }
    ck_assert_int_eq(amr_map_init(&m, 5, 5, res, lim, -lim, g_buf, sizeof g_buf), AMR_OK);
    ck_assert_int_eq(amr_map_init(&m, 5, 5, res, -lim, lim, g_buf, sizeof g_buf), AMR_OK);
}
END_TEST

static Suite *optim_suite(void)
{
    Suite *s = suite_create("optim");
    TCase *tm = tcase_create("maths");
    tcase_set_timeout(tm, 60);
    tcase_add_test(tm, logistic_map_sequence);
    tcase_add_test(tm, linear_decrease_eq8);
    tcase_add_test(tm, expf_logf_against_libm);
    tcase_add_test(tm, expf_batch_bit_identical);
    tcase_add_test(tm, path_cost_below_contract);
    tcase_add_test(tm, rng_deterministic_and_uniform);
    tcase_add_test(tm, map_init_errors);
    tcase_add_test(tm, map_init_rejects_resolution_and_origin_out_of_range_edges);
    suite_add_tcase(s, tm);
    TCase *ts = tcase_create("single_steps");
    tcase_add_test(ts, pso_single_step_by_hand);
    tcase_add_test(ts, fa_single_step_by_hand);
    tcase_add_test(ts, hybrid_single_step_by_hand);
    tcase_add_test(ts, mcpso_coefficients);
    tcase_add_test(ts, step_lanes_equal_the_scalar_equations);
    suite_add_tcase(s, ts);
    TCase *tr = tcase_create("runs");
    tcase_set_timeout(tr, 120);
    tcase_add_loop_test(tr, each_optimizer_empty_map_reaches_straight_line, 0, AMR_ALGO_SWARM_COUNT);
    tcase_add_loop_test(tr, each_optimizer_wall_map_never_collides, 0, AMR_ALGO_SWARM_COUNT);
    tcase_add_test(tr, fa_beta0_one_converges);
    tcase_add_test(tr, default_planner_near_optimal_on_wall);
    tcase_add_loop_test(tr, same_seed_same_answer_bit_for_bit, 0, AMR_ALGO_SWARM_COUNT);
    tcase_add_loop_test(tr, bounded_evaluations_keep_bests_exact, 0, AMR_ALGO_SWARM_COUNT);
    tcase_add_test(tr, unreachable_goal_is_no_path);
    tcase_add_test(tr, bad_requests);
    tcase_add_test(tr, plan_checks_requests_as_the_baselines);
    suite_add_tcase(s, tr);
    return s;
}

AMR_CHECK_MAIN(optim_suite)
