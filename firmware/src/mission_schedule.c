/* The peers' shared trajectories as the mission reads them, and its timing
 * around the robots with priority over it (issue 19; amr/schedule.h,
 * docs/fleet.md "Planning around the others"): which shared trajectories
 * it plans around, when it plans again, what it shares, and the waits it
 * keeps. Private to the mission. */
#include <math.h>
#include <string.h>

#include "amr/aside.h"
#include "amr/mathf.h"
#include "amr/schedule.h"
#include "mission_telemetry.h"

bool amr_mission_peer_moving(int8_t s)
{
    return s == (int8_t)AMR_MISSION_PLAN || s == (int8_t)AMR_MISSION_TRACK;
}

/* Whether a peer could have sent trajectory t (amr_aside_traj_valid). */
static bool traj_valid(const amr_mission_t *m, const hal_peer_traj_t *t)
{
    return amr_aside_traj_valid(t, m->cfg.plan.map, m->cfg.peer_guard.map_margin,
                                m->cfg.peer_guard.v_max);
}

/* The trajectory the peer of slot s shared last, when it could have sent it. */
static bool peer_traj(amr_mission_t *m, const amr_peer_slot_t *s, hal_peer_traj_t *t)
{
    return hal_peer_traj_get(m->hal, s->id, t) && traj_valid(m, t);
}

bool amr_mission_peer_remaining(amr_mission_t *m, const amr_peer_slot_t *s, hal_peer_traj_t *t,
                                float *xy, uint32_t *n)
{
    if (!peer_traj(m, s, t)) {
        return false;
    }
    amr_aside_remaining(t, s->x, s->y, xy, n);
    return true;
}

bool amr_mission_off_its_way(amr_mission_t *m, const amr_peer_slot_t *s, const amr_traj_ref_t *next,
                             float keep)
{
    hal_peer_traj_t t;
    float xy[2 * AMR_SHARE_MAX_SAMPLES];
    uint32_t n = 0;
    return amr_peer_reach(&m->peers, s, m->ticks) == 0.0f &&
           amr_mission_peer_remaining(m, s, &t, xy, &n) &&
           amr_aside_polyline_dist(xy, n, next->x, next->y) >= keep + t.max_deviation + AMR_ASIDE_MARGIN;
}

/* The last trajectory of the peer of slot s, when the robot gives way to
 * that peer: a moving peer of higher priority, or one making way for this
 * robot. (A robot that makes way is timed around nobody:
 * amr_mission_schedule.) */
static bool gives_way(amr_mission_t *m, const amr_peer_slot_t *s, hal_peer_traj_t *t)
{
    return amr_mission_peer_moving(s->state) && hal_peer_traj_get(m->hal, s->id, t) &&
           (s->id < m->cfg.robot_id || t->making_way_for == m->cfg.robot_id);
}

/* The same, when the robot plans around it: a trajectory it could have
 * sent, made no later than the guard's clock slack from now. */
static bool constraint(amr_mission_t *m, const amr_peer_slot_t *s, hal_peer_traj_t *t)
{
    if (!gives_way(m, s, t) || !traj_valid(m, t)) {
        return false;
    }
    uint64_t now = hal_time_us(m->hal);
    float slack_us = m->cfg.peer_guard.clock_slack_s * 1e6f;
    if (t->utime > now && (float)(t->utime - now) > slack_us) {
        return false; /* from the future: not believed */
    }
    return true;
}

/* What the schedule depends on: the ids and sequence numbers of the
 * trajectories of the peers it gives way to (FNV-1a over them; checked
 * every period, so without the trajectories' own checks, which a change
 * of sequence number brings on in the timing it starts). */
static uint32_t constraints_key(amr_mission_t *m)
{
    uint32_t key = 2166136261u;
    hal_peer_traj_t t;
    for (uint32_t i = 0; i < m->peers.n; ++i) {
        const amr_peer_slot_t *s = &m->peers.slot[i];
        if (gives_way(m, s, &t)) {
            const uint32_t v[2] = {(uint32_t)s->id, (uint32_t)t.seq};
            for (uint32_t j = 0; j < 2u; ++j) {
                key = (key ^ v[j]) * 16777619u;
            }
        }
    }
    return key;
}

