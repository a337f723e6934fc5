/* Suite "smooth" (issue 15, items 2 and 3): the trajectory's geometry is
 * curvature-continuous and keeps the clearance, and its timing keeps every
 * limit, each checked by a method of its own:
 *   - the curvature by the Menger curvature of three points of the curve
 *     (the circle through them), and its continuity by brute force at
 *     0.5 mm (no jump beyond what the curvature's slope explains);
 *   - the clearance of the curve at 1 mm and of the chords the robot
 *     drives at Ts, against every occupied cell in double (ref_geom.h);
 *   - the limits on the reference sampled at 1 kHz, by finite differences
 *     of its speed and turn rate and Eqs. 25-30 computed here by hand,
 *     with a torque limit low enough to bind (so that ignoring it fails);
 *   - a turn in place under w_max and the torque, against its closed form;
 *   - amr_traj_accel_range against the constraints written out by hand.
 * The time-optimality against TOPP-RA is tools/tests/test_topp_profile.py. */
#include <math.h>
#include <string.h>

#include "amr/trajectory.h"
#include "amr_check.h"
#include "ref_geom.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef M_PI_2
#define M_PI_2 1.57079632679489661923
#endif

#define MW 200
#define MH 200
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_traj_t g_tr;

static void empty_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.05f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
}

/* A deterministic zig-zag of n points with turns of 20-150 degrees. */
static uint32_t zigzag(float *xy, uint32_t n, uint32_t seed)
{
    float x = 1.0f, y = 5.0f, h = 0.0f;
    xy[0] = x;
    xy[1] = y;
    for (uint32_t i = 1; i < n; ++i) {
        seed = seed * 1103515245u + 12345u;
        float turn = (20.0f + (float)((seed >> 16) % 131u)) * 3.14159265f / 180.0f;
        if (i > 1) h += (i % 2u) ? turn : -turn;
        seed = seed * 1103515245u + 12345u;
        float len = 0.6f + 0.1f * (float)((seed >> 16) % 10u);
        x += len * cosf(h);
        y += len * sinf(h);
        xy[2 * i] = x;
        xy[2 * i + 1] = y;
    }
    return n;
}

/* The curvature of the circle through three points, signed CCW. */
static double menger(double ax, double ay, double bx, double by, double cx, double cy)
{
    double cr = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    double ab = hypot(bx - ax, by - ay), bc = hypot(cx - bx, cy - by), ca = hypot(ax - cx, ay - cy);
    return 2.0 * cr / (ab * bc * ca);
}

START_TEST(curvature_is_continuous_brute_force)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    float xy[2 * 8];
    zigzag(xy, 8, 7u + (uint32_t)_i);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 8, &lim), AMR_OK);
    ck_assert_uint_eq(g_tr.sharp_corners, 0);
    double dkmax = 0.0;
    for (uint32_t i = 0; i < g_tr.n_pieces; ++i) {
        const amr_piece_t *p = &g_tr.piece[i];
        if (p->kind == AMR_PIECE_SPIRAL) {
            dkmax = fmax(dkmax, fabs(p->curvature) / (0.5 * p->length));
        }
    }
    const double ds = 5e-4, h = 5e-3; /* brute-force step; Menger spacing */
    float px, py, ph, pk;
    amr_traj_point(&g_tr, 0.0f, &px, &py, &ph, &pk);
    double worst_menger = 0.0, worst_jump = 0.0;
    for (double s = ds; s < g_tr.length; s += ds) {
        float x, y, hd, k;
        amr_traj_point(&g_tr, (float)s, &x, &y, &hd, &k);
        ck_assert_double_le(hypot(x - px, y - py), ds * (1.0 + 1e-3) + 1e-6);
        ck_assert_double_le(fabs(remainder((double)hd - ph, 2.0 * M_PI)), 0.5 * (dkmax * ds + fabs(k) + fabs(pk)) * ds + 1e-5);
        worst_jump = fmax(worst_jump, fabs((double)k - pk) - dkmax * ds);
        if (s > h && s + h < g_tr.length) {
            float ax, ay, bx, by, t1, t2;
            amr_traj_point(&g_tr, (float)(s - h), &ax, &ay, &t1, &t2);
            amr_traj_point(&g_tr, (float)(s + h), &bx, &by, &t1, &t2);
            double km = menger(ax, ay, x, y, bx, by);
            /* over +-h the curvature changes by at most dkmax h; the
             * float positions add about 1e-7 / h^2 */
            worst_menger = fmax(worst_menger, fabs(km - k) - dkmax * h - 2e-2);
        }
        px = x;
        py = y;
        ph = hd;
        pk = k;
    }
    ck_assert_msg(worst_jump <= 1e-4, "curvature jumps by %g beyond its slope", worst_jump);
    ck_assert_msg(worst_menger <= 0.0, "curvature off the Menger curvature by %g", worst_menger);
}
END_TEST

