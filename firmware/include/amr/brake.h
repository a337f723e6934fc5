/* Planned stops along the reference (issue 15, item 5): a governor of the
 * reference's time.
 *
 * The mission advances the reference's time t by dt per control period
 * (Ts normally). When it must stop (a hold or yield for a peer, a timed
 * wait, a replan, a map change, moving aside) the governor shrinks dt
 * period by period, so that the robot decelerates along the same path,
 * and when it may go on it lets dt grow back to the profile's. What the
 * tracker drives per period is the reference's chord: the speed
 * V(dt) = |ref(t + dt) - ref(t)| / Ts and the turn rate
 * W(dt) = wrap(theta(t + dt) - theta(t)) / Ts. Braking takes the smallest
 * dt with
 *   V(dt) >= V_prev - 0.95 |lo| Ts   and   |W(dt)| >= |W_prev| - 0.95 alpha_max Ts,
 * lo the lower end of amr_traj_accel_range at (s, V_prev) (a_max, alpha_max
 * along the curve: alpha = kappa' v^2 + kappa a, the wheel torques of Eqs.
 * 25-30); resuming takes the largest dt with
 *   V(dt) <= V_prev + hi Ts   and   |W(dt)| <= |W_prev| + alpha_max Ts
 * until dt reaches the profile's own step, where the governor lets go
 * (the reference's timing again). Because dt <= the profile's step, the
 * speed stays under the curvature's caps (wheel speed, w_max, v_max) that
 * the profile keeps. From speed v on a line it stops within
 * v^2 / (2 * 0.95 a_max) + v Ts (amr_brake_distance). */
#ifndef AMR_BRAKE_H
#define AMR_BRAKE_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/trajectory.h"

/* The derating of the limits while braking (room for float32 chords). */
#define AMR_BRAKE_DERATE 0.95f

typedef struct {
    float v, w;      /* the reference's chord speed (m/s) and turn rate (rad/s)
                        over the last period: what the tracker drove */
    bool governed;   /* off the profile's timing: braking, at rest or resuming */
    uint32_t stops;  /* times it braked to rest */
} amr_brake_t;

/* At rest and governed (after a stop of the motors); stops kept. */
void amr_brake_reset(amr_brake_t *b);

/* True when the last period's chord was at rest. */
bool amr_brake_at_rest(const amr_brake_t *b);

/* The time the reference advances this period from t, in [0, dt_max]
 * (dt_max: the profile's own step, Ts or less): dt_max when not governed
 * and not stopping (the profile as it is); braking (stop) or resuming as
 * above otherwise. Records the chord driven (b->v, b->w). */
float amr_brake_step(amr_brake_t *b, const amr_traj_t *tr, float t, float dt_max, bool stop,
                     float ts);

/* The arc length (m) the governor needs to stop from speed v, plus one
 * period at v (the decision is taken a period ahead):
 * v^2 / (2 AMR_BRAKE_DERATE a_max) + v ts. */
float amr_brake_distance(const amr_traj_t *tr, float v, float ts);

/* The time (s) that takes: v / (AMR_BRAKE_DERATE a_max) + ts. */
float amr_brake_time(const amr_traj_t *tr, float v, float ts);

/* The reference point at arc length s + amr_brake_distance(v) (clamped to
 * the path's end): where a robot at s and speed v would come to rest. */
void amr_brake_ahead(const amr_traj_t *tr, float s, float v, float ts, amr_traj_ref_t *ahead);

/* A turn in place by `remaining` rad (signed) from turn rate w_prev under
 * alpha (rad/s^2) and w_max (rad/s): the rate for the coming period. The
 * discrete time-optimal law: at most w_prev +- alpha Ts, at most w_max,
 * and at most the rate from which the steps w, w - alpha Ts, ... cover
 * exactly what remains (alpha Ts (sqrt(2 R / (alpha Ts^2) + 1/4) - 1/2));
 * the last step is remaining / Ts once that is at most alpha Ts. Ends at
 * rest on the heading with every step's change within alpha Ts. With
 * stop, it brakes the turn to rest instead (|w| - alpha Ts). */
float amr_brake_turn_rate(float remaining, float w_prev, float alpha, float w_max, float ts,
                          bool stop);

#endif
