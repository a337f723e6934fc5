/* The multi-objective path cost (objective.h). */
#include "amr/objective.h"

#include <math.h>
#include <stddef.h>

#include "amr/collide.h"
#include "amr/config.h"
#include "amr/mathf.h"

void amr_objective_default(amr_objective_t *o)
{
    o->w_length = 1.0f;
    o->w_clearance = 0.0f;
    o->w_smooth = 0.0f;
    o->w_energy = 0.0f;
    o->band = 0.3f;
    amr_robot_params_paper(&o->robot);
    o->v_max = 0.4f;
    o->a_max = 0.5f;
    o->w_max = 2.0f * 0.6f / o->robot.L;
    o->alpha_max = 2.0f;
}

static bool nonneg(float v) { return amr_isfinitef(v) && v >= 0.0f; }
static bool pos(float v) { return amr_isfinitef(v) && v > 0.0f; }

amr_err_t amr_objective_check(const amr_objective_t *o)
{
    if (o == NULL || !nonneg(o->w_length) || !nonneg(o->w_clearance) || !nonneg(o->w_smooth) ||
        !nonneg(o->w_energy) || !pos(o->band) || !pos(o->v_max) || !pos(o->a_max) ||
        !pos(o->w_max) || !pos(o->alpha_max) || amr_robot_params_check(&o->robot) != AMR_OK) {
        return AMR_ERR_ARG;
    }
    if (!(o->w_length + o->w_clearance + o->w_smooth + o->w_energy > 0.0f)) {
        return AMR_ERR_ARG;
    }
    return AMR_OK;
}

bool amr_objective_is_length(const amr_objective_t *o)
{
    return o->w_length == 1.0f && o->w_clearance == 0.0f && o->w_smooth == 0.0f &&
           o->w_energy == 0.0f;
}

/* Clearance term of one segment: every occupied cell of the box around it
 * (grown by c + band) that comes within c + band. */
static float seg_clearance(const amr_objective_t *o, const amr_map_t *m, float c, float ax,
                           float ay, float bx, float by)
{
    float reach = c + o->band;
    float res = m->resolution;
    float x0 = (ax < bx ? ax : bx) - reach, x1 = (ax < bx ? bx : ax) + reach;
    float y0 = (ay < by ? ay : by) - reach, y1 = (ay < by ? by : ay) + reach;
    int32_t cx0 = (int32_t)floorf((x0 - m->origin_x) / res);
    int32_t cx1 = (int32_t)floorf((x1 - m->origin_x) / res);
    int32_t cy0 = (int32_t)floorf((y0 - m->origin_y) / res);
    int32_t cy1 = (int32_t)floorf((y1 - m->origin_y) / res);
    cx0 = cx0 < 0 ? 0 : cx0;
    cy0 = cy0 < 0 ? 0 : cy0;
    cx1 = cx1 >= (int32_t)m->width ? (int32_t)m->width - 1 : cx1;
    cy1 = cy1 >= (int32_t)m->height ? (int32_t)m->height - 1 : cy1;
    float sum = 0.0f;
    for (int32_t cy = cy0; cy <= cy1; ++cy) {
        for (int32_t cx = cx0; cx <= cx1; ++cx) {
            if (!amr_map_occupied(m, cx, cy)) {
                continue;
            }
            float qx = m->origin_x + (float)cx * res, qy = m->origin_y + (float)cy * res;
            float d2 = amr_segment_box_dist2(ax, ay, bx, by, qx, qy, qx + res, qy + res);
            if (d2 >= reach * reach) {
                continue;
            }
            float d = sqrtf(d2);
            float u = d > c ? (d - c) / o->band : 0.0f;
            sum += res * (1.0f - u) * (1.0f - u);
        }
    }
    return sum;
}

void amr_objective_terms(const amr_objective_t *o, const amr_map_t *map, float c,
                         const float *xy, uint32_t n, amr_objective_terms_t *t)
{
    t->length = t->clearance = t->smooth = t->energy = 0.0f;
    const float rm = o->robot.r * o->robot.M;
    const float ki = 2.0f * o->robot.r / o->robot.L * o->robot.I;
    float hx = 0.0f, hy = 0.0f; /* unit direction of the last non-empty segment */
    bool have_dir = false;
    for (uint32_t i = 0; i + 1 < n; ++i) {
        float ax = xy[2 * i], ay = xy[2 * i + 1], bx = xy[2 * i + 2], by = xy[2 * i + 3];
        float dx = bx - ax, dy = by - ay;
        float l = sqrtf(dx * dx + dy * dy);
        t->length += l;
        if (map != NULL) {
            t->clearance += seg_clearance(o, map, c, ax, ay, bx, by);
        }
        if (!(l > 0.0f)) {
            continue;
        }
        float vp = sqrtf(o->a_max * l);
        vp = vp < o->v_max ? vp : o->v_max;
        t->energy += rm * rm * o->a_max * vp;
        float ux = dx / l, uy = dy / l;
        if (have_dir) {
            float phi = fabsf(amr_atan2f(hx * uy - hy * ux, hx * ux + hy * uy));
            t->smooth += phi;
            float wp = sqrtf(o->alpha_max * phi);
            wp = wp < o->w_max ? wp : o->w_max;
            t->energy += ki * ki * o->alpha_max * wp;
        }
        hx = ux;
        hy = uy;
        have_dir = true;
    }
}

float amr_objective_value(const amr_objective_t *o, const amr_objective_terms_t *t)
{
    return o->w_length * t->length + o->w_clearance * t->clearance + o->w_smooth * t->smooth +
           o->w_energy * t->energy;
}

float amr_objective_path_cost(const amr_objective_t *o, const amr_problem_t *prob,
                              const float *wp, uint16_t k, float length)
{
    float xy[2 * (AMR_MAX_WAYPOINTS + 2)];
    if (k > AMR_MAX_WAYPOINTS) {
        return INFINITY;
    }
    xy[0] = prob->start[0];
    xy[1] = prob->start[1];
    for (uint16_t i = 0; i < k; ++i) {
        xy[2 * i + 2] = wp[2 * i];
        xy[2 * i + 3] = wp[2 * i + 1];
    }
    xy[2 * k + 2] = prob->goal[0];
    xy[2 * k + 3] = prob->goal[1];
    /* the clearance term is the expensive one: only when it is weighted */
    const amr_map_t *map = o->w_clearance > 0.0f ? prob->map : NULL;
    amr_objective_terms_t t;
    amr_objective_terms(o, map, prob->clearance, xy, k + 2u, &t);
    t.length = length;
    return amr_objective_value(o, &t);
}
