/* Closed-loop tracking of the timed reference (issue 4).
 *
 * Feed-forward through Eqs. 23-24 from the reference's derivatives, plus
 * feedback: `gain` of the difference to the deadbeat move, the inverse of
 * the discrete kinematic model (Eqs. 3-5: the (v, w) that carries the robot
 * from its measured pose to the reference's next sample within one period
 * Ts, heading to the chord direction, speed to the chord length; in place,
 * the turn to the next reference heading). At gain 1 (deadbeat) an error
 * is removed within one period; lower values trade speed for noise
 * rejection (amr_tracker_track). The wheel speeds and torques then follow
 * from the inverse dynamic model (Eqs. 25-30) and are saturated with yaw
 * priority. */
#ifndef AMR_TRACKER_H
#define AMR_TRACKER_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/err.h"
#include "amr/kinematics.h"
#include "amr/map.h"
#include "amr/trajectory.h"

/* Lost commands (amr_tracker_predict with odometry): a period whose
 * encoders disagree with the command that should have acted by more than
 * AMR_TRACKER_LOSS_TOL m/s on a wheel puts the tracker into its lossy mode
 * for AMR_TRACKER_LOSS_HOLD periods (re-armed by every further one): the
 * gain is at most AMR_TRACKER_LOSS_GAIN and the heading the command turns
 * to stays within AMR_TRACKER_LOSS_HEADING rad of the reference's
 * direction of motion (amr_tracker_track). */
#define AMR_TRACKER_LOSS_GAIN 0.3f
#define AMR_TRACKER_LOSS_HEADING 0.5f
#define AMR_TRACKER_LOSS_TOL 1e-3f
#define AMR_TRACKER_LOSS_HOLD 50u
/* In the lossy mode under an actuation delay (d >= 1) the reference
 * slows down (amr_tracker_time_scale):
 * its time advances by scale Ts per period, the scale moving towards
 * AMR_TRACKER_LOSS_SPEED by at most (1 - AMR_TRACKER_LOSS_SPEED) /
 * AMR_TRACKER_LOSS_RAMP per period, and back to 1 at the same rate once
 * the mode has run out. A lost command is seen d + 1 periods after it
 * was sent; at speed fraction s the robot drives s of the distance in
 * that time and the reference's turn-rate steps (kappa v) shrink by s,
 * so the drift a loss leaves shrinks by about s^2. */
#define AMR_TRACKER_LOSS_SPEED 0.5f
#define AMR_TRACKER_LOSS_RAMP 10u

/* Below this chord (m) the deadbeat move turns to the reference's heading
 * half-way through the period instead of the chord's direction, which a
 * lateral offset of e turns by e / d (amr_tracker_track). */
#define AMR_TRACKER_SHORT_CHORD AMR_TRAJ_SHORT_CHORD

/* A wheel command as the tracker sent it (m/s), for the predictor. */
typedef struct {
    float v_r, v_l;
} amr_tracker_sent_t;

typedef struct {
    amr_robot_params_t robot;
    float ts;          /* s */
    float wheel_max;   /* m/s: the motors' limit (>= the trajectory's) */
    float gain;        /* (0, 1]: fraction of the pose error removed per step */
    float v_prev, w_prev;
    /* Delay compensation and pose filter (amr_tracker_predict). */
    uint32_t delay;    /* actuation delay, periods, 0 .. AMR_TRACKER_MAX_DELAY */
    float filter;      /* (0, 1]: weight of the measurement in the estimate */
    amr_pose_t est;    /* the filtered estimate of the present pose */
    bool est_valid;    /* false: the next measurement is taken as it is */
    uint32_t n_sent;   /* commands recorded since the reset (saturates) */
    uint32_t head;     /* ring index of the newest command */
    amr_tracker_sent_t sent[AMR_TRACKER_MAX_DELAY + 1]; /* newest at head */
    uint32_t lossy;    /* periods left in the lossy mode (kept by the reset) */
    uint32_t losses;   /* periods the odometry disagreed with the command */
    float scale;       /* the reference's time scale (kept by the reset) */
} amr_tracker_t;

/* No delay compensation, no filter (delay 0, filter 1). */
amr_err_t amr_tracker_init(amr_tracker_t *tk, const amr_robot_params_t *robot, float ts,
                           float wheel_max, float gain);

/* Sets the actuation delay (periods between sending a command and the
 * motors acting on it, 0 .. AMR_TRACKER_MAX_DELAY) and the filter weight
 * (0, 1]; AMR_ERR_ARG otherwise. Resets the predictor. */
amr_err_t amr_tracker_set_compensation(amr_tracker_t *tk, uint32_t delay, float filter);

/* The steady-state Kalman weight of a pose measurement of noise std
 * sigma_meas against a prediction whose error grows by std sigma_model per
 * period (a random walk): with l = (sigma_model / sigma_meas)^2,
 * K = (-l + sqrt(l^2 + 4 l)) / 2, the root of K^2 + l K - l = 0 in (0, 1].
 * kept in [1e-6, 1]; 1 when sigma_meas is 0 (trust the measurement);
 * AMR_ERR_ARG for negative
 * or non-finite values, or sigma_model 0 with sigma_meas > 0. */
amr_err_t amr_tracker_filter_gain(float sigma_meas, float sigma_model, float *gain);

/* Forgets the commands sent and the estimate: call it whenever the motors
 * were stopped and the commands in flight discarded (hal_motors_stop). */
void amr_tracker_reset(amr_tracker_t *tk);

/* The wheel speeds (v_r, v_l) of a platform speed v and turn rate w on
 * this tracker's robot: v +- w L / 2 (odometry, hal_pose_t v and w, into
 * the form amr_tracker_predict takes). */
