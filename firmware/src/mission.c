#include "amr/mission.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "amr/aside.h"
#include "amr/brake.h"
#include "amr/collide.h"
#include "amr/mathf.h"
#include "mission_telemetry.h"
#include "amr_msgs_convergence_t.h"
#include "amr_msgs_event_t.h"
#include "amr_msgs_path_t.h"
#include "amr_msgs_state_t.h"
#include "amr_msgs_traj_t.h"
#include "amr_msgs_wheel_cmd_t.h"

/* The PATH message carries every path the mission can drive, and no more:
 * path_t.lcm's MAX_POINTS is AMR_TRAJ_MAX_POINTS (amr/config.h). */
#if AMR_MSGS_PATH_T_MAX_POINTS != AMR_TRAJ_MAX_POINTS
#error "firmware/msgs/path_t.lcm MAX_POINTS (and its arrays) must equal AMR_TRAJ_MAX_POINTS"
#endif
#if AMR_MSGS_TRAJ_T_MAX_SAMPLES != AMR_SHARE_MAX_SAMPLES
#error "firmware/msgs/traj_t.lcm MAX_SAMPLES (and its arrays) must equal AMR_SHARE_MAX_SAMPLES"
#endif

/* --- telemetry: mission_telemetry.c --- */
static void set_state(amr_mission_t *m, amr_mission_state_t st, const char *detail)
{
    if (m->state != st) {
        m->state = st;
        amr_mission_pub_event(m, AMR_MSGS_EVENT_T_STATE_CHANGE, 0, detail);
    }
}

amr_err_t amr_mission_init(amr_mission_t *m, hal_ctx_t *hal, const amr_mission_config_t *cfg)
{
    if (m == NULL || hal == NULL || cfg == NULL || cfg->plan.map == NULL ||
        !(cfg->tracking_margin >= 0.0f) || !(cfg->goal_tolerance > 0.0f) ||
        !(cfg->timeout_s > 0.0f) || !(cfg->hold_error >= 0.0f) ||
        !(cfg->replan_drift >= 0.0f) ||
        !(cfg->feedback_reserve >= 0.0f && cfg->feedback_reserve < 1.0f) ||
        !(cfg->wheel_hw_max > 0.0f) || !amr_isfinitef(cfg->wheel_hw_max)) {
        return AMR_ERR_ARG;
    }
    m->hal = hal;
    m->cfg = *cfg;
    /* one Ts: the trajectory is timed and chord-checked for the period the
     * HAL runs, the one the tracker steers at */
    m->cfg.limits.ts = hal_period_s(hal);
    /* the reference within what the motors can deliver, with room for the
     * feedback */
    float wheel_ref = (1.0f - cfg->feedback_reserve) * cfg->wheel_hw_max;
    if (m->cfg.limits.wheel_max > wheel_ref) {
        m->cfg.limits.wheel_max = wheel_ref;
    }
    if (m->cfg.limits.v_max > m->cfg.limits.wheel_max) {
        m->cfg.limits.v_max = m->cfg.limits.wheel_max;
    }
    m->state = AMR_MISSION_IDLE;
    m->fault = AMR_OK;
    m->telemetry_errors = 0;
    m->ticks = 0;
    m->replans = 0;
    m->replanning = false;
    m->path_given = false;
    m->peer_holds = 0;
    m->stalled = 0;
    m->retreats = 0;
    m->arrived_short = false;
    m->blocked_replans = 0;
    m->brakes = 0;
    m->ref_cached = false;
    memset(&m->cmd, 0, sizeof m->cmd);
    m->aside = AMR_MISSION_ASIDE_NONE;
    m->aside_for = -1;
    m->aside_retry = 0;
    m->asides = 0;
    m->trajs = 0;
    m->arrived_aside = false;
    m->sched_mode = AMR_MISSION_SCHED_NONE;
    memset(&m->sched, 0, sizeof m->sched);
    m->sched_t0 = 0.0f;
    m->sched_tick0 = 0;
    m->sched_key = 0;
    m->schedules = 0;
    m->sched_failures = 0;
    m->sched_waits = 0;
    m->plan_phase = AMR_MISSION_PLAN_NONE;
    m->t = 0.0f; /* STATE's t_ref while the first plan is in progress */
    m->t_total = 0.0f;
    m->plan_periods = 0;
    m->plan_restarts = 0;
    amr_plan_cancel(&m->planner);
    m->rejected_logged = 0;
    memset(&m->brake, 0, sizeof m->brake);
    amr_brake_reset(&m->brake);
    m->immediate_stops = 0;
    m->stop_pending = 0;
    m->cfg.peer_guard.ts = m->cfg.limits.ts;
    m->cfg.peer_guard.own_id = cfg->robot_id;
    amr_err_t err = amr_peer_guard_init(&m->peers, &m->cfg.peer_guard);
    if (err != AMR_OK) {
        return err;
    }
    err = amr_tracker_init(&m->tracker, &cfg->robot, m->cfg.limits.ts,
                                     cfg->wheel_hw_max, cfg->tracker_gain);
    if (err != AMR_OK) {
        return err;
    }
    return amr_tracker_set_compensation(&m->tracker, cfg->actuation_delay, cfg->pose_filter);
}

