/* A robot's description and where it goes (amr/robot_model.h). */
#include "amr/robot_model.h"

#include "amr/mathf.h"
#include "amr/peers.h"
#include "amr/trajectory.h"

void amr_robot_model_paper(amr_robot_model_t *m)
{
    amr_traj_limits_t lim;
    amr_traj_limits_default(&lim);
    amr_robot_params_paper(&m->body);
    m->v_max = lim.v_max;
    m->a_max = lim.a_max;
    m->w_max = 2.0f * lim.wheel_max / m->body.L; /* what the wheel limit allows: 4.8 rad/s */
    m->alpha_max = lim.alpha_max;
    m->wheel_max = lim.wheel_max;
    m->torque_max = 1.0f; /* ours: above Case A's peak, 0.263 N m */
    m->jerk_max = 0.0f;
}

static bool positive(float v) { return amr_isfinitef(v) && v > 0.0f; }

amr_err_t amr_robot_model_check(const amr_robot_model_t *m)
{
    if (m == NULL || amr_robot_params_check(&m->body) != AMR_OK || !positive(m->v_max) ||
        !positive(m->a_max) || !positive(m->w_max) || !positive(m->alpha_max) ||
        !positive(m->wheel_max) || !positive(m->torque_max) || !amr_isfinitef(m->jerk_max) ||
        m->jerk_max < 0.0f) {
        return AMR_ERR_ARG;
    }
    if (m->v_max > m->wheel_max || m->w_max > 2.0f * m->wheel_max / m->body.L * (1.0f + 1e-6f)) {
        return AMR_ERR_ARG;
    }
    return AMR_OK;
}

void amr_mission_config_set_robot(amr_mission_config_t *cfg, const amr_robot_model_t *m)
{
    cfg->robot = m->body;
    cfg->limits.v_max = m->v_max;
    cfg->limits.a_max = m->a_max;
    cfg->limits.wheel_max = m->wheel_max;
    cfg->limits.alpha_max = m->alpha_max;
    cfg->limits.L = m->body.L;
    cfg->limits.w_max = m->w_max;
    cfg->limits.torque_max = m->torque_max;
    cfg->limits.r = m->body.r;
    cfg->limits.M = m->body.M;
    cfg->limits.I = m->body.I;
    /* as amr_mission_config_default derives them */
    cfg->peer_separation = amr_robot_separation(cfg->plan.clearance, &cfg->robot);
    cfg->peer_margin = 2.0f * cfg->limits.v_max * cfg->limits.ts + 0.02f;
    amr_peer_guard_config_default(&cfg->peer_guard, cfg->limits.v_max, cfg->limits.ts, 0);
}

void amr_objective_set_robot(amr_objective_t *o, const amr_robot_model_t *m)
{
    o->robot = m->body;
    o->v_max = m->v_max;
    o->a_max = m->a_max;
    o->w_max = 2.0f * m->wheel_max / m->body.L;
    o->alpha_max = m->alpha_max;
}
