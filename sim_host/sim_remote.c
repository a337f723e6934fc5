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
    t->making_way_for = m.making_way_for;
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

static uint64_t period_us(void) { return (uint64_t)AMR_CONTROL_PERIOD_US; }

/* A TRAJ from another process: kept by seq (the newest SIM_RX_TRAJS), and
 * handed to the HAL by the lock-step with the TICK that names its seq, as
 * in one process. The first TRAJ of a seq keeps it (another with that seq
 * is a second stream: rejected). */
static void on_traj(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    int32_t id = topic_channel_id(channel, "TRAJ");
    sim_robot_t *r = id >= 0 ? robot_by_id(w, id) : NULL;
    hal_peer_traj_t t;
    if (id < 0) w->peer_messages_rejected++; /* a name no robot uses */
    if (r == NULL || r->local) return;
    if (!sim_traj_decode(id, rbuf->data, rbuf->data_size, &t) || t.seq <= 0 ||
        t.utime > w->sync_t_us + 2u * period_us()) {
        w->peer_messages_rejected++;
        return;
    }
    uint32_t n = r->n_rx_traj, at = 0;
    while (at < n && r->rx_traj[at].seq > t.seq) ++at; /* newest first */
    if (at < n && r->rx_traj[at].seq == t.seq) {
        if (memcmp(&r->rx_traj[at], &t, sizeof t) != 0) w->peer_messages_rejected++;
        return; /* a repeat (heartbeat), or a second stream */
    }
    if (at == SIM_RX_TRAJS) return; /* older than every one kept: not needed any more */
    n = n < SIM_RX_TRAJS ? n + 1u : SIM_RX_TRAJS;
    memmove(&r->rx_traj[at + 1u], &r->rx_traj[at], (n - 1u - at) * sizeof t);
    r->rx_traj[at] = t;
    r->n_rx_traj = n;
    w->peer_trajs_received++;
}

/* A TICK: two amr_state_t back to back, the first's utime the tick it
 * closes and mission_state the drive's state after it, the second the
 * robot's last STATE of that tick (stamped that tick or, the settle's
 * final STATE at rest, the next). False when it is not one. */
static bool tick_decode(int32_t id, const uint8_t *data, uint32_t len, sim_tick_t *k)
{
    amr_msgs_state_t head;
    int n = amr_msgs_state_t_decode(data, 0, (int)len, &head);
    if (n <= 0 || head.utime < 0 || !sim_state_decode(id, data + n, len - (uint32_t)n, &k->st, &k->seq)) {
        return false;
    }
    k->tick_us = (uint64_t)head.utime;
    k->drive_state = head.mission_state;
    amr_msgs_state_t tail;
    int m = amr_msgs_state_t_decode(data, n, (int)len - n, &tail);
    return n + m == (int)len && k->st.utime >= k->tick_us && k->st.utime <= k->tick_us + period_us();
}

static bool same_tick(const sim_tick_t *a, const sim_tick_t *b)
{
    const hal_peer_t *p = &a->st, *q = &b->st;
    return a->tick_us == b->tick_us && a->drive_state == b->drive_state && a->seq == b->seq &&
           p->utime == q->utime && p->x == q->x && p->y == q->y && p->theta == q->theta && p->v == q->v &&
           p->mission_state == q->mission_state;
}

#define SIM_PEER_REJOINS 3u

/* Keeps TICK k of r (newest first, SIM_RX_TICKS of them); false when it
 * contradicts the TICK of that time already kept (a second stream). */
