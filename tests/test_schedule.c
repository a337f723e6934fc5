/* Suite "schedule" (issue 19, item 2): timing a reference around the
 * trajectories of the robots with priority (amr/schedule.h), against a
 * brute force that tries every schedule (every set of waiting periods, in
 * order of arrival) and checks it in double precision with its own
 * interpolation: on 300 random crossings the sweep's arrival is the
 * earliest safe one, its schedule is safe, and where it finds none within
 * the brute force's horizon there is none. Edge cases by name: no peers,
 * the turn at the start, a peer parked for ever at the goal, a peer that
 * crosses the goal after the robot could have arrived, a peer head-on
 * (trapped), more runs of waits than are kept, too many stations, bad
 * arguments, and the interpolation of a peer before, between and after
 * its samples. */
#include <math.h>
#include <string.h>

#include "amr/schedule.h"
#include "amr_check.h"

static amr_sched_ws_t g_ws;

/* A peer's position at period t, in double: the reference's own reading of
 * the contract (clamped to the first and last samples). */
static void ref_peer_at(const amr_sched_peer_t *p, double t, double *x, double *y)
{
    double u = (t - (double)p->t0) / (double)p->dt;
    if (u <= 0.0 || p->n == 1u) {
        *x = p->x[0];
        *y = p->y[0];
        return;
    }
    if (u >= (double)(p->n - 1u)) {
        *x = p->x[p->n - 1u];
        *y = p->y[p->n - 1u];
        return;
    }
    uint32_t k = (uint32_t)floor(u);
    double f = u - (double)k;
    *x = p->x[k] + f * ((double)p->x[k + 1u] - (double)p->x[k]);
    *y = p->y[k] + f * ((double)p->y[k + 1u] - (double)p->y[k]);
}

static bool ref_safe_at(const float *st, uint32_t k, const amr_sched_peer_t *peers, uint32_t np,
                        uint32_t t)
{
    for (uint32_t i = 0; i < np; ++i) {
        double x, y;
        ref_peer_at(&peers[i], (double)t, &x, &y);
        double end = (double)peers[i].t0 + (double)(peers[i].n - 1u) * (double)peers[i].dt;
        double keep = (double)t >= end ? peers[i].keep_end : peers[i].keep;
        if (hypot((double)st[2 * k] - x, (double)st[2 * k + 1] - y) < keep) {
            return false;
        }
    }
    return true;
}

/* The schedule given by its waiting periods (bit t of waits: waits in
 * period t), checked: safe from period 1 to arrival, and at the goal after
 * it up to every peer's end and one more period. */
static bool ref_check(const float *st, uint32_t n_st, const amr_sched_peer_t *peers, uint32_t np,
                      uint32_t hold, uint32_t T, uint32_t waits)
{
    uint32_t k = 0, t_end = 0;
    for (uint32_t i = 0; i < np; ++i) {
        double e = ceil((double)peers[i].t0 + (double)(peers[i].n - 1u) * (double)peers[i].dt);
        t_end = e > (double)t_end ? (uint32_t)e : t_end;
    }
    for (uint32_t t = 0; t < T; ++t) {
        bool wait = (waits >> t) & 1u;
        if (t < hold && !wait) {
            return false;
        }
        k += wait ? 0u : 1u;
        if (k >= n_st || !ref_safe_at(st, k, peers, np, t + 1u)) {
            return false;
        }
    }
    if (k != n_st - 1u) {
        return false;
    }
    for (uint32_t t = T; t <= (t_end > T ? t_end : T) + 1u; ++t) {
        if (t > 0u && !ref_safe_at(st, k, peers, np, t)) {
            return false;
        }
    }
    return true;
}

/* Earliest arrival by trying every set of waits, up to horizon periods;
 * UINT32_MAX when none. */
static uint32_t brute_force(const float *st, uint32_t n_st, const amr_sched_peer_t *peers,
                            uint32_t np, uint32_t hold, uint32_t horizon)
{
    for (uint32_t T = n_st - 1u; T <= horizon; ++T) {
        for (uint32_t waits = 0; waits < (1u << T); ++waits) {
            if ((uint32_t)__builtin_popcount(waits) == T - (n_st - 1u) &&
                ref_check(st, n_st, peers, np, hold, T, waits)) {
                return T;
            }
        }
    }
    return UINT32_MAX;
}

