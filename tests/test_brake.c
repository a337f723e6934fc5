/* Suite "brake" (issue 15, item 5): planned stops along the reference
 * (amr/brake.h). Braking from full speed on a straight line and on a
 * spiral keeps every limit per period, with the accelerations and the
 * wheel torques computed here by hand from the commands (Eqs. 25-30 in
 * double), and stops within v^2 / (2 a_max) + one period; resuming
 * reaches the profile again; the governed turn in place; a mission held
 * by a parked peer brakes (no period beyond a_max) and keeps the
 * separation; a map update right in front of the robot is an immediate
 * stop, and counted. */
#include <math.h>
#include <string.h>

#include "amr/brake.h"
#include "amr/mission.h"
#include "amr_check.h"
#include "hal_host.h"

#define MW 200
#define MH 100
#define TS ((double)AMR_CONTROL_PERIOD_S)
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_traj_t g_tr;
static amr_mission_t g_m;

static void empty_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.05f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
}

/* One period's command (V, W) after (vp, wp), checked by hand against
 * every limit: Eqs. 25-26 (a, alpha), 27-30 (force, torque, wheel
 * torques), the wheel speeds V +- W L / 2, V <= v_max, |W| <= w_max. */
static void check_period(const amr_traj_limits_t *l, double v, double w, double vp, double wp)
{
    const double tol = 1.001, eps = 1e-6;
    double a = (v - vp) / TS, al = (w - wp) / TS;
    ck_assert_double_le(fabs(a), tol * l->a_max + eps);
    ck_assert_double_le(fabs(al), tol * l->alpha_max + eps);
    double F = l->M * a, T = l->I * al, k = 2.0 * l->r / l->L;
    double tr = (l->r * F + k * T) / 2.0, tl = (l->r * F - k * T) / 2.0;
    ck_assert_double_le(fabs(tr), tol * l->torque_max);
    ck_assert_double_le(fabs(tl), tol * l->torque_max);
    ck_assert_double_le(fabs(v + w * l->L / 2.0), tol * l->wheel_max + eps);
    ck_assert_double_le(fabs(v - w * l->L / 2.0), tol * l->wheel_max + eps);
    ck_assert_double_le(v, tol * l->v_max + eps);
    ck_assert_double_le(fabs(w), tol * l->w_max + eps);
}

/* Follows the profile to t_brake, then brakes to rest: every period within
 * the limits, at rest within the analytic distance; then resumes until
 * the governor lets go, within the limits too, and on the profile's
 * timing after. Returns the speed braking began at. */
static double brake_and_resume(float t_brake, double *kappa_at)
{
    const amr_traj_limits_t *l = &g_tr.lim;
    amr_brake_t b;
    memset(&b, 0, sizeof b);
    amr_brake_reset(&b);
    float t = 0.0f;
    double vp = 0.0, wp = 0.0;
    while (t < t_brake) {
        t += amr_brake_step(&b, &g_tr, t, AMR_CONTROL_PERIOD_S, false, AMR_CONTROL_PERIOD_S);
        check_period(l, b.v, b.w, vp, wp);
        vp = b.v;
        wp = b.w;
    }
    ck_assert(!b.governed);
    amr_traj_ref_t r0, r1;
    amr_traj_sample(&g_tr, t, &r0);
    *kappa_at = r0.kappa;
    double v0 = vp;
    int k = 0;
    for (; k < 40 && !amr_brake_at_rest(&b); ++k) {
        t += amr_brake_step(&b, &g_tr, t, AMR_CONTROL_PERIOD_S, true, AMR_CONTROL_PERIOD_S);
        check_period(l, b.v, b.w, vp, wp);
        vp = b.v;
        wp = b.w;
    }
    ck_assert(amr_brake_at_rest(&b));
    ck_assert_uint_eq(b.stops, 1);
    amr_traj_sample(&g_tr, t, &r1);
    double dist = (double)r1.s - (double)r0.s;
    ck_assert_double_le(dist, v0 * v0 / (2.0 * l->a_max) + v0 * TS);
    ck_assert_double_gt(dist, 0.0);
    /* stays at rest while stopping */
    ck_assert_float_eq(amr_brake_step(&b, &g_tr, t, AMR_CONTROL_PERIOD_S, true, AMR_CONTROL_PERIOD_S), 0.0f);
    /* resumes under the limits, back on the profile */
    for (k = 0; k < 60 && b.governed; ++k) {
        t += amr_brake_step(&b, &g_tr, t, AMR_CONTROL_PERIOD_S, false, AMR_CONTROL_PERIOD_S);
        check_period(l, b.v, b.w, vp, wp);
        vp = b.v;
        wp = b.w;
    }
    ck_assert(!b.governed);
    ck_assert_float_eq(amr_brake_step(&b, &g_tr, t, AMR_CONTROL_PERIOD_S, false, AMR_CONTROL_PERIOD_S),
                       AMR_CONTROL_PERIOD_S);
    return v0;
}

START_TEST(brake_on_a_line_and_on_a_spiral)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    const float line[4] = {1.0f, 2.5f, 9.0f, 2.5f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, line, 2, &lim), AMR_OK);
    double kap;
    double v0 = brake_and_resume(0.5f * g_tr.duration, &kap);
    ck_assert_double_ge(v0, 0.999 * lim.v_max); /* from full speed */
    /* a corner: brake where the curvature is on its way up */
    const float corner[6] = {1.0f, 1.0f, 6.0f, 1.0f, 6.0f, 4.5f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, corner, 3, &lim), AMR_OK);
    float t_sp = -1.0f;
    for (float t = 0.0f; t < g_tr.duration; t += 0.01f) {
        amr_traj_ref_t r;
        amr_traj_sample(&g_tr, t, &r);
        if (fabsf(r.kappa) > 0.5f && r.v > 0.2f) {
            t_sp = t;
            break;
        }
    }
    ck_assert_float_gt(t_sp, 0.0f);
    v0 = brake_and_resume(t_sp, &kap);
    ck_assert_double_gt(fabs(kap), 0.3);
    ck_assert_double_gt(v0, 0.2);
}
END_TEST

