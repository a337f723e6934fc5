/* Plant faults in the host port (hal_host.h) and the mission's recovery:
 * each fault alone on a small map (arrives within 10 cm, the TRUE driven
 * path keeps the clearance by the brute-force reference of ref_geom.h), the
 * motor-side watchdog, delayed commands, determinism per fault seed. */
#include <math.h>
#include <string.h>

#include "amr/mission.h"
#include "amr_check.h"
#include "hal_host.h"
#include "ref_geom.h"

#define MW 100
#define MH 80
static uint8_t g_buf[AMR_MAP_BYTES(MW, MH)];
static amr_mission_t g_m;
static hal_ctx_t g_hal;

/* 10 x 8 m, a wall at x in [4.5, 5.5) from y = 0 to 6 m. */
static void wall_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, MW, MH, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
    for (int cy = 0; cy < 60; ++cy)
        for (int cx = 45; cx < 55; ++cx) amr_map_set(m, cx, cy, true);
}

typedef struct {
    amr_mission_state_t st;
    float final_error, min_clearance, x, y;
    uint32_t replans, ticks;
} drive_t;

/* The firmware's side of a run: tracker gain, compensated delay, filter. */
typedef struct {
    float gain;
    uint32_t delay;
    float filter;
    float motor_limit; /* 0: the default wheel_hw_max */
    bool no_odometry;
    float worst_est;   /* out: largest |estimate - truth| while tracking, m */
} fw_t;