START_TEST(smooth_curve_and_driven_chords_keep_the_clearance)
{
    amr_map_t m;
    empty_map(&m);
    /* a post (one 5 cm cell) 0.7 m inside each corner of a zig-zag:
     * the corners' curves must shrink to keep off them */
    for (int k = 0; k < 5; ++k) amr_map_set(&m, 40 + 20 * k, k % 2 ? 88 : 112, true);
    const float c = 0.15f;
    const float xy[] = {1.0f, 5.0f, 2.0f, 6.3f, 3.0f, 3.7f, 4.0f, 6.3f, 5.0f, 3.7f, 6.0f, 6.3f, 7.0f, 5.0f};
    for (uint32_t i = 0; i + 1 < 7; ++i) { /* the polyline itself keeps c */
        ck_assert_double_ge(ref_clearance(&m, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]), c);
    }
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, c, xy, 7, &lim), AMR_OK);
    float ax, ay, ah, ak;
    amr_traj_point(&g_tr, 0.0f, &ax, &ay, &ah, &ak);
    double worst = 1e9;
    for (double s = 1e-3; s <= g_tr.length; s += 1e-3) {
        float x, y, h, k;
        amr_traj_point(&g_tr, (float)s, &x, &y, &h, &k);
        worst = fmin(worst, ref_clearance(&m, ax, ay, x, y));
        ax = x;
        ay = y;
    }
    ck_assert_msg(worst >= c - 1e-5, "curve comes %g m from an obstacle", worst);
    ck_assert_msg(worst < c + 0.05, "the posts never came near (%g m): the test tests nothing", worst);
    amr_traj_ref_t a, b;
    amr_traj_sample(&g_tr, 0.0f, &a);
    worst = 1e9;
    for (uint32_t k = 1; !a.done; ++k) {
        amr_traj_sample(&g_tr, (float)k * lim.ts, &b);
        worst = fmin(worst, ref_clearance(&m, a.x, a.y, b.x, b.y));
        a = b;
    }
    ck_assert_msg(worst >= c - 1e-5, "a driven chord comes %g m from an obstacle", worst);
}
END_TEST

/* The limits at 1 kHz, by hand: finite differences of v and w over the
 * float times the sampler is given (as amr_sim run --reference-csv) and
 * the wheel torques of Eqs. 25-30 in double. */
static void check_limits_1khz(const amr_traj_limits_t *lim, double *tau_peak, double *alpha_peak)
{
    const double tol = 2e-3;
    amr_traj_ref_t p, r;
    amr_traj_sample(&g_tr, 0.0f, &p);
    *tau_peak = *alpha_peak = 0.0;
    const double rm = (double)lim->r * lim->M, ki = 2.0 * lim->r / lim->L * lim->I;
    for (uint32_t k = 1; !p.done; ++k) {
        float t0 = (float)((double)(k - 1u) / 1000.0), t1 = (float)((double)k / 1000.0);
        amr_traj_sample(&g_tr, t1, &r);
        double dt = (double)t1 - t0;
        double a = (r.v - p.v) / dt, al = (r.w - p.w) / dt;
        double tr = 0.5 * (rm * a + ki * al), tl = 0.5 * (rm * a - ki * al);
        double wheel = fmax(fabs(r.v + 0.5 * r.w * lim->L), fabs(r.v - 0.5 * r.w * lim->L));
        ck_assert_double_le(r.v, lim->v_max * (1.0 + tol));
        ck_assert_double_le(fabs(r.w), lim->w_max * (1.0 + tol));
        ck_assert_double_le(wheel, lim->wheel_max * (1.0 + tol));
        ck_assert_msg(fabs(a) <= lim->a_max * (1.0 + tol), "a %g at t %g", a, (double)t1);
        ck_assert_msg(fabs(al) <= lim->alpha_max * (1.0 + tol), "alpha %g at t %g", al, (double)t1);
        ck_assert_msg(fmax(fabs(tr), fabs(tl)) <= lim->torque_max * (1.0 + tol), "torque %g at t %g",
                      fmax(fabs(tr), fabs(tl)), (double)t1);
        *tau_peak = fmax(*tau_peak, fmax(fabs(tr), fabs(tl)));
        *alpha_peak = fmax(*alpha_peak, fabs(al));
        p = r;
    }
}

