/* The mission's telemetry (mission_telemetry.h). */
#include "mission_telemetry.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "amr/mathf.h"
#include "amr_msgs_convergence_t.h"
#include "amr_msgs_event_t.h"
#include "amr_msgs_path_t.h"
#include "amr_msgs_state_t.h"
#include "amr_msgs_traj_t.h"
#include "amr_msgs_wheel_cmd_t.h"

static const char *channel(amr_mission_t *m, const char *topic)
{
    size_t i = 0, j = 0;
    while (i < sizeof m->cfg.channel_prefix && m->cfg.channel_prefix[i] != '\0' &&
           j + 1 < sizeof m->channel) {
        m->channel[j++] = m->cfg.channel_prefix[i++];
    }
    if (j + 1 < sizeof m->channel) {
        m->channel[j++] = '/';
    }
    for (i = 0; topic[i] != '\0' && j + 1 < sizeof m->channel; ++i) {
        m->channel[j++] = topic[i];
    }
    m->channel[j] = '\0';
    return m->channel;
}

static void publish(amr_mission_t *m, const char *topic, int len)
{
    if (len < 0 || hal_telemetry_send(m->hal, channel(m, topic), m->msg, (uint32_t)len) != AMR_OK) {
        m->telemetry_errors++;
    }
}

void amr_mission_pub_event(amr_mission_t *m, int8_t kind, int16_t code, const char *detail)
{
    amr_msgs_event_t e;
    e.utime = (int64_t)hal_time_us(m->hal);
    e.kind = kind;
    e.state = (int8_t)m->state;
    e.code = code;
    e.detail = (char *)(uintptr_t)detail; /* the generated struct is not const-correct */
    publish(m, "EVENT", amr_msgs_event_t_encode(m->msg, 0, (int)sizeof m->msg, &e));
}

void amr_mission_pub_plan(amr_mission_t *m, const amr_plan_request_t *req, bool ok)
{
    const amr_plan_result_t *r = &m->plan;
    int64_t now = (int64_t)hal_time_us(m->hal);
    amr_msgs_convergence_t cv;
    cv.utime = now;
    cv.algorithm = (char *)(uintptr_t)amr_algo_name(m->cfg.plan.algo);
    for (uint32_t i = 0; ok && i < r->iterations && i < AMR_MISSION_HISTORY; ++i) {
        cv.iteration = (int32_t)(i + 1u);
        cv.best_cost = m->history[i];
        publish(m, "CONVERGENCE", amr_msgs_convergence_t_encode(m->msg, 0, (int)sizeof m->msg, &cv));
    }
    amr_msgs_path_t p;
    memset(&p, 0, sizeof p);
    p.utime = now;
    p.success = ok;
    p.n_points = ok ? (int32_t)r->n_points : 0;
    for (uint32_t i = 0; i < (uint32_t)p.n_points && i < AMR_MSGS_PATH_T_MAX_POINTS; ++i) {
        p.x[i] = r->path[2 * i];
        p.y[i] = r->path[2 * i + 1];
    }
    p.length = r->length;
    p.optimizer_cost = r->best_cost;
    p.clearance = req->clearance;
    p.start_x = req->start[0];
    p.start_y = req->start[1];
    p.goal_x = req->goal[0];
    p.goal_y = req->goal[1];
    p.algorithm = cv.algorithm;
    p.seed = (int32_t)m->cfg.plan.seed;
    p.best_iteration = (int32_t)r->best_iteration;
    p.iterations = (int32_t)r->iterations;
    p.evaluations = (int32_t)r->evaluations;
    p.paper = m->cfg.plan.paper;
    publish(m, "PATH", amr_msgs_path_t_encode(m->msg, 0, (int)sizeof m->msg, &p));
}

/* The reference as timed (amr_mission_schedule), shared (TRAJ,
 * firmware/msgs/traj_t.lcm): n samples dt apart from now, dt the fewest
 * whole periods that fit the timing into AMR_SHARE_MAX_SAMPLES samples,
 * and the largest deviation, every period, of the timed reference from
 * the chords between the samples at the same time. */
