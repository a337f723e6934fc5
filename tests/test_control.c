/* Trajectory, tracker and mission on the host HAL port. References: the
 * trapezoidal profile in closed form, the geometric limits the trajectory
 * must respect sample by sample, and the brute-force geometry of
 * ref_geom.h for everything the robot drives. */
#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/mission.h"
#include "amr/trajectory.h"
#include "amr_check.h"
#include "check_loop.h"
#include "hal_host.h"
#include "ref_geom.h"

#ifndef M_PI_2
#define M_PI_2 1.57079632679489661923
#endif

#define MW 100
#define MH 80
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_traj_t g_tr;
static amr_mission_t g_m;

static void empty_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
}

static void limits(amr_traj_limits_t *lim) { amr_traj_limits_default(lim); }

START_TEST(straight_line_trapezoid)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    limits(&lim);
    float xy[] = {1.0f, 1.0f, 3.0f, 1.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 2, &lim), AMR_OK);
    ck_assert_float_eq_tol(g_tr.length, 2.0f, 1e-5f);
    /* accelerate 0.4^2 / (2 * 0.5) = 0.16 m, cruise 1.68 m, brake 0.16 m:
     * 0.8 + 4.2 + 0.8 = 5.8 s */
    ck_assert_float_eq_tol(g_tr.duration, 5.8f, 0.02f);
    amr_traj_ref_t r;
    amr_traj_sample(&g_tr, 2.9f, &r);
    ck_assert_float_eq_tol(r.v, 0.4f, 1e-3f);
    ck_assert_float_eq_tol(r.y, 1.0f, 1e-6f);
    ck_assert_float_eq_tol(r.x, 2.0f, 0.01f); /* half way at half time (symmetric) */
    amr_traj_sample(&g_tr, 100.0f, &r);
    ck_assert(r.done);
    ck_assert_float_eq_tol(r.x, 3.0f, 1e-5f);
    ck_assert_float_eq(r.v, 0.0f);
}
END_TEST

/* Every sample obeys the limits; the curve is continuous; every point of
 * the curve keeps the clearance (brute-force reference, fine sampling of
 * the CURVE is fine here: the reference is the thing under test). */
static void check_limits_and_clearance(const amr_map_t *m, const amr_traj_limits_t *lim, float c)
{
    amr_traj_ref_t prev, r;
    amr_traj_sample(&g_tr, 0.0f, &prev);
    const float dt = 0.01f;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (float t = dt; t <= g_tr.duration + dt; t += dt) {
        amr_traj_sample(&g_tr, t, &r);
        float step = hypotf(r.x - prev.x, r.y - prev.y);
        LOOP_CHECK(&lc, step <= lim->v_max * dt * 1.05f + 1e-5f, "jump %.5f at t %.2f", step, t);
        LOOP_CHECK(&lc, r.v <= lim->v_max + 1e-4f, "v %.7f above v_max %.7f at t %.2f", r.v, lim->v_max, t);
        float k = r.v > 1e-4f ? fabsf(r.w / r.v) : 0.0f;
        LOOP_CHECK(&lc, r.v * (1.0f + k * lim->L / 2.0f) <= lim->wheel_max * 1.01f,
                   "wheel limit at t %.2f: v %.3f k %.3f", t, r.v, k);
        LOOP_CHECK(&lc, fabsf(r.v - prev.v) <= lim->a_max * dt * 1.2f + 1e-4f, "accel at t %.2f: v %.5f after %.5f",
                   t, r.v, prev.v);
        if (r.v > 1e-4f) {
            double clr = ref_clearance(m, r.x, r.y, r.x, r.y);
            LOOP_CHECK(&lc, clr >= c - 1e-5, "clearance %.5f at t %.2f", clr, t);
        }
        prev = r;
    }
    LOOP_ASSERT(&lc);
}

START_TEST(corner_fillet_respects_limits)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    limits(&lim);
    float xy[] = {1.0f, 1.0f, 5.0f, 1.0f, 5.0f, 5.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 3, &lim), AMR_OK);
    ck_assert_uint_eq(g_tr.sharp_corners, 0);
    ck_assert_uint_eq(g_tr.n_pieces, 3); /* line, spiral pair, line */
    /* the 90 degree spiral pair of size 0.6 m leaves each line d = 0.6 tan 45
     * = 0.6 m from the vertex (tests/ref_geom.h, independent of the
     * firmware's Gauss-Legendre): length 8 - 2 d + 2 lh */
    double lh, peak;
    ref_spiral_pair(5.0, 1.0, 0.0, M_PI_2, 0.6, 0, &lh, &peak, NULL, NULL);
    ck_assert_double_eq_tol(g_tr.length, 8.0 - 1.2 + 2.0 * lh, 1e-4);
    ck_assert_double_eq_tol(g_tr.piece[1].curvature, peak, 1e-4 * peak);
    ck_assert_double_eq_tol(g_tr.piece[1].x0, 4.4, 1e-5); /* the tangent points */
    float ex, ey, eh, ek;
    amr_traj_point(&g_tr, g_tr.piece[2].s0, &ex, &ey, &eh, &ek);
    ck_assert_double_eq_tol(ex, 5.0, 2e-5);
    ck_assert_double_eq_tol(ey, 1.6, 2e-5);
    ck_assert_double_eq_tol(g_tr.piece[2].x0, 5.0, 1e-5);
    ck_assert_double_eq_tol(g_tr.piece[2].y0, 1.6, 1e-5);
    check_limits_and_clearance(&m, &lim, 0.15f);
}
END_TEST

