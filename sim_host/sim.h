/* The host's one simulation loop: the robots of a world (a scenario file,
 * or the one robot of `amr_sim run --map`), each its own firmware mission
 * (amr_mission_t) on its own host HAL context and kinematic plant,
 * publishing on its own channels AMR<id>/...; timed events change the map;
 * the robots see each other only through the STATE telemetry they publish,
 * delivered to the others through the HAL (hal_peers_get) one period
 * later. With only = ID just that robot runs here and the others' STATE
 * comes over LCM from their own processes, in lock-step on the simulated
 * time (sim_remote.h, docs/fleet.md).
 *
 * A period, for every robot together: the events due, the peers' STATEs,
 * amr_drive_step of each robot (amr/drive.h); the period passes on each
 * plant (hal_wait_tick); amr_drive_settle with the true pose, the TRUTH
 * message, the robot's metrics; the separation between the robots. The
 * loop ends when no robot plans or tracks any more, or at max_ticks. */
#ifndef AMR_HOST_SIM_H
#define AMR_HOST_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/drive.h"
#include "amr/mission.h"
#include "faults.h"
#include "hal_host.h"
#include "lcm_out.h"
#include "map_load.h"
#include "motion.h"
#include "planners.h"
#include "ref_csv.h"
#include "robot_load.h"
#include "scenario_load.h"

#define SIM_MAX_ROBOTS AMR_SCN_MAX_ROBOTS
#define SIM_RX_TICKS 4 /* a remote robot's newest TICKs kept (a true peer is at most a tick ahead) */
#define SIM_RX_TRAJS 4 /* and its newest TRAJs, by seq (at most two a tick) */
#define SIM_TX_TRAJS 4 /* a robot's own last TRAJ messages, sent again with the heartbeats */

/* --robot: a robot's AMR<id>/TICK (sim_remote.h): the tick it closed and
 * what one process would hand its peers after that tick. */
typedef struct {
    uint64_t tick_us;        /* the simulated time the tick began */
    int8_t drive_state;      /* amr_drive_t.st after the tick: the loop goes on while one is under way */
    hal_peer_t st;           /* the last STATE it published in that tick (the settle's final one too) */
    int32_t seq;             /* that STATE's traj_seq: the TRAJ a peer must have with it */
} sim_tick_t;

typedef struct {
    int32_t id;
    bool local;              /* runs in this process */
    /* local robots */
    hal_ctx_t hal;
    amr_mission_config_t cfg;
    amr_mission_t *m;
    lcm_out_t *out;          /* the world's telemetry */
    sim_faults_t faults;
    float start[2], goal[2];
    bool has_theta;          /* the start heading is given; else aligned with the path */
    float theta;
    amr_drive_t drive;       /* the per-period sequence and its statistics */
    sim_motion_t motion;     /* what its commands ask of a real robot (motion.h) */
    double plan_ms;          /* wall time spent planning (first plan and replans) */
    double torque_energy;    /* sum of (tau_r^2 + tau_l^2) Ts, N^2 m^2 s */
    double wheel_work;       /* sum of (|tau_r v_r| + |tau_l v_l|) / r Ts, J */
    bool collision_free;     /* every period's true segment kept the clearance */
    uint32_t collision_ticks;
    float arrival_s;         /* simulated time of arrival, -1 before */
    uint32_t refs_written;   /* references written to --reference-csv */
    hal_peer_t pending;      /* the STATE it published last (for the peers) */
    bool have_pending;
    hal_peer_traj_t traj;    /* the TRAJ it published last */
    bool traj_new;           /* not yet delivered to the peers */
    /* for --robot: its last TRAJ messages (slot trajs_sent % SIM_TX_TRAJS
     * the newest), sent again with each heartbeat */
    uint8_t traj_msg[SIM_TX_TRAJS][512];
    uint32_t traj_len[SIM_TX_TRAJS];
    int32_t traj_seq[SIM_TX_TRAJS];
    uint32_t trajs_sent;
    /* remote robots: the newest TICKs (newest first) and TRAJs received */
    sim_tick_t rx[SIM_RX_TICKS];
    uint32_t n_rx;
    hal_peer_traj_t rx_traj[SIM_RX_TRAJS];
    uint32_t n_rx_traj;
    hal_peer_t seen;         /* the STATE of the TICK last handed over (dropped or not) */
    bool have_seen;
    bool ended;              /* its process said BYE: not waited for any more */
    bool absent;             /* missed a --peer-timeout: not waited for until back in step */
    uint32_t timeouts;       /* --peer-timeouts it caused (SIM_PEER_REJOINS at most rejoin on a new TICK) */
} sim_robot_t;