/* The schedule s, checked as ref_check does, station by station. */
static bool ref_check_sched(const float *st, uint32_t n_st, const amr_sched_peer_t *peers,
                            uint32_t np, const amr_sched_t *s)
{
    if (amr_sched_station(s, s->arrival) != n_st - 1u) {
        return false;
    }
    for (uint32_t t = 1; t <= s->arrival + 200u; ++t) {
        if (!ref_safe_at(st, amr_sched_station(s, t), peers, np, t)) {
            return false;
        }
    }
    return true;
}

static uint32_t waits_mask(const amr_sched_t *s)
{
    uint32_t w = 0;
    for (uint32_t t = 0; t < s->arrival; ++t) {
        w |= amr_sched_waits(s, t) ? 1u << t : 0u;
    }
    return w;
}

static uint32_t g_rng = 12345u;
static float rnd(void)
{
    g_rng = g_rng * 1664525u + 1013904223u;
    return (float)(g_rng >> 8) / 16777216.0f;
}

/* Stations along x, 0.1 m apart (a period each at 0.5 m/s, Ts 0.2 s). */
static float *line_stations(uint32_t n, float y)
{
    float *st = amr_sched_stations(&g_ws, n);
    ck_assert_ptr_nonnull(st);
    for (uint32_t k = 0; k < n; ++k) {
        st[2 * k] = 0.1f * (float)k;
        st[2 * k + 1] = y;
    }
    return st;
}

/* Peer i crossing the line: from (cx, cy0) to (cx, cy1) in n samples dt apart. */
static amr_sched_peer_t crossing(uint32_t n_st, uint32_t i, float cx, float cy0, float cy1,
                                 uint32_t n, float t0, float dt, float keep)
{
    float *xy = amr_sched_peer_samples(&g_ws, n_st, i);
    ck_assert_ptr_nonnull(xy);
    for (uint32_t k = 0; k < n; ++k) {
        xy[k] = cx;
        xy[n + k] = cy0 + (cy1 - cy0) * (float)k / (float)(n > 1u ? n - 1u : 1u);
    }
    amr_sched_peer_t p = {xy, xy + n, n, t0, dt, keep, keep};
    return p;
}

START_TEST(matches_brute_force_on_random_crossings)
{
    uint32_t agreed = 0, none = 0, waited = 0;
    for (int trial = 0; trial < 300; ++trial) {
        uint32_t n_st = 4u + (uint32_t)(rnd() * 6.0f); /* 4 .. 9 stations */
        uint32_t np = 1u + (uint32_t)(rnd() * 3.0f);
        uint32_t hold = rnd() < 0.3f ? (uint32_t)(rnd() * 3.0f) : 0u;
        float *st = line_stations(n_st, 0.0f);
        amr_sched_peer_t peers[3];
        for (uint32_t i = 0; i < np; ++i) {
            float cx = rnd() * 0.1f * (float)n_st, dir = rnd() < 0.5f ? 1.0f : -1.0f;
            uint32_t n = 2u + (uint32_t)(rnd() * 5.0f);
            peers[i] = crossing(n_st, i, cx, -dir * 0.6f, dir * 0.6f, n, rnd() * 8.0f - 2.0f,
                                0.5f + rnd() * 2.0f, 0.12f + rnd() * 0.2f);
            if (rnd() < 0.2f) {
                peers[i].keep_end = 0.0f; /* leaves the line for good */
            }
        }
        amr_sched_t s;
        amr_err_t err = amr_sched_plan(&g_ws, n_st, hold, peers, np, &s);
        uint32_t bf = brute_force(st, n_st, peers, np, hold, 16u);
        if (err == AMR_OK && s.arrival <= 16u) {
            ck_assert_uint_eq(s.arrival, bf);
            ck_assert(ref_check(st, n_st, peers, np, hold, s.arrival, waits_mask(&s)));
            ck_assert_uint_eq(amr_sched_station(&s, s.arrival), n_st - 1u);
            agreed++;
            waited += s.arrival > n_st - 1u + hold ? 1u : 0u;
        } else {
            ck_assert_msg(err == AMR_OK || err == AMR_ERR_NO_PATH, "trial %d: err %d", trial, err);
            ck_assert_uint_eq(bf, UINT32_MAX);
            none++;
        }
    }
    /* the instances exercise both outcomes, and waiting */
    ck_assert_uint_gt(agreed, 100u);
    ck_assert_uint_gt(none, 10u);
    ck_assert_uint_gt(waited, 30u);
}
END_TEST