START_TEST(fillet_shrinks_near_an_obstacle_or_turns_in_place)
{
    amr_map_t m;
    empty_map(&m);
    /* an obstacle inside the corner at (4.9 .. 5.1, 1.2 .. 1.4): the fillet
     * of the corner (5.3, 1) must keep 0.15 m from it */
    for (int cy = 12; cy < 14; ++cy)
        for (int cx = 49; cx < 51; ++cx) amr_map_set(&m, cx, cy, true);
    amr_traj_limits_t lim;
    limits(&lim);
    float xy[] = {1.0f, 1.0f, 5.3f, 1.0f, 5.3f, 5.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 3, &lim), AMR_OK);
    ck_assert_uint_eq(g_tr.sharp_corners, 0);
    /* shrunk: the size-0.6 pair's peak curvature is 2.68 / m */
    ck_assert_float_gt(g_tr.piece[1].curvature, amr_traj_spiral_peak(AMR_PI_F / 2.0f, 0.6f));
    check_limits_and_clearance(&m, &lim, 0.15f);
    /* at c = 0 a path that touches the obstacle's corner keeps it sharp:
     * the robot stops and turns in place */
    float xy2[] = {1.0f, 1.2f, 5.1f, 1.2f, 5.1f, 5.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.0f, xy2, 3, &lim), AMR_OK);
    ck_assert_uint_eq(g_tr.sharp_corners, 1);
    ck_assert_uint_eq(g_tr.n_legs, 2);
    amr_traj_ref_t r;
    float tmid = g_tr.leg[0].t_end + 0.5f * g_tr.leg[0].turn_duration;
    amr_traj_sample(&g_tr, tmid, &r);
    ck_assert_float_eq(r.v, 0.0f);
    ck_assert_float_gt(r.w, 0.0f);
    ck_assert_float_eq_tol(r.x, 5.1f, 1e-4f);
    ck_assert_float_eq_tol(r.y, 1.2f, 1e-4f);
}
END_TEST

/* amr_traj_fillet_radius, the search the trajectory and the energy term
 * share: r0 on a free map; near an obstacle a radius between the first
 * free one of the halving (r0 / 2^j) and twice that (the bisection after
 * it) whose spiral pair keeps the clearance by the brute-force reference
 * (2,000 chords of the true curve), the one amr_traj_build drives; 0 when
 * no size down to AMR_TRAJ_MIN_FILLET fits. */
START_TEST(fillet_radius_search)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    limits(&lim);
    const float h = 0.0f, dth = (float)M_PI_2;
    ck_assert_float_eq(amr_traj_fillet_radius(&m, 0.15f, 5.3f, 1.0f, h, dth, 0.6f, &lim), 0.6f);
    ck_assert_float_eq(amr_traj_fillet_radius(&m, 0.15f, 5.3f, 1.0f, h, -dth, 0.45f, &lim), 0.45f);
    for (int cy = 12; cy < 14; ++cy)
        for (int cx = 49; cx < 51; ++cx) amr_map_set(&m, cx, cy, true);
    float r = amr_traj_fillet_radius(&m, 0.15f, 5.3f, 1.0f, h, dth, 0.6f, &lim);
    ck_assert_float_lt(r, 0.6f);
    ck_assert_float_ge(r, AMR_TRAJ_MIN_FILLET);
    float q = 0.6f;
    while (q > r) q *= 0.5f;
    ck_assert_float_le(q, r); /* at least the halving's radius */
    ck_assert_float_lt(r, 2.0f * q); /* below the blocked one */
    ck_assert_float_gt(r, q); /* the bisection gained something here */
    /* the spiral pair of that size, by the reference (2,000 chords of a
     * double integration of its heading), keeps the clearance */
    static double sx[2001], sy[2001];
    double lh, peak, worst = 1e9;
    ref_spiral_pair(5.3, 1.0, 0.0, M_PI_2, r, 2000, &lh, &peak, sx, sy);
    for (int k = 0; k < 2000; ++k) {
        double d = ref_clearance(&m, sx[k], sy[k], sx[k + 1], sy[k + 1]);
        worst = d < worst ? d : worst;
    }
    ck_assert_msg(worst >= 0.15 - 1e-5, "spiral pair of size %g comes %g m from the obstacle", (double)r, worst);
    ck_assert_double_eq_tol(sx[2000], 5.3, 1e-6); /* it ends on the exit line */
    ck_assert_double_eq_tol(sy[2000], 1.0 + r, 1e-6);
    float xy[] = {1.0f, 1.0f, 5.3f, 1.0f, 5.3f, 5.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 3, &lim), AMR_OK);
    ck_assert_double_eq_tol(g_tr.piece[1].curvature, peak, 1e-4 * peak);
    ck_assert_double_eq_tol(g_tr.piece[1].length, 2.0 * lh, 1e-5);
    /* a clearance that no fillet of the corner keeps: a sharp corner */
    for (int cy = 0; cy < 40; ++cy)
        for (int cx = 54; cx < 56; ++cx) amr_map_set(&m, cx, cy, true);
    ck_assert_float_eq(amr_traj_fillet_radius(&m, 0.15f, 5.3f, 1.0f, h, dth, 0.6f, &lim), 0.0f);
}
END_TEST

START_TEST(bad_trajectory_inputs)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    limits(&lim);
    float xy[] = {1.0f, 1.0f, NAN, 2.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 2, &lim), AMR_ERR_ARG);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 1, &lim), AMR_ERR_ARG);
    lim.a_max = 0.0f;
    float ok[] = {1.0f, 1.0f, 2.0f, 2.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, ok, 2, &lim), AMR_ERR_ARG);
    limits(&lim);
    float same[] = {1.0f, 1.0f, 1.0f, 1.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, same, 2, &lim), AMR_OK);
    ck_assert_float_eq(g_tr.duration, 0.0f);
}
END_TEST

