/* Inverse kinematic and dynamic model of the differential-drive robot
 * (paper Eqs. 23-30, with the erratum of Eq. 24) and its kinematic plant
 * (Eqs. 3-5, with the erratum of Eq. 5). A small library of its own with
 * the edge cases named in tests/test_kinematics.c (after PX4's
 * RoverDifferentialKinematics). */
#ifndef AMR_KINEMATICS_H
#define AMR_KINEMATICS_H

#include "amr/err.h"

typedef struct {
    float r;  /* wheel radius, m (paper: 0.035) */
    float L;  /* distance between the driving wheels, m (0.25) */
    float M;  /* mass, kg (1.130) */
    float I;  /* moment of inertia, kg m^2 (0.36) */
} amr_robot_params_t;

/* The paper's robot. */
void amr_robot_params_paper(amr_robot_params_t *p);

/* AMR_ERR_ARG unless every parameter is finite and > 0. */
amr_err_t amr_robot_params_check(const amr_robot_params_t *p);

/* The distance two robots' centres keep: twice the larger of the
 * clearance c and the robot's body radius (L / 2, the circle through the
 * wheels' contact points; README "clearance"). The clearance is how near
 * the map the robot may come; the body is there whatever c is, so c = 0
 * (a path may touch cell edges) does not let two robots meet. A NaN
 * or negative c counts as 0. */
float amr_robot_separation(float c, const amr_robot_params_t *robot);

typedef struct {
    float v;          /* V_Lin, m/s (Eq. 23) */
    float w;          /* W_ang, rad/s (Eq. 24) */
    float acc_lin;    /* m/s^2 (Eq. 25) */
    float acc_ang;    /* rad/s^2 (Eq. 26) */
    float force;      /* F, N (Eq. 27) */
    float torque;     /* tau_a, N m (Eq. 28) */
    float tau_r;      /* right wheel torque, N m (Eq. 29) */
    float tau_l;      /* left wheel torque, N m (Eq. 30) */
    float v_r;        /* right wheel linear speed V + w L / 2, m/s */
    float v_l;        /* left wheel linear speed V - w L / 2, m/s */
} amr_wheel_cmd_t;

/* Eqs. 23-24 (24 corrected): platform speed and turn rate of a reference
 * x(t), y(t) from its first and second derivatives:
 *   V = sqrt(xd^2 + yd^2),  w = (xd ydd - yd xdd) / (xd^2 + yd^2).
 * Below a speed of 1e-6 m/s the heading is undefined and w is 0. */
amr_err_t amr_twist_from_derivatives(float xd, float yd, float xdd, float ydd, float *v,
                                     float *w);

/* Eqs. 25-30 and the wheel speeds, from the commanded (v, w) now and at
 * the previous sample, Ts seconds before. */
amr_err_t amr_inverse_dynamics(const amr_robot_params_t *p, float v, float w, float v_prev,
                               float w_prev, float ts, amr_wheel_cmd_t *out);

/* Wheel-speed saturation with yaw priority (after PX4's
 * DifferentialActControl): the turn is kept as far as the wheels allow and
 * the linear speed gives way, so that |v_r|, |v_l| <= wheel_max. Writes the
 * achievable (v, w). AMR_ERR_ARG for wheel_max <= 0 or non-finite input. */
amr_err_t amr_saturate_yaw_priority(float v, float w, float L, float wheel_max, float *v_out,
                                    float *w_out);

typedef struct {
    float x, y;   /* m */
    float theta;  /* rad, CCW from +x, wrapped to (-pi, pi] */
} amr_pose_t;

/* One step of the kinematic plant, Eqs. 3-5 (5 corrected, CCW-positive):
 *   theta(t) = theta(t-1) + (v_r - v_l) Ts / L
 *   x(t) = x(t-1) + 0.5 (v_r + v_l) cos(theta(t)) Ts
 *   y(t) = y(t-1) + 0.5 (v_r + v_l) sin(theta(t)) Ts
 * as printed: the position uses the heading of the same step. */
void amr_plant_step(amr_pose_t *pose, float v_r, float v_l, float L, float ts);

#endif