amr_err_t amr_mission_set_goal(amr_mission_t *m, float x, float y)
{
    if (m == NULL || !amr_isfinitef(x) || !amr_isfinitef(y)) {
        return AMR_ERR_ARG;
    }
    if (m->state == AMR_MISSION_PLAN || m->state == AMR_MISSION_TRACK) {
        return AMR_ERR_STATE;
    }
    m->goal[0] = x;
    m->goal[1] = y;
    m->replans = 0;
    m->replanning = false;
    m->path_given = false;
    m->arrived_short = false;
    m->aside = AMR_MISSION_ASIDE_NONE;
    m->arrived_aside = false;
    m->stop_pending = 0;
    m->plan_phase = AMR_MISSION_PLAN_NONE;
    set_state(m, AMR_MISSION_PLAN, "goal set: plan");
    return AMR_OK;
}

static void send(amr_mission_t *m, const amr_wheel_cmd_t *c)
{
    hal_wheel_cmd_t hc = {c->v_r, c->v_l, c->tau_r, c->tau_l};
    m->cmd = *c;
    if (hal_motors_set(m->hal, &hc) != AMR_OK) {
        hal_motors_stop(m->hal);
        amr_tracker_reset(&m->tracker); /* nothing in flight any more */
    }
}

/* Stops the motors (hal_motors_stop: no torque is commanded). The command
 * logged is the one sent: at rest, with the accelerations of the step to
 * rest from the last command, (0 - v) / Ts and (0 - w) / Ts; a second stop
 * in the same period keeps them (amr_mission_step clears them when a
 * period begins at rest). A stop beyond a_max or alpha_max (not braked to
 * rest by the governor: a safety stop, a fault) is counted. */
static void stop(amr_mission_t *m)
{
    const float ts = m->cfg.limits.ts;
    float acc_lin = m->cmd.acc_lin, acc_ang = m->cmd.acc_ang;
    m->immediate_stops += amr_mission_stop_breaks_limits(m) ? 1u : 0u;
    amr_brake_reset(&m->brake); /* resumes from rest, governed */
    if (m->cmd.v != 0.0f || m->cmd.w != 0.0f) {
        acc_lin = -m->cmd.v / ts;
        acc_ang = -m->cmd.w / ts;
    }
    memset(&m->cmd, 0, sizeof m->cmd);
    m->cmd.acc_lin = acc_lin;
    m->cmd.acc_ang = acc_ang;
    hal_motors_stop(m->hal);
    amr_tracker_reset(&m->tracker); /* the commands in flight are discarded */
}

static void fault(amr_mission_t *m, amr_err_t why)
{
    m->fault = why;
    m->stop_pending = 0;
    stop(m);
    set_state(m, AMR_MISSION_FAULT, amr_err_str(why));
    amr_mission_pub_event(m, AMR_MSGS_EVENT_T_FAULT, (int16_t)why, amr_err_str(why));
}

