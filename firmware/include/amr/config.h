/* Capacities and fixed parameters of the firmware core, in one place:
 * every knob of the core, of the HAL contract (hal.h) and of the telemetry
 * frame (frame.h). The host's own knobs (map and scenario loaders, LCM
 * pacing) are in sim_host/host_config.h, which includes this file.
 *
 * Every value may be overridden: define AMR_CONFIG_USER_H as the name of a
 * header (e.g. -DAMR_CONFIG_USER_H='"my_amr_config.h"', or the CMake cache
 * variable AMR_CONFIG_USER_H=/path/my_amr_config.h, which gives it to every
 * file of the build) that defines the values you want; the rest keep the
 * defaults below (after lwIP opt.h). Every value is range-checked at
 * compile time (#error), and the values that depend on each other are
 * checked together (the "ties" at the end; the tie with the PATH message,
 * firmware/msgs/path_t.lcm, is in mission.c, the one file that sees the
 * generated header). tests/config/small_config.h is a small configuration
 * the test suites are built with too (preset host-small).
 *
 * C99's preprocessor has no floating point, so a knob that is a real
 * number is set in integer units (_US microseconds, _MM millimetres, _NM
 * nanometres) that #if can check; the float the code uses is derived from
 * it by one division of two exact floats, (float)N / 1000.0f, which is the
 * float nearest N / 1000: the same float as the decimal literal.
 *
 * Host and target builds use the same planner capacities so that the same
 * seed gives the same path on both (see docs/equations.md, determinism). */
#ifndef AMR_CONFIG_H
#define AMR_CONFIG_H

#ifdef AMR_CONFIG_USER_H
#include AMR_CONFIG_USER_H
#endif

/* --- the planners --------------------------------------------------- */

/* Largest swarm (particles / fireflies / GA individuals). The paper uses
 * 25-50; the default planner stays within 50 x 100. */
#ifndef AMR_MAX_PARTICLES
#define AMR_MAX_PARTICLES 50
#endif

/* The swarm the defaults ask for (amr_swarm_params_default,
 * amr_ga_params_default, a plan request's particles = 0): the paper's 50,
 * or AMR_MAX_PARTICLES when a build holds fewer, so that a small build
 * accepts its own defaults. */
#define AMR_DEFAULT_PARTICLES (AMR_MAX_PARTICLES < 50 ? AMR_MAX_PARTICLES : 50)

/* Largest number of intermediate waypoints of a swarm's path (a particle
 * has 2 * AMR_MAX_WAYPOINTS coordinates; the swarm is 50 x 3 x 2 K floats).
 * The paper uses K = 6; the default planner K = 2m + 1 for a path of m
 * corners, so 26 takes 12. */
#ifndef AMR_MAX_WAYPOINTS
#define AMR_MAX_WAYPOINTS 26
#endif

/* Largest iteration count (the per-iteration best-cost record is sized
 * by the caller; this only bounds what the optimizers accept). */
#ifndef AMR_MAX_ITERATIONS
#define AMR_MAX_ITERATIONS 10000
#endif

/* Node capacity of the coarse any-angle search that seeds the default
 * planner in its built-in memory (the firmware's; a host gives it a
 * full-resolution workspace instead, amr_planner_attach). The search
 * lattice is coarsened until it fits. 2809 nodes (12 B each) keep the
 * search workspace within the phase union of amr_planner_t: the whole
 * mission then fits in 64 KiB of RAM on the target with its stack
 * (docs/reports/target_budget.md). Case A (120 x 160 cells) gets 3-cell blocks, a
 * 256 x 256 map 5-cell blocks. */
#ifndef AMR_SEARCH_MAX_NODES
#define AMR_SEARCH_MAX_NODES 2809
#endif

/* The default planner's complete search (amr/flood.h) in built-in memory:
 * four bit planes of AMR_FLOOD_MAX_CELLS bits (32 KiB for 256 x 256). It
 * takes every map of up to 256 x 256 cells, and any other whose rows along
 * its longer side, padded to 32-bit words, fit. */
#ifndef AMR_FLOOD_MAX_CELLS
#define AMR_FLOOD_MAX_CELLS (256u * 256u)
#endif

/* Points of a path in the planner's built-in memory (seed, candidate and
 * result buffers: 20 B per point in all). */