/* Gain 1 without feed-forward (now = next): the deadbeat move from the
 * pose, which lands the plant on the target in one period. */
START_TEST(tracker_deadbeat_step)
{
    amr_tracker_t tk;
    amr_robot_params_t rp;
    amr_robot_params_paper(&rp);
    ck_assert_int_eq(amr_tracker_init(&tk, &rp, 0.2f, 1.0f, 1.0f), AMR_OK);
    amr_pose_t p = {1.0f, 1.0f, 0.1f};
    amr_traj_ref_t next = {1.06f, 1.03f, 0.0f, 0.3f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
    amr_wheel_cmd_t c;
    ck_assert_int_eq(amr_tracker_track(&tk, &p, &next, &next, &c), AMR_OK);
    amr_plant_step(&p, c.v_r, c.v_l, rp.L, 0.2f);
    ck_assert_float_eq_tol(p.x, 1.06f, 1e-5f);
    ck_assert_float_eq_tol(p.y, 1.03f, 1e-5f);
    /* far away: saturated with yaw priority, no wheel beyond the limit */
    amr_traj_ref_t far = {5.0f, 1.0f, 0.0f, 0.3f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
    ck_assert_int_eq(amr_tracker_track(&tk, &p, &far, &far, &c), AMR_OK);
    ck_assert_float_le(fabsf(c.v_r), 1.0f + 1e-6f);
    ck_assert_float_le(fabsf(c.v_l), 1.0f + 1e-6f);
    ck_assert_int_eq(amr_tracker_init(&tk, &rp, 0.2f, 1.0f, 0.0f), AMR_ERR_ARG);
}
END_TEST

/* --- delay compensation and pose filter (amr_tracker_predict) --- */

/* A plant whose wheel commands act `delay` periods after they are given,
 * integrated in double by Eqs. 3-5 as printed (the test's own copy). */
typedef struct {
    double x, y, th;
    float q_r[AMR_TRACKER_MAX_DELAY + 1], q_l[AMR_TRACKER_MAX_DELAY + 1];
    uint32_t delay;
} delayed_plant_t;

static void dplant_init(delayed_plant_t *p, double x, double y, double th, uint32_t delay)
{
    memset(p, 0, sizeof *p);
    p->x = x;
    p->y = y;
    p->th = th;
    p->delay = delay;
}

/* Gives the plant this period's command and drives one period with the one
 * given `delay` periods ago (stopped before the first). */
static void dplant_step(delayed_plant_t *p, const amr_wheel_cmd_t *c, double L, double ts)
{
    for (uint32_t i = p->delay; i > 0; --i) {
        p->q_r[i] = p->q_r[i - 1];
        p->q_l[i] = p->q_l[i - 1];
    }
    p->q_r[0] = c->v_r;
    p->q_l[0] = c->v_l;
    double vr = p->q_r[p->delay], vl = p->q_l[p->delay];
    p->th += (vr - vl) * ts / L;
    p->x += 0.5 * (vr + vl) * cos(p->th) * ts;
    p->y += 0.5 * (vr + vl) * sin(p->th) * ts;
}

static void tracker_with(amr_tracker_t *tk, float gain, uint32_t delay, float filter)
{
    amr_robot_params_t rp;
    amr_robot_params_paper(&rp);
    ck_assert_int_eq(amr_tracker_init(tk, &rp, 0.2f, 1.0f, gain), AMR_OK);
    ck_assert_int_eq(amr_tracker_set_compensation(tk, delay, filter), AMR_OK);
}

/* A still target 0.1 m ahead, gain g, delay d: nothing moves for d periods
 * (the commands are in flight), then the predicted error shrinks by
 * (1 - g) per period, so the true error is 0.1 (1 - g)^(t - d) for t >= d,
 * down to the tracker's 0.1 mm dead band. */
START_TEST(predictor_converges_on_delayed_plant_analytic)
{
    const float g = 0.5f;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (uint32_t d = 0; d <= 3; ++d) {
        amr_tracker_t tk;
        tracker_with(&tk, g, d, 1.0f);
        delayed_plant_t pl;
        dplant_init(&pl, 0.9, 0.0, 0.0, d);
        amr_traj_ref_t goal = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
        /* (below 0.1 mm the tracker stops correcting the position) */
        for (uint32_t t = 0; t < d + 9u; ++t) {
            double want = t <= d ? 0.1 : 0.1 * pow(1.0 - g, (double)(t - d));
            LOOP_CHECK(&lc, fabs((1.0 - pl.x) - want) < 2e-6 && fabs(pl.y) < 1e-6,
                       "delay %u tick %u: error %.7f, want %.7f (y %.3g)", (unsigned)d, (unsigned)t, 1.0 - pl.x,
                       want, pl.y);
            amr_pose_t z = {(float)pl.x, (float)pl.y, (float)pl.th}, pred;
            LOOP_INT(&lc, amr_tracker_predict(&tk, &z, NULL, NULL, &pred), ==, AMR_OK, "delay %u tick %u",
                     (unsigned)d, (unsigned)t);
            amr_wheel_cmd_t c;
            LOOP_INT(&lc, amr_tracker_track(&tk, &pred, &goal, &goal, &c), ==, AMR_OK, "delay %u tick %u",
                     (unsigned)d, (unsigned)t);
            dplant_step(&pl, &c, 0.25, 0.2);
        }
    }
    LOOP_ASSERT(&lc);
}
END_TEST

/* Deadbeat (gain 1) on a reference moving at 0.3 m/s along y = 0 from a
 * 5 cm lateral offset, delay 3: the command given at tick k lands the robot
 * on ref(k + 1) when it has acted, so from tick d + 1 on the robot is
 * exactly d periods behind its reference, on the line. Told nothing about
 * the delay (delay 0), the same loop does not settle. */
START_TEST(predictor_keeps_deadbeat_under_delay)
{
    const uint32_t d = 3;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int comp = 1; comp >= 0; --comp) {
        amr_tracker_t tk;
        tracker_with(&tk, 1.0f, comp ? d : 0u, 1.0f);
        delayed_plant_t pl;
        dplant_init(&pl, 0.0, 0.05, 0.0, d);
        double worst_late = 0.0;
        for (uint32_t k = 0; k < 30; ++k) {
            if (k >= d + 1u) {
                double rx = 0.06 * (double)(k - d), e = hypot(pl.x - rx, pl.y);
                worst_late = k >= 20 && e > worst_late ? e : worst_late;
                if (comp) {
                    LOOP_CHECK(&lc, e < 2e-5, "tick %u: %.7f from ref(k - d)", (unsigned)k, e);
                }
            }
            amr_pose_t z = {(float)pl.x, (float)pl.y, (float)pl.th}, pred;
            LOOP_INT(&lc, amr_tracker_predict(&tk, &z, NULL, NULL, &pred), ==, AMR_OK, "compensated %d tick %u",
                     comp, (unsigned)k);
            amr_traj_ref_t now = {0.06f * (float)k, 0.0f, 0.0f, 0.3f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
            amr_traj_ref_t next = {0.06f * (float)(k + 1u), 0.0f, 0.0f, 0.3f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
            amr_wheel_cmd_t c;
            LOOP_INT(&lc, amr_tracker_track(&tk, &pred, &now, &next, &c), ==, AMR_OK, "compensated %d tick %u",
                     comp, (unsigned)k);
            dplant_step(&pl, &c, 0.25, 0.2);
        }
        LOOP_ASSERT(&lc);
        if (!comp) {
            ck_assert_msg(worst_late > 0.01, "uncompensated: still within %.4f m", worst_late);
        }
    }
}
END_TEST

/* The filter weight is the fixed point of the scalar Kalman recursion for
 * a random walk (iterated here in double). */
START_TEST(filter_gain_is_steady_state_kalman)
{
    const float meas[] = {0.001f, 0.01f, 0.02f, 0.05f, 0.5f};
    const float model[] = {0.0001f, 0.005f, 0.01f, 0.1f};
    for (size_t i = 0; i < sizeof meas / sizeof meas[0]; ++i) {
        for (size_t j = 0; j < sizeof model / sizeof model[0]; ++j) {
            double r = (double)meas[i] * meas[i], q = (double)model[j] * model[j], P = 1.0, K = 1.0;
            for (int it = 0; it < 100000; ++it) {
                double Pm = P + q;
                K = Pm / (Pm + r);
                P = (1.0 - K) * Pm;
            }
            float k = 0.0f;
            ck_assert_int_eq(amr_tracker_filter_gain(meas[i], model[j], &k), AMR_OK);
            ck_assert_msg(fabs(k - K) < 1e-5 * K + 1e-6, "sigma %g / %g: %.7f, Riccati %.7f",
                          (double)meas[i], (double)model[j], (double)k, K);
        }
    }
    float k = 0.0f;
    ck_assert_int_eq(amr_tracker_filter_gain(0.0f, 0.005f, &k), AMR_OK);
    ck_assert_float_eq(k, 1.0f); /* a perfect sensor: no filtering */
    ck_assert_int_eq(amr_tracker_filter_gain(0.0f, 0.0f, &k), AMR_OK);
    ck_assert_float_eq(k, 1.0f);
    /* extremes: no overflow to 0 for a near-perfect sensor, no 0 weight */
    ck_assert_int_eq(amr_tracker_filter_gain(1e-30f, 0.005f, &k), AMR_OK);
    ck_assert_float_eq(k, 1.0f);
    ck_assert_int_eq(amr_tracker_filter_gain(1e30f, 1e-30f, &k), AMR_OK);
    ck_assert_float_eq(k, 1e-6f);
    ck_assert_int_eq(amr_tracker_filter_gain(0.01f, 0.0f, &k), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_filter_gain(-0.01f, 0.005f, &k), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_filter_gain(0.01f, -0.005f, &k), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_filter_gain(NAN, 0.005f, &k), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_filter_gain(0.01f, INFINITY, &k), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_filter_gain(0.01f, 0.005f, NULL), AMR_ERR_ARG);
}
END_TEST

/* A robot at rest measured at +a, -a, +a, ...: the estimate e' = e +
 * K (z - e) settles on +-A with A = K a / (2 - K) (from A = -A + K (a + A)). */
START_TEST(filter_attenuates_alternating_noise)
{
    const float K = 0.4f, a = 0.01f;
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 2u, K);
    amr_pose_t est, pred;
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int k = 0; k < 200; ++k) {
        float s = (k % 2 == 0) ? a : -a;
        amr_pose_t z = {1.0f + s, 2.0f - s, 0.5f + s};
        LOOP_INT(&lc, amr_tracker_predict(&tk, &z, NULL, &est, &pred), ==, AMR_OK, "measurement %d", k);
        /* nothing was sent: nothing in flight, the prediction is the estimate */
        LOOP_CHECK(&lc, memcmp(&est, &pred, sizeof est) == 0, "measurement %d", k);
        if (k == 0) {
            ck_assert(memcmp(&est, &z, sizeof z) == 0); /* the first measurement as it is */
        }
    }
    LOOP_ASSERT(&lc);
    const double A = (double)K * a / (2.0 - K); /* the last measurement was -a */
    ck_assert_double_eq_tol(est.x, 1.0 - A, 1e-6);
    ck_assert_double_eq_tol(est.y, 2.0 + A, 1e-6);
    ck_assert_double_eq_tol(est.theta, 0.5 - A, 1e-6);
}
END_TEST

START_TEST(predictor_edge_cases)
{
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 0u, 1.0f);
    ck_assert_int_eq(amr_tracker_set_compensation(&tk, AMR_TRACKER_MAX_DELAY + 1u, 1.0f), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_set_compensation(&tk, 0u, 0.0f), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_set_compensation(&tk, 0u, 1.5f), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_set_compensation(&tk, 0u, NAN), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_set_compensation(NULL, 0u, 1.0f), AMR_ERR_ARG);
    amr_pose_t bad = {NAN, 0.0f, 0.0f}, z = {1.0f, 2.0f, 3.0f}, est, pred;
    ck_assert_int_eq(amr_tracker_predict(&tk, &bad, NULL, &est, &pred), AMR_ERR_ARG);
    ck_assert_int_eq(amr_tracker_predict(&tk, NULL, NULL, &est, &pred), AMR_ERR_ARG);
    /* delay 0, filter 1: the measurement itself, twice */
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, &est, &pred), AMR_OK);
    ck_assert(memcmp(&est, &z, sizeof z) == 0 && memcmp(&pred, &z, sizeof z) == 0);
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, NULL, NULL), AMR_OK);

    /* the ring: more commands than it holds; the prediction goes through
     * the last `delay` of them (computed here with the plant step) */
    const uint32_t d = AMR_TRACKER_MAX_DELAY;
    tracker_with(&tk, 1.0f, d, 1.0f);
    amr_pose_t start = {0.0f, 0.0f, 0.0f};
    ck_assert_int_eq(amr_tracker_predict(&tk, &start, NULL, NULL, &pred), AMR_OK);
    amr_wheel_cmd_t sent[40];
    for (uint32_t k = 0; k < 40; ++k) {
        amr_traj_ref_t next = {0.01f * (float)(k + 1u), 0.002f * (float)(k * k % 7u), 0.0f,
                               0.1f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
        ck_assert_int_eq(amr_tracker_track(&tk, &start, &next, &next, &sent[k]), AMR_OK);
    }
    amr_pose_t want = z;
    for (uint32_t k = 40u - d; k < 40u; ++k) {
        amr_plant_step(&want, sent[k].v_r, sent[k].v_l, 0.25f, 0.2f);
    }
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, &est, &pred), AMR_OK);
    ck_assert(memcmp(&pred, &want, sizeof want) == 0);
    /* reset: nothing in flight any more (the motors were stopped) */
    amr_tracker_reset(&tk);
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, &est, &pred), AMR_OK);
    ck_assert(memcmp(&pred, &z, sizeof z) == 0);
}
END_TEST