/* The three for mission_plan.c (mission_telemetry.h). */
void amr_mission_set_state(amr_mission_t *m, amr_mission_state_t st, const char *detail)
{
    set_state(m, st, detail);
}
void amr_mission_stop(amr_mission_t *m) { stop(m); }
void amr_mission_fault(amr_mission_t *m, amr_err_t why) { fault(m, why); }

void amr_mission_reference(const amr_mission_t *m, amr_traj_ref_t *ref)
{
    amr_traj_sample(&m->traj, m->t, ref);
}

/* Stops, reports the fault (kind FAULT, non-fatal code > 0) and the
 * replan, and plans from the pose of the next step; faults for good
 * (AMR_ERR_GAVE_UP) after max_replans. */
static void replan(amr_mission_t *m, int16_t code, const char *why)
{
    amr_mission_pub_event(m, AMR_MSGS_EVENT_T_FAULT, code, why);
    if (m->replans >= m->cfg.max_replans) {
        fault(m, AMR_ERR_GAVE_UP);
        return;
    }
    stop(m);
    m->replanning = true;
    set_state(m, AMR_MISSION_PLAN, "replan");
    amr_mission_pub_event(m, AMR_MSGS_EVENT_T_REPLAN, code, "replan from here");
}

/* A replan (or moving aside: code AMR_MISSION_EV_ASIDE) once at rest:
 * while tracking and moving, the governor brakes along the path first
 * (stop_pending); true when it happened now (the step ends here). */
static bool replan_soon(amr_mission_t *m, int16_t code, const char *why)
{
    if (m->state == AMR_MISSION_TRACK && !amr_brake_at_rest(&m->brake)) {
        m->stop_pending = code;
        return false;
    }
    m->stop_pending = 0;
    if (code != AMR_MISSION_EV_ASIDE) {
        replan(m, code, why);
        return true;
    }
    stop(m);
    amr_mission_pub_event(m, AMR_MSGS_EVENT_T_REPLAN, AMR_MISSION_EV_ASIDE, "move aside for a peer");
    set_state(m, AMR_MISSION_PLAN, "move aside");
    return true;
}

amr_err_t amr_mission_replan(amr_mission_t *m)
{
    if (m == NULL || m->state != AMR_MISSION_TRACK) {
        return AMR_ERR_STATE;
    }
    /* braked to rest along the path first, as the mission's own replans */
    (void)replan_soon(m, AMR_MISSION_EV_REQUEST, amr_mission_pending_why(AMR_MISSION_EV_REQUEST));
    return AMR_OK;
}

/* --- fleet (docs/fleet.md) and map updates --- */
typedef enum { PEER_GO = 0, PEER_HOLD, PEER_SHORT, PEER_YIELD_STILL } peer_rule_t;

/* What the peers allow for the step from here to next: go, hold (wait
 * where we are), or stop short of a goal a parked peer occupies. */
