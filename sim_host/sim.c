#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr_msgs_state_t.h"
#include "clock.h"
#include "sim_remote.h"

static amr_mission_t g_missions[SIM_MAX_ROBOTS]; /* ~70 KB each: static, never on the stack */

static bool is_topic_of(const char *channel, int32_t id, const char *topic)
{
    char own[32];
    snprintf(own, sizeof own, "AMR%d/%s", (int)id, topic);
    return strcmp(channel, own) == 0;
}

/* The mission's telemetry: out on LCM and into the log, and its STATE and
 * TRAJ kept for delivery to the peers after this period. */
static void robot_telemetry(void *user, const char *channel, const uint8_t *data, uint32_t len)
{
    sim_robot_t *r = user;
    lcm_out_send(r->out, channel, data, len);
    if (is_topic_of(channel, r->id, "STATE") && sim_state_decode(r->id, data, len, &r->pending, NULL)) {
        r->have_pending = true;
    } else if (is_topic_of(channel, r->id, "TRAJ") && sim_traj_decode(r->id, data, len, &r->traj)) {
        r->traj_new = true;
        uint32_t slot = ++r->trajs_sent % SIM_TX_TRAJS; /* for --robot: sent again with the heartbeats */
        r->traj_len[slot] = len <= sizeof r->traj_msg[slot] ? len : 0u;
        memcpy(r->traj_msg[slot], data, r->traj_len[slot]);
        r->traj_seq[slot] = r->traj.seq;
    }
}

/* The plant's true pose on AMR<id>/TRUTH (amr_state_t): the firmware's
 * STATE carries the pose it measured, noisy under --fault noise. */
static void publish_truth(sim_robot_t *r)
{
    uint8_t buf[256];
    amr_msgs_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = (int64_t)hal_time_us(&r->hal);
    s.x = r->hal.pose.x;
    s.y = r->hal.pose.y;
    s.theta = r->hal.pose.theta;
    s.v = r->hal.v;
    s.w = r->hal.w;
    s.mission_state = (int8_t)r->m->state;
    int n = amr_msgs_state_t_encode(buf, 0, (int)sizeof buf, &s);
    char ch[32];
    snprintf(ch, sizeof ch, "AMR%d/TRUTH", (int)r->id);
    if (n > 0) {
        lcm_out_send(r->out, ch, buf, (uint32_t)n);
    }
}

static void mission_config(sim_world_t *w, sim_robot_t *r, const amr_plan_request_t *req,
                           const sim_faults_t *f, float tracker_gain)
{
    amr_mission_config_t *cfg = &r->cfg;
    amr_mission_config_default(cfg, &w->hm.map);
    amr_mission_config_set_robot(cfg, &w->robot_model.model);
    cfg->plan = *req;
    cfg->plan.map = &w->hm.map;
    cfg->plan.clearance = w->clearance;
    cfg->plan.start[0] = r->start[0];
    cfg->plan.start[1] = r->start[1];
    cfg->plan.goal[0] = r->goal[0];
    cfg->plan.goal[1] = r->goal[1];
    if (tracker_gain > 0.0f) {
        cfg->tracker_gain = tracker_gain;
    }
    cfg->actuation_delay = sim_faults_actuation_delay(f);
    cfg->pose_filter = sim_faults_pose_filter(f);
    cfg->odometry = !f->odometry_off;
    if (sim_faults_motor_limit(f) > 0.0f) {
        cfg->wheel_hw_max = sim_faults_motor_limit(f);
    }
    cfg->robot_id = r->id;
    cfg->schedule = !w->untimed;
    if (w->plan_units_set) {
        cfg->plan_units = w->plan_units;
    }

    cfg->peer_separation = amr_robot_separation(w->clearance, &cfg->robot);
    snprintf(cfg->channel_prefix, sizeof cfg->channel_prefix, "AMR%d", (int)r->id);
}

