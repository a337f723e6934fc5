/* Host port of the HAL: the kinematic plant of Eqs. 3-5 integrated at Ts
 * in simulated time, telemetry handed to a host callback.
 *
 * Faults (issue "Faults in the plant", docs/reports/robustness.md) are injected
 * here, between the firmware and the plant, never in the firmware core:
 *   slip      the wheels deliver (1 - slip) of the motor speed
 *   noise     hal_pose_get returns the truth plus Gaussian noise (one
 *             measurement per tick); ctx->pose stays the truth
 *   drop      a command given to hal_motors_set is lost with probability drop
 *   delay     a command reaches the motors delay ticks after it was given
 *   saturate  each motor is clipped to +-saturate m/s
 * hal_pose_get's v and w are the odometry of the last period: the speeds
 * the motors turned at (what wheel encoders measure: after drop, delay,
 * watchdog and saturation, but not the slip of the wheels on the ground),
 * as v = (v_r + v_l) / 2 and the turn rate of the plant step they drive.
 * Without slip they are the plant's own v and w, as on the Cortex-M port.
 * Every random draw comes from the port's own xoshiro128** streams seeded by
 * faults.seed, so a run repeats exactly for a seed.
 *
 * The motor driver (its checks, the held command, the watchdog) and the
 * plant step are hal/plant/plant.h, shared with the cortex_m port; the
 * faults wrap them. A command drives the wheels for at most
 * HAL_HOST_WATCHDOG_TICKS periods (2 Ts) after it reached the motors;
 * after that, if no newer command arrived, the motors stop. */
#ifndef AMR_HAL_HOST_H
#define AMR_HAL_HOST_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/kinematics.h"
#include "amr/rng.h"
#include "hal.h"
#include "plant.h"

typedef void (*hal_host_telemetry_fn)(void *user, const char *channel, const uint8_t *data,
                                      uint32_t len);

#define HAL_HOST_MAX_DELAY 5u
/* A held command older than this many periods stops the motors (the
 * plant's watchdog). */
#define HAL_HOST_WATCHDOG_TICKS HAL_PLANT_WATCHDOG_TICKS

typedef struct {
    float slip;        /* [0, 0.5] */
    float noise_xy;    /* m, standard deviation per axis */
    float noise_theta; /* rad, standard deviation */
    float drop;        /* [0, 1) */
    uint32_t delay;    /* ticks, 0 .. HAL_HOST_MAX_DELAY */
    float saturate;    /* m/s per motor, 0 = no limit */
    bool eq5_printed;  /* the plant as Eq. 5 is printed: theta += (v_l - v_r) Ts / L
                          (run --set eq5=printed; DESIGN.md 5) */
    uint32_t seed;
} hal_host_faults_t;

struct hal_ctx {
    amr_pose_t pose;          /* plant state (truth) */
    float v, w;               /* platform speed and turn rate of the last step (truth) */
    float odo_v, odo_w;       /* the same from the wheel encoders (no slip): what
                                 hal_pose_get reports as v, w */
    hal_wheel_cmd_t cmd;      /* the command the motors hold (after drop/delay) */
    uint64_t cmd_tick;        /* tick at which cmd reached the motors */
    bool cmd_valid;           /* false: stopped (never commanded, stop, or watchdog) */
    float ts;                 /* s */
    float L;                  /* m */
    uint64_t ticks;
    uint64_t max_ticks;       /* hal_wait_tick refuses beyond this */
    hal_host_telemetry_fn telemetry;
    void *user;
    /* faults */
    hal_host_faults_t faults;
    amr_rng_t rng_cmd, rng_pose;
    hal_wheel_cmd_t queue[HAL_HOST_MAX_DELAY + 1u]; /* commands in flight */
    uint64_t queue_tick[HAL_HOST_MAX_DELAY + 1u];   /* tick each was given */
    uint32_t queue_n;
    amr_pose_t meas;          /* the pose measurement of this tick */
    /* counters */
    uint32_t cmds_dropped;
    uint32_t watchdog_trips;  /* times the watchdog stopped the motors */
    uint32_t motor_calls;     /* hal_motors_set and hal_motors_stop calls: commands given */
    /* fleet and map updates (hal_peers_get, hal_map_updated; docs/fleet.md) */
    hal_peer_t peers[HAL_MAX_PEERS]; /* latest STATE of each other robot */
    uint32_t n_peers;
    hal_peer_traj_t trajs[HAL_MAX_PEERS]; /* latest TRAJ of each other robot */
    uint32_t n_trajs;
    bool map_updated;                /* set by hal_host_map_changed */
};

/* Places the robot at (x, y, theta), wheels stopped, time 0, no faults. */
amr_err_t hal_host_init(hal_ctx_t *ctx, float x, float y, float theta, float L, float ts,
                        uint64_t max_ticks);

void hal_host_set_telemetry(hal_ctx_t *ctx, hal_host_telemetry_fn fn, void *user);

/* Installs faults (and reseeds their streams). AMR_ERR_ARG when a value is
 * outside its range (see hal_host_faults_t). */
amr_err_t hal_host_set_faults(hal_ctx_t *ctx, const hal_host_faults_t *f);

/* Moves the plant (truth) to a pose, e.g. to start aligned with a path;
 * refreshes the measurement. */
void hal_host_set_pose(hal_ctx_t *ctx, float x, float y, float theta);

/* Records what a peer's STATE said (replaces the entry with the same id;
 * AMR_ERR_CAPACITY beyond HAL_MAX_PEERS peers). */
amr_err_t hal_host_set_peer(hal_ctx_t *ctx, const hal_peer_t *peer);

/* Records a peer's TRAJ (replaces the entry with the same id;
 * AMR_ERR_CAPACITY beyond HAL_MAX_PEERS peers). */
amr_err_t hal_host_set_peer_traj(hal_ctx_t *ctx, const hal_peer_traj_t *traj);

/* The simulator changed the map in place: hal_map_updated says so once. */
void hal_host_map_changed(hal_ctx_t *ctx);

#endif