static peer_rule_t peer_rule(amr_mission_t *m, const amr_pose_t *here, const amr_traj_ref_t *next,
                             const amr_traj_ref_t *ahead)
{
    const amr_mission_config_t *cfg = &m->cfg;
    const float ts = hal_period_s(m->hal);
    if (!(cfg->peer_separation > 0.0f)) {
        return PEER_GO;
    }
    const amr_peer_guard_t *g = &m->peers;
    float keep = cfg->peer_separation + cfg->peer_margin;
    peer_rule_t rule = PEER_GO;
    bool other = false; /* held by anything but a still robot of higher priority */
    for (uint32_t i = 0; i < g->n; ++i) {
        const amr_peer_slot_t *p = &g->slot[i];
        /* a stale peer: anywhere within reach of where it was last heard;
         * a fresh one: where its speed and heading take it, now (its
         * report is a period old) and at the end of our step, so that two
         * robots side by side on converging courses see each other close in */
        float reach = amr_peer_reach(g, p, m->ticks);
        float ux = 0.0f, uy = 0.0f;
        if (reach == 0.0f) {
            ux = p->v * ts * amr_cosf(p->theta);
            uy = p->v * ts * amr_sinf(p->theta);
        }
        float d_now = amr_distf(here->x, here->y, p->x + ux, p->y + uy);
        float d_next = amr_distf(next->x, next->y, p->x + 2.0f * ux, p->y + 2.0f * uy);
        if (!(d_next < d_now)) {
            continue; /* not closing in on it */
        }
        /* kept at the point where braking from the step would end too,
         * from a silent peer's reach as it will have grown by then */
        float d_stop = amr_distf(ahead->x, ahead->y, p->x + 2.0f * ux, p->y + 2.0f * uy);
        d_stop = (d_stop < d_next ? d_stop : d_next) -
                 (reach > 0.0f ? cfg->peer_guard.v_max * amr_brake_time(&m->traj, next->v, ts) : 0.0f);
        bool parked = p->state != (int8_t)AMR_MISSION_PLAN && p->state != (int8_t)AMR_MISSION_TRACK;
        bool still_higher =
            !parked && reach == 0.0f && p->id < cfg->robot_id && fabsf(p->v) < 1e-3f;
        if (d_stop < keep + reach) {
            if (parked && amr_distf(p->x, p->y, m->goal[0], m->goal[1]) < keep) {
                return PEER_SHORT;
            }
            rule = PEER_HOLD;
            other = other || !still_higher;
        } else if (!parked && p->id < cfg->robot_id && m->aside == AMR_MISSION_ASIDE_NONE &&
                   d_next < cfg->yield_radius + reach && !amr_mission_off_its_way(m, p, next, keep) &&
                   !amr_mission_scheduled_around(m, p)) {
            rule = PEER_HOLD; /* yield to a robot of higher priority on its way */
            other = other || !still_higher;
        }
    }
    /* held only by robots of higher priority that stand still: they may be
     * held by us (a deadlock) */
    return rule == PEER_HOLD && !other ? PEER_YIELD_STILL : rule;
}

/* The tracker's command from pose towards next (now: the reference the
 * last command aimed at), sent; a tracker error faults. */
static void command_towards(amr_mission_t *m, const amr_pose_t *pose, const amr_traj_ref_t *now,
                            const amr_traj_ref_t *next)
{
    amr_wheel_cmd_t c;
    amr_err_t err = amr_tracker_track(&m->tracker, pose, now, next, &c);
    if (err != AMR_OK) {
        fault(m, err);
        return;
    }
    send(m, &c);
}

/* Arrival, drift and timeout, from the estimate of the present pose and
 * the reference now; true when the step ends here (arrived, or a replan).
 * Arrived when the command that acted last aimed at the end of the
 * reference (under an actuation delay of d periods, the one sent d periods
 * ago) and the robot is within the tolerance of the goal. */
static bool arrived_or_lost(amr_mission_t *m, const amr_pose_t *here, const amr_traj_ref_t *now,
                            float ts)
{
    float ex = m->goal[0] - here->x, ey = m->goal[1] - here->y;
    amr_traj_ref_t acted;
    if (m->tracker.delay == 0u) {
        acted = *now;
    } else {
        amr_traj_sample(&m->traj, m->t - (float)m->tracker.delay * ts, &acted);
    }
    if (m->stop_pending != 0 && amr_brake_at_rest(&m->brake)) {
        return replan_soon(m, m->stop_pending, amr_mission_pending_why(m->stop_pending));
    }
    if (m->aligned && acted.done && amr_normf(ex, ey) <= m->cfg.goal_tolerance) {
        stop(m);
        if (m->aside == AMR_MISSION_ASIDE_GOING) {
            m->aside = AMR_MISSION_ASIDE_WAITING; /* at the refuge: wait there */
            m->aside_since = m->ticks;
            return true;
        }
        set_state(m, AMR_MISSION_ARRIVED, "arrived");
        return true;
    }
    if (m->cfg.replan_drift > 0.0f &&
        amr_traj_distance_near(&m->traj, here->x, here->y, now->s - AMR_MISSION_DRIFT_WINDOW,
                               now->s + AMR_MISSION_DRIFT_WINDOW) > m->cfg.replan_drift) {
        return replan_soon(m, AMR_MISSION_EV_DRIFT, amr_mission_pending_why(AMR_MISSION_EV_DRIFT));
    }
    if (m->t_total > m->traj.duration + m->cfg.timeout_s) {
        return replan_soon(m, AMR_MISSION_EV_TIMEOUT, amr_mission_pending_why(AMR_MISSION_EV_TIMEOUT));
    }
    return false;
}

