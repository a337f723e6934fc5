/* Suite "fleet" (issue 8): the multi-objective cost's terms against values
 * computed by hand on analytic paths; the map-update replan decision; the
 * peer rules of the mission (hold, stop short of an occupied goal). */
#include <math.h>
#include <string.h>

#include "amr/mission.h"
#include "amr/objective.h"
#include "amr_check.h"
#include "hal_host.h"

#define PI_D 3.14159265358979323846

#define W 200
#define H 100
static uint8_t g_bits[AMR_MAP_BYTES(W, H)];
static amr_mission_t g_m;

static void empty_map(amr_map_t *m)
{
    ck_assert_int_eq(amr_map_init(m, W, H, 0.05f, 0.0f, 0.0f, g_bits, sizeof g_bits), AMR_OK);
}

/* F(u) of objective.h, the expected sum of squared steps of a sampled
 * unit rate box of u periods (derived independently by integration over the
 * sampling phase; checked numerically in tools/tests/test_fleet.py terms). */
static double box_steps_ref(double u)
{
    if (u <= 1.0) return 2.0 * u * u - u * u * u;
    if (u <= 2.0) return 4.0 / 3.0 - (2.0 - u) * (2.0 - u) * (2.0 - u) / 3.0;
    return 4.0 / 3.0;
}

/* length, turning and the filleted-drive energy of an L-shaped path:
 * (1, 1) -> (5, 1) -> (5, 2): segments of 4 m and 1 m, one turn of pi/2. */
START_TEST(objective_terms_of_an_l_path)
{
    amr_objective_t o;
    amr_objective_default(&o);
    ck_assert(amr_objective_is_length(&o));
    const float xy[] = {1, 1, 5, 1, 5, 2};
    amr_objective_terms_t t;
    amr_objective_terms(&o, NULL, 0.15f, xy, 3, &t);
    double rm = 0.035 * 1.130, ki = 2.0 * 0.035 / 0.25 * 0.36;
    /* one leg of 5 m: sqrt(a l) = 1.58 > v_max: v_p = 0.4 */
    double e_leg = rm * rm * 0.5 * 0.4;
    /* fillet 0.6 (tangent length 0.6 < 1 m, the whole last segment):
     * v_a = 0.6 / (1 + 0.125 / 0.6) = 0.497 > v_max, h = 0.4 / 0.6, an arc of
     * 0.6 pi / 2 / 0.4 = 2.36 s > 2 Ts: F = 4 / 3; no dip */
    double h = 0.4 / 0.6;
    double e_turn = ki * ki * h * h * (4.0 / 3.0) / (2.0 * 0.2);
    ck_assert_double_eq_tol(t.length, 5.0, 1e-6);
    ck_assert_double_eq_tol(t.smooth, PI_D / 2.0, 1e-6);
    ck_assert_double_eq_tol(t.energy, e_leg + e_turn, 1e-5 * (e_leg + e_turn));
    ck_assert(t.clearance == 0.0f); /* no map: no term */
    /* a short segment has a triangular profile: v_p = sqrt(a l) */
    const float sh[] = {0, 0, 0.1f, 0};
    amr_objective_terms(&o, NULL, 0.0f, sh, 2, &t);
    ck_assert_double_eq_tol(t.energy, rm * rm * 0.5 * sqrt(0.5 * 0.1), 1e-9);
    ck_assert(t.smooth == 0.0f);
    /* a slight bend of 0.02 rad midway along 4 m: R = 0.6, an arc of
     * 0.6 0.02 / 0.4 = 0.03 s, u = 0.15: a cost of order phi^2, not sqrt(phi) */
    const double phi = 0.02;
    const float bend[] = {0, 0, 2, 0, (float)(2 + 2 * cos(phi)), (float)(2 * sin(phi))};
    amr_objective_terms(&o, NULL, 0.0f, bend, 3, &t);
    double u = 0.6 * phi / (0.4 * 0.2);
    double e_bend = ki * ki * h * h * box_steps_ref(u) / (2.0 * 0.2);
    ck_assert_double_eq_tol(t.energy, e_leg + e_bend, 1e-4 * (e_leg + e_bend));
    ck_assert(e_bend < 2.0 * ki * ki * phi * phi / (0.2 * 0.2 * 0.2)); /* <= 2 (phi/Ts)^2 */
    /* a tight corner: segments of 0.2 m around a pi/2 turn, R = 0.1 (half
     * the middle segment): v_a = 0.6 / 2.25, the speed dips */
    const float zz[] = {0, 0, 1, 0, 1, 0.2f, 2, 0.2f};
    amr_objective_terms(&o, NULL, 0.0f, zz, 4, &t);
    double va = 0.6 / (1.0 + 0.125 / 0.1), hz = va / 0.1, uz = 0.1 * PI_D / 2.0 / (va * 0.2);
    double e_zz = rm * rm * 0.5 * 0.4 +
                  2.0 * (ki * ki * hz * hz * box_steps_ref(uz) / 0.4 + rm * rm * 0.5 * (0.4 - va));
    ck_assert_double_eq_tol(t.energy, e_zz, 1e-4 * e_zz);
    /* the weighted sum */
    o.w_smooth = 2.0f;
    o.w_energy = 10.0f;
    amr_objective_terms(&o, NULL, 0.15f, xy, 3, &t);
    ck_assert(!amr_objective_is_length(&o));
    ck_assert_double_eq_tol(amr_objective_value(&o, &t), 5.0 + PI_D + 10.0 * (e_leg + e_turn), 1e-5);
}
END_TEST

