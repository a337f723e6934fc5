/* The hardware abstraction layer: the contract every port implements
 * (after FreeRTOS portable.h: each function must be defined for each port).
 *
 * The firmware talks to the world only through these functions, always
 * with the port's context pointer (no global HAL object). Ports:
 *   hal/ports/host      the kinematic plant of Eqs. 3-5 integrated at Ts,
 *                       simulated time, telemetry to a host callback
 *   hal/ports/template  does nothing, compiles everywhere
 * Time advances only through hal_wait_tick, so simulation runs faster than
 * real time and repeats exactly (lock-step, after PX4 SITL). */
#ifndef AMR_HAL_H
#define AMR_HAL_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/err.h"

typedef struct hal_ctx hal_ctx_t; /* defined by each port */

/* A wheel command: the speeds the motors must hold until the next tick,
 * and the torques of the inverse dynamic model (telemetry, feed-forward
 * for torque-controlled drives). */
typedef struct {
    float v_r, v_l;     /* m/s at the wheel rim */
    float tau_r, tau_l; /* N m */
} hal_wheel_cmd_t;

typedef struct {
    float x, y, theta; /* m, m, rad (map frame) */
    float v, w;        /* m/s, rad/s */
} hal_pose_t;

/* Microseconds since the port started. */
uint64_t hal_time_us(hal_ctx_t *ctx);

/* The control period Ts in seconds (AMR_CONTROL_PERIOD_S, amr/config.h:
 * 0.2 for the paper's robot). */
float hal_period_s(hal_ctx_t *ctx);

/* Blocks until the next tick (Ts after the previous one). On the host it
 * applies the last wheel command to the plant over Ts. Returns AMR_OK, or
 * AMR_ERR_STATE when the port wants the firmware to stop. */
amr_err_t hal_wait_tick(hal_ctx_t *ctx);

/* Sets the wheel command. AMR_ERR_ARG for non-finite values. */
amr_err_t hal_motors_set(hal_ctx_t *ctx, const hal_wheel_cmd_t *cmd);

/* Stops both wheels now. */
void hal_motors_stop(hal_ctx_t *ctx);

/* The latest pose estimate (odometry, or the simulator's truth). */
amr_err_t hal_pose_get(hal_ctx_t *ctx, hal_pose_t *pose);

/* Sends an encoded message on a channel; the bytes are copied or sent
 * before the call returns. */
amr_err_t hal_telemetry_send(hal_ctx_t *ctx, const char *channel, const uint8_t *data,
                             uint32_t len);

/* Other robots of a fleet as this robot last heard of them: each peer's
 * own STATE telemetry (DESIGN.md 4), received by the port (on the host: the
 * other missions' AMR<id>/STATE, in one process or over LCM). The
 * firmware keeps its distance from them (docs/fleet.md). At most
 * HAL_MAX_PEERS (amr/config.h). */

typedef struct {
    int32_t id;            /* the peer's robot id (its channel AMR<id>/) */
    float x, y, theta;     /* m, m, rad (map frame) */
    float v;               /* m/s */
    int8_t mission_state;  /* amr_mission_state_t of the peer */
    uint64_t utime;        /* the peer's timestamp of the pose, us */
} hal_peer_t;

/* Copies up to max peers into peers; returns how many (0 for a robot
 * alone; a port without a fleet link returns 0). */
uint32_t hal_peers_get(hal_ctx_t *ctx, hal_peer_t *peers, uint32_t max);

/* A peer's shared trajectory as this robot last heard of it: its TRAJ
 * telemetry (firmware/msgs/traj_t.lcm): positions dt apart from the time it
 * was made, the last at its goal. */
typedef struct {
    int32_t id;
    int32_t seq;
    uint64_t utime;         /* when it was made (the peer's clock), us */
    uint32_t n_points;      /* 2 .. AMR_SHARE_MAX_SAMPLES */
    float dt, duration;     /* s */
    float max_deviation;    /* m: of the reference from the chords */
    int32_t making_way_for; /* the robot it makes way for, -1 none */
    float x[AMR_SHARE_MAX_SAMPLES], y[AMR_SHARE_MAX_SAMPLES];
} hal_peer_traj_t;

/* Copies the last trajectory peer id shared into *out (the caller's memory:
 * the port keeps one per peer); false when there is none (a port without a
 * fleet link returns false). */
bool hal_peer_traj_get(hal_ctx_t *ctx, int32_t id, hal_peer_traj_t *out);

/* True once after the port changed the map the firmware plans on (an
 * obstacle appeared or vanished; the cells are updated in place in the
 * caller-owned map buffer before this returns true); false otherwise. */
bool hal_map_updated(hal_ctx_t *ctx);

#endif