bool amr_mission_scheduled_around(amr_mission_t *m, const amr_peer_slot_t *s)
{
    hal_peer_traj_t t;
    return m->sched_mode == AMR_MISSION_SCHED_TIMED && constraint(m, s, &t);
}

/* The peers' trajectories into the work area as schedule constraints;
 * returns how many. */
static uint32_t gather(amr_mission_t *m, amr_sched_ws_t *ws, uint32_t n_st, amr_sched_peer_t *out)
{
    const float ts = hal_period_s(m->hal);
    const int64_t now = (int64_t)hal_time_us(m->hal);
    /* the distance kept: the peer rules' (separation + margin for a report a
     * period old), the trajectory's own deviation and AMR_ASIDE_MARGIN for
     * the tracking, and one period of driving for a peer up to a period
     * late on its own timing (it shares a new one beyond that) */
    const float keep = m->cfg.peer_separation + m->cfg.peer_margin + AMR_ASIDE_MARGIN +
                       m->cfg.limits.v_max * ts;
    uint32_t n = 0;
    hal_peer_traj_t t;
    for (uint32_t i = 0; i < m->peers.n; ++i) {
        const amr_peer_slot_t *s = &m->peers.slot[i];
        float *xy = amr_sched_peer_samples(ws, n_st, n);
        if (xy == NULL || !constraint(m, s, &t)) {
            continue;
        }
        memcpy(xy, t.x, t.n_points * sizeof *xy);
        memcpy(xy + t.n_points, t.y, t.n_points * sizeof *xy);
        amr_sched_peer_t *p = &out[n++];
        p->x = xy;
        p->y = xy + t.n_points;
        p->n = t.n_points;
        /* t.utime <= now + the clock slack (constraint): no overflow */
        p->t0 = (float)((int64_t)t.utime - now) * 1e-6f / ts;
        p->dt = t.dt / ts;
        p->keep = keep + t.max_deviation;
        /* parked at its goal: the peer rules' distance from where it stops */
        p->keep_end = m->cfg.peer_separation + m->cfg.peer_margin + m->cfg.goal_tolerance;
    }
    return n;
}

/* Periods of turning in place to the trajectory's start heading: the
 * deadbeat turn at the motors' limit (amr_tracker_track), a lower bound,
 * so that the robot is never ahead of the timing it shares (a slower turn
 * makes it late, and it is timed again). */
static uint32_t align_periods(amr_mission_t *m, float theta)
{
    if (m->aligned) {
        return 0u;
    }
    amr_traj_ref_t r;
    amr_traj_sample(&m->traj, 0.0f, &r);
    float w = 2.0f * m->cfg.wheel_hw_max / m->cfg.robot.L * hal_period_s(m->hal);
    float turn = fabsf(amr_wrap_pi(r.theta - theta)) - m->cfg.align_tolerance;
    return turn > 0.0f && w > 0.0f ? (uint32_t)ceilf(turn / w) : 0u;
}

/* Stations: the reference every period from m->t to its end. */
static uint32_t station_count(const amr_mission_t *m, float ts)
{
    float rest = m->traj.duration - m->t;
    return rest > 0.0f ? (uint32_t)ceilf(rest / ts) + 1u : 1u;
}

/* The stations into the work area; false when they do not fit. */
static bool stations(amr_mission_t *m, amr_sched_ws_t *ws, uint32_t n, float ts)
{
    const float dur = m->traj.duration;
    float *st = amr_sched_stations(ws, n);
    if (st == NULL) {
        return false;
    }
    for (uint32_t k = 0; k < n; ++k) {
        float t = m->t + (float)k * ts;
        amr_traj_ref_t r;
        amr_traj_sample(&m->traj, t < dur ? t : dur, &r);
        st[2u * k] = r.x;
        st[2u * k + 1u] = r.y;
    }
    return true;
}