static bool keep_tick(sim_robot_t *r, const sim_tick_t *k)
{
    uint32_t n = r->n_rx, at = 0;
    while (at < n && r->rx[at].tick_us > k->tick_us) ++at;
    if (at < n && r->rx[at].tick_us == k->tick_us) return same_tick(&r->rx[at], k);
    if (at == SIM_RX_TICKS) return true; /* older than every one kept */
    /* a new TICK: it is back, waited for again; a robot that has made the
     * wait run out SIM_PEER_REJOINS times (one that keeps falling behind)
     * is waited for again only once it is in step (peers_ready) */
    if (at == 0 && r->timeouts < SIM_PEER_REJOINS) r->absent = false;
    n = n < SIM_RX_TICKS ? n + 1u : SIM_RX_TICKS;
    memmove(&r->rx[at + 1u], &r->rx[at], (n - 1u - at) * sizeof *k);
    r->rx[at] = *k;
    r->n_rx = n;
    return true;
}

/* The TICK message of robot id on a channel, checked: it decodes and is
 * not from further on than the lock-step allows (in lock-step a peer is at
 * most a tick ahead of the one we wait for: a TICK from later is false).
 * NULL (and counted) otherwise. */
static sim_robot_t *tick_of(sim_world_t *w, const lcm_recv_buf_t *rbuf, const char *channel,
                            const char *topic, sim_tick_t *k)
{
    int32_t id = topic_channel_id(channel, topic);
    sim_robot_t *r = id >= 0 ? robot_by_id(w, id) : NULL;
    if (r == NULL || r->local) {
        if (id < 0) w->peer_messages_rejected++; /* a name no robot uses */
        return NULL;
    }
    if (!tick_decode(id, rbuf->data, rbuf->data_size, k) || k->tick_us > w->sync_t_us + 2u * period_us()) {
        w->peer_messages_rejected++;
        return NULL;
    }
    return r;
}

/* AMR<id>/TICK from another process. */
static void on_tick(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    sim_tick_t k;
    sim_robot_t *r = tick_of(w, rbuf, channel, "TICK", &k);
    if (r != NULL && !keep_tick(r, &k)) w->peer_messages_rejected++;
}

/* AMR<id>/BYE: that robot's process has ended (no more TICKs to wait
 * for). It carries the robot's last TICK: newer than any TICK heard from
 * it, or that TICK itself. One that does not decode or is not its last
 * is not its own BYE (rejected and counted; issue 18: any bytes on the
 * channel stopped the lock-step with that robot). A replay of its true
 * last TICK cannot be told apart: LCM has no authentication
 * (docs/security.md). */
static void on_bye(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_world_t *w = user;
    sim_tick_t k;
    sim_robot_t *r = tick_of(w, rbuf, channel, "BYE", &k);
    if (r == NULL) return;
    if (r->n_rx == 0 || k.tick_us < r->rx[0].tick_us || !keep_tick(r, &k)) {
        w->peer_messages_rejected++;
        return;
    }
    r->ended = true;
}