/* Deadlock: back off along the path we came from t_before, a short step
 * (the tracker backs up rather than turning round), when that keeps clear
 * of every peer; true when it did (the step's command is sent). */
static bool back_off(amr_mission_t *m, const amr_pose_t *here, const amr_pose_t *pose,
                     const amr_traj_ref_t *now, float t_before, float ts)
{
    float t_back = t_before, s_now = now->s;
    amr_traj_ref_t back;
    do {
        t_back -= 0.25f * ts;
        amr_traj_sample(&m->traj, t_back > 0.0f ? t_back : 0.0f, &back);
    } while (t_back > 0.0f && s_now - back.s < AMR_MISSION_RETREAT_STEP);
    t_back = t_back > 0.0f ? t_back : 0.0f;
    amr_traj_sample(&m->traj, t_back, &back);
    peer_rule_t r2 = peer_rule(m, here, &back, &back);
    if (r2 != PEER_GO && r2 != PEER_YIELD_STILL) {
        return false;
    }
    m->t = t_back;
    m->t_total -= ts;
    m->retreats++;
    command_towards(m, pose, now, &back);
    return true;
}

/* Aligned: the reference advances by one period unless the robot lags
 * behind it (it waits), and the peers' rules apply to the step to *next
 * and to where braking from it would end; a hold, a timed wait or a
 * pending replan brakes along the path (amr_brake_step) and a free step
 * resumes; true when the step ends here (backed off, at rest braked, or
 * arrived short of a goal a peer occupies). */
static bool advance(amr_mission_t *m, const amr_pose_t *here, const amr_pose_t *pose,
                    const amr_traj_ref_t *now, float ts, amr_traj_ref_t *next)
{
    bool waits = amr_mission_schedule_waits(m); /* its timing waits for a robot of higher priority */
    float lag = amr_distf(pose->x, pose->y, now->x, now->y);
    float t_before = m->t, step = ts;
    if (!now->done) {
        /* lagging behind: the reference waits; slowed down while the
         * tracker sees lost commands (time scaling; the time slowed is not
         * counted against the timeout) */
        float scale = amr_tracker_time_scale(&m->tracker);
        step = m->cfg.hold_error > 0.0f && lag > m->cfg.hold_error ? 0.0f : scale * ts;
        m->t_total -= step > 0.0f ? (1.0f - scale) * ts : 0.0f;
    }
    amr_mission_sample_ref(m, t_before + step, next);
    amr_traj_ref_t ahead;
    amr_brake_ahead(&m->traj, next->s, next->v, ts, &ahead);
    peer_rule_t rule = peer_rule(m, here, next, &ahead);
    m->stalled = rule == PEER_YIELD_STILL ? m->stalled + 1u : 0u;
    if (m->stalled >= AMR_MISSION_STALL_PERIODS && t_before > 0.0f &&
        amr_brake_at_rest(&m->brake) && back_off(m, here, pose, now, t_before, ts)) {
        return true;
    }
    bool brake = rule != PEER_GO || waits || m->stop_pending != 0;
    m->peer_holds += rule != PEER_GO ? 1u : 0u;
    float dt = amr_brake_step(&m->brake, &m->traj, t_before, step, brake, ts);
    m->t = t_before + dt;
    m->t_total -= step - dt; /* the time waited does not count against the timeout */
    if (dt != step) {
        amr_mission_sample_ref(m, m->t, next);
    }
    if (!brake || !amr_brake_at_rest(&m->brake)) {
        return false; /* the command of the step (braking, or on) */
    }
    stop(m); /* at rest: wait where we are */
    if (rule == PEER_SHORT) {
        m->arrived_short = true;
        set_state(m, AMR_MISSION_ARRIVED, "arrived short of a goal a peer occupies");
    }
    return true;
}

