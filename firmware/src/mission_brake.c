/* Planned stops of the mission (issue 15, item 5; amr/brake.h): the
 * turn in place to the start heading under the limits, whether braking
 * along the path stays free after a map update, the count of stops that
 * were not braked, and the chords of the reference ahead (a map update's
 * replan decision). Private to mission.c (mission_telemetry.h). */
#include <math.h>
#include <stddef.h>

#include "amr/brake.h"
#include "amr/collide.h"
#include "amr/mathf.h"
#include "mission_telemetry.h"

#define BRAKE_MAX_PERIODS 64u /* more than any stop from v_max takes */

bool amr_mission_path_free(const amr_traj_t *tr, const amr_map_t *map, float c, float x,
                           float y, float t, float ts)
{
    if (!(ts > 0.0f)) {
        return false;
    }
    float px = x, py = y;
    uint32_t steps = (uint32_t)((tr->duration - t) / ts) + 2u;
    for (uint32_t k = 0; k <= steps; ++k) {
        amr_traj_ref_t r;
        amr_traj_sample(tr, t + (float)k * ts, &r);
        if (!amr_segment_free(map, px, py, r.x, r.y, c)) {
            return false;
        }
        px = r.x;
        py = r.y;
        if (r.done) {
            break;
        }
    }
    return true;
}

bool amr_mission_brake_free(const amr_mission_t *m, float x, float y)
{
    const float ts = m->cfg.limits.ts;
    amr_brake_t b = m->brake; /* a copy: what the governor would do */
    float t = m->t, px = x, py = y;
    for (uint32_t k = 0; k < BRAKE_MAX_PERIODS; ++k) {
        float dt = amr_brake_step(&b, &m->traj, t, ts, true, ts);
        if (!(dt > 0.0f)) {
            return true;
        }
        t += dt;
        amr_traj_ref_t r;
        amr_traj_sample(&m->traj, t, &r);
        if (!amr_segment_free(m->cfg.plan.map, px, py, r.x, r.y, m->cfg.plan.clearance)) {
            return false;
        }
        px = r.x;
        py = r.y;
    }
    return false;
}

bool amr_mission_stop_breaks_limits(const amr_mission_t *m)
{
    const amr_traj_limits_t *lim = &m->cfg.limits;
    const float tol = 1.001f; /* the motion metrics' 0.1 % */
    return fabsf(m->cmd.v) > tol * lim->a_max * lim->ts ||
           fabsf(m->cmd.w) > tol * lim->alpha_max * lim->ts;
}

const char *amr_mission_pending_why(int16_t code)
{
    switch (code) {
    case AMR_MISSION_EV_DRIFT:
        return "drifted from the reference";
    case AMR_MISSION_EV_TIMEOUT:
        return "goal not reached in time";
    case AMR_MISSION_EV_BLOCKED:
        return "the path ahead is blocked: replan";
    case AMR_MISSION_EV_REQUEST:
        return "a replan was asked for";
    default:
        return "move aside for a peer";
    }
}

float amr_mission_align_rate(amr_mission_t *m, float turn)
{
    const amr_traj_limits_t *lim = &m->cfg.limits;
    float w_cap = 2.0f * lim->wheel_max / lim->L; /* the wheels, turning in place */
    w_cap = w_cap < lim->w_max ? w_cap : lim->w_max;
    float w = amr_brake_turn_rate(turn, m->brake.w, AMR_BRAKE_DERATE * lim->alpha_max, w_cap,
                                  lim->ts, m->stop_pending != 0);
    m->brake.v = 0.0f;
    m->brake.w = w;
    m->brake.governed = true;
    return w;
}