/* With a map, the fillet radius is the one amr_traj_build gives the corner
 * (an obstacle inside the turn shrinks it), so the energy term is the
 * formula at the trajectory's own radius. */
START_TEST(objective_fillet_is_the_trajectorys)
{
    amr_map_t m;
    empty_map(&m);
    for (int cy = 0; cy < 40; ++cy)
        for (int cx = 95; cx < 105; ++cx) amr_map_set(&m, cx, cy, true); /* x 4.75-5.25, y 0-2 */
    const float c = 0.18f;
    const float xy[] = {3.0f, 3.0f, 5.45f, 2.2f, 5.45f, 0.5f};
    static amr_traj_t tr;
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    ck_assert_int_eq(amr_traj_build(&tr, &m, c, xy, 3, &lim), AMR_OK);
    /* the corner's size: the radius of the circular fillet with the
     * spiral pair's tangent points, R = d / tan(phi / 2) */
    double phi = fabs(atan2(-1.7, 0.0) - atan2(-0.8, 2.45)); /* -18 to -90 degrees */
    double R = 0.0;
    for (uint32_t i = 0; i < tr.n_pieces; ++i) {
        if (tr.piece[i].kind == AMR_PIECE_SPIRAL) {
            double d = hypot((double)tr.piece[i].x0 - 5.45, (double)tr.piece[i].y0 - 2.2);
            R = d / tan(0.5 * phi);
        }
    }
    ck_assert(R > 0.01 && R < 0.59); /* shrunk for the obstacle */
    amr_objective_t o;
    amr_objective_default(&o);
    amr_objective_terms_t t, tfree;
    amr_objective_terms(&o, &m, c, xy, 3, &t);
    amr_objective_terms(&o, NULL, c, xy, 3, &tfree);
    double rm = 0.035 * 1.130, ki = 2.0 * 0.035 / 0.25 * 0.36;
    double va = 0.6 / (1.0 + 0.125 / R);
    va = va < 0.4 ? va : 0.4;
    double h = va / R, u = R * phi / (va * 0.2);
    double e = rm * rm * 0.5 * 0.4 + ki * ki * h * h * box_steps_ref(u) / 0.4 +
               rm * rm * 0.5 * (0.4 - va);
    ck_assert_double_eq_tol(t.energy, e, 1e-4 * e);
    ck_assert(t.energy > tfree.energy); /* the unshrunk fillet would cost less */
}
END_TEST