amr_tracker_sent_t amr_tracker_wheels(const amr_tracker_t *tk, float v, float w);

/* Once per period, before the command of the period is computed: the
 * estimate of the present pose and the prediction of the pose at which the
 * coming command will start to act (docs/equations.md, "Delay
 * compensation"):
 *   prior    e- = plant(e(k-1), o(k-1))    what drove the last period: the
 *                 wheel speeds measured by the encoders over it (`odo`), or,
 *                 with odo NULL, the command sent then, u(k-1-d)
 *   estimate e  = e- + filter (z - e-)     (heading difference wrapped)
 *   predict  p  = plant(... plant(e, u(k-d)) ..., u(k-1))  the d commands in flight
 * with plant = amr_plant_step (Eqs. 3-5) and u the commands this tracker
 * recorded (stopped before the reset). The first measurement after a reset
 * is taken as it is. With delay 0 and filter 1, est = pred = z. On an exact
 * plant without noise, pred is the true pose d periods ahead, so the
 * deadbeat tracker stays deadbeat under the delay. The odometry corrects
 * the prior for a command that was lost (the motors held the previous one
 * or stopped) or clipped by the motors; the commands still in flight are
 * integrated as sent (whether they will arrive is not known yet). odo
 * drives the prior only with filter < 1 (with filter 1 the estimate is z);
 * it is always compared with the command that should have acted (the lossy
 * mode, AMR_TRACKER_LOSS_*; odo NULL: no watch). Either output
 * may be NULL; AMR_ERR_ARG for a non-finite measurement or odometry. */
amr_err_t amr_tracker_predict(amr_tracker_t *tk, const amr_pose_t *measured,
                              const amr_tracker_sent_t *odo, amr_pose_t *est, amr_pose_t *pred);

/* The time scale of the reference for this period, (0, 1]: how far the
 * mission advances the reference's time per period, in periods. 1 while
 * no loss is seen; in the lossy mode it falls from 1 by
 * (1 - AMR_TRACKER_LOSS_SPEED) / AMR_TRACKER_LOSS_RAMP per period to
 * AMR_TRACKER_LOSS_SPEED and, once the mode has run out, rises back at
 * the same rate (updated by amr_tracker_predict with odometry). On a
 * reference of speed v the scaled speed is scale v, and the scale's own
 * part of its acceleration at most (1 - AMR_TRACKER_LOSS_SPEED) v /
 * (AMR_TRACKER_LOSS_RAMP Ts) (0.1 m/s^2 at 0.4 m/s, Ts 0.2 s): no sudden
 * stop. */
float amr_tracker_time_scale(const amr_tracker_t *tk);

/* The poses the commands in flight will carry the robot to if they all
 * arrive: p[i] after the i + 1 oldest of them, driven (amr_plant_step)
 * from the estimate of the last amr_tracker_predict; returns their number
 * (the delay, or fewer after a reset). p holds AMR_TRACKER_MAX_DELAY. */
uint32_t amr_tracker_in_flight(const amr_tracker_t *tk, amr_pose_t *p);

/* False when the commands in flight (amr_tracker_in_flight), driven from
 * here, would break clearance c on map: the mission brakes then, while
 * losses are seen under a delay. True from a pose already inside the
 * clearance (braking there would not get it out; the tracker steers back). */
bool amr_tracker_in_flight_free(const amr_tracker_t *tk, const amr_map_t *map, float c,
                                const amr_pose_t *here);

/* The wheel command for platform speeds (v, w) as they are (no reference,
 * no feedback): saturated with yaw priority, through Eqs. 25-30, recorded
 * for the predictor. For the mission's governed turn in place
 * (amr_brake_turn_rate). AMR_ERR_ARG for non-finite input. */
amr_err_t amr_tracker_command(amr_tracker_t *tk, float v, float w, amr_wheel_cmd_t *out);

/* The wheel command for the coming period, from the pose at which it will
 * act (the measured pose, or amr_tracker_predict's prediction under an
 * actuation delay), the reference the previous command aimed at (`now`)
 * and the reference at the END of the period (`next`); the command is
 * recorded for the predictor. Feed-forward plus feedback
 * (docs/equations.md, "Tracking"). Feed-forward through Eqs. 23-24
 * (amr_twist_from_derivatives on the samples' v, a, theta, kappa): the
 * turn rate of Eq. 24 at `now` (in place, the mean of the two samples'
 * rates; in the lossy mode, the reference's heading change over the
 * period), the speed the mean of Eq. 23 over the period (the arc length
 * advanced over Ts) shortened to the chord the plant drives. Feedback:
 * `gain` of the difference between that and the deadbeat move from the
 * pose (turn to the chord to `next`, drive its length; a chord under
 * AMR_TRACKER_SHORT_CHORD on the heading half-way through the period, or
 * at its end where a turn in place begins or ends in it). With gain 1 the
 * command is the deadbeat move (zero tracking error on the exact plant);
 * otherwise the turn and the distance errors shrink by (1 - gain) per
 * period. Under pose noise of std sigma the error settles near
 * sigma sqrt(g / (2 - g)). Without compensation, one period of command
 * delay makes the error loop e' = e - g e_prev, stable only for g < 1;
 * given the predicted pose it is e' = (1 - g) e again. A target less than
 * 0.05 m behind is backed up to, one further behind turned round to;
 * within 0.1 mm, the turn to next's heading. */
amr_err_t amr_tracker_track(amr_tracker_t *tk, const amr_pose_t *pose, const amr_traj_ref_t *now,
                            const amr_traj_ref_t *next, amr_wheel_cmd_t *out);

#endif
