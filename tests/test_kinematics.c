/* Inverse kinematics and dynamics (Eqs. 23-30), yaw-priority saturation,
 * the kinematic plant (Eqs. 3-5) and the float trigonometry, against values
 * derived by hand and closed forms. Edge cases are named after PX4's
 * RoverDifferentialKinematics tests. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "amr/kinematics.h"
#include "amr/mathf.h"
#include "amr/robot_model.h"
#include "amr_check.h"
#include "check_loop.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static amr_robot_params_t P;

static void setup(void) { amr_robot_params_paper(&P); }

START_TEST(all_zero_input)
{
    amr_wheel_cmd_t c;
    ck_assert_int_eq(amr_inverse_dynamics(&P, 0, 0, 0, 0, 0.2f, &c), AMR_OK);
    ck_assert(c.v == 0 && c.w == 0 && c.acc_lin == 0 && c.acc_ang == 0 && c.force == 0);
    ck_assert(c.torque == 0 && c.tau_r == 0 && c.tau_l == 0 && c.v_r == 0 && c.v_l == 0);
    float v, w;
    ck_assert_int_eq(amr_twist_from_derivatives(0, 0, 0, 0, &v, &w), AMR_OK);
    ck_assert(v == 0 && w == 0);
}
END_TEST

START_TEST(straight_line_accelerating)
{
    /* 0.3 -> 0.5 m/s over Ts = 0.2 s: a = 1 m/s^2, F = M a = 1.13 N,
     * tau_R = tau_L = r F / 2 = 0.019775 N m. */
    amr_wheel_cmd_t c;
    ck_assert_int_eq(amr_inverse_dynamics(&P, 0.5f, 0, 0.3f, 0, 0.2f, &c), AMR_OK);
    ck_assert_float_eq_tol(c.acc_lin, 1.0f, 1e-5f);
    ck_assert_float_eq_tol(c.force, 1.13f, 1e-5f);
    ck_assert_float_eq_tol(c.tau_r, 0.019775f, 1e-6f);
    ck_assert_float_eq_tol(c.tau_l, 0.019775f, 1e-6f);
    ck_assert_float_eq(c.v_r, 0.5f);
    ck_assert_float_eq(c.v_l, 0.5f);
    ck_assert_float_eq(c.torque, 0.0f);
}
END_TEST

START_TEST(rotate_in_place)
{
    /* w 0 -> 1 rad/s: alpha = 5 rad/s^2, tau_a = I alpha = 1.8 N m,
     * tau_R = (2 r / L) tau_a / 2 = 0.28 * 1.8 / 2 = 0.252 N m = -tau_L;
     * wheels +- w L / 2 = +- 0.125 m/s. */
    amr_wheel_cmd_t c;
    ck_assert_int_eq(amr_inverse_dynamics(&P, 0, 1.0f, 0, 0, 0.2f, &c), AMR_OK);
    ck_assert_float_eq_tol(c.acc_ang, 5.0f, 1e-5f);
    ck_assert_float_eq_tol(c.torque, 1.8f, 1e-5f);
    ck_assert_float_eq_tol(c.tau_r, 0.252f, 1e-5f);
    ck_assert_float_eq_tol(c.tau_l, -0.252f, 1e-5f);
    ck_assert_float_eq_tol(c.v_r, 0.125f, 1e-7f);
    ck_assert_float_eq_tol(c.v_l, -0.125f, 1e-7f);
    ck_assert_float_eq(c.force, 0.0f);
}
END_TEST

START_TEST(circle_of_known_radius)
{
    /* A circle of radius R = 1.2 m at V = 0.4 m/s, CCW: w = V / R, wheels
     * V (1 +- L / (2 R)); steady, so no force and no torque. The twist
     * comes from the circle's derivatives (Eqs. 23-24 corrected). */
    const double R = 1.2, V = 0.4, om = V / R;
    for (double t = 0.0; t < 20.0; t += 1.7) {
        float xd = (float)(-R * om * sin(om * t)), yd = (float)(R * om * cos(om * t));
        float xdd = (float)(-R * om * om * cos(om * t)), ydd = (float)(-R * om * om * sin(om * t));
        float v, w;
        ck_assert_int_eq(amr_twist_from_derivatives(xd, yd, xdd, ydd, &v, &w), AMR_OK);
        ck_assert_double_eq_tol(v, V, 1e-6);
        ck_assert_double_eq_tol(w, om, 1e-6);
        amr_wheel_cmd_t c;
        ck_assert_int_eq(amr_inverse_dynamics(&P, v, w, v, w, 0.2f, &c), AMR_OK);
        ck_assert_double_eq_tol(c.v_r, V * (1.0 + 0.25 / (2.0 * R)), 1e-6);
        ck_assert_double_eq_tol(c.v_l, V * (1.0 - 0.25 / (2.0 * R)), 1e-6);
        ck_assert_float_eq(c.tau_r, 0.0f);
        ck_assert_float_eq(c.tau_l, 0.0f);
    }
    /* Clockwise: w < 0, the left wheel is the outer one. */
    float v, w;
    amr_twist_from_derivatives(0.4f, 0.0f, 0.0f, -0.4f * 0.4f / 1.2f, &v, &w);
    ck_assert_float_eq_tol(w, -1.0f / 3.0f, 1e-6f);
}
END_TEST

