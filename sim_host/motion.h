/* What a run's commands ask of a real robot (issue 15, item 8): measured
 * on the host, per robot, from the sequence of commands the mission sent,
 * one per period (amr_mission_t.cmd after each amr_drive_step: the
 * tracker's command, or the stop at rest), the period before the first at
 * rest. The measurement does not change the motion. Definitions
 * (docs/equations.md "Motion limits"), k the period, Ts its length:
 *   angular acceleration |w_k - w_{k-1}| / Ts, rad/s^2
 *   linear acceleration  |v_k - v_{k-1}| / Ts, m/s^2
 *   jerk                 |v_k - 2 v_{k-1} + v_{k-2}| / Ts^2, m/s^3
 *   wheel torque         max(|tau_r|, |tau_l|), N m
 *   torque rate          max over the wheels of |tau_k - tau_{k-1}| / Ts, N m/s
 *   wheel reversal       a period with v_{k-1} > 0 and v_k > 0 (driving
 *                        forward in both) in which a wheel's speed has the
 *                        opposite sign to its speed in the period before
 *                        (v_j,k v_j,k-1 < 0): the inner wheel of an arc
 *                        turning backwards
 *   limit violation      a period in which any of |v| > v_max,
 *                        |a| > a_max, |w| > w_max, |dw/dt| > alpha_max,
 *                        max(|v_r|, |v_l|) > wheel_max, or a wheel's torque
 *                        (Eqs. 29-30) > wheel_torque_max, by more than
 *                        SIM_MOTION_TOL of the limit; the limits are the
 *                        mission's (amr_mission_t.cfg.limits, the robot
 *                        model's, after amr_mission_init lowered the wheel
 *                        speed to the motors' reserve): w_max its w_max,
 *                        wheel_torque_max its torque_max.
 * The summary's limits also give what a_max and alpha_max imply through
 * Eqs. 27-28 for the robot (amr_mission_t.cfg.robot), for the figures
 * (amr_plot): force_max M a_max and torque_max I alpha_max; they are not
 * counted as violations. */
#ifndef AMR_HOST_MOTION_H
#define AMR_HOST_MOTION_H

#include <stdint.h>

#include "amr/kinematics.h"
#include "amr/trajectory.h"
#include "json_out.h"

#define SIM_MOTION_TOL 1e-3f /* relative: 0.1 % of a limit */

typedef struct {
    float v_max, a_max, w_max, alpha_max, wheel_max; /* the limits checked */
    float wheel_torque_max;  /* checked too: each wheel's torque, N m */
    float wheel_hw_max;      /* the motors' (reported, not checked) */
    float force_max, torque_max; /* implied (reported, not checked) */
    float ts;                /* s */
    uint32_t periods;        /* commands seen */
    float v1, v2, w1;        /* v one and two periods back, w one back */
    float vr1, vl1, tr1, tl1;/* the wheels' speeds and torques one back */
    float max_alpha, max_acc, max_jerk, max_tau, max_tau_rate;
    uint32_t reversals, violations;
} sim_motion_t;

/* At rest, with the mission's limits lim (its ts the period), the
 * motors' limit wheel_hw_max and the robot. */
void sim_motion_init(sim_motion_t *mm, const amr_traj_limits_t *lim, float wheel_hw_max,
                     const amr_robot_params_t *robot);

/* One period's command. */
void sim_motion_add(sim_motion_t *mm, const amr_wheel_cmd_t *c);

/* Sets max_angular_acceleration, max_linear_acceleration, max_jerk,
 * max_wheel_torque, max_torque_rate, wheel_reversals, limit_violations
 * and limits {v_max, a_max, w_max, alpha_max, wheel_max, wheel_hw_max,
 * force_max, torque_max, wheel_torque_max, ts, tolerance} in o. */
void sim_motion_json(json_t *o, const sim_motion_t *mm);

#endif