#ifndef AMR_PLAN_MAX_POINTS
#define AMR_PLAN_MAX_POINTS 128u
#endif

/* Planning in slices (amr_plan_step; docs/architecture.md, "Planning in
 * slices"). Work units: the optimizer's steps weigh one per cost
 * evaluation (its population per iteration); each search stage of the
 * default pipeline (a lattice search, the flood, a corridor round, the
 * refinement) weighs AMR_PLAN_STAGE_UNITS. AMR_MISSION_PLAN_UNITS is the
 * mission's default budget per control period (amr_mission_config_t
 * plan_units): with both at their defaults a search stage takes a period
 * of its own and the optimizer AMR_MISSION_PLAN_UNITS / population
 * iterations a period. Measured on the target (docs/reports/target_budget.md):
 * a slice and a control step stay well under 168 MHz x Ts. */
#ifndef AMR_PLAN_STAGE_UNITS
#define AMR_PLAN_STAGE_UNITS 500u
#endif
/* Wavefront steps of the flood (amr/flood.h) a planner step makes. */
#ifndef AMR_PLAN_FLOOD_LAYERS
#define AMR_PLAN_FLOOD_LAYERS 64u
#endif
#ifndef AMR_MISSION_PLAN_UNITS
#define AMR_MISSION_PLAN_UNITS 500u
#endif

/* Nodes of the default planner's corridor stage (the visibility graph of
 * the obstacle corners near the seed path) in built-in memory, 37 B each
 * within the phase union. */
#ifndef AMR_CORRIDOR_MAX_NODES
#define AMR_CORRIDOR_MAX_NODES 900u
#endif

/* Pieces per quarter circle of the circumscribed polygon that replaces each
 * clearance arc (c > 0) in the visibility graph (amr/baselines.h). 16
 * bounds the excess length by 0.080 % of the path's arc length, see
 * amr_visgraph_arc_excess. At most AMR_VISGRAPH_MAX_ARC_PIECES (256). */
#ifndef AMR_VISGRAPH_ARC_PIECES
#define AMR_VISGRAPH_ARC_PIECES 16u
#endif

/* Largest map side in cells accepted by amr_map_init (cell indices are
 * 16-bit). The actual cell capacity is the caller's buffer. */
#ifndef AMR_MAP_MAX_SIDE
#define AMR_MAP_MAX_SIDE 4096
#endif

/* Collision tolerance: a path may penetrate an occupied square's clearance
 * zone by at most this much, in nanometres (float32 rounding at 10 m is
 * about 1e-6 m; DESIGN.md allows 1e-5 m). AMR_COLLIDE_TOL is it in metres. */
#ifndef AMR_COLLIDE_TOL_NM
#define AMR_COLLIDE_TOL_NM 2000
#endif

/* --- trajectory and tracking --------------------------------------- */

/* The control period Ts, microseconds: the paper's 0.2 s. The one place it
 * is written: the trajectory's and the objective's defaults, the mission
 * config, the ports' init calls (amr_sim, the firmware image) take
 * AMR_CONTROL_PERIOD_S. A running mission takes it from the HAL
 * (hal_period_s). A whole number of microseconds, as the cortex_m port's
 * SysTick needs. */
#ifndef AMR_CONTROL_PERIOD_US
#define AMR_CONTROL_PERIOD_US 200000
#endif

/* Points of a path the mission can drive: the trajectory's capacity, and
 * the PATH message's (firmware/msgs/path_t.lcm MAX_POINTS, which must be
 * the same number: checked in mission.c). */
#ifndef AMR_TRAJ_MAX_POINTS
#define AMR_TRAJ_MAX_POINTS 34u
#endif

/* Samples of the trajectory's velocity profile (12 B each in amr_traj_t);
 * every leg between two stops takes at least 3. */
#ifndef AMR_TRAJ_MAX_KNOTS
#define AMR_TRAJ_MAX_KNOTS 1024
#endif

/* Largest actuation delay (control periods between a wheel command and
 * the motors acting on it) the tracker's predictor compensates; it keeps
 * AMR_TRACKER_MAX_DELAY + 1 commands (8 B each). */
#ifndef AMR_TRACKER_MAX_DELAY
#define AMR_TRACKER_MAX_DELAY 5
#endif

/* --- the mission (amr/mission.h) ----------------------------------- */