/* Odometry in the filter's prior. A robot at rest at z0, heading 0.3,
 * filter K = 0.4, delay 1: the tracker sends u1 (0.3 m/s straight: 0.06 m
 * per period) at tick 0, u2 at tick 1. The motors never drove u1 (lost: the
 * encoders say 0) and the robot is measured at z0 again at tick 2:
 *   with odometry   prior = plant(z0, 0) = z0, est = z0 exactly;
 *   as sent         prior = z0 + 0.06 (cos, sin) 0.3, est = z0 + (1 - K) 0.06;
 * both predict through u2, still in flight, as sent: pred = plant(est, u2).
 * Clipped to 0.2 m/s instead (encoders 0.2, the robot 0.04 m on): est is
 * the true pose, whatever K. */
START_TEST(odometry_prior_analytic)
{
    const float K = 0.4f, th = 0.3f;
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 1u, K);
    /* v +- w L / 2 */
    amr_tracker_sent_t u = amr_tracker_wheels(&tk, 0.3f, 1.0f);
    ck_assert_float_eq_tol(u.v_r, 0.425f, 1e-7f);
    ck_assert_float_eq_tol(u.v_l, 0.175f, 1e-7f);
    for (int mode = 0; mode < 3; ++mode) {
        tracker_with(&tk, 1.0f, 1u, K);
        amr_pose_t z0 = {1.0f, 2.0f, th}, est, pred;
        ck_assert_int_eq(amr_tracker_predict(&tk, &z0, NULL, &est, &pred), AMR_OK);
        amr_traj_ref_t r1 = {1.0f + 0.06f * cosf(th), 2.0f + 0.06f * sinf(th), th, 0.3f, 0.0f,
                             0.06f, false, 0.0f, 0.0f, 0.0f, 0.0f};
        amr_wheel_cmd_t c1, c2;
        ck_assert_int_eq(amr_tracker_track(&tk, &z0, &r1, &r1, &c1), AMR_OK);
        ck_assert_float_eq_tol(c1.v_r, 0.3f, 1e-5f);
        ck_assert_float_eq_tol(c1.v_l, 0.3f, 1e-5f);
        /* tick 1: u1 in flight, nothing driven yet (the encoders say 0) */
        amr_tracker_sent_t still = {0.0f, 0.0f};
        ck_assert_int_eq(amr_tracker_predict(&tk, &z0, &still, &est, &pred), AMR_OK);
        ck_assert_int_eq(amr_tracker_track(&tk, &z0, &r1, &r1, &c2), AMR_OK);
        /* tick 2: the period u1 should have driven is over */
        amr_tracker_sent_t odo = {0.0f, 0.0f};
        amr_pose_t z = z0;
        double ahead = 0.0; /* est - z0 along the heading */
        if (mode == 1) {
            ahead = (1.0 - K) * 0.06; /* as sent, the robot did not move */
        } else if (mode == 2) {
            odo.v_r = odo.v_l = 0.2f; /* clipped: 0.04 m */
            amr_plant_step(&z, 0.2f, 0.2f, 0.25f, 0.2f);
            ahead = 0.04;
        }
        ck_assert_int_eq(amr_tracker_predict(&tk, &z, mode == 1 ? NULL : &odo, &est, &pred),
                         AMR_OK);
        ck_assert_msg(fabs(est.x - (1.0 + ahead * cos(th))) < 1e-6 &&
                          fabs(est.y - (2.0 + ahead * sin(th))) < 1e-6 &&
                          fabs(est.theta - th) < 1e-6,
                      "mode %d: est (%.7f, %.7f, %.7f)", mode, (double)est.x, (double)est.y,
                      (double)est.theta);
        amr_pose_t want = est;
        amr_plant_step(&want, c2.v_r, c2.v_l, 0.25f, 0.2f);
        ck_assert(memcmp(&pred, &want, sizeof want) == 0);
    }
    amr_tracker_sent_t bad = {NAN, 0.0f};
    amr_pose_t z = {0.0f, 0.0f, 0.0f};
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &bad, NULL, NULL), AMR_ERR_ARG);
    bad.v_r = 0.0f;
    bad.v_l = INFINITY;
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &bad, NULL, NULL), AMR_ERR_ARG);
}
END_TEST