START_TEST(no_peers_goes_at_once_after_the_turn)
{
    line_stations(20, 0.0f);
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 20, 0, NULL, 0, &s), AMR_OK);
    ck_assert_uint_eq(s.arrival, 19);
    ck_assert_uint_eq(s.n_waits, 0);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 20, 3, NULL, 0, &s), AMR_OK);
    ck_assert_uint_eq(s.arrival, 22);
    ck_assert_uint_eq(s.n_waits, 1);
    ck_assert_uint_eq(s.at[0], 0);
    ck_assert_uint_eq(s.len[0], 3);
    ck_assert_uint_eq(amr_sched_station(&s, 3), 0);
    ck_assert_uint_eq(amr_sched_station(&s, 4), 1);
    ck_assert_uint_eq(amr_sched_station(&s, 100), 19);
    line_stations(1, 0.0f); /* already at the goal */
    ck_assert_int_eq(amr_sched_plan(&g_ws, 1, 0, NULL, 0, &s), AMR_OK);
    ck_assert_uint_eq(s.arrival, 0);
}
END_TEST

START_TEST(waits_at_rest_before_a_crossing)
{
    /* 30 stations; a peer crosses x = 1.0 from y -1 to 1 over periods 5 .. 15,
     * at y = 0 at period 10, when the robot would be there */
    line_stations(30, 0.0f);
    amr_sched_peer_t p = crossing(30, 0, 1.0f, -1.0f, 1.0f, 11, 5.0f, 1.0f, 0.4f);
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 30, 0, &p, 1, &s), AMR_OK);
    ck_assert_uint_gt(s.arrival, 29);
    ck_assert_uint_eq(s.n_waits, 1);
    ck_assert_uint_eq(s.at[0], 0); /* waits first: at its start, at rest */
    float *st = amr_sched_stations(&g_ws, 30);
    ck_assert(ref_check_sched(st, 30, &p, 1, &s));
    /* one period earlier is not safe: waiting one period less at the start */
    amr_sched_t less = s;
    less.len[0]--;
    less.arrival--;
    ck_assert(!ref_check_sched(st, 30, &p, 1, &less));
}
END_TEST

START_TEST(a_peer_parked_at_the_goal_for_ever_leaves_no_schedule)
{
    line_stations(10, 0.0f);
    amr_sched_peer_t p = crossing(10, 0, 0.9f, 2.0f, 0.1f, 5, -1.0f, 2.0f, 0.3f);
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &p, 1, &s), AMR_ERR_NO_PATH);
    ck_assert_uint_eq(s.rows, 1); /* known before the sweep: the goal is never safe */
    p.keep_end = 0.05f; /* parked 0.1 m off it, kept 0.05 m once there: it may come */
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &p, 1, &s), AMR_OK);
}
END_TEST

START_TEST(a_peer_crossing_the_goal_later_delays_the_arrival)
{
    /* the robot could arrive at period 9; the peer crosses the goal around
     * period 15: arriving early would leave it standing in the way */
    float *st = line_stations(10, 0.0f);
    amr_sched_peer_t p = crossing(10, 0, 0.9f, -1.0f, 1.0f, 11, 10.0f, 1.0f, 0.3f);
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &p, 1, &s), AMR_OK);
    ck_assert_uint_ge(s.arrival, 18);
    ck_assert_uint_eq(s.arrival, brute_force(st, 10, &p, 1, 0, 24));
}
END_TEST

