/* Smooth timed reference through a planned polyline; see amr/trajectory.h. */
#include "amr/trajectory.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "trajectory_priv.h"

void amr_traj_limits_default(amr_traj_limits_t *lim)
{
    lim->v_max = 0.4f;
    lim->a_max = 0.5f;
    lim->wheel_max = 0.6f;
    lim->alpha_max = 2.0f;
    lim->fillet_max = 0.6f;
    lim->L = 0.25f;
    lim->ts = AMR_CONTROL_PERIOD_S;
    lim->w_max = 2.0f * lim->wheel_max / lim->L;
    lim->torque_max = 1.0f;
    lim->r = 0.035f;
    lim->M = 1.13f;
    lim->I = 0.36f;
}

static void add_piece(amr_traj_t *tr, amr_piece_kind_t kind, float x0, float y0, float h0,
                      float len, float kappa)
{
    if (len <= 0.0f) {
        return;
    }
    amr_piece_t *p = &tr->piece[tr->n_pieces++];
    p->kind = kind;
    p->x0 = x0;
    p->y0 = y0;
    p->heading0 = h0;
    p->curvature = kappa;
    p->s0 = tr->length;
    tr->length += len;
    /* the length as the arc lengths have it, so that a piece ends where
     * the next starts (its curvature reaches 0 there, not a rounding away) */
    p->length = tr->length - p->s0;
}

/* Time of a knot interval of length ds from speed v0 to v1 at constant
 * acceleration. */
static float interval_time(float ds, float v0, float v1, float a_max)
{
    float vs = v0 + v1;
    return vs > 1e-9f ? 2.0f * ds / vs : 2.0f * sqrtf(ds / a_max);
}

static amr_err_t build_profile(amr_traj_t *tr, const float *leg_len, const float *turn, uint32_t n_legs)
{
    const amr_traj_limits_t *lim = &tr->lim;
    tr->n_legs = n_legs;
    tr->n_knots = 0;
    float total = tr->length > 0.0f ? tr->length : 1.0f;
    uint32_t budget = AMR_TRAJ_MAX_KNOTS - 3u * n_legs;
    float s_begin = 0.0f, t = 0.0f;
    for (uint32_t k = 0; k < n_legs; ++k) {
        amr_leg_t *lg = &tr->leg[k];
        /* at least 3 knots, about one per centimetre, within the budget */
        uint32_t want = (uint32_t)(leg_len[k] / 0.01f) + 1u;
        uint32_t share = (uint32_t)((float)budget * (leg_len[k] / total));
        uint32_t nk = 3u + (want < share ? want : share);
        if (tr->n_knots + nk > AMR_TRAJ_MAX_KNOTS) {
            return AMR_ERR_CAPACITY;
        }
        lg->knot0 = tr->n_knots;
        lg->n_knots = nk;
        lg->s_begin = s_begin;
        lg->ds = leg_len[k] / (float)(nk - 1u);
        amr_traj_leg_profile(tr, lg);
        const float *v = &tr->v[lg->knot0];
        float *tt = &tr->t[lg->knot0];
        lg->t_begin = t;
        tt[0] = t;
        for (uint32_t i = 1; i < nk; ++i) {
            tt[i] = tt[i - 1] + interval_time(lg->ds, v[i - 1], v[i], lim->a_max);
        }
        lg->t_end = tt[nk - 1];
        float wp;
        lg->turn_after = turn[k];
        lg->turn_duration = turn[k] != 0.0f ? amr_traj_turn_time(lim, turn[k], &wp) : 0.0f;
        t = lg->t_end + lg->turn_duration;
        tr->n_knots += nk;
        s_begin += leg_len[k];
    }
    tr->duration = t;
    return AMR_OK;
}

/* The polyline's geometry for amr_traj_build: its m points without
 * repeats, each segment's length and heading, and at each interior vertex
 * the turn, the fillet radius R and its tangent length d (0 at the ends,
 * and where the corner stays sharp or is straight). */
typedef struct {
    uint32_t m;
    float pts[2 * AMR_TRAJ_MAX_POINTS];
    float seglen[AMR_TRAJ_MAX_POINTS - 1], head[AMR_TRAJ_MAX_POINTS - 1];
    float d[AMR_TRAJ_MAX_POINTS], R[AMR_TRAJ_MAX_POINTS], turn[AMR_TRAJ_MAX_POINTS];
} corners_t;

