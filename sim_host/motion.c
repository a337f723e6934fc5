/* What a run's commands ask of a real robot (motion.h). */
#include "motion.h"

#include <math.h>
#include <string.h>

static float maxf(float m, float v) { return v > m ? v : m; }

static int over(float value, float limit) { return fabsf(value) > limit * (1.0f + SIM_MOTION_TOL); }

void sim_motion_init(sim_motion_t *mm, const amr_traj_limits_t *lim, float wheel_hw_max,
                     const amr_robot_params_t *robot)
{
    memset(mm, 0, sizeof *mm);
    mm->v_max = lim->v_max;
    mm->a_max = lim->a_max;
    mm->w_max = lim->w_max;
    mm->alpha_max = lim->alpha_max;
    mm->wheel_max = lim->wheel_max;
    mm->wheel_hw_max = wheel_hw_max;
    mm->ts = lim->ts;
    mm->force_max = robot->M * lim->a_max;                                    /* Eq. 27 */
    mm->torque_max = robot->I * lim->alpha_max;                               /* Eq. 28 */
    mm->wheel_torque_max = lim->torque_max; /* the robot's, each wheel (Eqs. 29-30) */
}

void sim_motion_add(sim_motion_t *mm, const amr_wheel_cmd_t *c)
{
    const float ts = mm->ts;
    float acc = (c->v - mm->v1) / ts;
    float alpha = (c->w - mm->w1) / ts;
    float jerk = (c->v - 2.0f * mm->v1 + mm->v2) / (ts * ts);
    float tau = maxf(fabsf(c->tau_r), fabsf(c->tau_l));
    float rate = maxf(fabsf(c->tau_r - mm->tr1), fabsf(c->tau_l - mm->tl1)) / ts;
    mm->max_acc = maxf(mm->max_acc, fabsf(acc));
    mm->max_alpha = maxf(mm->max_alpha, fabsf(alpha));
    mm->max_jerk = maxf(mm->max_jerk, fabsf(jerk));
    mm->max_tau = maxf(mm->max_tau, tau);
    mm->max_tau_rate = maxf(mm->max_tau_rate, rate);
    if (mm->v1 > 0.0f && c->v > 0.0f &&
        (c->v_r * mm->vr1 < 0.0f || c->v_l * mm->vl1 < 0.0f)) {
        mm->reversals++;
    }
    if (over(c->v, mm->v_max) || over(acc, mm->a_max) || over(c->w, mm->w_max) ||
        over(alpha, mm->alpha_max) || over(c->v_r, mm->wheel_max) || over(c->v_l, mm->wheel_max) ||
        over(tau, mm->wheel_torque_max)) {
        mm->violations++;
    }
    mm->periods++;
    mm->v2 = mm->v1;
    mm->v1 = c->v;
    mm->w1 = c->w;
    mm->vr1 = c->v_r;
    mm->vl1 = c->v_l;
    mm->tr1 = c->tau_r;
    mm->tl1 = c->tau_l;
}

void sim_motion_json(json_t *o, const sim_motion_t *mm)
{
    jset(o, "max_angular_acceleration", jreal((double)mm->max_alpha));
    jset(o, "max_linear_acceleration", jreal((double)mm->max_acc));
    jset(o, "max_jerk", jreal((double)mm->max_jerk));
    jset(o, "max_wheel_torque", jreal((double)mm->max_tau));
    jset(o, "max_torque_rate", jreal((double)mm->max_tau_rate));
    jset(o, "wheel_reversals", json_integer(mm->reversals));
    jset(o, "limit_violations", json_integer(mm->violations));
    json_t *l = json_object();
    jset(l, "v_max", jreal((double)mm->v_max));
    jset(l, "a_max", jreal((double)mm->a_max));
    jset(l, "w_max", jreal((double)mm->w_max));
    jset(l, "alpha_max", jreal((double)mm->alpha_max));
    jset(l, "wheel_max", jreal((double)mm->wheel_max));
    jset(l, "wheel_hw_max", jreal((double)mm->wheel_hw_max));
    jset(l, "force_max", jreal((double)mm->force_max));
    jset(l, "torque_max", jreal((double)mm->torque_max));
    jset(l, "wheel_torque_max", jreal((double)mm->wheel_torque_max));
    jset(l, "ts", jreal((double)mm->ts));
    jset(l, "tolerance", jreal((double)SIM_MOTION_TOL));
    jset(o, "limits", l);
}