START_TEST(profile_keeps_every_limit_at_1khz_by_hand)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    float xy[2 * 8];
    zigzag(xy, 8, 3u);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 8, &lim), AMR_OK);
    double tau, alpha;
    check_limits_1khz(&lim, &tau, &alpha);
    ck_assert_double_ge(alpha, 0.95 * lim.alpha_max); /* alpha binds */
    /* a torque limit below what alpha_max asks (r I alpha / L = 0.1 N m)
     * binds instead, and is kept */
    lim.torque_max = 0.04f;
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 8, &lim), AMR_OK);
    float slow = g_tr.duration;
    check_limits_1khz(&lim, &tau, &alpha);
    ck_assert_double_ge(tau, 0.95 * lim.torque_max);
    ck_assert_double_le(alpha, 0.8 * 2.0);
    lim.torque_max = 1.0f;
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 8, &lim), AMR_OK);
    ck_assert_float_lt(g_tr.duration, slow);
    /* w_max below what the wheels allow */
    lim.w_max = 0.8f;
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 8, &lim), AMR_OK);
    check_limits_1khz(&lim, &tau, &alpha);
}
END_TEST

/* The reference's own derivatives agree with its samples. */
START_TEST(reference_derivatives_match_its_samples)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    float xy[2 * 6];
    zigzag(xy, 6, 11u);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 6, &lim), AMR_OK);
    const float dt = 1e-3f;
    uint32_t checked = 0;
    for (float t = 0.5f; t + dt < g_tr.duration; t += 0.37f) {
        amr_traj_ref_t a, b, c;
        amr_traj_sample(&g_tr, t - dt, &a);
        amr_traj_sample(&g_tr, t, &b);
        amr_traj_sample(&g_tr, t + dt, &c);
        if (b.v < 0.02f) continue;
        double acc = (c.v - a.v) / (2.0 * dt), al = (c.w - a.w) / (2.0 * dt);
        /* at a knot the acceleration steps: the central difference mixes */
        if (fabs(acc - b.a) < 1e-2) {
            ck_assert_double_eq_tol(al, b.alpha, 3e-2);
            ++checked;
        }
        ck_assert_double_eq_tol(b.w, b.kappa * b.v, 1e-6);
    }
    ck_assert_uint_gt(checked, 10);
}
END_TEST

START_TEST(turn_in_place_under_w_max_and_torque)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    lim.fillet_max = 0.0f; /* every corner sharp */
    const float xy[] = {1.0f, 1.0f, 3.0f, 1.0f, 3.0f, 3.0f};
    for (int variant = 0; variant < 3; ++variant) {
        double alpha = 2.0, wmax = 4.8;
        if (variant == 1) {
            lim.w_max = 0.5f; /* the rate caps: a trapezoid */
            wmax = 0.5;
        }
        if (variant == 2) {
            lim.w_max = 4.8f;
            lim.torque_max = 0.03f; /* r I alpha / L <= 0.03: alpha 0.595 */
            alpha = 0.03 * 0.25 / (0.035 * 0.36);
        }
        ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.0f, xy, 3, &lim), AMR_OK);
        ck_assert_uint_eq(g_tr.n_legs, 2);
        double a = M_PI_2, wp = sqrt(a * alpha);
        double T = wp <= wmax ? 2.0 * wp / alpha : a / wmax + wmax / alpha;
        ck_assert_double_eq_tol(g_tr.leg[0].turn_duration, T, 1e-4 * T);
    }
}
END_TEST

/* On a spiral's first half, at speed v: |u| <= a_max, |dk v^2 + k u| <=
 * alpha_max and |r M u +- (2 r / L) I (dk v^2 + k u)| <= 2 torque_max,
 * solved for u by hand. */