static drive_t drive_fw(const hal_host_faults_t *f, fw_t *fw)
{
    amr_map_t m;
    wall_map(&m);
    ck_assert_int_eq(hal_host_init(&g_hal, 2.0f, 2.0f, 1.57079633f, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    if (f != NULL) ck_assert_int_eq(hal_host_set_faults(&g_hal, f), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    if (fw != NULL) {
        cfg.tracker_gain = fw->gain;
        cfg.actuation_delay = fw->delay;
        cfg.pose_filter = fw->filter;
        if (fw->motor_limit > 0.0f) cfg.wheel_hw_max = fw->motor_limit;
        cfg.odometry = !fw->no_odometry;
        fw->worst_est = 0.0f;
    }
    ck_assert_int_eq(amr_mission_init(&g_m, &g_hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 8.0f, 2.0f), AMR_OK);
    drive_t d = {amr_mission_step(&g_m), 0, 1e9f, 0, 0, 0, 0};
    float px = g_hal.pose.x, py = g_hal.pose.y;
    while ((d.st == AMR_MISSION_TRACK || d.st == AMR_MISSION_PLAN) && hal_wait_tick(&g_hal) == AMR_OK) {
        double clr = fmin(ref_clearance(&m, px, py, g_hal.pose.x, g_hal.pose.y),
                          ref_boundary(&m, px, py, g_hal.pose.x, g_hal.pose.y));
        if (clr < d.min_clearance) d.min_clearance = (float)clr;
        px = g_hal.pose.x;
        py = g_hal.pose.y;
        d.st = amr_mission_step(&g_m);
        if (fw != NULL && d.st == AMR_MISSION_TRACK && g_m.tracker.est_valid) {
            float e = hypotf(g_m.tracker.est.x - g_hal.pose.x, g_m.tracker.est.y - g_hal.pose.y);
            fw->worst_est = e > fw->worst_est ? e : fw->worst_est;
        }
    }
    d.final_error = hypotf(g_hal.pose.x - 8.0f, g_hal.pose.y - 2.0f);
    d.replans = g_m.replans;
    d.ticks = (uint32_t)g_hal.ticks;
    d.x = g_hal.pose.x;
    d.y = g_hal.pose.y;
    return d;
}

static drive_t drive(const hal_host_faults_t *f)
{
    return drive_fw(f, NULL);
}

static void arrives_fw(const hal_host_faults_t *f, fw_t *fw)
{
    drive_t d = drive_fw(f, fw);
    ck_assert_int_eq(d.st, AMR_MISSION_ARRIVED);
    ck_assert_float_le(d.final_error, 0.10f);
    ck_assert_msg(d.min_clearance >= 0.15f - 1e-5f, "true driven path at clearance %.5f",
                  (double)d.min_clearance);
}

static void arrives(const hal_host_faults_t *f)
{
    arrives_fw(f, NULL);
}

START_TEST(slip_alone_arrives_clear)
{
    hal_host_faults_t f = {0};
    f.slip = 0.1f;
    f.seed = 1;
    arrives(&f);
}
END_TEST

START_TEST(noise_alone_arrives_clear)
{
    hal_host_faults_t f = {0};
    f.noise_xy = 0.01f;
    f.noise_theta = 0.04f;
    f.seed = 2;
    arrives(&f);
}
END_TEST

START_TEST(drop_alone_arrives_clear)
{
    hal_host_faults_t f = {0};
    f.drop = 0.2f;
    f.seed = 3;
    arrives(&f);
    ck_assert_uint_gt(g_hal.cmds_dropped, 0);
}
END_TEST

START_TEST(saturate_alone_arrives_clear)
{
    hal_host_faults_t f = {0};
    f.saturate = 0.35f;
    f.seed = 4;
    arrives(&f);
}
END_TEST

/* Commands acting 1 or 2 periods late, the tracker told so: deadbeat
 * again, the same arrival as without delay (d periods later). Told
 * nothing (delay 0), the deadbeat loop is unstable and does not arrive
 * cleanly. */
START_TEST(delay_compensated_arrives_clear)
{
    drive_t ref = drive(NULL);
    ck_assert_int_eq(ref.st, AMR_MISSION_ARRIVED);
    for (uint32_t n = 1; n <= 2; ++n) {
        hal_host_faults_t f = {0};
        f.delay = n;
        f.seed = 5;
        fw_t fw = {1.0f, n, 1.0f, 0.0f, false, 0.0f};
        drive_t d = drive_fw(&f, &fw);
        ck_assert_int_eq(d.st, AMR_MISSION_ARRIVED);
        ck_assert_uint_eq(d.replans, 0);
        ck_assert_uint_eq(d.ticks, ref.ticks + n);
        ck_assert_float_le(d.final_error, 1e-4f);
        ck_assert_msg(d.min_clearance >= 0.15f - 1e-5f, "delay %u: clearance %.5f", (unsigned)n,
                      (double)d.min_clearance);
        fw.delay = 0; /* not compensated */
        d = drive_fw(&f, &fw);
        ck_assert_msg(d.st != AMR_MISSION_ARRIVED || d.replans > 0 || d.min_clearance < 0.15f,
                      "delay %u uncompensated: arrived cleanly", (unsigned)n);
    }
}
END_TEST

/* Pose noise 0.01 m (0.04 rad) with the Kalman weight of that sensor
 * against 5 mm of model error per period, with delay 2 on top. */
START_TEST(noise_filtered_arrives_clear)
{
    float k = 0.0f;
    ck_assert_int_eq(amr_tracker_filter_gain(0.01f, 0.005f, &k), AMR_OK);
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        hal_host_faults_t f = {0};
        f.noise_xy = 0.01f;
        f.noise_theta = 0.04f;
        f.delay = 2;
        f.seed = seed;
        fw_t fw = {0.5f, 2u, k, 0.0f, false, 0.0f};
        arrives_fw(&f, &fw);
    }
}
END_TEST

/* hal_pose_get's v and w are the encoders': the speed the motors turned
 * at, clipped by saturation, but not the slip on the ground (the plant's
 * own v); a lost command is not driven (0 before any arrived). */
START_TEST(odometry_is_what_the_motors_turned)
{
    ck_assert_int_eq(hal_host_init(&g_hal, 0.0f, 0.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 100), AMR_OK);
    hal_host_faults_t f = {0};
    f.saturate = 0.3f;
    f.slip = 0.1f;
    ck_assert_int_eq(hal_host_set_faults(&g_hal, &f), AMR_OK);
    hal_wheel_cmd_t c = {0.5f, 0.1f, 0.0f, 0.0f}; /* right wheel clipped to 0.3 */
    ck_assert_int_eq(hal_motors_set(&g_hal, &c), AMR_OK);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    hal_pose_t p;
    ck_assert_int_eq(hal_pose_get(&g_hal, &p), AMR_OK);
    ck_assert_float_eq_tol(p.v, 0.2f, 1e-6f);                /* (0.3 + 0.1) / 2 */
    ck_assert_float_eq_tol(p.w, 0.2f / 0.25f, 1e-5f);        /* (0.3 - 0.1) / L */
    ck_assert_float_eq_tol(g_hal.v, 0.9f * 0.2f, 1e-6f);     /* the ground: slip */
    ck_assert_float_eq_tol(g_hal.w, 0.9f * 0.8f, 1e-5f);
    /* every command lost: nothing ever reaches the motors */
    ck_assert_int_eq(hal_host_init(&g_hal, 0.0f, 0.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 100), AMR_OK);
    hal_host_faults_t g = {0};
    g.drop = 0.999f;
    g.seed = 3;
    ck_assert_int_eq(hal_host_set_faults(&g_hal, &g), AMR_OK);
    ck_assert_int_eq(hal_motors_set(&g_hal, &c), AMR_OK);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    ck_assert_int_eq(hal_pose_get(&g_hal, &p), AMR_OK);
    ck_assert_uint_eq(g_hal.cmds_dropped, 1);
    ck_assert_float_eq(p.v, 0.0f);
    ck_assert_float_eq(p.w, 0.0f);
}
END_TEST

/* Lost commands, exact pose measurements, filter weight 0.4: the prior
 * from the encoders is the true motion, so the estimate stays on the truth
 * (float rounding only); the prior from the commands as sent runs ahead by
 * (1 - K) of a lost command's motion and the filter pulls it back over
 * several periods. */
START_TEST(odometry_keeps_estimate_on_truth_under_drop)
{
    hal_host_faults_t f = {0};
    f.drop = 0.2f;
    f.seed = 3;
    fw_t on = {0.5f, 0u, 0.4f, 0.0f, false, 0.0f};
    drive_t d = drive_fw(&f, &on);
    ck_assert_int_eq(d.st, AMR_MISSION_ARRIVED);
    ck_assert_uint_gt(g_hal.cmds_dropped, 5);
    ck_assert_msg(on.worst_est < 1e-4f, "estimate %.6f m from the truth", (double)on.worst_est);
    fw_t off = {0.5f, 0u, 0.4f, 0.0f, true, 0.0f};
    drive_fw(&f, &off);
    ck_assert_msg(off.worst_est > 0.01f, "as sent: estimate only %.6f m off",
                  (double)off.worst_est);
}
END_TEST

/* Motors saturated at 0.35 m/s, commands 2 periods late. Told the limit,
 * the mission builds its reference within 0.8 of it and the tracker keeps
 * its commands within it, so the motors never clip and the predictor is
 * exact: deadbeat (gain 1) arrives as on the fault-free plant with the
 * same limit, 2 periods later. Not told (motors assumed 1 m/s), the
 * commands in flight are not what the motors drive. */
START_TEST(saturation_known_keeps_delay_deadbeat)
{
    fw_t lim = {1.0f, 0u, 1.0f, 0.35f, false, 0.0f};
    drive_t ref = drive_fw(NULL, &lim);
    ck_assert_int_eq(ref.st, AMR_MISSION_ARRIVED);
    ck_assert_float_eq_tol(g_m.cfg.limits.wheel_max, 0.8f * 0.35f, 1e-7f);
    ck_assert_float_le(g_m.cfg.limits.v_max, g_m.cfg.limits.wheel_max);
    hal_host_faults_t f = {0};
    f.saturate = 0.35f;
    f.delay = 2;
    f.seed = 6;
    fw_t fw = {1.0f, 2u, 1.0f, 0.35f, false, 0.0f};
    drive_t d = drive_fw(&f, &fw);
    ck_assert_int_eq(d.st, AMR_MISSION_ARRIVED);
    ck_assert_uint_eq(d.replans, 0);
    ck_assert_uint_eq(d.ticks, ref.ticks + 2u);
    ck_assert_float_le(d.final_error, 1e-4f);
    ck_assert_msg(d.min_clearance >= 0.15f - 1e-5f, "clearance %.5f", (double)d.min_clearance);
    ck_assert_uint_eq(g_m.tracker.losses, 0u); /* the motors never clipped */
    fw.motor_limit = 0.0f;
    d = drive_fw(&f, &fw);
    /* not told: the encoders show the clipping as disagreement (the lossy
     * mode, which under the delay also slows the reference down) */
    ck_assert_msg(g_m.tracker.losses > 0u, "limit not known: no clipping seen");
    /* a reserve outside [0, 1) is refused */
    amr_map_t m;
    wall_map(&m);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    cfg.feedback_reserve = 1.0f;
    ck_assert_int_eq(amr_mission_init(&g_m, &g_hal, &cfg), AMR_ERR_ARG);
    cfg.feedback_reserve = -0.1f;
    ck_assert_int_eq(amr_mission_init(&g_m, &g_hal, &cfg), AMR_ERR_ARG);
}
END_TEST

START_TEST(watchdog_stops_after_two_periods)
{
    ck_assert_int_eq(hal_host_init(&g_hal, 1.0f, 1.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 100), AMR_OK);
    hal_wheel_cmd_t c = {0.3f, 0.3f, 0.0f, 0.0f};
    ck_assert_int_eq(hal_motors_set(&g_hal, &c), AMR_OK);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK); /* age 0 .. Ts */
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK); /* age Ts .. 2 Ts */
    ck_assert_float_eq_tol(g_hal.pose.x, 1.0f + 2.0f * 0.3f * 0.2f, 1e-5f);
    ck_assert_uint_eq(g_hal.watchdog_trips, 0);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK); /* older than 2 Ts: stopped */
    ck_assert_float_eq_tol(g_hal.pose.x, 1.12f, 1e-5f);
    ck_assert_float_eq(g_hal.v, 0.0f);
    ck_assert_uint_eq(g_hal.watchdog_trips, 1);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    ck_assert_float_eq_tol(g_hal.pose.x, 1.12f, 1e-5f);
    /* a fresh command drives again */
    ck_assert_int_eq(hal_motors_set(&g_hal, &c), AMR_OK);
    ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
    ck_assert_float_eq_tol(g_hal.pose.x, 1.18f, 1e-5f);
}
END_TEST