/* Lost commands: a robot 5 cm left of a reference moving along +x by
 * 0.06 m per period. While the encoders agree with the commands, gain 1 is
 * the deadbeat move (turn -0.695 rad to the chord, land on next). One
 * period whose encoders disagree with the last command (it was lost: the
 * wheels stood still) arms the lossy mode: the heading the move turns to
 * is bounded to -0.5 rad from the reference's direction and the gain to
 * 0.3, so w = 0.3 (-0.5) / Ts and v = (0.06 + 0.3 (p - 0.06)) / Ts with
 * p = 0.06 cos 0.5 + 0.05 sin 0.5 the chord's projection on that heading;
 * a turn in place keeps its target (only the gain); after
 * AMR_TRACKER_LOSS_HOLD agreeing periods the deadbeat move is back. */
START_TEST(lost_command_bounds_heading_and_gain_analytic)
{
    const double ts = 0.2, L = 0.25;
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 0u, 1.0f);
    amr_pose_t z = {0.0f, 0.05f, 0.0f}, pred;
    amr_traj_ref_t now = {0.0f, 0.0f, 0.0f, 0.3f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
    amr_traj_ref_t next = {0.06f, 0.0f, 0.0f, 0.3f, 0.0f, 0.06f, false, 0.0f, 0.0f, 0.0f, 0.0f};
    amr_tracker_sent_t still = {0.0f, 0.0f};
    amr_wheel_cmd_t c;
    /* after the reset the stopped wheels agree with "nothing sent" */
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &still, NULL, &pred), AMR_OK);
    ck_assert_uint_eq(tk.lossy, 0u);
    ck_assert_int_eq(amr_tracker_track(&tk, &pred, &now, &next, &c), AMR_OK);
    amr_pose_t p = z;
    amr_plant_step(&p, c.v_r, c.v_l, (float)L, (float)ts);
    ck_assert_msg(fabs(p.x - 0.06) < 1e-5 && fabs(p.y) < 1e-5, "deadbeat: (%.6f, %.6f)",
                  (double)p.x, (double)p.y);
    /* the command was lost: the encoders saw the wheels stand still */
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &still, NULL, &pred), AMR_OK);
    ck_assert_uint_eq(tk.lossy, AMR_TRACKER_LOSS_HOLD);
    ck_assert_uint_eq(tk.losses, 1u);
    ck_assert_int_eq(amr_tracker_track(&tk, &pred, &now, &next, &c), AMR_OK);
    double v = 0.5 * ((double)c.v_r + (double)c.v_l), w = ((double)c.v_r - (double)c.v_l) / L;
    double proj = 0.06 * cos(0.5) + 0.05 * sin(0.5);
    ck_assert_msg(fabs(w - 0.3 * -0.5 / ts) < 1e-5, "lossy w %.7f", w);
    ck_assert_msg(fabs(v - (0.06 + 0.3 * (proj - 0.06)) / ts) < 1e-5, "lossy v %.7f", v);
    /* in place: the turn to the target heading, at the lossy gain */
    amr_traj_ref_t here = {0.0f, 0.05f, 1.0f, 0.0f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &still, NULL, &pred), AMR_OK);
    ck_assert_uint_eq(tk.lossy, AMR_TRACKER_LOSS_HOLD); /* re-armed */
    ck_assert_int_eq(amr_tracker_track(&tk, &pred, &here, &here, &c), AMR_OK);
    w = ((double)c.v_r - (double)c.v_l) / L;
    ck_assert_msg(fabs(w - 0.3 * 1.0 / ts) < 1e-4 && fabs((double)c.v_r + (double)c.v_l) < 1e-6,
                  "in place: w %.7f", w);
    /* the encoders agree again (they report what was sent) */
    for (uint32_t k = 1; k <= AMR_TRACKER_LOSS_HOLD; ++k) {
        amr_tracker_sent_t odo = {c.v_r, c.v_l};
        ck_assert_int_eq(amr_tracker_predict(&tk, &z, &odo, NULL, &pred), AMR_OK);
        ck_assert_uint_eq(tk.lossy, AMR_TRACKER_LOSS_HOLD - k);
        ck_assert_int_eq(amr_tracker_track(&tk, &pred, &now, &next, &c), AMR_OK);
    }
    p = z;
    amr_plant_step(&p, c.v_r, c.v_l, (float)L, (float)ts);
    ck_assert_msg(fabs(p.x - 0.06) < 1e-5 && fabs(p.y) < 1e-5, "deadbeat again: (%.6f, %.6f)",
                  (double)p.x, (double)p.y);
    ck_assert_uint_eq(tk.losses, 2u);
}
END_TEST

