/* The firmware's mission state machine: idle -> plan -> track -> arrived,
 * or fault. It talks to the world only through the HAL (hal.h): pose in,
 * wheel commands out, one step per tick of hal_wait_tick. */
#ifndef AMR_MISSION_H
#define AMR_MISSION_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/brake.h"
#include "amr/config.h"
#include "amr/planner.h"
#include "amr/tracker.h"
#include "amr/trajectory.h"
#include "hal.h"

/* The mission's knobs (amr/config.h): AMR_MISSION_HISTORY (iterations of
 * convergence it keeps and publishes), AMR_MISSION_DRIFT_WINDOW (the arc
 * length around the reference's point that drift is measured against),
 * AMR_MISSION_FILLET_SLACK (extra planning clearance for the fillets),
 * AMR_MISSION_STALL_PERIODS and AMR_MISSION_RETREAT_STEP (backing off from
 * a deadlock), AMR_MISSION_MSG_BYTES (the telemetry encoding buffer). */

/* Telemetry (DESIGN.md 4), LCM-encoded with the generated C code into the
 * mission's buffer and handed to hal_telemetry_send:
 *   <prefix>/PATH         amr_path_t, once per plan
 *   <prefix>/CONVERGENCE  amr_convergence_t, one per optimizer iteration
 *   <prefix>/WHEEL_CMD    amr_wheel_cmd_t, every tick while tracking
 *   <prefix>/STATE        amr_state_t, every tick (5 Hz at Ts = 0.2 s)
 *   <prefix>/EVENT        amr_event_t, on state changes and faults */

typedef enum {
    AMR_MISSION_IDLE = 0,
    AMR_MISSION_PLAN,
    AMR_MISSION_TRACK,
    AMR_MISSION_ARRIVED,
    AMR_MISSION_FAULT
} amr_mission_state_t;

const char *amr_mission_state_name(amr_mission_state_t s);

#include "amr/peers.h" /* after amr_mission_state_t, which the guard reads */

typedef struct {
    amr_plan_request_t plan;   /* map, clearance, algorithm, seed, budget; start/goal set by the mission */
    amr_traj_limits_t limits;  /* its ts is the HAL's: amr_mission_init sets it to
                                  hal_period_s, the period the tracker runs at */
    amr_robot_params_t robot;
    float tracking_margin;     /* m added to the clearance when planning and smoothing */
    float wheel_hw_max;        /* m/s: motor limit for the tracker */
    float tracker_gain;        /* (0, 1] */
    /* Delay compensation (amr_tracker_predict, docs/reports/robustness.md): the
     * periods between sending a wheel command and the motors acting on it
     * (a property of the drive chain, 0 .. AMR_TRACKER_MAX_DELAY), and the
     * weight (0, 1] of a pose measurement against the prediction from the
     * commands sent (1: the measurement as it is). */
    uint32_t actuation_delay;
    float pose_filter;
    /* The port reports the wheel encoders' speeds of the last period in
     * hal_pose_t v, w: the pose filter's prior is driven by them instead of
     * by the command as sent (a lost or clipped command shows). false for a
     * port without encoders. */
    bool odometry;
    /* The reference is built for at most (1 - feedback_reserve) of the
     * motors' limit wheel_hw_max (its wheel_max and v_max are lowered to it
     * when they exceed it), so that the tracker's corrections fit under the
     * limit: a command the motors cannot deliver would make the delay
     * predictor wrong. [0, 1). */
    float feedback_reserve;
    float goal_tolerance;      /* m */
    float align_tolerance;     /* rad: heading error accepted before driving off */
    float timeout_s;           /* beyond the trajectory's duration: then replan */
    /* Recovery (docs/reports/robustness.md). The reference waits (its time does not
     * advance) while the robot is more than hold_error from it, so a robot
     * that is slowed down (slip, saturated or stopped motors) catches up
     * instead of falling ever further behind. When the robot is more than
     * replan_drift from the reference's curve (cross-track), or the goal is
     * not reached within the trajectory's duration + timeout_s, the mission
     * stops, reports it (EVENT FAULT, then REPLAN) and plans again from where
     * it is; after max_replans it faults (AMR_ERR_GAVE_UP). 0 switches hold
     * / replan off. */
    float hold_error;          /* m */
    float replan_drift;        /* m */
    uint32_t max_replans;
    char channel_prefix[12];   /* telemetry channels "<prefix>/PATH", ... ("AMR0") */
    /* Fleet (docs/fleet.md): the other robots come from hal_peers_get.
     * A robot never takes a step that brings it closer to a peer than
     * peer_separation + peer_margin (the margin covers one period of
     * telemetry latency for both robots); it yields (waits) to a moving
     * peer of higher priority (lower id) within yield_radius when its step
     * would close in on it; held by a parked peer that sits on its goal, it
     * stops there and arrives short of the goal. peer_separation 0 switches
     * the fleet rules off. */
    int32_t robot_id;          /* priority: lower ids go first */
    float peer_separation;     /* m: amr_robot_separation by default */
    float peer_margin;         /* m */
    float yield_radius;        /* m */
    /* The peers' reports are checked first (amr/peers.h): rejected ones
     * are counted and ignored; a moving peer not heard from this period
     * is kept away from as a disc grown by peer_guard.v_max times the
     * time since its last report. Its ts and own_id are the
     * HAL's period and robot_id (set by amr_mission_init). */
    amr_peer_guard_config_t peer_guard;
    /* Moving aside (docs/fleet.md): a robot in the way of a peer's shared
     * trajectory (parked, or meeting a peer of higher priority head-on)
     * drives to the nearest refuge within aside_radius off the peers'
     * remaining paths, waits there until the peer's remaining path is
     * yield_radius away and does not end at its goal (aside_wait_s at
     * most), then goes on to its goal, or stays (ARRIVED, arrived_aside)
     * when a parked peer holds the goal. false: never. */
    bool move_aside;
    /* Planning around the others (docs/fleet.md; amr/schedule.h): the
     * reference is timed, with waits, around the shared trajectories of
     * the moving robots of higher priority, and shared with that timing.
     * false: untimed (the peer rules alone). */
    bool schedule;
    float aside_radius;          /* m */
    float aside_wait_s;          /* s */
    /* Planning in slices (docs/architecture.md): the work units
     * (amr_plan_step) the mission plans per control period, while it holds
     * the motors every period; each period of planning is a period of
     * simulated time. 0: the whole plan, and the trajectory, in one period
     * (the behaviour before slicing; a period then overruns on the target). */
    uint32_t plan_units;
} amr_mission_config_t;