/* --- moving aside (docs/fleet.md; amr/aside.h) --- */
#define ASIDE_MAX_PATHS 3u /* peers' remaining paths kept off (each 256 B on the stack) */

/* Whether this robot makes way for the peer of slot s whose remaining path
 * passes within keep + dev of it: always when parked; when driving, for a
 * peer of higher priority whose own position is on this robot's way on
 * (head-on). */
static bool makes_way(amr_mission_t *m, const amr_peer_slot_t *s, bool parked, float keep)
{
    if (parked) {
        return true;
    }
    if (s->id > m->cfg.robot_id || m->sched_mode == AMR_MISSION_SCHED_TIMED) {
        return false; /* timed around it */
    }
    if (m->cfg.schedule && m->sched_mode == AMR_MISSION_SCHED_UNTIMED) {
        return true; /* no timing around it found: out of its way */
    }
    amr_traj_ref_t now;
    amr_mission_sample_ref(m, m->t, &now);
    return amr_traj_distance_near(&m->traj, s->x, s->y, now.s, INFINITY) < keep;
}

/* Parked or tracking, not aside: in the way of a peer? Then plan to the
 * nearest refuge (this period). */
static void consider_aside(amr_mission_t *m, const hal_pose_t *pose)
{
    const amr_mission_config_t *cfg = &m->cfg;
    bool parked = m->state == AMR_MISSION_ARRIVED;
    if (!cfg->move_aside || !(cfg->peer_separation > 0.0f) || m->ticks < m->aside_retry ||
        (m->aside != AMR_MISSION_ASIDE_NONE && m->aside != AMR_MISSION_ASIDE_DONE) ||
        !(parked || m->state == AMR_MISSION_TRACK)) {
        return;
    }
    float keep = cfg->peer_separation + cfg->peer_margin;
    amr_aside_avoid_t av;
    memset(&av, 0, sizeof av);
    av.keep = keep;
    float paths[ASIDE_MAX_PATHS][2 * AMR_SHARE_MAX_SAMPLES];
    hal_peer_traj_t t;
    int32_t yield_to = -1;
    for (uint32_t i = 0; i < m->peers.n; ++i) {
        const amr_peer_slot_t *s = &m->peers.slot[i];
        av.peer_xy[2 * av.n_peers] = s->x;
        av.peer_xy[2 * av.n_peers + 1] = s->y;
        av.n_peers++;
        uint32_t n = 0;
        if (!amr_mission_peer_moving(s->state) || av.n_paths == ASIDE_MAX_PATHS ||
            !amr_mission_peer_remaining(m, s, &t, paths[av.n_paths], &n)) {
            continue;
        }
        float d = amr_aside_polyline_dist(paths[av.n_paths], n, pose->x, pose->y);
        if (yield_to < 0 && d < keep + t.max_deviation && makes_way(m, s, parked, keep)) {
            yield_to = s->id;
        }
        av.path[av.n_paths] = paths[av.n_paths];
        av.n_path[av.n_paths] = n;
        av.dev[av.n_paths] = t.max_deviation;
        av.n_paths++;
    }
    if (yield_to < 0) {
        return;
    }
    m->aside_retry = m->ticks + 5u * AMR_MISSION_STALL_PERIODS; /* when there is no refuge */
    float refuge[2];
    if (!amr_aside_refuge(&m->planner.ws.flood, cfg->plan.map,
                          cfg->plan.clearance + cfg->tracking_margin, pose->x, pose->y, &av,
                          cfg->aside_radius, refuge)) {
        return;
    }
    if (m->aside == AMR_MISSION_ASIDE_NONE) {
        m->real_goal[0] = m->goal[0];
        m->real_goal[1] = m->goal[1];
    }
    m->goal[0] = refuge[0];
    m->goal[1] = refuge[1];
    m->aside = AMR_MISSION_ASIDE_GOING;
    m->aside_for = yield_to;
    m->asides++;
    (void)replan_soon(m, AMR_MISSION_EV_ASIDE, NULL); /* braked to rest first */
}