/* The legs between stops (start, sharp corners, goal). */
typedef struct {
    uint32_t n;
    float len[AMR_TRAJ_MAX_POINTS - 1], turn[AMR_TRAJ_MAX_POINTS - 1];
} legs_t;

/* xy's n points without repeats (closer than 1e-6 m to the last kept one);
 * AMR_ERR_ARG for a non-finite coordinate. */
static amr_err_t drop_repeats(const float *xy, uint32_t n, corners_t *k)
{
    k->m = 0;
    for (uint32_t i = 0; i < n; ++i) {
        if (!amr_isfinitef(xy[2 * i]) || !amr_isfinitef(xy[2 * i + 1])) {
            return AMR_ERR_ARG;
        }
        uint32_t m = k->m;
        if (m > 0 && amr_normf(xy[2 * i] - k->pts[2 * m - 2], xy[2 * i + 1] - k->pts[2 * m - 1]) <
                         1e-6f) {
            continue;
        }
        k->pts[2 * m] = xy[2 * i];
        k->pts[2 * m + 1] = xy[2 * i + 1];
        k->m = m + 1u;
    }
    return AMR_OK;
}

/* Segments, then a spiral pair at each interior vertex: as large as
 * fillet_max (the size of amr_traj_fillet_radius) and the neighbouring
 * segments allow (the whole first and last segment, half of the others),
 * shrunk until it clears the map (amr_traj_fillet_radius); a corner none
 * fits stays sharp. */
static void corner_fillets(amr_traj_t *tr, const amr_map_t *map, float c,
                           const amr_traj_limits_t *lim, corners_t *k)
{
    const uint32_t m = k->m;
    const float *pts = k->pts;
    for (uint32_t i = 0; i + 1 < m; ++i) {
        float dx = pts[2 * i + 2] - pts[2 * i], dy = pts[2 * i + 3] - pts[2 * i + 1];
        k->seglen[i] = amr_normf(dx, dy);
        k->head[i] = amr_atan2f(dy, dx);
    }
    k->d[0] = k->d[m - 1] = 0.0f;
    k->R[0] = k->R[m - 1] = 0.0f;
    k->turn[0] = k->turn[m - 1] = 0.0f;
    for (uint32_t i = 1; i + 1 < m; ++i) {
        float dth = amr_wrap_pi(k->head[i] - k->head[i - 1]);
        k->turn[i] = dth;
        k->d[i] = 0.0f;
        k->R[i] = 0.0f;
        if (fabsf(dth) < 1e-5f) {
            k->turn[i] = 0.0f;
            continue; /* collinear: nothing to smooth */
        }
        float half_tan = amr_sinf(0.5f * fabsf(dth)) / amr_cosf(0.5f * fabsf(dth));
        float fin = i == 1 ? 1.0f : 0.5f, fout = i + 2 == m ? 1.0f : 0.5f;
        float dmax = fin * k->seglen[i - 1];
        if (fout * k->seglen[i] < dmax) dmax = fout * k->seglen[i];
        float r = lim->fillet_max;
        if (r * half_tan > dmax) r = dmax / half_tan;
        k->R[i] = amr_traj_fillet_radius(map, c, pts[2 * i], pts[2 * i + 1], k->head[i - 1], dth,
                                         r, lim);
        k->d[i] = k->R[i] * half_tan;
        if (k->R[i] == 0.0f) {
            tr->sharp_corners++;
        }
    }
}

/* The curve's pieces (each segment's line between its corners' curves,
 * then the corner's spiral pair) and the legs: a sharp corner ends one. */
static void pieces_and_legs(amr_traj_t *tr, const corners_t *k, legs_t *legs)
{
    const uint32_t m = k->m;
    const float *pts = k->pts;
    legs->n = 0;
    float leg_start = 0.0f;
    for (uint32_t i = 0; i + 1 < m; ++i) {
        float ux = amr_cosf(k->head[i]), uy = amr_sinf(k->head[i]);
        float x0 = pts[2 * i] + k->d[i] * ux, y0 = pts[2 * i + 1] + k->d[i] * uy;
        add_piece(tr, AMR_PIECE_LINE, x0, y0, k->head[i], k->seglen[i] - k->d[i] - k->d[i + 1],
                  0.0f);
        uint32_t v = i + 1; /* the vertex after this segment */
        if (v + 1 < m && k->R[v] > 0.0f) {
            float tx = pts[2 * v] - k->d[v] * ux, ty = pts[2 * v + 1] - k->d[v] * uy;
            float K = amr_traj_spiral_peak(k->turn[v], k->R[v]);
            add_piece(tr, AMR_PIECE_SPIRAL, tx, ty, k->head[i], 2.0f * fabsf(k->turn[v]) / K,
                      k->turn[v] > 0.0f ? K : -K);
        } else if (v + 1 < m && k->turn[v] != 0.0f) {
            /* sharp corner: this leg ends, the robot turns in place */
            legs->len[legs->n] = tr->length - leg_start;
            legs->turn[legs->n] = k->turn[v];
            ++legs->n;
            leg_start = tr->length;
        }
    }
    legs->len[legs->n] = tr->length - leg_start;
    legs->turn[legs->n] = 0.0f;
    ++legs->n;
}

