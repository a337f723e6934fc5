#include "sim_remote.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "amr_msgs_state_t.h"
#include "amr_msgs_traj_t.h"

bool sim_state_decode(int32_t id, const uint8_t *data, uint32_t len, hal_peer_t *p,
                      int32_t *traj_seq)
{
    amr_msgs_state_t st;
    if (amr_msgs_state_t_decode(data, 0, (int)len, &st) < 0) return false;
    if (traj_seq != NULL) *traj_seq = st.traj_seq;
    p->id = id;
    p->x = st.x;
    p->y = st.y;
    p->theta = st.theta;
    p->v = st.v;
    p->mission_state = st.mission_state;
    p->utime = (uint64_t)st.utime;
    return true;
}

bool sim_traj_decode(int32_t id, const uint8_t *data, uint32_t len, hal_peer_traj_t *t)
{
    amr_msgs_traj_t m;
    if (amr_msgs_traj_t_decode(data, 0, (int)len, &m) < 0 || m.n_points < 2 ||
        m.n_points > AMR_MSGS_TRAJ_T_MAX_SAMPLES) {
        return false;
    }
    memset(t, 0, sizeof *t);
    t->id = id;
    t->seq = m.seq;
    t->utime = (uint64_t)m.utime;
    t->n_points = (uint32_t)m.n_points;
    t->dt = m.dt;
    t->duration = m.duration;
    t->max_deviation = m.max_deviation;
    for (uint32_t k = 0; k < t->n_points; ++k) {
        t->x[k] = m.x[k];
        t->y[k] = m.y[k];
    }
    return true;
}

static sim_robot_t *robot_by_id(sim_world_t *w, int32_t id)
{
    for (uint32_t i = 0; i < w->n; ++i) {
        if (w->robot[i].id == id) return &w->robot[i];
    }
    return NULL;
}

/* "AMR<id>/<topic>" -> id, or -1: exactly the name robot id's mission
 * uses (no "AMR00", "AMR+0" or " 0"). */
static int32_t topic_channel_id(const char *ch, const char *topic)
{
    if (strncmp(ch, "AMR", 3) != 0) return -1;
    char *end = NULL;
    long id = strtol(ch + 3, &end, 10);
    if (end == ch + 3 || *end != '/' || strcmp(end + 1, topic) != 0 || id < 0 || id >= SIM_MAX_ROBOTS) {
        return -1;
    }
    char canon[32];
    snprintf(canon, sizeof canon, "AMR%ld/%s", id, topic);
    return strcmp(canon, ch) == 0 ? (int32_t)id : -1;
}

/* A TRAJ from another process: kept with the one before it, and handed
 * to the HAL by the lock-step when its tick is due (a peer may be a tick
 * ahead), as in one process. */
static void on_traj(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    int32_t id = topic_channel_id(channel, "TRAJ");
    sim_robot_t *r = id >= 0 ? robot_by_id(w, id) : NULL;
    hal_peer_traj_t t;
    if (id < 0) w->peer_messages_rejected++; /* a name no robot uses */
    if (r == NULL || r->local) return;
    if (!sim_traj_decode(id, rbuf->data, rbuf->data_size, &t) ||
        t.utime > w->sync_t_us + 2u * (uint64_t)AMR_CONTROL_PERIOD_US) {
        w->peer_messages_rejected++;
        return;
    }
    if (r->n_rx_traj > 0 && t.utime <= r->rx_traj[0].utime) return; /* a repeat or old */
    w->peer_trajs_received++;
    r->rx_traj[1] = r->rx_traj[0];
    r->rx_traj[0] = t;
    r->n_rx_traj = r->n_rx_traj < 2 ? r->n_rx_traj + 1 : 2;
}