void amr_mission_pub_traj(amr_mission_t *m)
{
    const float ts = m->cfg.limits.ts;
    amr_msgs_traj_t tr;
    memset(&tr, 0, sizeof tr);
    tr.utime = (int64_t)hal_time_us(m->hal);
    tr.seq = (int32_t)m->trajs;
    uint32_t periods = m->sched.arrival;
    tr.duration = (float)periods * ts;
    uint32_t per = (periods + AMR_SHARE_MAX_SAMPLES - 2u) / (AMR_SHARE_MAX_SAMPLES - 1u);
    per = per > 0u ? per : 1u;
    tr.dt = (float)per * ts;
    uint32_t n = (periods + per - 1u) / per + 1u; /* the last at the arrival */
    n = n < 2u ? 2u : n;
    tr.n_points = (int32_t)n;
    amr_traj_ref_t r;
    for (uint32_t k = 0; k < n; ++k) {
        amr_mission_scheduled_ref(m, k * per < periods ? k * per : periods, &r);
        tr.x[k] = r.x;
        tr.y[k] = r.y;
    }
    float worst = 0.0f;
    for (uint32_t j = 1; j < periods; ++j) {
        uint32_t k = j / per;
        float f = (float)(j - k * per) / (float)per;
        if (k + 1u >= n) {
            break;
        }
        amr_mission_scheduled_ref(m, j, &r);
        float lx = tr.x[k] + f * (tr.x[k + 1u] - tr.x[k]), ly = tr.y[k] + f * (tr.y[k + 1u] - tr.y[k]);
        float d = amr_distf(r.x, r.y, lx, ly);
        worst = d > worst ? d : worst;
    }
    tr.max_deviation = worst;
    tr.making_way_for = m->aside == AMR_MISSION_ASIDE_GOING ? m->aside_for : -1;
    tr.timed = m->sched_mode == AMR_MISSION_SCHED_TIMED ? 1 : 0;
    publish(m, "TRAJ", amr_msgs_traj_t_encode(m->msg, 0, (int)sizeof m->msg, &tr));
}

void amr_mission_sample_ref(amr_mission_t *m, float t, amr_traj_ref_t *ref)
{
    if (!m->ref_cached || m->ref_cache_t != t) {
        amr_traj_sample(&m->traj, t, &m->ref_cache);
        m->ref_cache_t = t;
        m->ref_cached = true;
    }
    *ref = m->ref_cache;
}

void amr_mission_pub_tick(amr_mission_t *m, const hal_pose_t *pose)
{
    int64_t now = (int64_t)hal_time_us(m->hal);
    amr_traj_ref_t ref;
    memset(&ref, 0, sizeof ref);
    bool has_ref = m->state == AMR_MISSION_TRACK || m->state == AMR_MISSION_ARRIVED;
    if (has_ref) {
        amr_mission_sample_ref(m, m->t, &ref);
    }
    amr_msgs_state_t st;
    st.utime = now;
    st.x = pose->x;
    st.y = pose->y;
    st.theta = pose->theta;
    st.v = pose->v;
    st.w = pose->w;
    st.has_ref = has_ref;
    st.ref_x = ref.x;
    st.ref_y = ref.y;
    st.ref_theta = ref.theta;
    st.t_ref = m->t;
    st.mission_state = (int8_t)m->state;
    st.traj_seq = (int32_t)m->trajs;
    publish(m, "STATE", amr_msgs_state_t_encode(m->msg, 0, (int)sizeof m->msg, &st));
    if (m->state == AMR_MISSION_TRACK) {
        const amr_wheel_cmd_t *c = &m->cmd;
        amr_msgs_wheel_cmd_t w;
        w.utime = now;
        w.v_r = c->v_r;
        w.v_l = c->v_l;
        w.tau_r = c->tau_r;
        w.tau_l = c->tau_l;
        w.v = c->v;
        w.w = c->w;
        w.force = c->force;
        w.torque = c->torque;
        w.acc_lin = c->acc_lin;
        w.acc_ang = c->acc_ang;
        publish(m, "WHEEL_CMD", amr_msgs_wheel_cmd_t_encode(m->msg, 0, (int)sizeof m->msg, &w));
    }
}

/* One EVENT a period in which the peer guard rejected reports (the log
 * shows them, not only the summary's count): code how many, detail the
 * check of the first kind that grew. */
void amr_mission_log_rejected(amr_mission_t *m, uint32_t own, uint32_t inconsistent)
{
    uint32_t k = m->peers.rejected - m->rejected_logged;
    if (k == 0) {
        return;
    }
    m->rejected_logged = m->peers.rejected;
    const char *why = own > 0 ? "peer report rejected: this robot's id"
                      : inconsistent > 0 ? "peer report rejected: replay, jump or clock ahead"
                                         : "peer report rejected: id, pose, speed or state invalid";
    amr_mission_pub_event(m, AMR_MSGS_EVENT_T_PEER_REJECTED, (int16_t)(k < 32767u ? k : 32767u), why);
}