/* One occupied cell [5, 5.05] x [1.2, 1.25] above the segment (1, 1) ->
 * (9, 1): d = 0.2, c = 0.15, band 0.3: res (1 - 0.05 / 0.3)^2. A straight
 * turn back (180 degrees) counts pi. */
START_TEST(objective_clearance_and_turn_back)
{
    amr_map_t m;
    empty_map(&m);
    amr_map_set(&m, 100, 24, true);
    amr_objective_t o;
    amr_objective_default(&o);
    amr_objective_terms_t t;
    const float xy[] = {1, 1, 9, 1};
    amr_objective_terms(&o, &m, 0.15f, xy, 2, &t);
    double u = (0.2 - 0.15) / 0.3;
    ck_assert_double_eq_tol(t.clearance, 0.05 * (1 - u) * (1 - u), 1e-6);
    /* beyond c + band: nothing */
    amr_objective_terms(&o, &m, 0.15f, (const float[]){1, 0.5f, 9, 0.5f}, 2, &t);
    ck_assert(t.clearance == 0.0f);
    /* within c: the full res */
    amr_objective_terms(&o, &m, 0.3f, xy, 2, &t);
    ck_assert_double_eq_tol(t.clearance, 0.05, 1e-7);
    amr_objective_terms(&o, NULL, 0.0f, (const float[]){1, 1, 3, 1, 2, 1}, 3, &t);
    ck_assert_double_eq_tol(t.smooth, PI_D, 1e-6);
    /* bad weights */
    o.w_length = 0.0f;
    ck_assert_int_eq(amr_objective_check(&o), AMR_ERR_ARG);
    o.w_energy = -1.0f;
    ck_assert_int_eq(amr_objective_check(&o), AMR_ERR_ARG);
}
END_TEST

/* The energy-weighted planner trades length for fewer, smaller turns. */
START_TEST(energy_weight_lowers_the_energy_term)
{
    amr_map_t m;
    empty_map(&m);
    for (int cy = 0; cy < 70; ++cy)
        for (int cx = 95; cx < 105; ++cx) amr_map_set(&m, cx, cy, true);
    static amr_planner_t pl;
    amr_plan_request_t r;
    memset(&r, 0, sizeof r);
    r.map = &m;
    r.start[0] = 2.0f;
    r.start[1] = 1.0f;
    r.goal[0] = 8.0f;
    r.goal[1] = 1.0f;
    r.clearance = 0.15f;
    r.algo = AMR_ALGO_HFAMCPSO;
    r.seed = 3;
    amr_plan_result_t a, b;
    ck_assert_int_eq(amr_plan(&pl, &r, NULL, 0, &a), AMR_OK);
    amr_objective_t o;
    amr_objective_default(&o);
    o.w_energy = 100.0f;
    r.objective = &o;
    ck_assert_int_eq(amr_plan(&pl, &r, NULL, 0, &b), AMR_OK);
    amr_objective_terms_t ta, tb;
    amr_objective_terms(&o, NULL, 0.15f, a.path, a.n_points, &ta);
    amr_objective_terms(&o, NULL, 0.15f, b.path, b.n_points, &tb);
    ck_assert(tb.energy <= ta.energy);
    ck_assert(amr_objective_value(&o, &tb) <= amr_objective_value(&o, &ta) + 1e-5f);
    ck_assert(b.success);
    /* a length-only objective is the plain planner, bit for bit */
    amr_objective_default(&o);
    ck_assert_int_eq(amr_plan(&pl, &r, NULL, 0, &b), AMR_OK);
    ck_assert_uint_eq(a.n_points, b.n_points);
    ck_assert(memcmp(a.path, b.path, sizeof(float) * 2u * a.n_points) == 0);
}
END_TEST

/* The replan decision: the chords of a straight reference are free, then
 * blocked once a wall appears across them, and free again from beyond it. */