/* Iterations of convergence the mission keeps and publishes (4 B each). */
#ifndef AMR_MISSION_HISTORY
#define AMR_MISSION_HISTORY 256
#endif

/* Drift (replan_drift) is the cross-track distance to the reference's
 * curve within this arc length (mm) of where the reference is: the part
 * the robot should be on, a few pieces instead of all (docs/equations.md). */
#ifndef AMR_MISSION_DRIFT_WINDOW_MM
#define AMR_MISSION_DRIFT_WINDOW_MM 1000
#endif

/* Extra clearance (mm) the mission plans with beyond clearance + tracking
 * margin, for the trajectory's fillets (built at clearance + margin): an
 * optimal path wraps corners at exactly its clearance, where no fillet
 * would fit. */
#ifndef AMR_MISSION_FILLET_SLACK_MM
#define AMR_MISSION_FILLET_SLACK_MM 10
#endif

/* Deadlock resolution (docs/fleet.md): a robot that yields to a robot of
 * higher priority which stands still (held by the separation from this
 * one: it stands in its way) for AMR_MISSION_STALL_PERIODS periods backs off
 * along the path it came, AMR_MISSION_RETREAT_STEP_MM millimetres a period,
 * while that lasts and the step keeps the separation from every peer. */
#ifndef AMR_MISSION_STALL_PERIODS
#define AMR_MISSION_STALL_PERIODS 5u
#endif
#ifndef AMR_MISSION_RETREAT_STEP_MM
#define AMR_MISSION_RETREAT_STEP_MM 40
#endif

/* Runs of waits a robot's timing around the robots of higher priority
 * keeps (amr/schedule.h; 4 B each in the mission): a timing that needs
 * more is not used (the reference runs untimed, the peer rules decide). */
#ifndef AMR_SCHED_MAX_WAITS
#define AMR_SCHED_MAX_WAITS 8u
#endif

/* Bytes of the mission's telemetry encoding buffer (the largest message,
 * PATH, needs about 330). */
#ifndef AMR_MISSION_MSG_BYTES
#define AMR_MISSION_MSG_BYTES 512
#endif

/* --- the HAL and the telemetry frame ------------------------------- */

/* Samples of the reference a robot shares with its fleet (TRAJ,
 * firmware/msgs/traj_t.lcm, whose MAX_SAMPLES must equal it): 8 B each in
 * the message. */
#ifndef AMR_SHARE_MAX_SAMPLES
#define AMR_SHARE_MAX_SAMPLES 32u
#endif

/* Robots in a fleet: ids 0 .. AMR_MAX_ROBOTS - 1 (channels AMR<id>/,
 * scenario files); the mission's peer guard (amr/peers.h) keeps
 * AMR_MAX_ROBOTS - 1 slots of 24 B. */
#ifndef AMR_MAX_ROBOTS
#define AMR_MAX_ROBOTS 16
#endif

/* Other robots of a fleet a port reports (hal_peers_get; hal.h), and the
 * mission reads each period (24 B each on its stack): one per id, so a
 * report that claims this robot's own id cannot push out a true peer. */
#ifndef HAL_MAX_PEERS
#define HAL_MAX_PEERS AMR_MAX_ROBOTS
#endif

/* Longest channel name and payload of a telemetry frame (amr/frame.h; the
 * frame decoder holds one whole frame). tools/amrtools/uart_bridge.py decodes with
 * the defaults. */
#ifndef AMR_FRAME_MAX_CHANNEL
#define AMR_FRAME_MAX_CHANNEL 32u
#endif
#ifndef AMR_FRAME_MAX_PAYLOAD
#define AMR_FRAME_MAX_PAYLOAD 1024u
#endif

/* --- derived: the floats the code uses ----------------------------- */

#if defined(AMR_CONTROL_PERIOD_S) || defined(AMR_COLLIDE_TOL) || \
    defined(AMR_MISSION_DRIFT_WINDOW) || defined(AMR_MISSION_FILLET_SLACK) || \
    defined(AMR_MISSION_RETREAT_STEP)
