/* A robot's description (robots/NAME.yaml, robots/README.md): its body (wheel
 * radius, axle length, mass, inertia) and the limits of its motion. The
 * host reads it from a file (amr_sim --robot-model, a scenario's
 * robot_model); a target image links one generated from robots/paper.yaml
 * by tools/amrtools/robot2c.py. amr_robot_model_paper is the paper's robot
 * with our limits, the numbers of amr_robot_params_paper and
 * amr_traj_limits_default, so a configuration given this model is the
 * default configuration, bit for bit.
 *
 * Applied: the body (plant, inverse dynamics, separation, the wheel
 * torques of the reference's profile), v_max, a_max, wheel_max, alpha_max,
 * w_max and torque_max (the reference's speed profile, trajectory.h; the
 * planner's energy term takes v_max, a_max, alpha_max). Recorded and
 * checked, not enforced: jerk_max (the profile's acceleration steps at its
 * knots). w_max may not exceed 2 wheel_max / L. */
#ifndef AMR_ROBOT_MODEL_H
#define AMR_ROBOT_MODEL_H

#include "amr/err.h"
#include "amr/kinematics.h"
#include "amr/mission.h"
#include "amr/objective.h"

typedef struct {
    amr_robot_params_t body; /* r, L, M, I */
    float v_max;             /* m/s, platform speed */
    float a_max;             /* m/s^2, platform acceleration */
    float w_max;             /* rad/s, platform angular speed */
    float alpha_max;         /* rad/s^2, angular acceleration (turning in place) */
    float wheel_max;         /* m/s, each wheel's rim speed */
    float torque_max;        /* N m, each wheel (Eqs. 29-30) */
    float jerk_max;          /* m/s^3, platform jerk; 0: no limit (recorded, not enforced) */
} amr_robot_model_t;

/* The paper's robot (r 0.035 m, L 0.25 m, M 1.13 kg, I 0.36 kg m^2) with
 * our limits: v_max 0.4, a_max 0.5, w_max 4.8 (= 2 wheel_max / L),
 * alpha_max 2, wheel_max 0.6, torque_max 1.0, no jerk limit. */
void amr_robot_model_paper(amr_robot_model_t *m);

/* AMR_ERR_ARG unless the body is valid (amr_robot_params_check), every
 * limit finite and > 0 (jerk_max >= 0), v_max <= wheel_max (on a straight
 * line both wheels run at v) and w_max <= 2 wheel_max / L (to 1e-6, relative:
 * turning faster needs a wheel faster than wheel_max). */
amr_err_t amr_robot_model_check(const amr_robot_model_t *m);

/* A target image's robot, in flash: tools/amrtools/robot2c.py writes them
 * from a robot description (apps/fw links robots/paper.yaml's). */
extern const amr_robot_model_t amr_rom_robot;
extern const char amr_rom_robot_name[];

/* The model into a mission configuration: robot, limits (v_max, a_max,
 * wheel_max, alpha_max, L) and what the default derives from them (peer
 * separation and margin, the peer guard). */
void amr_mission_config_set_robot(amr_mission_config_t *cfg, const amr_robot_model_t *m);

/* The model into an objective (its energy term's robot and limits:
 * v_max, a_max, alpha_max, w_max = 2 wheel_max / L as by default). */
void amr_objective_set_robot(amr_objective_t *o, const amr_robot_model_t *m);

#endif