amr_err_t sim_add_robot(sim_world_t *w, const amr_scn_robot_t *sr, const amr_plan_request_t *req,
                        const sim_faults_t *f, float tracker_gain, host_memory_t memory, char *msg,
                        size_t len)
{
    if (w->n >= SIM_MAX_ROBOTS) {
        snprintf(msg, len, "more than %u robots", (unsigned)SIM_MAX_ROBOTS);
        return AMR_ERR_CAPACITY;
    }
    sim_robot_t *r = &w->robot[w->n++];
    memset(r, 0, sizeof *r);
    r->id = sr->id;
    r->local = w->only < 0 || w->only == sr->id;
    if (!r->local) {
        return AMR_OK;
    }
    uint32_t n_local = 0;
    for (uint32_t i = 0; i + 1 < w->n; ++i) {
        n_local += w->robot[i].local ? 1u : 0u;
    }
    r->m = &g_missions[n_local];
    r->out = &w->out;
    r->start[0] = sr->start[0];
    r->start[1] = sr->start[1];
    r->goal[0] = sr->goal[0];
    r->goal[1] = sr->goal[1];
    r->has_theta = sr->has_theta;
    r->theta = sr->has_theta ? sr->start_theta : 0.0f;
    r->faults = *f;
    r->faults.hal.seed = f->hal.seed + (uint32_t)sr->id; /* robot 0: the seed itself */
    mission_config(w, r, req, &r->faults, tracker_gain);
    if (sr->planner[0] != '\0' && amr_algo_parse(sr->planner, &r->cfg.plan.algo) != AMR_OK) {
        snprintf(msg, len, "'%s' is not a planner a mission runs", sr->planner);
        return AMR_ERR_ARG;
    }
    const float ts = AMR_CONTROL_PERIOD_S; /* Ts, amr/config.h */
    hal_host_init(&r->hal, r->start[0], r->start[1], r->theta, r->cfg.robot.L, ts, w->max_ticks);
    sim_faults_resolve(&r->faults, r->cfg.robot.L);
    if (hal_host_set_faults(&r->hal, &r->faults.hal) != AMR_OK) {
        snprintf(msg, len, "--fault: invalid fault configuration");
        return AMR_ERR_ARG;
    }
    hal_host_set_telemetry(&r->hal, robot_telemetry, r);
    if (amr_mission_init(r->m, &r->hal, &r->cfg) != AMR_OK ||
        amr_mission_set_goal(r->m, r->goal[0], r->goal[1]) != AMR_OK) {
        snprintf(msg, len, "invalid mission configuration");
        return AMR_ERR_ARG;
    }
    if (host_planner_prepare(&r->m->planner, &w->hm.map, memory) != AMR_OK) {
        snprintf(msg, len, "out of memory for the planner's workspace");
        return AMR_ERR_CAPACITY;
    }
    amr_drive_init(&r->drive, r->start[0], r->start[1]);
    r->drive.replan_at = w->replan_at;
    sim_motion_init(&r->motion, &r->m->cfg.limits, r->m->cfg.wheel_hw_max, &r->m->cfg.robot);
    r->collision_free = true;
    r->arrival_s = -1.0f;
    return AMR_OK;
}

/* The cells c[0]..c[2] along x and c[1]..c[3] along y whose squares
 * overlap the interior of rectangle r (m) on map m. The rectangle is
 * clipped to the map in cell units, in float, before any conversion to an
 * index: a rectangle of 1e30 m converts no out-of-range float and walks no
 * more cells than the map has. False when no cell of the map is in it. */
static bool event_cells(const amr_map_t *m, const float r[4], int32_t c[4])
{
    const float res = m->resolution, w = (float)m->width, h = (float)m->height;
    /* fmaxf/fminf: an overflow to +-inf clips like any far value */
    float x0 = fminf(fmaxf((r[0] - m->origin_x) / res, 0.0f), w);
    float x1 = fminf(fmaxf((r[2] - m->origin_x) / res, 0.0f), w);
    float y0 = fminf(fmaxf((r[1] - m->origin_y) / res, 0.0f), h);
    float y1 = fminf(fmaxf((r[3] - m->origin_y) / res, 0.0f), h);
    c[0] = (int32_t)floorf(x0);
    c[1] = (int32_t)floorf(y0);
    c[2] = (int32_t)ceilf(x1) - 1;
    c[3] = (int32_t)ceilf(y1) - 1;
    return c[0] <= c[2] && c[1] <= c[3];
}