START_TEST(delayed_command_still_arrives)
{
    for (uint32_t n = 0; n <= HAL_HOST_MAX_DELAY; ++n) {
        ck_assert_int_eq(hal_host_init(&g_hal, 0.0f, 0.0f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 100), AMR_OK);
        hal_host_faults_t f = {0};
        f.delay = n;
        ck_assert_int_eq(hal_host_set_faults(&g_hal, &f), AMR_OK);
        hal_wheel_cmd_t c = {0.5f, 0.5f, 0.0f, 0.0f};
        /* commanded every tick (as the mission does): nothing moves for n
         * ticks, then the commands arrive in order */
        for (uint32_t k = 0; k < n + 3u; ++k) {
            ck_assert_int_eq(hal_motors_set(&g_hal, &c), AMR_OK);
            ck_assert_int_eq(hal_wait_tick(&g_hal), AMR_OK);
            float want = k < n ? 0.0f : 0.1f * (float)(k - n + 1u);
            ck_assert_msg(fabsf(g_hal.pose.x - want) < 1e-5f, "delay %u tick %u: x %.5f want %.5f",
                          (unsigned)n, (unsigned)k, (double)g_hal.pose.x, (double)want);
        }
        ck_assert_uint_eq(g_hal.watchdog_trips, 0);
    }
    hal_host_faults_t bad = {0};
    bad.delay = HAL_HOST_MAX_DELAY + 1u;
    ck_assert_int_eq(hal_host_set_faults(&g_hal, &bad), AMR_ERR_ARG);
    bad.delay = 0;
    bad.slip = 0.6f;
    ck_assert_int_eq(hal_host_set_faults(&g_hal, &bad), AMR_ERR_ARG);
    bad.slip = 0.0f;
    bad.drop = 1.0f;
    ck_assert_int_eq(hal_host_set_faults(&g_hal, &bad), AMR_ERR_ARG);
}
END_TEST