/* Caps the speed at f times its present value at the knots within one
 * knot of the arc-length range [s_a, s_b] of a chord that collides (f
 * 1/2) or whose command breaks a limit. */
static void scale_speed_near(amr_traj_t *tr, float s_a, float s_b, float f)
{
    for (uint32_t j = 0; j < tr->n_legs; ++j) {
        const amr_leg_t *lg = &tr->leg[j];
        for (uint32_t i = 0; i < lg->n_knots; ++i) {
            float s = lg->s_begin + lg->ds * (float)i;
            if (s >= s_a - lg->ds && s <= s_b + lg->ds) {
                float cur = tr->v[lg->knot0 + i];
                float capped = f * (cur > 1e-3f ? cur : 1e-3f) / tr->lim.v_max * 65535.0f;
                uint16_t *cap = &tr->cap[lg->knot0 + i];
                uint16_t q = (uint16_t)(capped < 1.0f ? 1.0f : capped); /* rounded down */
                *cap = *cap == 0u || q < *cap ? q : *cap;
            }
        }
    }
}

/* What the robot is commanded over one period on the reference: on the
 * exact plant (Eqs. 3-5: turn first, then drive) the deadbeat tracker
 * turns to the chord a -> b and drives its length, so its speed is the
 * chord over Ts and its turn rate the change of the chords' directions
 * (*phi, the previous one's; a chord under AMR_TRAJ_SHORT_CHORD is driven
 * on the reference's heading). Returns the largest ratio of a command to
 * its limit: speed, turn rate, each wheel's speed, and from the previous
 * command (*v1, *w1) the accelerations and each wheel's torque
 * (amr_inverse_dynamics, Eqs. 25-30). The windows of the two differ by half a period,
 * so a reference at a limit can ask a little more of a period. */
static float period_excess(const amr_traj_limits_t *lim, const amr_traj_ref_t *a,
                           const amr_traj_ref_t *b, float *phi, float *v1, float *w1)
{
    const float ts = lim->ts;
    float d = amr_normf(b->x - a->x, b->y - a->y);
    float dir = d > AMR_TRAJ_SHORT_CHORD ? amr_atan2f(b->y - a->y, b->x - a->x) : b->theta;
    float v = d / ts, w = amr_wrap_pi(dir - *phi) / ts;
    const amr_robot_params_t body = {lim->r, lim->L, lim->M, lim->I};
    amr_wheel_cmd_t c;
    if (amr_inverse_dynamics(&body, v, w, *v1, *w1, ts, &c) != AMR_OK) {
        return 0.0f; /* not finite: nothing to slow down for (the build checked its inputs) */
    }
    float tau = fabsf(c.tau_r) > fabsf(c.tau_l) ? fabsf(c.tau_r) : fabsf(c.tau_l);
    float wheel = fabsf(c.v_r) > fabsf(c.v_l) ? fabsf(c.v_r) : fabsf(c.v_l);
    float q = v / lim->v_max;
    float r[] = {fabsf(w) / lim->w_max, wheel / lim->wheel_max, fabsf(c.acc_lin) / lim->a_max,
                 fabsf(c.acc_ang) / lim->alpha_max, tau / lim->torque_max};
    for (unsigned i = 0; i < sizeof r / sizeof r[0]; ++i) {
        q = r[i] > q ? r[i] : q;
    }
    *phi = dir;
    *v1 = v;
    *w1 = w;
    return q;
}

/* Rounds of the check after the profile; a round that only finds
 * commands beyond a limit (no collision) slows down near them, for at
 * most AMR_TRAJ_LIMIT_ROUNDS rounds. Only a period that moves at 2 cm/s
 * or more at both ends is slowed down: one that ends or begins a turn in
 * place, or holds a whole short leg between two, is not mended by it. */
#define AMR_TRAJ_LIMIT_ROUNDS 6u