/* At the refuge: wait until the peer is parked, or its remaining path is
 * yield_radius away and does not end at our goal (aside_wait_s at most);
 * then back to the goal, or ARRIVED aside when a parked peer holds it. */
static void aside_release(amr_mission_t *m)
{
    const amr_mission_config_t *cfg = &m->cfg;
    const amr_peer_slot_t *s = NULL;
    for (uint32_t i = 0; i < m->peers.n; ++i) {
        s = m->peers.slot[i].id == m->aside_for ? &m->peers.slot[i] : s;
    }
    bool gone = s == NULL || !amr_mission_peer_moving(s->state);
    if (!gone) {
        hal_peer_traj_t t;
        float xy[2 * AMR_SHARE_MAX_SAMPLES];
        uint32_t n = 0;
        /* passed the refuge, and not on its way to our goal */
        gone = !amr_mission_peer_remaining(m, s, &t, xy, &n) ||
               (amr_aside_polyline_dist(xy, n, m->goal[0], m->goal[1]) > cfg->yield_radius &&
                !(amr_distf(xy[2 * n - 2], xy[2 * n - 1], m->real_goal[0], m->real_goal[1]) <
                  cfg->peer_separation + cfg->peer_margin));
    }
    if (!gone && (float)(m->ticks - m->aside_since) * hal_period_s(m->hal) < cfg->aside_wait_s) {
        return;
    }
    /* a parked peer holds the goal: stay (going back, its trajectory would
     * end at that peer, which would make way in turn) */
    float keep = cfg->peer_separation + cfg->peer_margin;
    for (uint32_t i = 0; i < m->peers.n; ++i) {
        const amr_peer_slot_t *p = &m->peers.slot[i];
        if (!amr_mission_peer_moving(p->state) && amr_distf(p->x, p->y, m->real_goal[0], m->real_goal[1]) < keep) {
            m->aside = AMR_MISSION_ASIDE_DONE;
            m->arrived_aside = true;
            set_state(m, AMR_MISSION_ARRIVED, "arrived aside: a parked peer holds the goal");
            return;
        }
    }
    m->goal[0] = m->real_goal[0];
    m->goal[1] = m->real_goal[1];
    m->aside = AMR_MISSION_ASIDE_NONE;
    m->arrived_short = false;
    m->arrived_aside = false;
    set_state(m, AMR_MISSION_PLAN, "back to the goal");
}

/* One period of TRACK: the pose estimate and prediction, the turn to the
 * start heading, arrival / drift / timeout, the reference's advance under
 * the peer rules, the command. */