/* The tracking margin's tries of a mission's plan in progress
 * (amr_mission_path_begin / amr_mission_path_step). */
typedef struct {
    float tries[3];              /* clearances: c + margin + slack, c + margin, c */
    float max_seg;               /* the bends merged (amr_plan_merge_bends) */
    float plan_c, traj_c;        /* the try in progress: planned at, fillets at */
    uint8_t i;                   /* the try in progress */
} amr_path_job_t;

/* tracking margin 0.03 m, motors 1.0 m/s, gain 1, no actuation delay,
 * pose filter 1 (off), odometry on, feedback reserve 0.2 (the default
 * limits' 0.6 m/s wheels are within 0.8 of 1.0 m/s), goal 0.02 m, align
 * 0.01 rad, timeout 30 s, hold 0.04 m, replan at 0.08 m, 10 replans; the
 * paper's robot; default limits; robot 0, peers kept
 * amr_robot_separation(clearance, robot) apart (2 x 0.15 m at the default clearance)

 * with a margin of 2 v_max Ts + 0.02 m, yield within 1.5 m; the peer
 * guard's defaults (amr_peer_guard_config_default). */
void amr_mission_config_default(amr_mission_config_t *cfg, const amr_map_t *map);

typedef struct {
    amr_mission_state_t state;
    amr_err_t fault;             /* why, in FAULT */
    hal_ctx_t *hal;
    amr_mission_config_t cfg;
    float goal[2];
    amr_planner_t planner;
    amr_plan_result_t plan;
    amr_traj_t traj;
    amr_tracker_t tracker;
    amr_wheel_cmd_t cmd;         /* the last command sent */
    float t;                     /* trajectory time, s */
    float t_total;               /* time since tracking began, s */
    bool aligned;
    /* the last reference sampled (amr_traj_sample is a pure function of
     * the trajectory and t: the control step and its telemetry reuse it) */
    bool ref_cached;
    float ref_cache_t;
    amr_traj_ref_t ref_cache;
    uint32_t ticks;
    uint32_t replans;            /* plans after the first one */
    bool replanning;             /* the coming plan is a replan */
    bool path_given;             /* the coming plan drives the path amr_mission_set_path gave
                                    (in the padding before history: amr_mission_t keeps its size) */
    float history[AMR_MISSION_HISTORY]; /* best cost per iteration of the last plan */
    uint8_t msg[AMR_MISSION_MSG_BYTES]; /* encoding buffer for telemetry */
    char channel[32];
    uint32_t telemetry_errors;          /* messages that did not fit or were refused */
    /* fleet and map updates */
    uint32_t peer_holds;         /* periods spent waiting for a peer */
    uint32_t stalled;            /* periods yielding to a peer that stands still */
    uint32_t retreats;           /* periods spent backing off for such a peer */
    bool arrived_short;          /* ARRIVED short of a goal a peer occupies */
    uint32_t blocked_replans;    /* replans because a map update blocked the path */
    uint32_t brakes;             /* periods braked: commands in flight would hit */
    amr_peer_guard_t peers;      /* the peers as checked (amr/peers.h) */
    uint32_t rejected_logged;    /* peers.rejected when the last PEER_REJECTED event went out */
    /* moving aside for a peer (docs/fleet.md; amr/aside.h) */
    uint8_t aside;               /* AMR_MISSION_ASIDE_* */
    int32_t aside_for;           /* the peer it makes way for */
    float real_goal[2];          /* the goal while it is aside */
    uint32_t aside_since;        /* tick it reached the refuge */
    uint32_t aside_retry;        /* no new search before this tick */
    uint32_t asides;             /* times it moved aside */
    uint32_t trajs;              /* references built (TRAJ seq) */
    bool arrived_aside;          /* ARRIVED aside: a parked peer holds its goal */
    /* the reference's timing around the robots of higher priority
     * (mission_schedule.c): what the robot shares on TRAJ */
    uint8_t sched_mode;          /* AMR_MISSION_SCHED_* */
    amr_sched_t sched;           /* from its period 0 */
    float sched_t0;              /* the reference's time at period 0, s */
    uint32_t sched_tick0;        /* the tick of period 0 */
    uint32_t sched_key;          /* the trajectories it was made around */
    uint32_t schedules;          /* timings searched */
    uint32_t sched_failures;     /* of them, with no safe timing found (untimed) */
    uint32_t sched_waits;        /* periods waited as timed */
    /* planning in slices (mission_plan.c) */
    uint8_t plan_phase;          /* AMR_MISSION_PLAN_* */
    float plan_start[2];         /* where the plan in progress starts */
    amr_path_job_t path_job;     /* its tracking margin's tries */
    uint32_t plan_periods;       /* periods spent in PLAN, every plan */
    uint32_t plan_restarts;      /* plans begun again: the map changed meanwhile */
    /* planned stops (amr/brake.h, mission_brake.c) */
    amr_brake_t brake;           /* the governor of the reference's time */
    uint32_t immediate_stops;    /* motor stops from beyond a_max Ts or alpha_max Ts (not braked) */
    int16_t stop_pending;        /* AMR_MISSION_EV_* of a replan or move aside that waits
                                    until the governor has braked to rest; 0: none */
} amr_mission_t;