/* One round of the check of the periods: each chord's collision (halved
 * near it) and its commands' limits (scaled down near it); *collided,
 * *limited say what was found. */
static void check_periods(amr_traj_t *tr, const amr_map_t *map, float c_chord, bool *collided,
                          bool *limited)
{
    const float ts = tr->lim.ts;
    amr_traj_ref_t a, b;
    amr_traj_sample(tr, 0.0f, &a);
    float phi = a.theta, v1 = 0.0f, w1 = 0.0f;
    *collided = *limited = false;
    for (uint32_t k = 1; !a.done; ++k) {
        amr_traj_sample(tr, (float)k * ts, &b);
        if (!amr_segment_free(map, a.x, a.y, b.x, b.y, c_chord)) {
            *collided = true;
            scale_speed_near(tr, a.s, b.s, 0.5f);
        }
        float q = period_excess(&tr->lim, &a, &b, &phi, &v1, &w1);
        if (q > 1.0f + 1e-4f && a.v > 0.02f && b.v > 0.02f) {
            *limited = true;
            scale_speed_near(tr, a.s, b.s, 1.0f / (q * (1.0f + 1e-3f)));
        }
        a = b;
    }
}

/* The timing, then the check of the periods the robot drives between the
 * samples at k ts (check_periods): where a chord collides, the speed near
 * it is halved and the profile rebuilt, for at most 12 rounds (then
 * AMR_ERR_NO_PATH); where a period's command breaks a limit it is slowed
 * down likewise, for at most AMR_TRAJ_LIMIT_ROUNDS rounds (then left). */
static amr_err_t time_and_check_chords(amr_traj_t *tr, const amr_map_t *map, float c,
                                       const legs_t *legs)
{
    amr_err_t err = build_profile(tr, legs->len, legs->turn, legs->n);
    /* The samples are recomputed from the curve (sin, cos), a few 1e-7 m
     * off a path that may touch the clearance exactly: check the chords
     * with DESIGN.md's float allowance (they stay within 1e-5 m of c). */
    const float c_chord = c > 8e-6f ? c - 8e-6f : 0.0f;
    uint32_t limit_rounds = 0;
    for (uint32_t round = 0; err == AMR_OK; ++round) {
        bool collided, limited;
        check_periods(tr, map, c_chord, &collided, &limited);
        if (!collided && (!limited || limit_rounds >= AMR_TRAJ_LIMIT_ROUNDS)) {
            break;
        }
        if (collided && round >= 12) {
            return AMR_ERR_NO_PATH;
        }
        limit_rounds += limited ? 1u : 0u;
        tr->slowdowns++;
        err = build_profile(tr, legs->len, legs->turn, legs->n);
    }
    return err;
}

amr_err_t amr_traj_build(amr_traj_t *tr, const amr_map_t *map, float c, const float *xy,
                         uint32_t n, const amr_traj_limits_t *lim)
{
    if (tr == NULL || map == NULL || xy == NULL || lim == NULL || n < 2 ||
        n > AMR_TRAJ_MAX_POINTS || !(c >= 0.0f) || !(lim->v_max > 0.0f) ||
        !(lim->a_max > 0.0f) || !(lim->wheel_max > 0.0f) || !(lim->alpha_max > 0.0f) ||
        !(lim->L > 0.0f) || !(lim->fillet_max >= 0.0f) || !(lim->ts > 0.0f) ||
        !(lim->w_max > 0.0f) || !(lim->torque_max > 0.0f) || !(lim->r > 0.0f) ||
        !(lim->M > 0.0f) || !(lim->I > 0.0f)) {
        return AMR_ERR_ARG;
    }
    memset(tr, 0, sizeof *tr);
    tr->lim = *lim;
    corners_t k;
    if (drop_repeats(xy, n, &k) != AMR_OK) {
        return AMR_ERR_ARG;
    }
    if (k.m < 2) {
        /* start == goal: a zero-length trajectory */
        tr->n_legs = 0;
        tr->duration = 0.0f;
        tr->piece[0].x0 = xy[0];
        tr->piece[0].y0 = xy[1];
        return AMR_OK;
    }
    corner_fillets(tr, map, c, lim, &k);
    legs_t legs;
    pieces_and_legs(tr, &k, &legs);
    return time_and_check_chords(tr, map, c, &legs);
}

