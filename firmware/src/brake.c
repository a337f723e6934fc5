#include "amr/brake.h"

#include <math.h>
#include <stddef.h>

#include "amr/mathf.h"

#define BRAKE_BISECT 16u /* bisection steps on dt: Ts / 65536 */

void amr_brake_reset(amr_brake_t *b)
{
    b->v = 0.0f;
    b->w = 0.0f;
    b->governed = true;
}

bool amr_brake_at_rest(const amr_brake_t *b)
{
    return b->v == 0.0f && b->w == 0.0f;
}

/* The chord speed and turn rate of the step from ref(t) to ref(t + dt). */
static void chord(const amr_traj_t *tr, const amr_traj_ref_t *r0, float t, float dt, float ts,
                  float *v, float *w)
{
    if (!(dt > 0.0f)) {
        *v = 0.0f;
        *w = 0.0f;
        return;
    }
    amr_traj_ref_t r1;
    amr_traj_sample(tr, t + dt, &r1);
    *v = amr_distf(r0->x, r0->y, r1.x, r1.y) / ts;
    *w = amr_wrap_pi(r1.theta - r0->theta) / ts;
}

/* Bounds of the step: braking, dt is feasible when it decelerates no
 * faster than the limits (v >= vb, |w| >= wb); resuming, when it
 * accelerates no faster (v <= vb, |w| <= wb). */
typedef struct {
    float vb, wb;
    bool brake;
} bounds_t;

static bool feasible(const bounds_t *bd, float v, float w)
{
    if (bd->brake) {
        return v >= bd->vb && fabsf(w) >= bd->wb;
    }
    return v <= bd->vb && fabsf(w) <= bd->wb;
}

float amr_brake_step(amr_brake_t *b, const amr_traj_t *tr, float t, float dt_max, bool stop,
                     float ts)
{
    amr_traj_ref_t r0;
    amr_traj_sample(tr, t, &r0);
    float v, w;
    dt_max = dt_max > 0.0f ? dt_max : 0.0f;
    float dt = dt_max;
    if (b->governed || stop) {
        const amr_traj_limits_t *lim = &tr->lim;
        float lo, hi;
        amr_traj_accel_range(tr, r0.s, b->v, &lo, &hi);
        const float floor_a = 0.1f * lim->a_max; /* always some progress */
        bounds_t bd;
        bd.brake = stop;
        if (stop) {
            float dec = -lo > floor_a ? -lo : floor_a;
            bd.vb = b->v - AMR_BRAKE_DERATE * dec * ts;
            bd.wb = fabsf(b->w) - AMR_BRAKE_DERATE * lim->alpha_max * ts;
        } else {
            float acc = hi > floor_a ? hi : floor_a;
            bd.vb = b->v + acc * ts;
            bd.wb = fabsf(b->w) + lim->alpha_max * ts;
        }
        chord(tr, &r0, t, dt_max, ts, &v, &w);
        bool at_max = feasible(&bd, v, w);
        if (!stop && at_max) {
            b->governed = false; /* back on the profile's timing */
        } else if (stop && !at_max) {
            dt = dt_max; /* the profile itself slows down faster: follow it */
        } else {
            /* braking: the smallest feasible dt (dt_max is); resuming: the
             * largest (0 is) */
            float ok = stop ? dt_max : 0.0f, bad = stop ? 0.0f : dt_max;
            chord(tr, &r0, t, 0.0f, ts, &v, &w);
            if (stop && feasible(&bd, v, w)) {
                ok = 0.0f; /* slow enough to stop within this period */
            } else {
                for (uint32_t i = 0; i < BRAKE_BISECT; ++i) {
                    float mid = 0.5f * (ok + bad);
                    chord(tr, &r0, t, mid, ts, &v, &w);
                    if (feasible(&bd, v, w)) {
                        ok = mid;
                    } else {
                        bad = mid;
                    }
                }
            }
            dt = ok;
            b->governed = true;
        }
    }
    bool was_moving = !amr_brake_at_rest(b);
    chord(tr, &r0, t, dt, ts, &b->v, &b->w);
    if (stop && was_moving && amr_brake_at_rest(b)) {
        b->stops++;
    }
    return dt;
}

float amr_brake_distance(const amr_traj_t *tr, float v, float ts)
{
    float a = AMR_BRAKE_DERATE * tr->lim.a_max;
    v = fabsf(v);
    return v * v / (2.0f * a) + v * ts;
}

float amr_brake_time(const amr_traj_t *tr, float v, float ts)
{
    return fabsf(v) / (AMR_BRAKE_DERATE * tr->lim.a_max) + ts;
}

void amr_brake_ahead(const amr_traj_t *tr, float s, float v, float ts, amr_traj_ref_t *ahead)
{
    float sa = s + amr_brake_distance(tr, v, ts);
    sa = sa < tr->length ? sa : tr->length;
    float k;
    amr_traj_point(tr, sa, &ahead->x, &ahead->y, &ahead->theta, &k);
    ahead->s = sa;
    ahead->v = 0.0f;
    ahead->w = 0.0f;
    ahead->done = false;
    ahead->a = 0.0f;
    ahead->alpha = 0.0f;
    ahead->kappa = k;
    ahead->dkappa = 0.0f;
}

float amr_brake_turn_rate(float remaining, float w_prev, float alpha, float w_max, float ts,
                          bool stop)
{
    const float dw = alpha * ts;
    if (stop) {
        float m = fabsf(w_prev) - dw;
        return m > 0.0f ? (w_prev > 0.0f ? m : -m) : 0.0f;
    }
    float sgn = remaining < 0.0f ? -1.0f : 1.0f;
    float r = fabsf(remaining), wp = sgn * w_prev;
    if (r / ts <= dw && fabsf(r / ts - wp) <= dw) {
        return sgn * r / ts; /* the last step: onto the heading */
    }
    float n = sqrtf(2.0f * r / (alpha * ts * ts) + 0.25f) - 0.5f;
    float w = dw * n;
    w = w < wp + dw ? w : wp + dw;
    w = w < w_max ? w : w_max;
    w = w > wp - dw ? w : wp - dw;
    return sgn * w;
}