/* A STATE from another process. */
static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    int32_t id = topic_channel_id(channel, "STATE");
    sim_robot_t *r = id >= 0 ? robot_by_id(w, id) : NULL;
    hal_peer_t p;
    int32_t seq = 0;
    if (id < 0) w->peer_messages_rejected++; /* a name no robot uses */
    if (r == NULL || r->local) return;
    /* in lock-step a peer is at most a period ahead of the tick we wait
     * for: a STATE from further on is false (and would end the wait); the
     * firmware's peer guard checks the rest */
    if (!sim_state_decode(id, rbuf->data, rbuf->data_size, &p, &seq) ||
        p.utime > w->sync_t_us + 2u * (uint64_t)AMR_CONTROL_PERIOD_US) {
        w->peer_messages_rejected++;
        return;
    }
    if (sim_drop_next(&w->drop)) return; /* --peer-drop */
    if (r->n_rx > 0 && p.utime <= r->rx[0].utime) {
        if (p.utime == r->rx[0].utime) {
            r->rx[0] = p; /* a repeat */
        } else if (r->n_rx < 2 || p.utime > r->rx[1].utime) {
            r->rx[1] = p; /* the one before, sent again: it was lost */
            r->rx_seq[1] = seq;
            r->n_rx = 2;
        }
        return;
    }
    r->rx[1] = r->rx[0];
    r->rx_seq[1] = r->rx_seq[0];
    r->rx[0] = p;
    r->rx_seq[0] = seq;
    r->n_rx = r->n_rx < 2 ? r->n_rx + 1 : 2;
    r->absent = false; /* a new STATE: it is back, waited for again */
}

/* A BYE's STATE is the robot's last: newer than any STATE heard from it,
 * or that STATE itself. Not earlier than it (a robot that ran on alone
 * after a peer it took for ended may end periods ahead). */
static bool bye_is_last(const sim_robot_t *r, const hal_peer_t *p)
{
    if (r->n_rx == 0) return false;
    const hal_peer_t *q = &r->rx[0];
    if (p->utime != q->utime) return p->utime > q->utime;
    return p->x == q->x && p->y == q->y && p->theta == q->theta && p->v == q->v &&
           p->mission_state == q->mission_state;
}

/* AMR<id>/BYE: that robot's process has ended (no more STATEs to wait
 * for). It carries the robot's last STATE: one that does not decode, or
 * is not its last (bye_is_last), is not its own BYE (rejected and
 * counted; issue 18: any bytes on the channel stopped the lock-step with
 * that robot). A replay of its true last STATE cannot be told apart: LCM
 * has no authentication (docs/security.md). */
static void on_bye(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    int32_t id = topic_channel_id(channel, "BYE");
    sim_robot_t *r = id >= 0 ? robot_by_id(w, id) : NULL;
    hal_peer_t p;
    if (r == NULL || r->local) {
        if (id < 0) w->peer_messages_rejected++;
        return;
    }
    if (!sim_state_decode(id, rbuf->data, rbuf->data_size, &p, NULL) || !bye_is_last(r, &p)) {
        w->peer_messages_rejected++;
        return;
    }
    r->ended = true;
}