/* Events due at time t change the map: a rectangle's cells (those whose
 * square overlaps its interior) become occupied or free. */
static uint32_t apply_events(sim_world_t *w, uint32_t next, float t)
{
    amr_map_t *m = &w->hm.map;
    while (next < w->n_events && w->events[next].t <= t + 1e-4f) {
        const amr_scn_event_t *e = &w->events[next];
        int32_t c[4];
        bool any = event_cells(m, e->rect, c);
        for (int32_t cy = c[1]; any && cy <= c[3]; ++cy) {
            for (int32_t cx = c[0]; cx <= c[2]; ++cx) {
                amr_map_set(m, cx, cy, e->appear);
            }
        }
        for (uint32_t i = 0; i < w->n; ++i) {
            if (w->robot[i].local) hal_host_map_changed(&w->robot[i].hal);
        }
        w->events_applied++;
        ++next;
    }
    return next;
}

/* The STATEs of the previous period reach the peers now (each may be
 * dropped, --peer-drop). */
static void deliver_local(sim_world_t *w)
{
    for (uint32_t i = 0; i < w->n; ++i) {
        const sim_robot_t *src = &w->robot[i];
        for (uint32_t j = 0; j < w->n && src->traj_new; ++j) {
            if (j != i) hal_host_set_peer_traj(&w->robot[j].hal, &src->traj);
        }
        w->robot[i].traj_new = false;
        if (!src->have_pending) continue;
        for (uint32_t j = 0; j < w->n; ++j) {
            if (j != i && !sim_drop_next(&w->drop)) hal_host_set_peer(&w->robot[j].hal, &src->pending);
        }
    }
}

/* The firmware's work of the period starting at time t; a reference
 * built in it (PLAN -> TRACK) goes to --reference-csv. */
static void step_robot(sim_robot_t *r, float t, ref_csv_t *ref_csv)
{
    double tp = now_ms();
    bool planning = r->m->state == AMR_MISSION_PLAN;
    amr_mission_state_t st = amr_drive_step(&r->drive, r->m);
    if (planning) r->plan_ms += now_ms() - tp;
    if (planning && st == AMR_MISSION_TRACK && ref_csv != NULL) {
        ref_csv_write(ref_csv, r->id, r->refs_written++, t, &r->m->traj);
    }
    float th;
    if (!r->has_theta && amr_drive_start_heading(&r->drive, r->m, &th)) {
        hal_host_set_pose(&r->hal, r->hal.pose.x, r->hal.pose.y, th); /* start aligned with the path */
    }
    if (st == AMR_MISSION_ARRIVED && r->arrival_s < 0.0f) r->arrival_s = t;
    const amr_wheel_cmd_t *cm = &r->m->cmd;
    sim_motion_add(&r->motion, cm);
    double tr = (double)cm->tau_r, tl = (double)cm->tau_l, ts = (double)r->hal.ts;
    r->torque_energy += (tr * tr + tl * tl) * ts;
    r->wheel_work += (fabs(tr * (double)cm->v_r) + fabs(tl * (double)cm->v_l)) / (double)r->cfg.robot.r * ts;
}

/* After the period: the true pose against the map as it is during this
 * period (DESIGN.md 2: a path may break the clearance by float rounding,
 * never by more than 1e-5 m), the drive's statistics, TRUTH. */
static void settle_robot(sim_world_t *w, sim_robot_t *r)
{
    float x = r->hal.pose.x, y = r->hal.pose.y, c = w->clearance;
    if (!amr_segment_free(&w->hm.map, r->drive.last[0], r->drive.last[1], x, y, c > 1e-5f ? c - 1e-5f : 0.0f)) {
        r->collision_free = false;
        r->collision_ticks++;
    }
    amr_drive_settle(&r->drive, r->m, x, y);
    publish_truth(r);
}

/* Separation between the robots' true poses (local) or the STATE of the
 * last TICK handed over (remote). */