void amr_traj_point(const amr_traj_t *tr, float s, float *x, float *y, float *heading,
                    float *curvature)
{
    if (tr->n_pieces == 0) {
        *x = tr->piece[0].x0;
        *y = tr->piece[0].y0;
        *heading = 0.0f;
        *curvature = 0.0f;
        return;
    }
    /* the last piece with s0 <= s (piece 0 before the start): s0 never
     * decreases, so a binary search finds what a scan from 0 would */
    const amr_piece_t *p = &tr->piece[amr_traj_piece_at(tr, s)];
    float u = s - p->s0;
    if (u < 0.0f) u = 0.0f;
    if (u > p->length) u = p->length;
    if (p->kind == AMR_PIECE_LINE) {
        *x = p->x0 + u * amr_cosf(p->heading0);
        *y = p->y0 + u * amr_sinf(p->heading0);
        *heading = p->heading0;
        *curvature = 0.0f;
        return;
    }
    float lh = 0.5f * p->length, dk;
    amr_traj_spiral_at(p->x0, p->y0, p->heading0, p->curvature, lh, u, x, y);
    *heading = amr_wrap_pi(p->heading0 + amr_traj_spiral_turned(p->curvature, lh, u));
    amr_traj_piece_curvature(p, u, curvature, &dk);
}

/* The reference at time t moving along leg lg. */
static void sample_moving(const amr_traj_t *tr, const amr_leg_t *lg, float t, amr_traj_ref_t *ref)
{
    float k;
    /* moving along the leg: find the knot interval */
    const float *tt = &tr->t[lg->knot0], *v = &tr->v[lg->knot0];
    uint32_t lo = 0, hi = lg->n_knots - 1;
    while (hi - lo > 1) {
        uint32_t mid = (lo + hi) / 2;
        if (tt[mid] <= t) lo = mid; else hi = mid;
    }
    float tau = t - tt[lo];
    float dt = tt[hi] - tt[lo];
    if (tau > dt) tau = dt;
    float s, vel;
    if (v[lo] + v[hi] > 1e-9f && dt > 0.0f) {
        /* constant acceleration, by the fraction of the interval's
         * stored duration: continuous where two intervals meet
         * although the knots' times are rounded floats */
        float phi = tau / dt, dv = v[hi] - v[lo];
        s = 2.0f * lg->ds * phi * (v[lo] + 0.5f * dv * phi) / (v[lo] + v[hi]);
        vel = v[lo] + dv * phi;
        ref->a = dv / dt;
    } else { /* 0 -> 0 over ds: triangle at a_max */
        float a = tr->lim.a_max, half = 0.5f * dt;
        s = tau <= half ? 0.5f * a * tau * tau : lg->ds - 0.5f * a * (dt - tau) * (dt - tau);
        vel = tau <= half ? a * tau : a * (dt - tau);
        ref->a = tau <= half ? a : -a;
    }
    if (s > lg->ds) s = lg->ds;
    if (vel < 0.0f) vel = 0.0f; /* rounding at the end of a braking interval */
    ref->s = lg->s_begin + lg->ds * (float)lo + s;
    amr_traj_point(tr, ref->s, &ref->x, &ref->y, &ref->theta, &k);
    float dk = 0.0f;
    amr_traj_interval_curvature(tr, lg->s_begin + lg->ds * (float)lo,
                       lg->s_begin + lg->ds * (float)(lo + 1u), s / lg->ds, &k, &dk);
    ref->v = vel;
    ref->w = k * vel;
    ref->kappa = k;
    ref->dkappa = dk;
    ref->alpha = dk * vel * vel + k * ref->a;
}

/* The reference at time t turning in place at the end of leg lg. */
static void sample_turning(const amr_traj_t *tr, const amr_leg_t *lg, float t, amr_traj_ref_t *ref)
{
    float k;
    /* turning in place at the leg's end */
    float send = lg->s_begin + lg->ds * (float)(lg->n_knots - 1);
    ref->s = send;
    amr_traj_point(tr, send - 1e-6f, &ref->x, &ref->y, &ref->theta, &k);
    float wp;
    float T = amr_traj_turn_time(&tr->lim, lg->turn_after, &wp);
    float tau = t - lg->t_end, a = amr_traj_turn_alpha(&tr->lim);
    float sgn = lg->turn_after > 0.0f ? 1.0f : -1.0f;
    float ramp = wp / a, ang, w;
    if (tau < ramp) {
        ang = 0.5f * a * tau * tau;
        w = a * tau;
    } else if (tau < T - ramp) {
        ang = 0.5f * a * ramp * ramp + wp * (tau - ramp);
        w = wp;
    } else {
        float r = T - tau;
        ang = fabsf(lg->turn_after) - 0.5f * a * r * r;
        w = a * r;
    }
    ref->theta = amr_wrap_pi(ref->theta + sgn * ang);
    ref->w = sgn * w;
    ref->v = 0.0f;
    ref->alpha = tau < ramp ? sgn * a : (tau < T - ramp ? 0.0f : -sgn * a);
}