/* A lost command slows the reference down (time scaling): on a straight
 * cruise at 0.4 m/s the reference advances scale * 0.4 * Ts per period,
 * the scale falling by (1 - 0.5) / 10 per period from the loss to 0.5,
 * held there until the lossy mode has run out (50 periods after the
 * loss), then rising back to 1 at the same rate; the reference's
 * deceleration is (1 - 0.5) 0.4 / (10 Ts) = 0.1 m/s^2, never a stop.
 * Edge cases: the scale at the loss period itself, the exact floor, the
 * period the mode runs out, no delay (speed kept), no odometry. */
START_TEST(lost_command_slows_reference_ramped_analytic)
{
    const double ts = 0.2, v = 0.4, step = (1.0 - 0.5) / 10.0;
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    limits(&lim);
    float xy[] = {0.5f, 4.0f, 9.5f, 4.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 2, &lim), AMR_OK);
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 1u, 1.0f); /* delay 1: nothing sent, so 0 should act */
    ck_assert_float_eq(amr_tracker_time_scale(&tk), 1.0f);
    amr_pose_t z = {0.5f, 4.0f, 0.0f};
    const amr_tracker_sent_t agree = {0.0f, 0.0f}, lost = {0.1f, 0.1f};
    float t = 1.0f; /* past the 0.8 s of acceleration: cruising at 0.4 m/s */
    amr_traj_ref_t prev, r;
    amr_traj_sample(&g_tr, t, &prev);
    double chord_prev = v * ts;
    for (uint32_t j = 1; j <= 70u; ++j) {
        /* period 1: the encoders disagree with what should have acted */
        ck_assert_int_eq(amr_tracker_predict(&tk, &z, j == 1u ? &lost : &agree, NULL, NULL), AMR_OK);
        double want = j <= 50u ? fmax(0.5, 1.0 - j * step) : fmin(1.0, 0.5 + (j - 50u) * step);
        float sc = amr_tracker_time_scale(&tk);
        ck_assert_msg(fabs(sc - want) < 1e-6, "period %u: scale %.7f, want %.7f", j, (double)sc, want);
        t += sc * (float)ts;
        amr_traj_sample(&g_tr, t, &r);
        ck_assert_float_eq_tol(r.v, 0.4f, 1e-4f); /* still on the cruise */
        double chord = hypot((double)r.x - prev.x, (double)r.y - prev.y);
        ck_assert_msg(fabs(chord - want * v * ts) < 1e-5, "period %u: chord %.6f, want %.6f", j,
                      chord, want * v * ts);
        double acc = (chord - chord_prev) / (ts * ts);
        ck_assert_msg(fabs(acc) <= step * v / ts + 1e-3, "period %u: acceleration %.5f", j, acc);
        chord_prev = chord;
        prev = r;
    }
    ck_assert_float_eq(amr_tracker_time_scale(&tk), 1.0f);
    ck_assert_uint_eq(tk.losses, 1u);
    /* without odometry nothing is watched; without a delay the loss is
     * seen after one period and the speed is kept: the scale stays 1 */
    tracker_with(&tk, 1.0f, 1u, 1.0f);
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, NULL, NULL), AMR_OK);
    ck_assert_float_eq(amr_tracker_time_scale(&tk), 1.0f);
    tracker_with(&tk, 1.0f, 0u, 1.0f);
    ck_assert_int_eq(amr_tracker_predict(&tk, &z, &lost, NULL, NULL), AMR_OK);
    ck_assert_uint_eq(tk.lossy, AMR_TRACKER_LOSS_HOLD);
    ck_assert_float_eq(amr_tracker_time_scale(&tk), 1.0f);
}
END_TEST

