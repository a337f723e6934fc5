/* Inverse kinematics and dynamics (Eqs. 23-30) and the plant (Eqs. 3-5). */
#include "amr/kinematics.h"

#include <math.h>
#include <stddef.h>

#include "amr/mathf.h"

void amr_robot_params_paper(amr_robot_params_t *p)
{
    p->r = 0.035f;
    p->L = 0.25f;
    p->M = 1.130f;
    p->I = 0.36f;
}

static bool positive(float v) { return amr_isfinitef(v) && v > 0.0f; }

amr_err_t amr_robot_params_check(const amr_robot_params_t *p)
{
    if (p == NULL || !positive(p->r) || !positive(p->L) || !positive(p->M) || !positive(p->I)) {
        return AMR_ERR_ARG;
    }
    return AMR_OK;
}

float amr_robot_separation(float c, const amr_robot_params_t *robot)
{
    float body = 0.5f * robot->L;
    return 2.0f * (c > body ? c : body); /* NaN c: body */
}

amr_err_t amr_twist_from_derivatives(float xd, float yd, float xdd, float ydd, float *v, float *w)
{
    if (v == NULL || w == NULL || !amr_isfinitef(xd) || !amr_isfinitef(yd) ||
        !amr_isfinitef(xdd) || !amr_isfinitef(ydd)) {
        return AMR_ERR_ARG;
    }
    float s2 = xd * xd + yd * yd;
    *v = sqrtf(s2); /* Eq. 23 */
    /* Eq. 24 (corrected): the curvature times the speed. */
    *w = *v > 1e-6f ? (xd * ydd - yd * xdd) / s2 : 0.0f;
    return AMR_OK;
}

amr_err_t amr_inverse_dynamics(const amr_robot_params_t *p, float v, float w, float v_prev,
                               float w_prev, float ts, amr_wheel_cmd_t *out)
{
    if (out == NULL || amr_robot_params_check(p) != AMR_OK || !positive(ts) ||
        !amr_isfinitef(v) || !amr_isfinitef(w) || !amr_isfinitef(v_prev) ||
        !amr_isfinitef(w_prev)) {
        return AMR_ERR_ARG;
    }
    out->v = v;
    out->w = w;
    out->acc_lin = (v - v_prev) / ts;                     /* Eq. 25 */
    out->acc_ang = (w - w_prev) / ts;                     /* Eq. 26 */
    out->force = out->acc_lin * p->M;                     /* Eq. 27 */
    out->torque = out->acc_ang * p->I;                    /* Eq. 28 */
    float k = 2.0f * p->r / p->L;
    out->tau_r = (p->r * out->force + k * out->torque) / 2.0f; /* Eq. 29 */
    out->tau_l = (p->r * out->force - k * out->torque) / 2.0f; /* Eq. 30 */
    out->v_r = v + w * p->L / 2.0f;
    out->v_l = v - w * p->L / 2.0f;
    if (!amr_isfinitef(out->acc_lin) || !amr_isfinitef(out->acc_ang) ||
        !amr_isfinitef(out->tau_r) || !amr_isfinitef(out->tau_l)) {
        return AMR_ERR_RANGE; /* overflow: e.g. a huge jump over a tiny Ts */
    }
    return AMR_OK;
}

amr_err_t amr_saturate_yaw_priority(float v, float w, float L, float wheel_max, float *v_out,
                                    float *w_out)
{
    if (v_out == NULL || w_out == NULL || !positive(L) || !positive(wheel_max) ||
        !amr_isfinitef(v) || !amr_isfinitef(w)) {
        return AMR_ERR_ARG;
    }
    /* Turn first: the wheel-speed difference it needs, up to the limit. */
    float half = 0.5f * L;
    float turn = w * half;
    if (turn > wheel_max) turn = wheel_max;
    if (turn < -wheel_max) turn = -wheel_max;
    /* Then the forward speed within what is left. */
    float room = wheel_max - fabsf(turn);
    float vs = v > room ? room : (v < -room ? -room : v);
    *v_out = vs;
    *w_out = turn / half;
    return AMR_OK;
}

void amr_plant_step(amr_pose_t *pose, float v_r, float v_l, float L, float ts)
{
    pose->theta = amr_wrap_pi(pose->theta + (v_r - v_l) * ts / L); /* Eq. 5 corrected */
    float v = 0.5f * (v_r + v_l);
    pose->x += v * amr_cosf(pose->theta) * ts; /* Eq. 3 */
    pose->y += v * amr_sinf(pose->theta) * ts; /* Eq. 4 */
}