START_TEST(same_fault_seed_same_run)
{
    hal_host_faults_t f = {0};
    f.noise_xy = 0.01f;
    f.noise_theta = 0.04f;
    f.drop = 0.2f;
    f.seed = 7;
    drive_t a = drive(&f);
    uint32_t dropped = g_hal.cmds_dropped;
    drive_t b = drive(&f);
    ck_assert_int_eq(a.st, b.st);
    ck_assert_uint_eq(a.ticks, b.ticks);
    ck_assert_uint_eq(g_hal.cmds_dropped, dropped);
    ck_assert(memcmp(&a.x, &b.x, sizeof a.x) == 0 && memcmp(&a.y, &b.y, sizeof a.y) == 0);
    f.seed = 8;
    drive_t c = drive(&f);
    ck_assert(c.ticks != a.ticks || c.x != a.x || c.y != a.y);
}
END_TEST

static Suite *faults_suite(void)
{
    Suite *s = suite_create("faults");
    TCase *t = tcase_create("faults");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, slip_alone_arrives_clear);
    tcase_add_test(t, noise_alone_arrives_clear);
    tcase_add_test(t, drop_alone_arrives_clear);
    tcase_add_test(t, saturate_alone_arrives_clear);
    tcase_add_test(t, delay_compensated_arrives_clear);
    tcase_add_test(t, noise_filtered_arrives_clear);
    tcase_add_test(t, odometry_is_what_the_motors_turned);
    tcase_add_test(t, odometry_keeps_estimate_on_truth_under_drop);
    tcase_add_test(t, saturation_known_keeps_delay_deadbeat);
    tcase_add_test(t, watchdog_stops_after_two_periods);
    tcase_add_test(t, delayed_command_still_arrives);
    tcase_add_test(t, same_fault_seed_same_run);
    suite_add_tcase(s, t);
    return s;
}

AMR_CHECK_MAIN(faults_suite)