/* Whether schedule a (made at tick ta) and b (made at tick tb >= ta)
 * put the robot at the same place at every tick from tb on. */
static bool same_timing(const amr_sched_t *a, uint32_t ta, const amr_sched_t *b, uint32_t tb)
{
    uint32_t off = tb - ta, base = amr_sched_station(a, off);
    uint32_t end = a->arrival > off + b->arrival ? a->arrival - off : b->arrival;
    for (uint32_t t = 0; t <= end; ++t) {
        if (amr_sched_station(a, off + t) - base != amr_sched_station(b, t)) {
            return false;
        }
    }
    return true;
}

void amr_mission_schedule(amr_mission_t *m, float theta, bool publish)
{
    amr_sched_ws_t *ws = &m->planner.ws.sched;
    const float ts = hal_period_s(m->hal);
    uint32_t hold = align_periods(m, theta);
    hold = hold < 65535u ? hold : 65535u; /* a schedule's periods are 16-bit */
    uint32_t n_st = station_count(m, ts);
    amr_sched_t s;
    amr_err_t err = AMR_ERR_CAPACITY;
    m->sched_key = constraints_key(m);
    /* a robot making way goes first: timed around nobody (so no cycle of
     * timings: the one it makes way for is timed around it), the peer
     * rules keep it safe */
    bool timing = m->cfg.schedule && m->aside != AMR_MISSION_ASIDE_GOING;
    if (timing) {
        m->schedules++;
        if (m->peers.n == 0u) {
            amr_sched_untimed(&s, n_st, hold); /* nobody heard of: nothing to sample */
            err = AMR_OK;
        } else if (stations(m, ws, n_st, ts)) {
            amr_sched_peer_t peers[AMR_MAX_ROBOTS - 1];
            err = amr_sched_plan(ws, n_st, hold, peers, gather(m, ws, n_st, peers), &s);
        }
    }
    if (err != AMR_OK) {
        m->sched_failures += timing ? 1u : 0u;
        amr_sched_untimed(&s, n_st, hold);
    }
    uint8_t mode = err == AMR_OK ? AMR_MISSION_SCHED_TIMED : AMR_MISSION_SCHED_UNTIMED;
    bool changed = publish || mode != m->sched_mode ||
                   !same_timing(&m->sched, m->sched_tick0, &s, m->ticks);
    if (!changed) {
        return; /* the timing shared stands, and so does its origin */
    }
    m->sched = s;
    m->sched_mode = mode;
    m->sched_tick0 = m->ticks;
    m->sched_t0 = m->t;
    m->trajs++;
    amr_mission_pub_traj(m);
}

void amr_mission_schedule_check(amr_mission_t *m, float theta)
{
    const float ts = hal_period_s(m->hal);
    uint32_t j = m->ticks - m->sched_tick0;
    float planned = m->sched_t0 + (float)amr_sched_station(&m->sched, j) * ts;
    bool late = m->t < m->sched_t0 + (float)m->sched.arrival * ts && planned - m->t > 0.5f * ts;
    if (late) {
        amr_mission_schedule(m, theta, true); /* its timing changed: shared anew */
    } else if (constraints_key(m) != m->sched_key) {
        amr_mission_schedule(m, theta, false);
    }
}

bool amr_mission_schedule_waits(amr_mission_t *m)
{
    if (!amr_sched_waits(&m->sched, m->ticks - m->sched_tick0)) {
        return false;
    }
    m->sched_waits++;
    return true;
}

/* Where the shared trajectory puts the robot after j periods. */
void amr_mission_scheduled_ref(amr_mission_t *m, uint32_t j, amr_traj_ref_t *r)
{
    const float ts = hal_period_s(m->hal);
    float t = m->sched_t0 + (float)amr_sched_station(&m->sched, j) * ts;
    amr_traj_sample(&m->traj, t < m->traj.duration ? t : m->traj.duration, r);
}