START_TEST(circle_spin_up_torques)
{
    /* From rest onto the same circle in one sample: F = M V / Ts,
     * tau_a = I w / Ts; wheels share F and split tau_a by 2 r / L. */
    const float V = 0.4f, W = 0.4f / 1.2f, Ts = 0.2f;
    amr_wheel_cmd_t c;
    ck_assert_int_eq(amr_inverse_dynamics(&P, V, W, 0, 0, Ts, &c), AMR_OK);
    double F = 1.13 * 0.4 / 0.2, Ta = 0.36 * (0.4 / 1.2) / 0.2;
    ck_assert_double_eq_tol(c.force, F, 1e-5);
    ck_assert_double_eq_tol(c.torque, Ta, 1e-5);
    ck_assert_double_eq_tol(c.tau_r, (0.035 * F + 0.28 * Ta) / 2.0, 1e-6);
    ck_assert_double_eq_tol(c.tau_l, (0.035 * F - 0.28 * Ta) / 2.0, 1e-6);
}
END_TEST

START_TEST(unit_saturation_yaw_priority)
{
    float v, w;
    /* within limits: unchanged */
    ck_assert_int_eq(amr_saturate_yaw_priority(0.2f, 1.0f, 0.25f, 0.6f, &v, &w), AMR_OK);
    ck_assert_float_eq(v, 0.2f);
    ck_assert_float_eq_tol(w, 1.0f, 1e-6f);
    /* v = 1, w = 4: the turn needs 0.5 of 0.6, v gets the remaining 0.1 */
    amr_saturate_yaw_priority(1.0f, 4.0f, 0.25f, 0.6f, &v, &w);
    ck_assert_float_eq_tol(w, 4.0f, 1e-6f);
    ck_assert_float_eq_tol(v, 0.1f, 1e-6f);
    ck_assert_float_le(fabsf(v + w * 0.125f), 0.6f + 1e-6f);
    /* w = 10: the turn alone exceeds the wheels: w = 0.6 / 0.125, v = 0 */
    amr_saturate_yaw_priority(-1.0f, -10.0f, 0.25f, 0.6f, &v, &w);
    ck_assert_float_eq_tol(w, -4.8f, 1e-5f);
    ck_assert_float_eq(v, 0.0f);
}
END_TEST

START_TEST(invalid_parameters)
{
    amr_wheel_cmd_t c;
    float v, w;
    const float bad[] = {0.0f, -0.1f, NAN, INFINITY};
    for (int i = 0; i < 4; ++i) {
        amr_robot_params_t q = P;
        q.L = bad[i];
        ck_assert_int_eq(amr_inverse_dynamics(&q, 0.1f, 0.1f, 0, 0, 0.2f, &c), AMR_ERR_ARG);
        q = P;
        q.r = bad[i];
        ck_assert_int_eq(amr_robot_params_check(&q), AMR_ERR_ARG);
        q = P;
        q.M = bad[i];
        ck_assert_int_eq(amr_robot_params_check(&q), AMR_ERR_ARG);
        q = P;
        q.I = bad[i];
        ck_assert_int_eq(amr_robot_params_check(&q), AMR_ERR_ARG);
        ck_assert_int_eq(amr_inverse_dynamics(&P, 0.1f, 0.1f, 0, 0, bad[i], &c), AMR_ERR_ARG);
        ck_assert_int_eq(amr_saturate_yaw_priority(0.1f, 0.1f, bad[i], 0.6f, &v, &w), AMR_ERR_ARG);
        ck_assert_int_eq(amr_saturate_yaw_priority(0.1f, 0.1f, 0.25f, bad[i], &v, &w), AMR_ERR_ARG);
    }
    ck_assert_int_eq(amr_inverse_dynamics(&P, NAN, 0, 0, 0, 0.2f, &c), AMR_ERR_ARG);
    ck_assert_int_eq(amr_twist_from_derivatives(INFINITY, 0, 0, 0, &v, &w), AMR_ERR_ARG);
    ck_assert_int_eq(amr_inverse_dynamics(NULL, 0, 0, 0, 0, 0.2f, &c), AMR_ERR_ARG);
    /* a huge jump over a tiny Ts overflows: reported, not returned as inf */
    ck_assert_int_eq(amr_inverse_dynamics(&P, 3e38f, 0, -3e38f, 0, 1e-30f, &c), AMR_ERR_RANGE);
}
END_TEST