#error "set the integer knob (AMR_CONTROL_PERIOD_US, AMR_COLLIDE_TOL_NM, AMR_MISSION_*_MM), not the float derived from it"
#endif
#define AMR_CONTROL_PERIOD_S ((float)AMR_CONTROL_PERIOD_US / 1000000.0f)
#define AMR_COLLIDE_TOL ((float)AMR_COLLIDE_TOL_NM / 1000000000.0f)
#define AMR_MISSION_DRIFT_WINDOW ((float)AMR_MISSION_DRIFT_WINDOW_MM / 1000.0f)
#define AMR_MISSION_FILLET_SLACK ((float)AMR_MISSION_FILLET_SLACK_MM / 1000.0f)
#define AMR_MISSION_RETREAT_STEP ((float)AMR_MISSION_RETREAT_STEP_MM / 1000.0f)

/* --- ranges --------------------------------------------------------- */

#if AMR_MAX_PARTICLES < 2 || AMR_MAX_PARTICLES > 1024
#error "AMR_MAX_PARTICLES must be in [2, 1024]"
#endif
#if AMR_MAX_WAYPOINTS < 1 || AMR_MAX_WAYPOINTS > 256
#error "AMR_MAX_WAYPOINTS must be in [1, 256]"
#endif
#if AMR_MAX_ITERATIONS < 1 || AMR_MAX_ITERATIONS > 65535
#error "AMR_MAX_ITERATIONS must be in [1, 65535] (a request's iterations are 16-bit)"
#endif
#if AMR_SEARCH_MAX_NODES < 16 || AMR_SEARCH_MAX_NODES > 65535
#error "AMR_SEARCH_MAX_NODES must be in [16, 65535] (16-bit node ids)"
#endif
#if AMR_FLOOD_MAX_CELLS < 32 || AMR_FLOOD_MAX_CELLS > 16777216
#error "AMR_FLOOD_MAX_CELLS must be in [32, 4096 * 4096]"
#endif
#if AMR_PLAN_STAGE_UNITS < 1 || AMR_PLAN_STAGE_UNITS > 1000000
#error "AMR_PLAN_STAGE_UNITS must be in [1, 1000000]"
#endif
#if AMR_PLAN_FLOOD_LAYERS < 1 || AMR_PLAN_FLOOD_LAYERS > 1000000
#error "AMR_PLAN_FLOOD_LAYERS must be in [1, 1000000]"
#endif
#if AMR_MISSION_PLAN_UNITS > 100000000
#error "AMR_MISSION_PLAN_UNITS must be in [0, 100000000] (0: the whole plan in one period)"
#endif
#if AMR_PLAN_MAX_POINTS < 2 || AMR_PLAN_MAX_POINTS > 65535
#error "AMR_PLAN_MAX_POINTS must be in [2, 65535]"
#endif
#if AMR_CORRIDOR_MAX_NODES < 2 || AMR_CORRIDOR_MAX_NODES > 65535
#error "AMR_CORRIDOR_MAX_NODES must be in [2, 65535]"
#endif
#if AMR_VISGRAPH_ARC_PIECES < 1 || AMR_VISGRAPH_ARC_PIECES > 256
#error "AMR_VISGRAPH_ARC_PIECES must be in [1, 256] (AMR_VISGRAPH_MAX_ARC_PIECES)"
#endif
#if AMR_MAP_MAX_SIDE < 1 || AMR_MAP_MAX_SIDE > 65535
#error "AMR_MAP_MAX_SIDE must be in [1, 65535]"
#endif
#if AMR_COLLIDE_TOL_NM < 0 || AMR_COLLIDE_TOL_NM > 10000
#error "AMR_COLLIDE_TOL_NM must be in [0, 10000] (DESIGN.md: 1e-5 m)"
#endif
#if AMR_CONTROL_PERIOD_US < 1000 || AMR_CONTROL_PERIOD_US > 1000000
#error "AMR_CONTROL_PERIOD_US must be in [1000, 1000000] (1 ms .. 1 s)"
#endif
#if AMR_TRAJ_MAX_POINTS < 2 || AMR_TRAJ_MAX_POINTS > 4096
#error "AMR_TRAJ_MAX_POINTS must be in [2, 4096]"
#endif
#if AMR_TRAJ_MAX_KNOTS < 3 || AMR_TRAJ_MAX_KNOTS > 65535
#error "AMR_TRAJ_MAX_KNOTS must be in [3, 65535]"
#endif
#if AMR_TRACKER_MAX_DELAY < 0 || AMR_TRACKER_MAX_DELAY > 64
#error "AMR_TRACKER_MAX_DELAY must be in [0, 64]"
#endif
#if AMR_MISSION_HISTORY < 1 || AMR_MISSION_HISTORY > 65535
#error "AMR_MISSION_HISTORY must be in [1, 65535]"
#endif
#if AMR_MISSION_DRIFT_WINDOW_MM < 1 || AMR_MISSION_DRIFT_WINDOW_MM > 100000
#error "AMR_MISSION_DRIFT_WINDOW_MM must be in [1, 100000]"
#endif
#if AMR_MISSION_FILLET_SLACK_MM < 0 || AMR_MISSION_FILLET_SLACK_MM > 1000
#error "AMR_MISSION_FILLET_SLACK_MM must be in [0, 1000]"
#endif
#if AMR_MISSION_STALL_PERIODS < 1 || AMR_MISSION_STALL_PERIODS > 65535
#error "AMR_MISSION_STALL_PERIODS must be in [1, 65535]"
#endif
#if AMR_MISSION_RETREAT_STEP_MM < 1 || AMR_MISSION_RETREAT_STEP_MM > 1000
#error "AMR_MISSION_RETREAT_STEP_MM must be in [1, 1000]"
#endif
#if AMR_SCHED_MAX_WAITS < 1 || AMR_SCHED_MAX_WAITS > 255
#error "AMR_SCHED_MAX_WAITS must be in [1, 255]"
#endif
#if AMR_MISSION_MSG_BYTES < 64 || AMR_MISSION_MSG_BYTES > 65535
#error "AMR_MISSION_MSG_BYTES must be in [64, 65535]"
#endif
#if AMR_SHARE_MAX_SAMPLES < 2 || AMR_SHARE_MAX_SAMPLES > 4096
#error "AMR_SHARE_MAX_SAMPLES must be in [2, 4096]"
#endif
#if AMR_MAX_ROBOTS < 2 || AMR_MAX_ROBOTS > 127
#error "AMR_MAX_ROBOTS must be in [2, 127] (ids are int8_t in the peer guard)"
#endif
#if HAL_MAX_PEERS < AMR_MAX_ROBOTS || HAL_MAX_PEERS > 255
#error "HAL_MAX_PEERS must be in [AMR_MAX_ROBOTS, 255]: one per robot id"
#endif
#if AMR_FRAME_MAX_CHANNEL < 1 || AMR_FRAME_MAX_CHANNEL > 255
#error "AMR_FRAME_MAX_CHANNEL must be in [1, 255] (its length is one header byte)"
#endif
#if AMR_FRAME_MAX_PAYLOAD < 1 || AMR_FRAME_MAX_PAYLOAD > 65535
#error "AMR_FRAME_MAX_PAYLOAD must be in [1, 65535] (its length is two header bytes)"
#endif