/* The commands in flight as the mission's brake sees them: under delay 2,
 * two straight commands of 0.3 m/s from the origin carry the robot to
 * x = 0.06 and 0.12 m (Eqs. 3-4); none after the reset. */
START_TEST(in_flight_poses_straight_analytic)
{
    amr_tracker_t tk;
    tracker_with(&tk, 1.0f, 2u, 1.0f);
    amr_pose_t z = {0.0f, 0.0f, 0.0f}, pred, p[AMR_TRACKER_MAX_DELAY];
    amr_wheel_cmd_t c;
    for (int k = 1; k <= 2; ++k) {
        ck_assert_int_eq(amr_tracker_predict(&tk, &z, NULL, NULL, &pred), AMR_OK);
        amr_traj_ref_t now = {pred.x, 0.0f, 0.0f, 0.3f, 0.0f, pred.x, false, 0.0f, 0.0f, 0.0f, 0.0f};
        amr_traj_ref_t next = {pred.x + 0.06f, 0.0f, 0.0f, 0.3f, 0.0f, pred.x + 0.06f, false, 0.0f, 0.0f, 0.0f, 0.0f};
        ck_assert_int_eq(amr_tracker_track(&tk, &pred, &now, &next, &c), AMR_OK);
    }
    ck_assert_uint_eq(amr_tracker_in_flight(&tk, p), 2u);
    for (int i = 0; i < 2; ++i) {
        ck_assert_msg(fabs(p[i].x - 0.06 * (i + 1)) < 1e-6 && fabs(p[i].y) < 1e-7 &&
                          fabs(p[i].theta) < 1e-7,
                      "pose %d: (%.7f, %.7f, %.7f)", i, (double)p[i].x, (double)p[i].y,
                      (double)p[i].theta);
    }
    amr_tracker_reset(&tk);
    ck_assert_uint_eq(amr_tracker_in_flight(&tk, p), 0u);
}
END_TEST