typedef struct {
    amr_host_map_t hm;       /* the map; events change it */
    const char *map_name;
    const char *name;        /* the scenario's name ("" for run --map) */
    float clearance;
    float separation;        /* robots' centres keep this apart (amr_robot_separation) */
    host_robot_t robot_model; /* every robot's body and limits (--robot-model, robot_model:) */
    uint32_t n;
    sim_robot_t robot[SIM_MAX_ROBOTS];
    const amr_scn_event_t *events;
    uint32_t n_events, events_applied;
    lcm_out_t out;
    int32_t only;            /* the one local robot, -1 for all */
    sim_robot_t *me;         /* only: that robot */
    uint64_t peer_trajs_received; /* only: TRAJs of remote robots kept */
    bool remote_under_way;   /* only: a remote robot's TICK said under way (or none came) */
    double peer_timeout_s;   /* only: wall seconds to wait for a peer's STATE */
    uint64_t peer_timeouts;
    /* only: TICK, TRAJ and BYE messages that did not decode, came from
     * further on than a period after the tick waited for (sync_t_us), or
     * contradict one received */
    uint64_t peer_messages_rejected;
    uint64_t sync_t_us;
    /* --peer-drop: each STATE a robot would receive is dropped with this
     * probability (one stream, seeded --fault-seed; with --robot each
     * process draws the whole stream as one process does and uses its own
     * pairs, so the drops are the same) */
    sim_drop_t drop;
    /* --plan-units, where given (else the mission's default), and
     * --replan-at (0: none; amr_drive_t replan_at) */
    bool plan_units_set;
    uint32_t plan_units;
    uint32_t replan_at;
    bool realtime;           /* --realtime: one period per Ts of wall time */
    bool untimed;            /* --untimed: the missions' schedule switched off */
    const char *set_text;    /* --set as given ("" when none) */
    uint32_t late_periods;   /* --realtime: periods that ended after their time */
    uint32_t max_ticks;      /* periods before the loop gives up */
    ref_csv_t *ref_csv;      /* --reference-csv: each reference built, NULL for none */
    uint32_t ticks;          /* periods that passed */
    float min_sep;           /* smallest distance between two robots, INFINITY alone */
    double wall_ms;
    /* only: our last TICK, republished while we wait for the peers */
    uint8_t last_state[256];
    uint32_t last_len;
    int32_t last_seq;
    uint8_t prev_state[256]; /* the one before, sent with it (a peer a tick behind) */
    uint32_t prev_len;
    int32_t prev_seq;
} sim_world_t;

/* Robot i of scn at the world's clearance: its mission, HAL and plant
 * (with the faults f; fault streams seeded f's seed + id), planning with
 * req (map, start, goal and clearance set here; algo unless the robot
 * names a planner). msg gets one line on failure (AMR_ERR_ARG: a planner
 * the mission does not know; AMR_ERR_CAPACITY: out of memory). */
amr_err_t sim_add_robot(sim_world_t *w, const amr_scn_robot_t *sr, const amr_plan_request_t *req,
                        const sim_faults_t *f, float tracker_gain, host_memory_t memory, char *msg,
                        size_t len);

/* Runs the loop to its end (sim.h's comment); the robots keep their state
 * and statistics. */
void sim_run(sim_world_t *w);

/* Whether robot r arrived and kept the clearance all the way. */
bool sim_robot_success(const sim_robot_t *r);

#endif