START_TEST(far_peers_do_not_count_and_a_late_goal_crossing_is_waited_for)
{
    /* 100 stations; one peer crosses the goal around period 250, thirteen
     * more stand 500 m away: the far ones change nothing (nor does a long
     * reference they would once have made untimeable), the crossing is
     * waited for with the robot short of the goal */
    const uint32_t n_far = AMR_MAX_ROBOTS - 1u < 14u ? AMR_MAX_ROBOTS - 2u : 13u;
    float *st = line_stations(100, 0.0f);
    amr_sched_peer_t p[14];
    p[0] = crossing(100, 0, 9.9f, -2.0f, 2.0f, 3, 230.0f, 20.0f, 0.3f); /* within every horizon */
    for (uint32_t i = 1; i <= n_far; ++i) {
        p[i] = crossing(100, i, 500.0f, 500.0f, 501.0f, 2, 0.0f, 2000.0f, 0.3f);
    }
    amr_sched_t one, all;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 100, 0, p, 1, &one), AMR_OK);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 100, 0, p, 1u + n_far, &all), AMR_OK);
    ck_assert_uint_eq(one.arrival, all.arrival);
    ck_assert_uint_gt(all.arrival, 250);
    ck_assert(ref_check_sched(st, 100, p, 1u + n_far, &all));
    line_stations(460, 0.0f); /* 92 s of reference: more stations than rows once */
    amr_sched_peer_t far = crossing(460, 0, 500.0f, 500.0f, 501.0f, 2, 0.0f, 1.0f, 0.3f);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 460, 0, &far, 1, &all), AMR_OK);
    ck_assert_uint_eq(all.arrival, 459);
}
END_TEST

START_TEST(head_on_is_trapped)
{
    /* a peer drives down the line from the goal to the start and beyond */
    line_stations(20, 0.0f);
    float *xy = amr_sched_peer_samples(&g_ws, 20, 0);
    for (int k = 0; k < 3; ++k) {
        xy[k] = 1.9f - 2.5f * (float)k;
        xy[3 + k] = 0.0f;
    }
    amr_sched_peer_t p = {xy, xy + 3, 3, 0.0f, 12.5f, 0.3f, 0.3f};
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 20, 0, &p, 1, &s), AMR_ERR_NO_PATH);
    ck_assert_uint_lt(s.rows, 40); /* trapped on the way, not the horizon */
}
END_TEST

/* A gate across the line at x: a peer standing on it except in periods
 * open .. open + 3, when it is 5 m away. */
static amr_sched_peer_t gate(uint32_t n_st, uint32_t i, float x, float open)
{
    float *xy = amr_sched_peer_samples(&g_ws, n_st, i);
    ck_assert_ptr_nonnull(xy);
    for (uint32_t k = 0; k < 6; ++k) {
        xy[k] = x;
        xy[6 + k] = k == 0 || k == 5 ? 0.0f : 5.0f;
    }
    amr_sched_peer_t p = {xy, xy + 6, 6, open - 1.0f, 1.0f, 0.15f, 0.15f};
    return p;
}

START_TEST(more_runs_of_waits_than_kept)
{
    /* gates 1 m apart (10 stations) that open 13 periods apart, 4 periods
     * each: the robot gets through each only by waiting after the one
     * before, a run of waits per gate */
    const uint32_t n_gates = AMR_SCHED_MAX_WAITS + 1u, n_st = 10u * n_gates + 10u;
    if (n_gates > AMR_MAX_ROBOTS - 1u) {
        return; /* the configuration holds fewer peers than that */
    }
    float *st = line_stations(n_st, 0.0f);
    amr_sched_peer_t p[AMR_MAX_ROBOTS - 1];
    for (uint32_t i = 0; i < n_gates; ++i) {
        p[i] = gate(n_st, i, 0.5f + 1.0f * (float)i, 4.0f + 13.0f * (float)i);
    }
    amr_sched_t s;
    ck_assert_int_eq(amr_sched_plan(&g_ws, n_st, 0, p, n_gates, &s), AMR_ERR_CAPACITY);
    ck_assert_int_eq(amr_sched_plan(&g_ws, n_st, 0, p, n_gates - 1u, &s), AMR_OK);
    ck_assert_uint_eq(s.n_waits, AMR_SCHED_MAX_WAITS);
    /* one period at the start (waits first: gate 0 is open for four), then
     * three before each gate after it, two before the last */
    ck_assert_uint_eq(s.at[0], 0);
    ck_assert_uint_eq(s.len[0], 1);
    ck_assert_uint_eq(s.arrival, n_st - 1u + 3u * (n_gates - 2u));
    for (uint32_t t = 0; t < s.arrival; ++t) {
        uint32_t k = amr_sched_station(&s, t + 1u);
        ck_assert(ref_safe_at(st, k, p, n_gates - 1u, t + 1u));
    }
}
END_TEST