/* plan_phase: the next period of PLAN begins a plan; a path is being
 * planned in slices; the path is there, the trajectory is built next. */
#define AMR_MISSION_PLAN_NONE 0u
#define AMR_MISSION_PLAN_PATH 1u
#define AMR_MISSION_PLAN_TRAJ 2u

/* sched_mode: no reference yet; timed around every moving robot of higher
 * priority that shared a trajectory (the peer rules still apply); untimed
 * (none found, or switched off: the reference as it runs). */
#define AMR_MISSION_SCHED_NONE 0u
#define AMR_MISSION_SCHED_TIMED 1u
#define AMR_MISSION_SCHED_UNTIMED 2u

#define AMR_MISSION_ASIDE_NONE 0u
#define AMR_MISSION_ASIDE_GOING 1u   /* planning or driving to a refuge */
#define AMR_MISSION_ASIDE_WAITING 2u /* at the refuge (TRACK, stopped) */
#define AMR_MISSION_ASIDE_DONE 3u    /* ARRIVED aside */

amr_err_t amr_mission_init(amr_mission_t *m, hal_ctx_t *hal, const amr_mission_config_t *cfg);

/* Idle -> plan: the next step plans from the pose the HAL reports. */
amr_err_t amr_mission_set_goal(amr_mission_t *m, float x, float y);