START_TEST(min_input_values)
{
    amr_wheel_cmd_t c;
    const float tiny[] = {FLT_MIN, 1e-45f, -FLT_MIN, FLT_EPSILON};
    for (int i = 0; i < 4; ++i) {
        ck_assert_int_eq(amr_inverse_dynamics(&P, tiny[i], tiny[i], 0, 0, 0.2f, &c), AMR_OK);
        ck_assert(isfinite(c.tau_r) && isfinite(c.tau_l) && isfinite(c.v_r) && isfinite(c.v_l));
        float v, w;
        ck_assert_int_eq(amr_twist_from_derivatives(tiny[i], tiny[i], tiny[i], tiny[i], &v, &w), AMR_OK);
        ck_assert(isfinite(v) && w == 0.0f); /* no heading at such speeds */
    }
}
END_TEST

START_TEST(plant_straight_and_in_place)
{
    amr_pose_t p = {1.0f, 2.0f, 0.0f};
    for (int i = 0; i < 10; ++i) amr_plant_step(&p, 0.5f, 0.5f, 0.25f, 0.2f);
    ck_assert_float_eq_tol(p.x, 2.0f, 1e-5f);
    ck_assert_float_eq(p.y, 2.0f);
    amr_pose_t q = {1.0f, 2.0f, 0.0f};
    /* wheels +-0.125 m/s: theta += 0.25 * 0.2 / 0.25 = 0.2 rad a step, CCW */
    for (int i = 0; i < 5; ++i) amr_plant_step(&q, 0.125f, -0.125f, 0.25f, 0.2f);
    ck_assert_float_eq(q.x, 1.0f);
    ck_assert_float_eq(q.y, 2.0f);
    ck_assert_float_eq_tol(q.theta, 1.0f, 1e-5f);
    /* wrap to (-pi, pi] */
    for (int i = 0; i < 20; ++i) amr_plant_step(&q, 0.125f, -0.125f, 0.25f, 0.2f);
    ck_assert_double_eq_tol(q.theta, 5.0 - 2.0 * M_PI, 1e-4);
}
END_TEST

START_TEST(plant_against_analytic_arcs)
{
    /* Constant wheel speeds: the plant's n-th pose has theta_n = theta0 + n phi
     * (phi = (v_r - v_l) Ts / L) and, in closed form,
     *   x_n = x0 + V Ts sin(n phi/2)/sin(phi/2) cos(theta0 + (n+1) phi/2),
     * (y with sin): points on a circle of radius R' = V Ts / (2 sin(phi/2)),
     * the analytic arc of radius R = V L / (v_r - v_l) to O(phi^2). */
    const double vr = 0.45, vl = 0.35, L = 0.25, Ts = 0.2, V = 0.5 * (vr + vl);
    const double phi = (vr - vl) * Ts / L, th0 = 0.3;
    amr_pose_t p = {0.5f, -1.0f, (float)th0};
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int n = 1; n <= 120; ++n) {
        amr_plant_step(&p, (float)vr, (float)vl, (float)L, (float)Ts);
        double g = V * Ts * sin(n * phi / 2) / sin(phi / 2);
        double xe = 0.5 + g * cos(th0 + (n + 1) * phi / 2);
        double ye = -1.0 + g * sin(th0 + (n + 1) * phi / 2);
        LOOP_CHECK(&lc, fabs(p.x - xe) < 2e-5 && fabs(p.y - ye) < 2e-5, "step %d: (%g, %g) vs (%g, %g)", n, p.x,
                   p.y, xe, ye);
    }
    LOOP_ASSERT(&lc);
    /* and the discrete circle is the analytic one to phi^2 / 24 */
    double R = V * L / (vr - vl), Rd = V * Ts / (2 * sin(phi / 2));
    ck_assert_double_le(fabs(Rd - R) / R, phi * phi / 24 * 1.01);
}
END_TEST