START_TEST(accel_range_by_hand)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    lim.torque_max = 0.05f;
    const float xy[] = {1.0f, 1.0f, 5.0f, 1.0f, 5.0f, 5.0f};
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 3, &lim), AMR_OK);
    const amr_piece_t *p = &g_tr.piece[1];
    ck_assert_int_eq(p->kind, AMR_PIECE_SPIRAL);
    double lh = 0.5 * p->length, dk = p->curvature / lh;
    const double vs[] = {0.0, 0.1, 0.2, 0.3};
    for (int i = 0; i < 4; ++i) {
        double u = 0.3 * lh, k = dk * u, v = vs[i];
        float lo, hi;
        amr_traj_accel_range(&g_tr, p->s0 + (float)u, (float)v, &lo, &hi);
        double L = 1e30, H = -1e30, rm = 0.035 * 1.13, ki = 2.0 * 0.035 / 0.25 * 0.36;
        H = lim.a_max;
        L = -lim.a_max;
        /* alpha: -A <= dk v^2 + k u <= A */
        double A = lim.alpha_max, q = dk * v * v;
        H = fmin(H, (A - q) / k);
        L = fmax(L, (-A - q) / k);
        /* torques: |(rm +- ki k) u +- ki q| <= 2 T */
        double T2 = 2.0 * lim.torque_max;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double c = rm + sgn * ki * k, d = sgn * ki * q;
            if (c > 0) {
                H = fmin(H, (T2 - d) / c);
                L = fmax(L, (-T2 - d) / c);
            } else {
                H = fmin(H, (-T2 - d) / c);
                L = fmax(L, (T2 - d) / c);
            }
        }
        ck_assert_double_eq_tol(hi, H, 1e-4);
        ck_assert_double_eq_tol(lo, L, 1e-4);
    }
}
END_TEST

/* amr_traj_distance against brute force: the nearest of the curve's
 * points every 0.2 mm, for points scattered up to 0.5 m around it (the
 * brute force overestimates by at most (0.1 mm)^2 / (2 d)). */
START_TEST(distance_matches_brute_force)
{
    amr_map_t m;
    empty_map(&m);
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    float xy[2 * 6];
    zigzag(xy, 6, 5u);
    ck_assert_int_eq(amr_traj_build(&g_tr, &m, 0.15f, xy, 6, &lim), AMR_OK);
    static float cx[60000], cy[60000];
    uint32_t n = 0;
    ck_assert_double_lt(g_tr.length, 11.9);
    for (double s = 0.0; s <= g_tr.length && n + 1u < 60000u; s += 2e-4) {
        float h, k;
        amr_traj_point(&g_tr, (float)s, &cx[n], &cy[n], &h, &k);
        ++n;
    }
    float h_end, k_end; /* and the goal itself */
    amr_traj_point(&g_tr, g_tr.length, &cx[n], &cy[n], &h_end, &k_end);
    ++n;
    uint32_t seed = 99u;
    double worst = 0.0;
    for (int i = 0; i < 300; ++i) {
        seed = seed * 1103515245u + 12345u;
        uint32_t j = (seed >> 8) % n;
        seed = seed * 1103515245u + 12345u;
        double ang = (double)((seed >> 8) % 6283u) / 1000.0;
        seed = seed * 1103515245u + 12345u;
        double r = 0.5 * (double)((seed >> 8) % 1000u) / 1000.0;
        float px = cx[j] + (float)(r * cos(ang)), py = cy[j] + (float)(r * sin(ang));
        double brute = 1e9;
        for (uint32_t q = 0; q < n; ++q) brute = fmin(brute, hypot(px - cx[q], py - cy[q]));
        double d = amr_traj_distance(&g_tr, px, py);
        double e = fabs(d - brute) - (brute > 1e-3 ? 1e-8 / (2.0 * brute) : 1e-4);
        worst = fmax(worst, e);
    }
    ck_assert_msg(worst <= 1e-5, "distance off the brute force by %g m", worst);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("smooth");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, curvature_is_continuous_brute_force, 0, 4);
    tcase_add_test(tc, smooth_curve_and_driven_chords_keep_the_clearance);
    tcase_add_test(tc, profile_keeps_every_limit_at_1khz_by_hand);
    tcase_add_test(tc, reference_derivatives_match_its_samples);
    tcase_add_test(tc, turn_in_place_under_w_max_and_torque);
    tcase_add_test(tc, accel_range_by_hand);
    tcase_add_test(tc, distance_matches_brute_force);
    suite_add_tcase(s, tc);
    return s;
}

AMR_CHECK_MAIN(suite)