/* -> plan, with the path to drive instead of planning one: xy[0..2n)
 * (x, y of n points, 2 .. AMR_TRAJ_MAX_POINTS, as amr_sim plan prints
 * them), its last point the goal. The next step builds the trajectory
 * through it (fillets at clearance + tracking margin where the path keeps
 * that, else at the clearance) from the pose (within goal_tolerance of
 * xy[0], which it replaces), or faults (AMR_ERR_ARG, AMR_ERR_BLOCKED).
 * Replans plan as usual. AMR_ERR_CAPACITY for too many points, AMR_ERR_ARG
 * for fewer than 2, a non-finite or repeated point, AMR_ERR_BLOCKED when a
 * segment is not free at the clearance (the exact check,
 * amr_segment_free), AMR_ERR_STATE while tracking (in PLAN it replaces
 * the plan not yet made, and the goal); *bad (may
 * be NULL) the index of the point, or of the segment's first point, at
 * fault (n for too many points). */
amr_err_t amr_mission_set_path(amr_mission_t *m, const float *xy, uint32_t n, uint32_t *bad);

/* The path a mission plans for req (start, goal, clearance c): planned at
 * c + margin + AMR_MISSION_FILLET_SLACK, where that finds none at
 * c + margin, then at c; its bends merged (runs of segments shorter than
 * max_seg, the wheel base); AMR_ERR_CAPACITY beyond AMR_TRAJ_MAX_POINTS.
 * *plan_c the clearance it was planned at, *traj_c the one the
 * trajectory's fillets take. `amr_sim plan --tracking-margin` plans with
 * it, so the path is the one `amr_sim run` drives. */
amr_err_t amr_mission_plan_path(amr_planner_t *pl, const amr_plan_request_t *req, float margin,
                                float max_seg, float *history, uint32_t history_cap,
                                amr_plan_result_t *res, float *plan_c, float *traj_c);

/* The same in slices: amr_mission_path_begin starts the first try
 * (AMR_MORE, or the answer when no try got under way), each
 * amr_mission_path_step goes on for at most budget work units
 * (amr_plan_step; a new try begins in the step after the one that ended
 * the last) and returns AMR_MORE, then amr_mission_plan_path's answer, in
 * res (given to begin) and j->plan_c, j->traj_c. */
amr_err_t amr_mission_path_begin(amr_path_job_t *j, amr_planner_t *pl, const amr_plan_request_t *req,
                                 float margin, float max_seg, float *history, uint32_t history_cap,
                                 amr_plan_result_t *res);
amr_err_t amr_mission_path_step(amr_path_job_t *j, amr_planner_t *pl, uint32_t budget,
                                uint32_t *used);

/* Asks a tracking mission to plan again from where the robot is (an
 * operator's or a supervisor's request): as a drift replan, it brakes to
 * rest along the path (amr/brake.h), reports REPLAN (code
 * AMR_MISSION_EV_REQUEST) and plans in the coming steps; counted in
 * replans (beyond max_replans it faults, AMR_ERR_GAVE_UP). AMR_ERR_STATE
 * when it is not tracking. */
amr_err_t amr_mission_replan(amr_mission_t *m);

/* One control period: reads the pose, plans or computes and sends the
 * wheel command. Returns the state after the step. */
amr_mission_state_t amr_mission_step(amr_mission_t *m);

/* Codes of the mission's own FAULT / REPLAN events (amr_msgs event_t.code;
 * fatal faults carry an amr_err_t, which is negative). */
#define AMR_MISSION_EV_DRIFT 1   /* cross-track drift beyond replan_drift */
#define AMR_MISSION_EV_TIMEOUT 2 /* the goal was not reached in time */
#define AMR_MISSION_EV_BLOCKED 3 /* a map update blocked the path ahead */
#define AMR_MISSION_EV_ASIDE 4   /* it moves aside for a peer (REPLAN) */
#define AMR_MISSION_EV_REQUEST 5 /* a replan was asked for (amr_mission_replan) */

/* True when the chords the robot will drive from (x, y) along the
 * reference from time t to its end (samples every ts, as the tracker
 * drives them) are free at clearance c on map: the replan decision after
 * a map update. */
bool amr_mission_path_free(const amr_traj_t *tr, const amr_map_t *map, float c, float x,
                           float y, float t, float ts);

/* The reference at the mission's present time (for telemetry and tests). */
void amr_mission_reference(const amr_mission_t *m, amr_traj_ref_t *ref);

#endif