START_TEST(trig_against_libm)
{
    loop_check_t lc = LOOP_CHECK_INIT;
    for (double x = -60.0; x <= 60.0; x += 0.0123) {
        float xf = (float)x;
        LOOP_CHECK(&lc, fabs(amr_sinf(xf) - sin((double)xf)) < 3e-7, "sin(%a) = %a, libm %a", (double)xf,
                   (double)amr_sinf(xf), sin((double)xf));
        LOOP_CHECK(&lc, fabs(amr_cosf(xf) - cos((double)xf)) < 3e-7, "cos(%a) = %a, libm %a", (double)xf,
                   (double)amr_cosf(xf), cos((double)xf));
    }
    for (double a = -3.2; a <= 3.2; a += 0.01) {
        for (double r = 1e-3; r < 1e3; r *= 7.3) {
            float y = (float)(r * sin(a)), x = (float)(r * cos(a));
            LOOP_CHECK(&lc, fabs(amr_atan2f(y, x) - atan2((double)y, (double)x)) < 4e-7,
                       "atan2(%a, %a) = %a, libm %a", (double)y, (double)x, (double)amr_atan2f(y, x),
                       atan2((double)y, (double)x));
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_float_eq(amr_atan2f(0, 0), 0.0f);
    ck_assert_float_eq_tol(amr_atan2f(0, -1), (float)M_PI, 1e-6f);
    ck_assert_float_eq_tol(amr_wrap_pi(7.0f), (float)(7.0 - 2 * M_PI), 1e-6f);
    ck_assert_float_eq_tol(amr_wrap_pi(-(float)M_PI), (float)M_PI, 1e-6f);
}
END_TEST

/* The loop amr_wrap_pi always used, for |x| <= AMR_WRAP_PI_LOOP_MAX. */
static float wrap_pi_steps(float x)
{
    const float two_pi = 6.28318530717959f, pi = 3.14159265358979f;
    while (x > pi) x -= two_pi;
    while (x <= -pi) x += two_pi;
    return x;
}

/* x wrapped exactly modulo the float 2 pi (fmod is exact), then into
 * (-pi, pi] by one step (exact too: Sterbenz). */
static float wrap_pi_exact(float x)
{
    const float two_pi = 6.28318530717959f, pi = 3.14159265358979f;
    double r = fmod((double)x, (double)two_pi);
    if (r > (double)pi) r -= (double)two_pi;
    if (r <= -(double)pi) r += (double)two_pi;
    return (float)r;
}

static bool same_bits(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* The old loop subtracted 2 pi until x <= pi: from 2^27 on a step no
 * longer changes x and it never ended (run --heading 1.4e8). */
START_TEST(wrap_pi_huge_ends_exact_2pow27_1e30_flt_max)
{
    const float xs[] = {134217728.0f, 1.4e8f, 16777216.0f, 33554432.0f, 1e30f, FLT_MAX,
                        256.00003f, 257.0f, 1e5f, 3.0e9f};
    loop_check_t lc = LOOP_CHECK_INIT;
    for (unsigned i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            float x = (float)sgn * xs[i], got = amr_wrap_pi(x), want = wrap_pi_exact(x);
            LOOP_CHECK(&lc, same_bits(got, want), "wrap_pi(%a) = %a, want %a", (double)x, (double)got,
                       (double)want);
        }
    }
    /* a sweep over every binade up to FLT_MAX: always in (-pi, pi] and exact */
    for (uint32_t b = 0x43800001u; b < 0x7f800000u; b += 65521u) {
        float x;
        memcpy(&x, &b, sizeof x);
        float got = amr_wrap_pi(x);
        LOOP_CHECK(&lc, same_bits(got, wrap_pi_exact(x)) && got > -AMR_PI_F && got <= AMR_PI_F,
                   "wrap_pi(%a) = %a", (double)x, (double)got);
    }
    LOOP_ASSERT(&lc);
}
END_TEST

START_TEST(wrap_pi_infinite_and_nan_give_nan)
{
    ck_assert(isnan(amr_wrap_pi(INFINITY)));
    ck_assert(isnan(amr_wrap_pi(-INFINITY)));
    ck_assert(isnan(amr_wrap_pi(NAN)));
    ck_assert(isnan(amr_wrap_pi(-NAN)));
}
END_TEST

START_TEST(wrap_pi_edges_pi_minus_pi_zero_loop_max)
{
    const float pi = 3.14159265358979f, two_pi = 6.28318530717959f;
    ck_assert(same_bits(amr_wrap_pi(pi), pi));              /* pi is in (-pi, pi] */
    ck_assert(same_bits(amr_wrap_pi(-pi), pi));             /* -pi is not */
    ck_assert(same_bits(amr_wrap_pi(nextafterf(-pi, 0.0f)), nextafterf(-pi, 0.0f)));
    ck_assert(same_bits(amr_wrap_pi(0.0f), 0.0f));
    ck_assert(same_bits(amr_wrap_pi(-0.0f), -0.0f));
    ck_assert(same_bits(amr_wrap_pi(two_pi), 0.0f));
    ck_assert(same_bits(amr_wrap_pi(FLT_MIN), FLT_MIN));
    ck_assert(same_bits(amr_wrap_pi(AMR_WRAP_PI_LOOP_MAX), wrap_pi_steps(AMR_WRAP_PI_LOOP_MAX)));
    ck_assert(same_bits(amr_wrap_pi(-AMR_WRAP_PI_LOOP_MAX), wrap_pi_steps(-AMR_WRAP_PI_LOOP_MAX)));
    float above = nextafterf(AMR_WRAP_PI_LOOP_MAX, INFINITY);
    ck_assert(same_bits(amr_wrap_pi(above), wrap_pi_exact(above)));
}
END_TEST

/* Below the bound the steps are those of before, bit for bit (the target
 * tests compare host and QEMU runs, and old logs replay the same). */
START_TEST(wrap_pi_small_keeps_old_bits)
{
    loop_check_t lc = LOOP_CHECK_INIT;
    for (float x = -AMR_WRAP_PI_LOOP_MAX; x <= AMR_WRAP_PI_LOOP_MAX; x += 0.0371f) {
        float got = amr_wrap_pi(x), want = wrap_pi_steps(x);
        LOOP_CHECK(&lc, same_bits(got, want), "wrap_pi(%a) = %a, steps %a", (double)x, (double)got,
                   (double)want);
    }
    LOOP_ASSERT(&lc);
}
END_TEST

/* The paper's model is the default configuration, bit for bit (issue 15:
 * robots/paper.yaml changes nothing), and its rules hold. */
START_TEST(robot_model_paper_is_the_default)
{
    static amr_mission_config_t a, b;
    amr_robot_model_t m;
    amr_robot_model_paper(&m);
    ck_assert_int_eq(amr_robot_model_check(&m), AMR_OK);
    amr_mission_config_default(&a, NULL);
    amr_mission_config_default(&b, NULL);
    amr_mission_config_set_robot(&b, &m);
    ck_assert(memcmp(&a, &b, sizeof a) == 0);
    amr_objective_t oa, ob;
    amr_objective_default(&oa);
    amr_objective_default(&ob);
    amr_objective_set_robot(&ob, &m);
    ck_assert(memcmp(&oa, &ob, sizeof oa) == 0);
    amr_robot_model_t bad = m;
    bad.v_max = 0.61f; /* faster than the wheels */
    ck_assert_int_eq(amr_robot_model_check(&bad), AMR_ERR_ARG);
    bad = m;
    bad.w_max = 4.81f; /* beyond 2 wheel_max / L */
    ck_assert_int_eq(amr_robot_model_check(&bad), AMR_ERR_ARG);
    bad = m;
    bad.jerk_max = -1.0f;
    ck_assert_int_eq(amr_robot_model_check(&bad), AMR_ERR_ARG);
    bad = m;
    bad.torque_max = NAN;
    ck_assert_int_eq(amr_robot_model_check(&bad), AMR_ERR_ARG);
    ck_assert_int_eq(amr_robot_model_check(NULL), AMR_ERR_ARG);
}
END_TEST

static Suite *kinematics_suite(void)
{
    Suite *s = suite_create("kinematics");
    TCase *t = tcase_create("inverse_model");
    tcase_add_checked_fixture(t, setup, NULL);
    tcase_add_test(t, all_zero_input);
    tcase_add_test(t, straight_line_accelerating);
    tcase_add_test(t, rotate_in_place);
    tcase_add_test(t, circle_of_known_radius);
    tcase_add_test(t, circle_spin_up_torques);
    tcase_add_test(t, unit_saturation_yaw_priority);
    tcase_add_test(t, invalid_parameters);
    tcase_add_test(t, min_input_values);
    tcase_add_test(t, robot_model_paper_is_the_default);
    suite_add_tcase(s, t);
    TCase *p = tcase_create("plant");
    tcase_add_test(p, plant_straight_and_in_place);
    tcase_add_test(p, plant_against_analytic_arcs);
    tcase_add_test(p, trig_against_libm);
    tcase_add_test(p, wrap_pi_huge_ends_exact_2pow27_1e30_flt_max);
    tcase_add_test(p, wrap_pi_infinite_and_nan_give_nan);
    tcase_add_test(p, wrap_pi_edges_pi_minus_pi_zero_loop_max);
    tcase_add_test(p, wrap_pi_small_keeps_old_bits);
    suite_add_tcase(s, p);
    return s;
}

AMR_CHECK_MAIN(kinematics_suite)