static void separation(sim_world_t *w)
{
    for (uint32_t i = 0; i < w->n; ++i) {
        for (uint32_t j = i + 1; j < w->n; ++j) {
            const sim_robot_t *a = &w->robot[i], *b = &w->robot[j];
            if (!(a->local || a->have_seen) || !(b->local || b->have_seen)) continue;
            float ax = a->local ? a->hal.pose.x : a->seen.x, ay = a->local ? a->hal.pose.y : a->seen.y;
            float bx = b->local ? b->hal.pose.x : b->seen.x, by = b->local ? b->hal.pose.y : b->seen.y;
            float d = amr_distf(ax, ay, bx, by);
            /* NaN-safe: a local robot's true pose that is not finite is a
             * failure (0); a remote pose is a report, and one that is not
             * finite says nothing (the peer guard rejects it) */
            if (!(d == d)) d = a->local && b->local ? 0.0f : w->min_sep;
            w->min_sep = d < w->min_sep ? d : w->min_sep;
        }
    }
}

/* --realtime: sleep until due_ms after t0_ms (a period that ran late is
 * counted, not caught up by skipping). */
static void pace(double t0_ms, double due_ms, sim_world_t *w)
{
    double left = t0_ms + due_ms - now_ms();
    if (left <= 0.0) {
        w->late_periods++;
        return;
    }
    struct timespec d = {(time_t)(left / 1e3), (long)(fmod(left, 1e3) * 1e6)};
    nanosleep(&d, NULL);
}

void sim_run(sim_world_t *w)
{
    sim_robot_t *me = NULL;
    float ts = AMR_CONTROL_PERIOD_S;
    for (uint32_t i = 0; i < w->n; ++i) {
        if (w->robot[i].local) {
            ts = w->robot[i].hal.ts;
            me = w->only >= 0 ? &w->robot[i] : NULL;
            w->me = me;
            w->out.hal = &w->robot[i].hal; /* the log's timestamps follow this robot's clock */
            break;
        }
    }
    w->min_sep = INFINITY;
    uint32_t next_event = 0;
    double t0 = now_ms();
    for (uint32_t k = 0;; ++k) {
        float t = (float)k * ts;
        uint64_t ts_us = (uint64_t)(ts * 1e6f + 0.5f);
        /* --robot: the peers' TICKs of the tick before; the run ends where
         * one process ends it, after the tick no robot was under way */
        if (me != NULL && k > 0 &&
            !sim_remote_sync(w, me, (uint64_t)(k - 1u) * ts_us, amr_drive_under_way(&me->drive))) {
            break;
        }
        next_event = apply_events(w, next_event, t);
        if (me == NULL) {
            deliver_local(w);
        }
        bool passes = false, under_way = false, ticked = true;
        for (uint32_t i = 0; i < w->n; ++i) {
            if (!w->robot[i].local) continue;
            step_robot(&w->robot[i], t, w->ref_csv);
            passes = passes || amr_drive_period_passes(&w->robot[i].drive);
        }
        for (uint32_t i = 0; i < w->n && passes && ticked; ++i) {
            ticked = !w->robot[i].local || hal_wait_tick(&w->robot[i].hal) == AMR_OK;
        }
        if (!ticked) {
            break; /* max_ticks: the missions still under way did not arrive in time */
        }
        w->ticks += passes ? 1u : 0u;
        for (uint32_t i = 0; i < w->n; ++i) {
            if (!w->robot[i].local) continue;
            if (passes) {
                settle_robot(w, &w->robot[i]);
            } else {
                publish_truth(&w->robot[i]); /* the first plans ended every mission */
            }
            under_way = under_way || amr_drive_under_way(&w->robot[i].drive);
        }
        if (me != NULL) {
            sim_remote_keep(w, me, (uint64_t)k * ts_us);
        }
        separation(w);
        /* --robot: the next sync decides (a parked robot may have to move
         * aside for a remote one under way) */
        if (!under_way && me == NULL) {
            break;
        }
        if (w->realtime) {
            pace(t0, (double)(k + 1u) * (double)ts * 1e3, w);
        }
    }
    if (me != NULL) {
        sim_remote_finish(w, me);
    }
    w->wall_ms = now_ms() - t0;
}

bool sim_robot_success(const sim_robot_t *r)
{
    return r->drive.st == AMR_MISSION_ARRIVED && r->collision_free;
}
