#include "amr/drive.h"

#include <math.h>
#include <string.h>

#include "amr/mathf.h"
#include "amr/trajectory.h"

static bool under_way(amr_mission_state_t s)
{
    return s == AMR_MISSION_PLAN || s == AMR_MISSION_TRACK;
}

/* max(m, v); NaN v leaves m (as fmaxf, without libm) */
static float maxf(float m, float v) { return v > m ? v : m; }

void amr_drive_init(amr_drive_t *d, float x, float y)
{
    memset(d, 0, sizeof *d);
    d->st = AMR_MISSION_PLAN;
    d->last[0] = x;
    d->last[1] = y;
}

bool amr_drive_under_way(const amr_drive_t *d) { return under_way(d->st); }

amr_mission_state_t amr_drive_step(amr_drive_t *d, amr_mission_t *m)
{
    d->was_under_way = under_way(d->st);
    if (d->replan_at > 0u && d->steps + 1u == d->replan_at) {
        (void)amr_mission_replan(m); /* AMR_ERR_STATE when not tracking: nothing */
    }
    d->st = amr_mission_step(m);
    d->steps++;
    d->first_track = !d->tracked && d->st == AMR_MISSION_TRACK;
    d->tracked = d->tracked || d->st == AMR_MISSION_TRACK;
    if (d->steps > 1) {
        const amr_wheel_cmd_t *c = &m->cmd;
        d->peak_tl = maxf(d->peak_tl, fabsf(c->tau_l));
        d->peak_tr = maxf(d->peak_tr, fabsf(c->tau_r));
        d->peak_ws = maxf(maxf(d->peak_ws, fabsf(c->v_l)), fabsf(c->v_r));
    }
    return d->st;
}

bool amr_drive_start_heading(const amr_drive_t *d, const amr_mission_t *m, float *theta)
{
    if (!d->first_track) {
        return false;
    }
    amr_traj_ref_t r0;
    amr_traj_sample(&m->traj, 0.0f, &r0);
    *theta = r0.theta;
    return true;
}

bool amr_drive_period_passes(const amr_drive_t *d) { return d->steps > 1 || under_way(d->st); }

void amr_drive_settle(amr_drive_t *d, amr_mission_t *m, float x, float y)
{
    if (d->steps > 1) {
        if (d->was_under_way && !under_way(d->st) && !d->final_sent) {
            amr_mission_step(m); /* publishes the final STATE at rest */
            d->final_sent = true;
        }
        d->driven += amr_distf(d->last[0], d->last[1], x, y);
        if (d->was_under_way && d->tracked && !d->first_track) {
            d->max_ct = maxf(d->max_ct, amr_traj_distance(&m->traj, x, y));
            amr_traj_ref_t ref;
            amr_mission_reference(m, &ref);
            d->max_te = maxf(d->max_te, amr_distf(ref.x, ref.y, x, y));
        }
    }
    d->last[0] = x;
    d->last[1] = y;
}