START_TEST(path_free_after_a_map_update)
{
    amr_map_t m;
    empty_map(&m);
    static amr_traj_t tr;
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    const float xy[] = {1, 2.5f, 9, 2.5f};
    ck_assert_int_eq(amr_traj_build(&tr, &m, 0.15f, xy, 2, &lim), AMR_OK);
    ck_assert(amr_mission_path_free(&tr, &m, 0.15f, 1.0f, 2.5f, 0.0f, 0.2f));
    for (int cy = 40; cy < 60; ++cy) amr_map_set(&m, 120, cy, true); /* x 6.0-6.05 */
    ck_assert(!amr_mission_path_free(&tr, &m, 0.15f, 1.0f, 2.5f, 0.0f, 0.2f));
    /* from the end of the reference (past the wall) nothing lies ahead */
    ck_assert(amr_mission_path_free(&tr, &m, 0.15f, 9.0f, 2.5f, tr.duration, 0.2f));
    ck_assert(!amr_mission_path_free(&tr, &m, 0.15f, 1.0f, 2.5f, 0.0f, 0.0f));
}
END_TEST

/* g_m on the host port from (1, 2.5) to (9, 2.5) on m, the goal set, not
 * stepped yet; max_replans < 0: the default. */
static void start_across(amr_map_t *m, hal_ctx_t *hal, int32_t max_replans)
{
    ck_assert_int_eq(hal_host_init(hal, 1.0f, 2.5f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, m);
    if (max_replans >= 0) {
        cfg.max_replans = (uint32_t)max_replans;
    }
    ck_assert_int_eq(amr_mission_init(&g_m, hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 9.0f, 2.5f), AMR_OK);
}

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

/* The mission on the host port: a wall appears across its path; the HAL
 * says so once, the mission replans from where it is and arrives. */
START_TEST(mission_replans_when_the_map_changes)
{
    amr_map_t m;
    empty_map(&m);
    static hal_ctx_t hal;
    start_across(&m, &hal, -1);
    ck_assert(!hal_map_updated(&hal));
    amr_mission_state_t st = plan_through(&hal, amr_mission_step(&g_m));
    for (int k = 0; k < 10 && st == AMR_MISSION_TRACK; ++k) {
        hal_wait_tick(&hal);
        st = amr_mission_step(&g_m);
    }
    ck_assert_int_eq(st, AMR_MISSION_TRACK);
    /* an unrelated change: no replan */
    amr_map_set(&m, 10, 95, true);
    hal_host_map_changed(&hal);
    hal_wait_tick(&hal);
    ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_TRACK);
    ck_assert_uint_eq(g_m.replans, 0);
    /* a wall across the path (x 6.0-6.05, y 1.0-4.0) */
    for (int cy = 20; cy < 80; ++cy) amr_map_set(&m, 120, cy, true);
    hal_host_map_changed(&hal);
    /* far enough ahead: braked along the path to rest first (issue 15
     * item 5), within a_max per period, then the replan */
    float v_prev = g_m.cmd.v;
    st = AMR_MISSION_TRACK;
    for (int k = 0; k < 12 && st == AMR_MISSION_TRACK; ++k) {
        hal_wait_tick(&hal);
        st = amr_mission_step(&g_m);
        ck_assert_float_le(fabsf(g_m.cmd.v - v_prev), g_m.cfg.limits.a_max * AMR_CONTROL_PERIOD_S * 1.001f);
        v_prev = g_m.cmd.v;
        ck_assert(!hal_map_updated(&hal)); /* consumed */
    }
    ck_assert_int_eq(st, AMR_MISSION_PLAN);
    ck_assert_uint_eq(g_m.blocked_replans, 1);
    ck_assert_uint_eq(g_m.immediate_stops, 0);
    ck_assert_uint_eq(g_m.brake.stops, 1);
    for (int k = 0; k < 2000 && (st == AMR_MISSION_TRACK || st == AMR_MISSION_PLAN); ++k) {
        st = amr_mission_step(&g_m);
        hal_wait_tick(&hal);
    }
    ck_assert_int_eq(st, AMR_MISSION_ARRIVED);
    ck_assert_uint_eq(g_m.replans, 1);
    ck_assert_float_le(hypotf(hal.pose.x - 9.0f, hal.pose.y - 2.5f), 0.02f);
}
END_TEST