START_TEST(capacity_and_bad_arguments)
{
    amr_sched_t s;
    ck_assert_ptr_null(amr_sched_stations(&g_ws, AMR_SCHED_WORK_WORDS));
    ck_assert_ptr_null(amr_sched_stations(&g_ws, 0));
    ck_assert_ptr_null(amr_sched_peer_samples(&g_ws, 10, AMR_MAX_ROBOTS - 1u));
    ck_assert_int_eq(amr_sched_plan(&g_ws, AMR_SCHED_WORK_WORDS, 0, NULL, 0, &s),
                     AMR_ERR_CAPACITY);
    ck_assert_int_eq(amr_sched_plan(NULL, 10, 0, NULL, 0, &s), AMR_ERR_ARG);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 0, 0, NULL, 0, &s), AMR_ERR_ARG);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, NULL, 0, NULL), AMR_ERR_ARG);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, NULL, 1, &s), AMR_ERR_ARG);
    line_stations(10, 0.0f);
    amr_sched_peer_t p = crossing(10, 0, 0.5f, -1.0f, 1.0f, 3, 0.0f, 1.0f, 0.2f);
    amr_sched_peer_t bad = p;
    bad.dt = 0.0f;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &bad, 1, &s), AMR_ERR_ARG);
    bad = p;
    bad.keep = NAN;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &bad, 1, &s), AMR_ERR_ARG);
    bad = p;
    bad.n = AMR_SHARE_MAX_SAMPLES + 1u;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &bad, 1, &s), AMR_ERR_ARG);
    bad = p;
    bad.t0 = INFINITY;
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &bad, 1, &s), AMR_ERR_ARG);
    ck_assert_int_eq(amr_sched_plan(&g_ws, 10, 0, &p, AMR_MAX_ROBOTS, &s), AMR_ERR_CAPACITY);
}
END_TEST

START_TEST(peer_interpolation)
{
    float x[3] = {0.0f, 1.0f, 1.0f}, y[3] = {0.0f, 0.0f, 2.0f};
    amr_sched_peer_t p = {x, y, 3, 4.0f, 2.0f, 0.1f, 0.1f};
    float px, py;
    amr_sched_peer_at(&p, 0.0f, &px, &py); /* before its time 0: at its first sample */
    ck_assert(px == 0.0f && py == 0.0f);
    amr_sched_peer_at(&p, 5.0f, &px, &py);
    ck_assert_float_eq_tol(px, 0.5f, 1e-6f);
    ck_assert(py == 0.0f);
    amr_sched_peer_at(&p, 7.0f, &px, &py);
    ck_assert(px == 1.0f);
    ck_assert_float_eq_tol(py, 1.0f, 1e-6f);
    amr_sched_peer_at(&p, 1000.0f, &px, &py); /* after its end: parked */
    ck_assert(px == 1.0f && py == 2.0f);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("schedule");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, matches_brute_force_on_random_crossings);
    tcase_add_test(tc, no_peers_goes_at_once_after_the_turn);
    tcase_add_test(tc, waits_at_rest_before_a_crossing);
    tcase_add_test(tc, a_peer_parked_at_the_goal_for_ever_leaves_no_schedule);
    tcase_add_test(tc, a_peer_crossing_the_goal_later_delays_the_arrival);
    tcase_add_test(tc, far_peers_do_not_count_and_a_late_goal_crossing_is_waited_for);
    tcase_add_test(tc, head_on_is_trapped);
    tcase_add_test(tc, more_runs_of_waits_than_kept);
    tcase_add_test(tc, capacity_and_bad_arguments);
    tcase_add_test(tc, peer_interpolation);
    suite_add_tcase(s, tc);
    return s;
}

AMR_CHECK_MAIN(suite)