/* The governed turn in place: from rest by pi/2 and by -3, each step's
 * change within alpha Ts, at most w_max, ending at rest on the heading. */
START_TEST(turn_in_place_within_the_limits)
{
    const float alpha = 1.9f, wmax = 4.8f, ts = AMR_CONTROL_PERIOD_S;
    const float turns[3] = {1.5707963f, -3.0f, 0.004f};
    for (int i = 0; i < 3; ++i) {
        float rem = turns[i], w = 0.0f;
        int k = 0;
        for (; k < 100 && (fabsf(rem) > 1e-5f || w != 0.0f); ++k) {
            float wn = amr_brake_turn_rate(rem, w, alpha, wmax, ts, false);
            ck_assert_float_le(fabsf(wn - w), alpha * ts * 1.0001f);
            ck_assert_float_le(fabsf(wn), wmax);
            rem -= wn * ts;
            w = wn;
        }
        ck_assert_float_le(fabsf(rem), 1e-5f);
        ck_assert_float_eq(w, 0.0f);
        ck_assert_int_lt(k, 100);
    }
    /* braking a turn */
    ck_assert_float_eq(amr_brake_turn_rate(1.0f, 1.0f, alpha, wmax, ts, true), 1.0f - alpha * ts);
    ck_assert_float_eq(amr_brake_turn_rate(1.0f, -0.2f, alpha, wmax, ts, true), 0.0f);
}
END_TEST

static void start(amr_map_t *m, hal_ctx_t *hal)
{
    ck_assert_int_eq(hal_host_init(hal, 1.0f, 2.5f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, m);
    cfg.robot_id = 1;
    ck_assert_int_eq(amr_mission_init(&g_m, hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 9.0f, 2.5f), AMR_OK);
}

/* A robot of the fleet parked on the goal: the mission brakes from full
 * speed (no period beyond a_max), stops short keeping separation + margin,
 * and no stop was immediate. */
START_TEST(hold_for_a_peer_brakes_and_keeps_the_separation)
{
    amr_map_t m;
    empty_map(&m);
    static hal_ctx_t hal;
    start(&m, &hal);
    hal_peer_t p = {0, 9.0f, 2.5f, 0.0f, 0.0f, (int8_t)AMR_MISSION_ARRIVED, 0};
    ck_assert_int_eq(hal_host_set_peer(&hal, &p), AMR_OK);
    amr_mission_state_t st = AMR_MISSION_PLAN;
    float dmin = 1e9f, vp = 0.0f, vmax = 0.0f;
    for (int k = 0; k < 2000 && (st == AMR_MISSION_TRACK || st == AMR_MISSION_PLAN); ++k) {
        st = amr_mission_step(&g_m);
        ck_assert_float_le(fabsf(g_m.cmd.v - vp), g_m.cfg.limits.a_max * AMR_CONTROL_PERIOD_S * 1.001f);
        vp = g_m.cmd.v;
        vmax = fmaxf(vmax, vp);
        hal_wait_tick(&hal);
        dmin = fminf(dmin, hypotf(hal.pose.x - 9.0f, hal.pose.y - 2.5f));
    }
    ck_assert_int_eq(st, AMR_MISSION_ARRIVED);
    ck_assert(g_m.arrived_short);
    ck_assert_float_ge(vmax, 0.399f);
    ck_assert_float_ge(dmin, g_m.cfg.peer_separation + g_m.cfg.peer_margin - 1e-3f);
    ck_assert_uint_eq(g_m.immediate_stops, 0);
    ck_assert_uint_ge(g_m.brake.stops, 1);
}
END_TEST

/* A wall appears right in front of the robot at full speed: braking
 * would run into it, so the mission stops at once, and counts it. */
START_TEST(immediate_stop_is_counted)
{
    amr_map_t m;
    empty_map(&m);
    static hal_ctx_t hal;
    start(&m, &hal);
    amr_mission_state_t st = AMR_MISSION_PLAN;
    for (int k = 0; k < 200 && !(st == AMR_MISSION_TRACK && hal.pose.x > 4.0f); ++k) {
        st = amr_mission_step(&g_m);
        hal_wait_tick(&hal);
    }
    ck_assert_float_ge(g_m.cmd.v, 0.399f);
    int cx = (int)((hal.pose.x + 0.3f) / 0.05f); /* 0.3 m ahead: inside the clearance at once */
    for (int cy = 20; cy < 80; ++cy) amr_map_set(&m, cx, cy, true);
    hal_host_map_changed(&hal);
    hal_wait_tick(&hal);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_PLAN);
    ck_assert_uint_eq(g_m.immediate_stops, 1);
    ck_assert_uint_eq(g_m.blocked_replans, 1);
}
END_TEST

static Suite *brake_suite(void)
{
    Suite *s = suite_create("brake");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, brake_on_a_line_and_on_a_spiral);
    tcase_add_test(tc, turn_in_place_within_the_limits);
    tcase_add_test(tc, hold_for_a_peer_brakes_and_keeps_the_separation);
    tcase_add_test(tc, immediate_stop_is_counted);
    suite_add_tcase(s, tc);
    return s;
}

AMR_CHECK_MAIN(brake_suite)