static void track(amr_mission_t *m, const hal_pose_t *hp)
{
    if (m->aside == AMR_MISSION_ASIDE_WAITING) {
        stop(m);
        aside_release(m);
        return;
    }
    const float ts = hal_period_s(m->hal);
    amr_pose_t meas = {hp->x, hp->y, hp->theta};
    /* here: the estimate of the present pose (arrival, drift); pose: where
     * the coming command will start to act (tracking; the measurement
     * itself without delay compensation and filter) */
    amr_pose_t here, pose;
    amr_tracker_sent_t odo = amr_tracker_wheels(&m->tracker, hp->v, hp->w);
    if (amr_tracker_predict(&m->tracker, &meas, m->cfg.odometry ? &odo : NULL, &here, &pose) !=
        AMR_OK) {
        fault(m, AMR_ERR_ARG);
        return;
    }
    if (m->tracker.lossy > 0u && m->tracker.delay > 0u &&
        !amr_tracker_in_flight_free(&m->tracker, m->cfg.plan.map, m->cfg.plan.clearance, &here)) {
        m->t_total += ts;
        m->brakes++;
        stop(m);
        return;
    }
    amr_traj_ref_t next;
    m->t_total += ts;
    float turn = 0.0f;
    if (!m->aligned) {
        /* Turn in place to the trajectory's initial heading first. */
        amr_traj_sample(&m->traj, 0.0f, &next);
        turn = amr_wrap_pi(next.theta - pose.theta);
        m->aligned = fabsf(turn) <= m->cfg.align_tolerance;
    }
    if (m->sched_mode == AMR_MISSION_SCHED_NONE) {
        amr_mission_schedule(m, pose.theta, true);
    } else {
        amr_mission_schedule_check(m, pose.theta);
    }
    amr_traj_ref_t now;
    amr_mission_sample_ref(m, m->t, &now);
    if (arrived_or_lost(m, &here, &now, ts)) {
        return;
    }
    if (m->aligned) {
        if (advance(m, &here, &pose, &now, ts, &next)) {
            return;
        }
    } else {
        /* turning in place to the start heading: a pure turn (a noisy
         * position must not make the robot chase chords round the start)
         * under alpha_max and w_max (mission_brake.c) */
        amr_wheel_cmd_t c;
        if (amr_tracker_command(&m->tracker, 0.0f, amr_mission_align_rate(m, turn), &c) != AMR_OK) {
            fault(m, AMR_ERR_ARG);
            return;
        }
        send(m, &c);
        return;
    }
    command_towards(m, &pose, &now, &next);
}

amr_mission_state_t amr_mission_step(amr_mission_t *m)
{
    hal_pose_t pose;
    m->ticks++;
    if (m->cmd.v == 0.0f && m->cmd.w == 0.0f) {
        m->cmd.acc_lin = 0.0f; /* at rest since the last period */
        m->cmd.acc_ang = 0.0f;
    }
    bool map_changed = hal_map_updated(m->hal); /* consumed in every state */
    if (hal_pose_get(m->hal, &pose) != AMR_OK) {
        fault(m, AMR_ERR_STATE);
        return m->state;
    }
    if (m->cfg.peer_separation > 0.0f) {
        hal_peer_t reports[HAL_MAX_PEERS]; /* 24 B each */
        uint32_t n = hal_peers_get(m->hal, reports, HAL_MAX_PEERS);
        uint32_t own = m->peers.own_id, odd = m->peers.inconsistent;
        amr_peer_guard_update(&m->peers, reports, n, m->cfg.plan.map, m->ticks);
        amr_mission_log_rejected(m, m->peers.own_id - own, m->peers.inconsistent - odd);
        consider_aside(m, &pose);
    }
    switch (m->state) {
    case AMR_MISSION_PLAN:
        amr_mission_plan_period(m, &pose, map_changed); /* mission_plan.c */
        break;
    case AMR_MISSION_TRACK:
        if (map_changed && !amr_mission_path_free(&m->traj, m->cfg.plan.map, m->cfg.plan.clearance,
                                                  pose.x, pose.y, m->t, hal_period_s(m->hal))) {
            /* braked along the path when that stays free, else at once */
            m->blocked_replans += m->stop_pending != AMR_MISSION_EV_BLOCKED ? 1u : 0u;
            if (!amr_mission_brake_free(m, pose.x, pose.y)) {
                m->stop_pending = 0;
                replan(m, AMR_MISSION_EV_BLOCKED, amr_mission_pending_why(AMR_MISSION_EV_BLOCKED));
            } else if (!replan_soon(m, AMR_MISSION_EV_BLOCKED,
                                    amr_mission_pending_why(AMR_MISSION_EV_BLOCKED))) {
                track(m, &pose);
            }
        } else {
            track(m, &pose);
        }
        break;
    case AMR_MISSION_IDLE:
    case AMR_MISSION_ARRIVED:
    case AMR_MISSION_FAULT:
        stop(m);
        break;
    }
    amr_mission_pub_tick(m, &pose);
    return m->state;
}