void sim_remote_open(sim_world_t *w)
{
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/BYE", on_bye, w);
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/TICK", on_tick, w);
    lcm_subscribe(w->out.lcm, "AMR[0-9]+/TRAJ", on_traj, w);
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void channel_of(const sim_robot_t *me, const char *topic, char *ch, size_t len)
{
    snprintf(ch, len, "AMR%d/%s", (int)me->id, topic);
}

/* r's TICK of time t_us, NULL when not (yet) received. */
static const sim_tick_t *tick_at(const sim_robot_t *r, uint64_t t_us)
{
    for (uint32_t i = 0; i < r->n_rx; ++i) {
        if (r->rx[i].tick_us == t_us) return &r->rx[i];
    }
    return NULL;
}

/* r's TRAJ of seq, NULL when not (yet) received. */
static const hal_peer_traj_t *traj_of(const sim_robot_t *r, int32_t seq)
{
    for (uint32_t i = 0; i < r->n_rx_traj; ++i) {
        if (r->rx_traj[i].seq == seq) return &r->rx_traj[i];
    }
    return NULL;
}

/* Remote robot r has sent its TICK of time t_us, and the TRAJ that TICK
 * names (sent again with each heartbeat: UDP may lose it). */
static bool peer_in_step(const sim_robot_t *r, uint64_t t_us)
{
    const sim_tick_t *k = tick_at(r, t_us);
    return k != NULL && (k->seq <= 0 || traj_of(r, k->seq) != NULL);
}

/* True when no remote robot holds up tick t_us: each is in step, has
 * ended, or is absent (a new TICK of an absent robot, keep_tick, or its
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
        if (!r->local && !r->ended && !peer_in_step(r, t_us)) {
            r->absent = true;
            r->timeouts++;
        }
    }
}

/* Our TRAJ of seq again, if we still have it. */
static void resend_traj(sim_world_t *w, const sim_robot_t *me, int32_t seq)
{
    char ch[32];
    channel_of(me, "TRAJ", ch, sizeof ch);
    for (uint32_t i = 0; i < SIM_TX_TRAJS && seq > 0; ++i) {
        if (me->traj_seq[i] == seq && me->traj_len[i] > 0) {
            lcm_publish(w->out.lcm, ch, me->traj_msg[i], (unsigned)me->traj_len[i]);
            return;
        }
    }
}

/* Our last two TICKs again, each after the TRAJ it names, for a peer that
 * joined late or lost them (UDP); a peer a tick behind needs the one
 * before the last. */
static void heartbeat(sim_world_t *w, const sim_robot_t *me, const char *ch)
{
    lcm_t *lcm = w->out.lcm;
    if (w->prev_len > 0) {
        if (w->prev_seq != w->last_seq) resend_traj(w, me, w->prev_seq);
        lcm_publish(lcm, ch, w->prev_state, (unsigned)w->prev_len);
    }
    if (w->last_len > 0) {
        resend_traj(w, me, w->last_seq);
        lcm_publish(lcm, ch, w->last_state, (unsigned)w->last_len);
    }
}

/* Waits for the peers of tick t_us (w->peer_timeout_s at most). */
static void wait_peers(sim_world_t *w, const sim_robot_t *me, uint64_t t_us)
{
    lcm_t *lcm = w->out.lcm;
    char ch[32];
    channel_of(me, "TICK", ch, sizeof ch);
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

/* The TICK of r to hand over for tick t_us: that very one, or (an absent
 * robot, or one that ended before) the newest before it; NULL if none. */
static const sim_tick_t *tick_for(const sim_robot_t *r, uint64_t t_us)
{
    for (uint32_t i = 0; i < r->n_rx; ++i) {
        if (r->rx[i].tick_us <= t_us) return &r->rx[i];
    }
    return NULL;
}

/* One process's --peer-drop draws of a period (sim.c deliver_local: for
 * each robot with a STATE, for each other robot, in order): the whole
 * stream is drawn here too, so that the drops of me's pairs are the ones
 * of one process; only those are counted. dropped[i]: robot i's STATE
 * does not reach me this period. */
static void drop_draws(sim_world_t *w, const sim_robot_t *me, bool dropped[SIM_MAX_ROBOTS])
{
    for (uint32_t i = 0; i < w->n; ++i) {
        dropped[i] = false;
        for (uint32_t j = 0; j < w->n; ++j) {
            if (j == i) continue;
            uint64_t rec = w->drop.received, dro = w->drop.dropped;
            bool d = sim_drop_next(&w->drop);
            if (&w->robot[j] == me && tick_for(&w->robot[i], w->sync_t_us) != NULL) {
                dropped[i] = d;
            } else {
                w->drop.received = rec; /* another process's pair: not counted here */
                w->drop.dropped = dro;
            }
        }
    }
}

/* Hands r's TICK for t_us to me's HAL, as one process delivers it: the
 * STATE (unless dropped) and the TRAJ its seq names. */
static void hand_over(sim_robot_t *me, sim_robot_t *r, const sim_tick_t *k, bool dropped)
{
    if (!dropped) hal_host_set_peer(&me->hal, &k->st);
    const hal_peer_traj_t *t = traj_of(r, k->seq);
    for (uint32_t i = 0; t == NULL && i < r->n_rx_traj; ++i) {
        if (r->rx_traj[i].seq <= k->seq) t = &r->rx_traj[i]; /* absent: the newest it named */
    }
    if (t != NULL) hal_host_set_peer_traj(&me->hal, t);
    r->seen = k->st;
    r->have_seen = true;
}

static bool tick_under_way(const sim_tick_t *k)
{
    return k->drive_state == (int8_t)AMR_MISSION_PLAN || k->drive_state == (int8_t)AMR_MISSION_TRACK;
}

bool sim_remote_sync(sim_world_t *w, sim_robot_t *me, uint64_t t_us, bool me_under_way)
{
    wait_peers(w, me, t_us);
    bool remote = false;
    for (uint32_t i = 0; i < w->n; ++i) {
        const sim_robot_t *r = &w->robot[i];
        const sim_tick_t *k = r->local ? NULL : tick_for(r, t_us);
        /* one never heard from counts as under way (it may start late) */
        remote = remote || (!r->local && !r->ended && (k == NULL || tick_under_way(k)));
    }
    w->remote_under_way = remote;
    if (!me_under_way && !remote) return false; /* one process ends here: no more deliveries */
    bool dropped[SIM_MAX_ROBOTS];
    drop_draws(w, me, dropped);
    for (uint32_t i = 0; i < w->n; ++i) {
        sim_robot_t *r = &w->robot[i];
        const sim_tick_t *k = r->local ? NULL : tick_for(r, t_us);
        /* only a TICK in step, or the last of a robot that ended: an
         * absent robot's TICK from ticks behind would reach the peer guard
         * as news (its clock is its own), at a place the robot has since
         * left; not handed over, the robot stays stale, grown by v_max
         * times the time since its last TICK in step, until it is back */
        if (k != NULL && (k->tick_us == t_us || r->ended)) hand_over(me, r, k, dropped[i]);
    }
    return true;
}

void sim_remote_keep(sim_world_t *w, const sim_robot_t *me, uint64_t tick_us)
{
    if (!me->have_pending) return;
    amr_msgs_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = (int64_t)tick_us;
    s.mission_state = (int8_t)me->drive.st;
    memcpy(w->prev_state, w->last_state, w->last_len);
    w->prev_len = w->last_len;
    w->prev_seq = w->last_seq;
    int n = amr_msgs_state_t_encode(w->last_state, 0, (int)sizeof w->last_state, &s);
    s.utime = (int64_t)me->pending.utime;
    s.x = me->pending.x;
    s.y = me->pending.y;
    s.theta = me->pending.theta;
    s.v = me->pending.v;
    s.mission_state = me->pending.mission_state;
    s.traj_seq = (int32_t)me->m->trajs;
    int m = n > 0 ? amr_msgs_state_t_encode(w->last_state, n, (int)sizeof w->last_state - n, &s) : -1;
    w->last_len = m > 0 ? (uint32_t)(n + m) : 0u;
    w->last_seq = s.traj_seq;
    char ch[32];
    channel_of(me, "TICK", ch, sizeof ch);
    if (w->last_len > 0) lcm_publish(w->out.lcm, ch, w->last_state, (unsigned)w->last_len);
}

void sim_remote_finish(sim_world_t *w, const sim_robot_t *me)
{
    if (w->last_len == 0) return;
    char ch[32], bye[32];
    channel_of(me, "TICK", ch, sizeof ch);
    channel_of(me, "BYE", bye, sizeof bye);
    for (int i = 0; i < 10; ++i) {
        resend_traj(w, me, w->last_seq);
        lcm_publish(w->out.lcm, ch, w->last_state, (unsigned)w->last_len);
        lcm_publish(w->out.lcm, bye, w->last_state, (unsigned)w->last_len);
        struct timespec pause = {0, 20000000L};
        nanosleep(&pause, NULL);
    }
}