void sim_remote_open(sim_world_t *w)
{
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/BYE", on_bye, w);
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/STATE", on_state, w);
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/TRAJ", on_traj, w);
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void state_channel(const sim_robot_t *me, char *ch, size_t len)
{
    snprintf(ch, len, "AMR%d/STATE", (int)me->id);
}

/* Remote robot r has sent its STATE of time >= t_us, and the TRAJ that
 * STATE says it sent (sent again with each heartbeat: UDP may lose it). */
static bool peer_in_step(const sim_robot_t *r, uint64_t t_us)
{
    if (r->n_rx == 0 || r->rx[0].utime < t_us) return false;
    int32_t need = r->rx[0].utime <= t_us || r->n_rx < 2 ? r->rx_seq[0] : r->rx_seq[1];
    return need <= 0 || (r->n_rx_traj > 0 && r->rx_traj[0].seq >= need);
}

/* True when no remote robot holds up tick t_us: each is in step, has
 * ended, or is absent (a new STATE of an absent robot, on_state, or its
 * being in step makes it waited for again). */
static bool peers_ready(sim_world_t *w, uint64_t t_us)
{
    bool ready = true;
    for (uint32_t i = 0; i < w->n; ++i) {
        sim_robot_t *r = &w->robot[i];
        /* a parked robot too: it may still move aside (every process
         * runs until no robot is under way, so none ends early) */
        if (r->local || r->ended) continue;
        if (peer_in_step(r, t_us)) {
            r->absent = false;
        } else if (!r->absent) {
            ready = false;
        }
    }
    return ready;
}

/* The wait ran out: every remote robot not in step is absent from now
 * on, so that later ticks do not wait for it (the bound is per run, not
 * per tick: a peer that never sends costs one timeout, not one a tick). */
static void mark_absent(sim_world_t *w, uint64_t t_us)
{
    w->peer_timeouts++;
    for (uint32_t i = 0; i < w->n; ++i) {
        sim_robot_t *r = &w->robot[i];
        if (!r->local && !r->ended && !peer_in_step(r, t_us)) r->absent = true;
    }
}

/* Our last STATEs and TRAJ again, for a peer that joined late or lost
 * them (UDP); the TRAJ is sent once per plan otherwise. */
static void heartbeat(sim_world_t *w, const sim_robot_t *me, const char *ch)
{
    lcm_t *lcm = w->out.lcm;
    if (w->prev_len > 0) {
        lcm_publish(lcm, ch, w->prev_state, (unsigned)w->prev_len);
    }
    if (w->last_len > 0) {
        if (me->traj_len > 0) {
            char tch[32];
            snprintf(tch, sizeof tch, "AMR%d/TRAJ", (int)me->id);
            lcm_publish(lcm, tch, me->traj_msg, (unsigned)me->traj_len);
        }
        lcm_publish(lcm, ch, w->last_state, (unsigned)w->last_len);
    }
}

/* Waits for the peers of tick t_us (w->peer_timeout_s at most). */
static void wait_peers(sim_world_t *w, const sim_robot_t *me, uint64_t t_us)
{
    lcm_t *lcm = w->out.lcm;
    char ch[32];
    state_channel(me, ch, sizeof ch);
    double t_end = wall_s() + w->peer_timeout_s, t_beat = wall_s() + 0.05;
    w->sync_t_us = t_us;
    for (;;) {
        while (lcm_handle_timeout(lcm, 0) > 0) {
        }
        if (peers_ready(w, t_us)) break;
        if (wall_s() > t_end) {
            mark_absent(w, t_us);
            break;
        }
        if (wall_s() > t_beat && w->last_len > 0) {
            heartbeat(w, me, ch);
            t_beat = wall_s() + 0.05;
        }
        lcm_handle_timeout(lcm, 5);
    }
}

void sim_remote_sync(sim_world_t *w, sim_robot_t *me, uint64_t t_us)
{
    wait_peers(w, me, t_us);
    for (uint32_t i = 0; i < w->n; ++i) {
        sim_robot_t *r = &w->robot[i];
        if (r->local || r->n_rx == 0) continue;
        const hal_peer_t *p = r->rx[0].utime <= t_us || r->n_rx < 2 ? &r->rx[0] : &r->rx[1];
        hal_host_set_peer(&me->hal, p);
        int32_t need = p == &r->rx[0] ? r->rx_seq[0] : r->rx_seq[1];
        for (uint32_t k = 0; k < r->n_rx_traj; ++k) {
            if (r->rx_traj[k].seq <= need) {
                hal_host_set_peer_traj(&me->hal, &r->rx_traj[k]);
                break;
            }
        }
        r->finished = p->mission_state == (int8_t)AMR_MISSION_ARRIVED ||
                      p->mission_state == (int8_t)AMR_MISSION_FAULT ||
                      p->mission_state == (int8_t)AMR_MISSION_IDLE;
    }
    w->remote_under_way = false;
    for (uint32_t i = 0; i < w->n; ++i) {
        const sim_robot_t *r = &w->robot[i];
        w->remote_under_way = w->remote_under_way || (!r->local && !r->ended && (r->n_rx == 0 || !r->finished));
    }
}

void sim_remote_keep(sim_world_t *w, const sim_robot_t *me)
{
    if (!me->have_pending) return;
    amr_msgs_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = (int64_t)me->pending.utime;
    s.x = me->pending.x;
    s.y = me->pending.y;
    s.theta = me->pending.theta;
    s.v = me->pending.v;
    s.mission_state = me->pending.mission_state;
    s.traj_seq = (int32_t)me->m->trajs;
    memcpy(w->prev_state, w->last_state, w->last_len);
    w->prev_len = w->last_len;
    int n = amr_msgs_state_t_encode(w->last_state, 0, (int)sizeof w->last_state, &s);
    w->last_len = n > 0 ? (uint32_t)n : 0u;
}

void sim_remote_finish(sim_world_t *w, const sim_robot_t *me)
{
    if (w->last_len == 0) return;
    char ch[32];
    state_channel(me, ch, sizeof ch);
    char bye[32];
    snprintf(bye, sizeof bye, "AMR%d/BYE", (int)me->id);
    for (int i = 0; i < 10; ++i) {
        lcm_publish(w->out.lcm, ch, w->last_state, (unsigned)w->last_len);
        lcm_publish(w->out.lcm, bye, w->last_state, (unsigned)w->last_len);
        struct timespec pause = {0, 20000000L};
        nanosleep(&pause, NULL);
    }
}