/* --- ties ----------------------------------------------------------- */

/* The built-in path memory holds any path a swarm returns (start, K
 * waypoints, goal), as amr_planner_attach demands of a host's. */
#if AMR_PLAN_MAX_POINTS < AMR_MAX_WAYPOINTS + 2
#error "AMR_PLAN_MAX_POINTS must be at least AMR_MAX_WAYPOINTS + 2"
#endif
/* Every leg of a drivable path (at most AMR_TRAJ_MAX_POINTS - 1) takes at
 * least 3 knots. */
#if AMR_TRAJ_MAX_KNOTS < 3 * (AMR_TRAJ_MAX_POINTS - 1)
#error "AMR_TRAJ_MAX_KNOTS must be at least 3 * (AMR_TRAJ_MAX_POINTS - 1)"
#endif
/* Every message the mission encodes fits one telemetry frame. */
#if AMR_MISSION_MSG_BYTES > AMR_FRAME_MAX_PAYLOAD
#error "AMR_MISSION_MSG_BYTES must not exceed AMR_FRAME_MAX_PAYLOAD"
#endif
/* The mission's longest channel, a 12-byte prefix + "/CONVERGENCE"
 * (mission.h channel_prefix), fits a frame. */
#if AMR_FRAME_MAX_CHANNEL < 24
#error "AMR_FRAME_MAX_CHANNEL must be at least 24 (the mission's channels)"
#endif

#endif