/* Giving up: each wall that appears across the path is a replan until
 * max_replans of them were made; the next one faults with AMR_ERR_GAVE_UP
 * (not AMR_ERR_STATE, "called out of order"), motors stopped. With
 * max_replans 0 the first wall does it, with 1 the second (the first
 * leaves a way round it, the second closes the map). */
START_TEST(mission_gives_up_after_max_replans)
{
    for (uint32_t max = 0; max <= 1; ++max) {
        amr_map_t m;
        empty_map(&m);
        static hal_ctx_t hal;
        start_across(&m, &hal, (int32_t)max);
        ck_assert_int_eq(plan_through(&hal, amr_mission_step(&g_m)), AMR_MISSION_TRACK);
        for (uint32_t wall = 0; wall <= max; ++wall) {
            for (int k = 0; k < 10; ++k) {
                hal_wait_tick(&hal);
                ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_TRACK);
            }
            /* x 6.0-6.05 for y 1.0-4.0, then x 8.5-8.55 across the map */
            for (int cy = wall == 0 ? 20 : 0; cy < (wall == 0 ? 80 : H); ++cy) {
                amr_map_set(&m, wall == 0 ? 120 : 170, cy, true);
            }
            hal_host_map_changed(&hal);
            amr_mission_state_t st = AMR_MISSION_TRACK;
            for (int k = 0; k < 12 && st == AMR_MISSION_TRACK; ++k) { /* braked first */
                hal_wait_tick(&hal);
                st = amr_mission_step(&g_m);
            }
            ck_assert_uint_eq(g_m.blocked_replans, wall + 1u);
            if (wall < max) {
                ck_assert_int_eq(st, AMR_MISSION_PLAN);
                ck_assert_int_eq(plan_through(&hal, st), AMR_MISSION_TRACK); /* round it */
                ck_assert_uint_eq(g_m.replans, wall + 1u);
            } else {
                ck_assert_int_eq(st, AMR_MISSION_FAULT);
            }
        }
        ck_assert_int_eq(g_m.fault, AMR_ERR_GAVE_UP);
        ck_assert_uint_eq(g_m.replans, max);
        ck_assert_str_eq(amr_err_str(g_m.fault), "gave up after the maximum number of replans");
        ck_assert_float_eq(hal.cmd.v_r, 0.0f);
        ck_assert_float_eq(hal.cmd.v_l, 0.0f);
        hal_wait_tick(&hal);
        ck_assert_int_eq(amr_mission_step(&g_m), AMR_MISSION_FAULT); /* for good */
    }
}
END_TEST

/* Peers through the HAL: a parked robot on the goal makes the mission stop
 * short of it, never closer than separation + margin; without the fleet
 * rules it would drive on. */