/* The mission plans in slices, a period each, holding the motors
 * (docs/architecture.md, "Planning in slices"): the periods pass until it
 * leaves PLAN; the state it leaves it for. */
static amr_mission_state_t plan_through(hal_ctx_t *hal, amr_mission_state_t st)
{
    for (int k = 0; k < 200 && st == AMR_MISSION_PLAN && hal_wait_tick(hal) == AMR_OK; ++k) {
        st = amr_mission_step(&g_m);
    }
    return st;
}

/* The whole mission on the host port: a wall between start and goal. */
START_TEST(mission_arrives_on_host_plant)
{
    amr_map_t m;
    empty_map(&m);
    for (int cy = 0; cy < 60; ++cy)
        for (int cx = 45; cx < 55; ++cx) amr_map_set(&m, cx, cy, true);
    static hal_ctx_t hal;
    ck_assert_int_eq(hal_host_init(&hal, 2.0f, 2.0f, (float)M_PI_2, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    ck_assert_int_eq(amr_mission_init(&g_m, &hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_IDLE);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 8.0f, 2.0f), AMR_OK);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_PLAN); /* the first slice */
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 8.0f, 2.0f), AMR_ERR_STATE);
    ck_assert_int_eq(plan_through(&hal, AMR_MISSION_PLAN), AMR_MISSION_TRACK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 8.0f, 2.0f), AMR_ERR_STATE);
    amr_mission_state_t st = AMR_MISSION_TRACK;
    float px = hal.pose.x, py = hal.pose.y, max_ct = 0.0f;
    loop_check_t lc = LOOP_CHECK_INIT;
    while (st == AMR_MISSION_TRACK && hal_wait_tick(&hal) == AMR_OK) {
        /* each driven step keeps the clearance (exact reference) */
        double clr = fmin(ref_clearance(&m, px, py, hal.pose.x, hal.pose.y),
                          ref_boundary(&m, px, py, hal.pose.x, hal.pose.y));
        LOOP_CHECK(&lc, clr >= 0.15 - 1e-5, "driven step (%.5f, %.5f) -> (%.5f, %.5f) at clearance %.5f", px, py,
                   hal.pose.x, hal.pose.y, clr);
        px = hal.pose.x;
        py = hal.pose.y;
        float ct = amr_traj_distance(&g_m.traj, px, py);
        max_ct = ct > max_ct ? ct : max_ct;
        st = amr_mission_step(&g_m);
    }
    LOOP_ASSERT(&lc);
    ck_assert_int_eq(st, AMR_MISSION_ARRIVED);
    ck_assert_float_le(hypotf(hal.pose.x - 8.0f, hal.pose.y - 2.0f), 0.02f);
    ck_assert_float_le(max_ct, 0.03f);
    /* arrived: the motors are stopped and stay stopped */
    ck_assert_float_eq(hal.cmd.v_r, 0.0f);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_ARRIVED);
}
END_TEST

START_TEST(mission_unreachable_goal_faults)
{
    amr_map_t m;
    empty_map(&m);
    for (int cy = 0; cy < MH; ++cy) amr_map_set(&m, 50, cy, true); /* a full wall */
    static hal_ctx_t hal;
    hal_host_init(&hal, 2.0f, 2.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 100);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    amr_mission_init(&g_m, &hal, &cfg);
    amr_mission_set_goal(&g_m, 8.0f, 2.0f);
    ck_assert_int_eq(plan_through(&hal, amr_mission_step(&g_m)), AMR_MISSION_FAULT);
    ck_assert_int_eq(g_m.fault, AMR_ERR_NO_PATH);
    ck_assert_str_eq(amr_mission_state_name(g_m.state), "fault");
}
END_TEST

static Suite *control_suite(void)
{
    Suite *s = suite_create("control");
    TCase *t = tcase_create("trajectory");
    tcase_add_test(t, straight_line_trapezoid);
    tcase_add_test(t, corner_fillet_respects_limits);
    tcase_add_test(t, fillet_shrinks_near_an_obstacle_or_turns_in_place);
    tcase_add_test(t, fillet_radius_search);
    tcase_add_test(t, bad_trajectory_inputs);
    suite_add_tcase(s, t);
    TCase *u = tcase_create("tracking");
    tcase_set_timeout(u, 60);
    tcase_add_test(u, tracker_deadbeat_step);
    tcase_add_test(u, predictor_converges_on_delayed_plant_analytic);
    tcase_add_test(u, predictor_keeps_deadbeat_under_delay);
    tcase_add_test(u, filter_gain_is_steady_state_kalman);
    tcase_add_test(u, filter_attenuates_alternating_noise);
    tcase_add_test(u, predictor_edge_cases);
    tcase_add_test(u, odometry_prior_analytic);
    tcase_add_test(u, lost_command_bounds_heading_and_gain_analytic);
    tcase_add_test(u, lost_command_slows_reference_ramped_analytic);
    tcase_add_test(u, in_flight_poses_straight_analytic);
    tcase_add_test(u, mission_arrives_on_host_plant);
    tcase_add_test(u, mission_unreachable_goal_faults);
    suite_add_tcase(s, u);
    return s;
}

AMR_CHECK_MAIN(control_suite)