void amr_traj_sample(const amr_traj_t *tr, float t, amr_traj_ref_t *ref)
{
    memset(ref, 0, sizeof *ref);
    if (tr->n_legs == 0) {
        ref->x = tr->piece[0].x0;
        ref->y = tr->piece[0].y0;
        ref->done = true;
        return;
    }
    if (t >= tr->duration) {
        t = tr->duration;
        ref->done = true;
    }
    if (t < 0.0f) {
        t = 0.0f;
    }
    for (uint32_t j = 0; j < tr->n_legs; ++j) {
        const amr_leg_t *lg = &tr->leg[j];
        if (t <= lg->t_end || j + 1 == tr->n_legs) {
            sample_moving(tr, lg, t, ref);
            return;
        }
        if (t < lg->t_end + lg->turn_duration) {
            sample_turning(tr, lg, t, ref);
            return;
        }
    }
}

uint32_t amr_traj_piece_at(const amr_traj_t *tr, float s)
{
    uint32_t i = 0, hi = tr->n_pieces;
    while (hi - i > 1u) {
        uint32_t mid = (i + hi) / 2u;
        if (s >= tr->piece[mid].s0) {
            i = mid;
        } else {
            hi = mid;
        }
    }
    return i;
}

static float piece_distance(const amr_piece_t *p, float x, float y)
{
    if (p->kind == AMR_PIECE_LINE) {
        float ux = amr_cosf(p->heading0), uy = amr_sinf(p->heading0);
        float t = (x - p->x0) * ux + (y - p->y0) * uy;
        t = t < 0.0f ? 0.0f : (t > p->length ? p->length : t);
        return amr_normf(x - (p->x0 + t * ux), y - (p->y0 + t * uy));
    }
    return amr_traj_spiral_distance(p, x, y);
}

/* Distance from (x, y) to the segment (ax, ay) - (bx, by). */
static float chord_distance(float ax, float ay, float bx, float by, float x, float y)
{
    float dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    float t = l2 > 0.0f ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    return amr_normf(x - (ax + t * dx), y - (ay + t * dy));
}

static float distance_over(const amr_traj_t *tr, float x, float y, uint32_t first, uint32_t last)
{
    if (tr->n_pieces == 0) {
        return amr_normf(x - tr->piece[0].x0, y - tr->piece[0].y0);
    }
    float best = 1e30f;
    for (uint32_t i = first; i <= last; ++i) {
        const amr_piece_t *p = &tr->piece[i];
        /* every point of the piece is within its length of its start (a
         * chord is no longer than its arc): a piece that cannot come closer
         * than the best so far is skipped, with a margin far above float
         * rounding so that the minimum is the one the full scan finds */
        float lower = amr_normf(x - p->x0, y - p->y0) - p->length;
        if (lower > best + 1e-3f) {
            continue;
        }
        if (p->kind == AMR_PIECE_SPIRAL && i + 1u < tr->n_pieces) {
            /* nor further from its chord (to the next piece's start) than
             * (1 - cos a) / K, a = K length / 2 its turn: cheaper than
             * its distance, which integrates it */
            const amr_piece_t *q = &tr->piece[i + 1u];
            float K = fabsf(p->curvature), a = 0.5f * K * p->length;
            float dev = (1.0f - amr_cosf(a < AMR_PI_F ? a : AMR_PI_F)) / K;
            if (chord_distance(p->x0, p->y0, q->x0, q->y0, x, y) - dev > best + 1e-3f) {
                continue;
            }
        }
        float d = piece_distance(p, x, y);
        if (d < best) {
            best = d;
        }
    }
    return best;
}

float amr_traj_distance(const amr_traj_t *tr, float x, float y)
{
    return distance_over(tr, x, y, 0u, tr->n_pieces > 0u ? tr->n_pieces - 1u : 0u);
}

float amr_traj_distance_near(const amr_traj_t *tr, float x, float y, float s_lo, float s_hi)
{
    if (tr->n_pieces == 0u) {
        return distance_over(tr, x, y, 0u, 0u);
    }
    return distance_over(tr, x, y, amr_traj_piece_at(tr, s_lo), amr_traj_piece_at(tr, s_hi));
}