START_TEST(mission_stops_short_of_an_occupied_goal)
{
    amr_map_t m;
    empty_map(&m);
    static hal_ctx_t hal;
    ck_assert_int_eq(hal_host_init(&hal, 1.0f, 2.5f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    hal_peer_t p = {AMR_MAX_ROBOTS - 1, 6.0f, 2.5f, 0.0f, 0.0f, (int8_t)AMR_MISSION_ARRIVED, 0};
    ck_assert_int_eq(hal_host_set_peer(&hal, &p), AMR_OK);
    hal_peer_t got[HAL_MAX_PEERS];
    ck_assert_uint_eq(hal_peers_get(&hal, got, HAL_MAX_PEERS), 1);
    ck_assert_int_eq(got[0].id, AMR_MAX_ROBOTS - 1);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    cfg.robot_id = 1;
    ck_assert_int_eq(amr_mission_init(&g_m, &hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 6.0f, 2.5f), AMR_OK);
    amr_mission_state_t st = AMR_MISSION_PLAN;
    float dmin = 1e9f;
    for (int k = 0; k < 2000 && (st == AMR_MISSION_TRACK || st == AMR_MISSION_PLAN); ++k) {
        st = amr_mission_step(&g_m);
        hal_wait_tick(&hal);
        dmin = fminf(dmin, hypotf(hal.pose.x - 6.0f, hal.pose.y - 2.5f));
    }
    ck_assert_int_eq(st, AMR_MISSION_ARRIVED);
    ck_assert(g_m.arrived_short);
    ck_assert_float_ge(dmin, cfg.peer_separation + cfg.peer_margin - 0.08f - 1e-4f);
    ck_assert_float_ge(dmin, 0.30f);
    /* the hold is decided where braking from the next step would end
     * (amr_brake_ahead): up to the braking distance from v_max further */
    ck_assert_float_le(dmin, cfg.peer_separation + cfg.peer_margin + 0.09f +
                                 amr_brake_distance(&g_m.traj, cfg.limits.v_max, AMR_CONTROL_PERIOD_S));
    ck_assert_uint_eq(g_m.immediate_stops, 0);
    /* a moving peer of higher priority within the yield radius: hold */
    ck_assert_int_eq(hal_host_init(&hal, 1.0f, 2.5f, 0.0f, 0.25f, AMR_CONTROL_PERIOD_S, 5000), AMR_OK);
    hal_peer_t q = {0, 2.2f, 2.5f, 0.0f, 0.3f, (int8_t)AMR_MISSION_TRACK, 0};
    hal_host_set_peer(&hal, &q);
    ck_assert_int_eq(amr_mission_init(&g_m, &hal, &cfg), AMR_OK);
    ck_assert_int_eq(amr_mission_set_goal(&g_m, 6.0f, 2.5f), AMR_OK);
    st = amr_mission_step(&g_m);
    for (int k = 0; k < 50; ++k) {
        hal_wait_tick(&hal);
        st = amr_mission_step(&g_m);
    }
    ck_assert_int_eq(st, AMR_MISSION_TRACK);
    ck_assert_float_le(hal.pose.x, 1.0f + 1e-6f); /* never moved toward it */
    ck_assert_uint_gt(g_m.peer_holds, 40);
    /* capacity of the peer table */
    for (int i = 0; i < HAL_MAX_PEERS; ++i) {
        hal_peer_t r = {100 + i, 0, 0, 0, 0, 0, 0};
        ck_assert_int_eq(hal_host_set_peer(&hal, &r), i < HAL_MAX_PEERS - 1 ? AMR_OK : AMR_ERR_CAPACITY);
    }
}
END_TEST

/* Edge cases of the robots' separation: the body radius L / 2 is the floor
 * (clearance 0, negative, NaN), the clearance above it. */
START_TEST(peer_separation_never_below_the_body)
{
    amr_robot_params_t r;
    amr_robot_params_paper(&r);
    ck_assert_float_eq(amr_robot_separation(0.0f, &r), r.L);
    ck_assert_float_eq(amr_robot_separation(-1.0f, &r), r.L);
    ck_assert_float_eq(amr_robot_separation(NAN, &r), r.L);
    ck_assert_float_eq(amr_robot_separation(0.1f, &r), r.L);
    ck_assert_float_eq(amr_robot_separation(0.15f, &r), 0.30f);
    ck_assert_float_eq(amr_robot_separation(INFINITY, &r), INFINITY);
    amr_map_t m;
    empty_map(&m);
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &m);
    ck_assert_float_eq(cfg.peer_separation, amr_robot_separation(cfg.plan.clearance, &cfg.robot));
}
END_TEST

static Suite *fleet_suite(void)
{
    Suite *s = suite_create("fleet");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, objective_terms_of_an_l_path);
    tcase_add_test(tc, objective_fillet_is_the_trajectorys);
    tcase_add_test(tc, objective_clearance_and_turn_back);
    tcase_add_test(tc, energy_weight_lowers_the_energy_term);
    tcase_add_test(tc, path_free_after_a_map_update);
    tcase_add_test(tc, mission_replans_when_the_map_changes);
    tcase_add_test(tc, mission_gives_up_after_max_replans);
    tcase_add_test(tc, mission_stops_short_of_an_occupied_goal);
    tcase_add_test(tc, peer_separation_never_below_the_body);
    suite_add_tcase(s, tc);
    return s;
}

AMR_CHECK_MAIN(fleet_suite)
