/* Smooth timed reference: the speed profile under every limit (TOPP-RA's
 * reachability analysis on the knots; see amr/trajectory.h and
 * docs/equations.md, "Speed profile"), and the turns in place. */
#include <math.h>

#include "amr/mathf.h"
#include "amr/trajectory.h"
#include "trajectory_priv.h"

/* Curvature and its slope at u along piece p (the slope of the half u is
 * in; at the peak, the first half's). */
void amr_traj_piece_curvature(const amr_piece_t *p, float u, float *k, float *dk)
{
    if (p->kind == AMR_PIECE_LINE) {
        *k = 0.0f;
        *dk = 0.0f;
        return;
    }
    float lh = 0.5f * p->length;
    if (u <= lh) {
        *k = p->curvature * (u > 0.0f ? u : 0.0f) / lh;
        *dk = p->curvature / lh;
    } else {
        float w = p->length - u;
        *k = p->curvature * (w > 0.0f ? w : 0.0f) / lh;
        *dk = -p->curvature / lh;
    }
}

/* Curvature and slope at arc length s, on the side of s towards s + dir
 * (dir > 0: the piece or half after s; otherwise the one before). */
static void curvature_at(const amr_traj_t *tr, float s, float dir, float *k, float *dk)
{
    if (tr->n_pieces == 0u) {
        *k = *dk = 0.0f;
        return;
    }
    float probe = s + (dir > 0.0f ? 1e-6f : -1e-6f) * (1.0f + fabsf(s));
    const amr_piece_t *p = &tr->piece[amr_traj_piece_at(tr, probe)];
    float dk_side;
    float u = probe - p->s0;
    amr_traj_piece_curvature(p, u, k, &dk_side);
    *dk = dk_side;
    /* the curvature itself is continuous: take it at s exactly */
    float dummy;
    u = s - p->s0;
    if (u < 0.0f) u = 0.0f;
    if (u > p->length) u = p->length;
    amr_traj_piece_curvature(p, u, k, &dummy);
}

/* The largest |curvature| over [s_lo, s_hi]: at the ends of each piece's
 * part in it, and at a spiral's peak inside. */
static float max_curvature(const amr_traj_t *tr, float s_lo, float s_hi)
{
    float kmax = 0.0f;
    for (uint32_t i = tr->n_pieces > 0u ? amr_traj_piece_at(tr, s_lo) : 0u; i < tr->n_pieces; ++i) {
        const amr_piece_t *p = &tr->piece[i];
        if (p->s0 > s_hi) {
            break;
        }
        if (p->kind == AMR_PIECE_LINE || p->s0 + p->length < s_lo) {
            continue;
        }
        float a = s_lo - p->s0, b = s_hi - p->s0, k, dk;
        a = a > 0.0f ? a : 0.0f;
        b = b < p->length ? b : p->length;
        float lh = 0.5f * p->length;
        if (a <= lh && b >= lh) {
            k = fabsf(p->curvature);
        } else {
            float kb;
            amr_traj_piece_curvature(p, a, &k, &dk);
            amr_traj_piece_curvature(p, b, &kb, &dk);
            k = fabsf(k) > fabsf(kb) ? fabsf(k) : fabsf(kb);
        }
        kmax = k > kmax ? k : kmax;
    }
    return kmax;
}

/* The constraints of one knot interval as bounds on its acceleration u
 * linear in x = v^2 at its first knot: u >= lo_p + lo_q x, u <= up_p +
 * up_q x, and x <= xmax. */
#define LP_MAX 48u
typedef struct {
    uint32_t n_lo, n_up;
    float lo_p[LP_MAX], lo_q[LP_MAX], up_p[LP_MAX], up_q[LP_MAX];
    float xmax;
} lp_t;

/* c_lo <= A u + B x <= c_hi, with c_lo <= 0 <= c_hi (u = x = 0 always
 * feasible). */
static void lp_add(lp_t *lp, float A, float B, float c_lo, float c_hi)
{
    if (fabsf(A) < 1e-9f) {
        if (B > 0.0f && c_hi / B < lp->xmax) lp->xmax = c_hi / B;
        if (B < 0.0f && c_lo / B < lp->xmax) lp->xmax = c_lo / B;
        return;
    }
    if (lp->n_lo >= LP_MAX || lp->n_up >= LP_MAX) {
        return; /* not reached: lp_interval adds at most LP_MAX of each */
    }
    float hi = (A > 0.0f ? c_hi : c_lo) / A, lo = (A > 0.0f ? c_lo : c_hi) / A;
    lp->up_p[lp->n_up] = hi;
    lp->up_q[lp->n_up++] = -B / A;
    lp->lo_p[lp->n_lo] = lo;
    lp->lo_q[lp->n_lo++] = -B / A;
}

/* At a point of curvature k and slope dk whose x is x_first + e 2 ds u
 * (e = 0: the interval's first knot, 1: its last, between: a point
 * inside, x being linear in s): the angular
 * acceleration dk x + k u and the wheel torques (Eqs. 25-30: tau =
 * (r M u +- (2 r / L) I alpha) / 2) within their limits. */
static void lp_point(lp_t *lp, const amr_traj_limits_t *lim, float k, float dk, float e, float ds)
{
    float A = k + e * 2.0f * ds * dk, B = dk;
    lp_add(lp, A, B, -lim->alpha_max, lim->alpha_max);
    float rm = lim->r * lim->M, ki = 2.0f * lim->r / lim->L * lim->I;
    float t2 = 2.0f * lim->torque_max;
    lp_add(lp, rm + ki * A, ki * B, -t2, t2);
    lp_add(lp, rm - ki * A, -ki * B, -t2, t2);
}

/* Where the curvature's slope changes inside (s_a, s_b): the pieces'
 * starts and the spirals' peaks; at most `cap` of them, in order; returns
 * how many there are (more than cap: the caller bounds the rest). */
static uint32_t slope_changes(const amr_traj_t *tr, float s_a, float s_b, float *at, uint32_t cap)
{
    uint32_t n = 0;
    for (uint32_t i = tr->n_pieces > 0u ? amr_traj_piece_at(tr, s_a) : 0u; i < tr->n_pieces; ++i) {
        const amr_piece_t *p = &tr->piece[i];
        const float pts[2] = {p->s0, p->s0 + 0.5f * p->length};
        for (unsigned j = 0; j < (p->kind == AMR_PIECE_SPIRAL ? 2u : 1u); ++j) {
            if (pts[j] > s_a && pts[j] < s_b) {
                if (n < cap) at[n] = pts[j];
                ++n;
            }
        }
        if (p->s0 > s_b) {
            break;
        }
    }
    return n;
}

/* The curvature and its slope at the fraction frac of the knot interval
 * [s_knot, s_next]: linear between its values at the interval's ends and at the
 * slope changes inside (exact for these pieces), so that it is as smooth
 * in u as u itself is precise: near s = 50 m a float arc length resolves
 * only 4e-6 m, which sampled at 1 kHz would make the turn rate jitter
 * (k(s_knot + u) rounds s_knot + u); here only the nodes round, each
 * computed the same way by both intervals that share it. */
void amr_traj_interval_curvature(const amr_traj_t *tr, float s_knot, float s_next, float frac,
                               float *k, float *dk)
{
    float at[5], k0, k1, slope;
    const float ds = s_next - s_knot, u = frac * ds; /* frac 1: exactly the next node */
    uint32_t n = slope_changes(tr, s_knot, s_next, at, 5u);
    if (n > 5u) {
        curvature_at(tr, s_knot + u, 1.0f, k, dk);
        return;
    }
    curvature_at(tr, s_knot, 1.0f, &k0, &slope);
    float u0 = 0.0f;
    for (uint32_t j = 0; j <= n; ++j) {
        float u1 = j < n ? at[j] - s_knot : ds;
        if (j < n) {
            curvature_at(tr, at[j], 1.0f, &k1, &slope);
        } else {
            curvature_at(tr, s_next, -1.0f, &k1, &slope);
        }
        if (u <= u1 || j == n) {
            float span = u1 - u0;
            if (span > 1e-9f) {
                *dk = (k1 - k0) / span;
                *k = k0 + *dk * (u - u0);
            } else {
                *k = k1;
                *dk = slope;
            }
            return;
        }
        u0 = u1;
        k0 = k1;
    }
}

/* The constraints of the interval [s_a, s_a + ds] reaching x_hi_next at
 * its end: |u| <= a_max, 0 <= x + 2 ds u <= x_hi_next, x <= x_cap, and at
 * each end and slope change (lp_point). On each stretch between them the
 * slope is constant and x = v^2 linear in s (constant u), so the angular
 * acceleration and the torques are linear in s there: their extremes are
 * at the stretch's ends. With more slope changes than
 * kept, the curvature's and the slope's ranges over the interval bound
 * every point (conservative). */
static void lp_interval(const amr_traj_t *tr, float s_a, float ds, float x_cap, float x_hi_next,
                        lp_t *lp)
{
    const amr_traj_limits_t *lim = &tr->lim;
    lp->n_lo = lp->n_up = 0;
    lp->xmax = x_cap;
    lp_add(lp, 1.0f, 0.0f, -lim->a_max, lim->a_max);
    lp_add(lp, 2.0f * ds, 1.0f, 0.0f, x_hi_next);
    float s_b = s_a + ds, at[5], k, dk;
    uint32_t n = slope_changes(tr, s_a, s_b, at, 5u);
    if (n > 5u) {
        float kmax = max_curvature(tr, s_a, s_b), dkmax = 0.0f;
        for (uint32_t i = amr_traj_piece_at(tr, s_a); i < tr->n_pieces && tr->piece[i].s0 <= s_b; ++i) {
            if (tr->piece[i].kind == AMR_PIECE_SPIRAL) {
                float d = fabsf(tr->piece[i].curvature) / (0.5f * tr->piece[i].length);
                dkmax = d > dkmax ? d : dkmax;
            }
        }
        for (unsigned c = 0; c < 8u; ++c) {
            lp_point(lp, lim, (c & 1u) ? kmax : -kmax, (c & 2u) ? dkmax : -dkmax,
                     (c & 4u) ? 1.0f : 0.0f, ds);
        }
        return;
    }
    curvature_at(tr, s_a, 1.0f, &k, &dk);
    lp_point(lp, lim, k, dk, 0.0f, ds);
    for (uint32_t j = 0; j < n; ++j) {
        float e = (at[j] - s_a) / ds; /* x there is x + 2 (e ds) u, exactly */
        for (unsigned side = 0; side < 2u; ++side) {
            curvature_at(tr, at[j], side ? 1.0f : -1.0f, &k, &dk);
            lp_point(lp, lim, k, dk, e, ds);
        }
    }
    curvature_at(tr, s_b, -1.0f, &k, &dk);
    lp_point(lp, lim, k, dk, 1.0f, ds);
}

/* The largest x of the interval's feasible set: it contains x = 0, and
 * it is where every lower bound is below every upper one. */
static float lp_max_x(const lp_t *lp)
{
    float hi = lp->xmax;
    for (uint32_t j = 0; j < lp->n_lo; ++j) {
        for (uint32_t k = 0; k < lp->n_up; ++k) {
            float dq = lp->lo_q[j] - lp->up_q[k];
            if (dq > 0.0f) {
                float lim = (lp->up_p[k] - lp->lo_p[j]) / dq;
                hi = lim < hi ? lim : hi;
            }
        }
    }
    return hi > 0.0f ? hi : 0.0f;
}

/* The feasible accelerations at x: [*lo, *hi] (the largest lower bound,
 * the smallest upper one). */
static void lp_u_range(const lp_t *lp, float x, float *lo, float *hi)
{
    float up = 1e30f, dn = -1e30f;
    for (uint32_t k = 0; k < lp->n_up; ++k) {
        float u = lp->up_p[k] + lp->up_q[k] * x;
        up = u < up ? u : up;
    }
    for (uint32_t j = 0; j < lp->n_lo; ++j) {
        float u = lp->lo_p[j] + lp->lo_q[j] * x;
        dn = u > dn ? u : dn;
    }
    *lo = dn;
    *hi = up;
}

/* The largest feasible acceleration at x (at least the smallest). */
static float lp_max_u(const lp_t *lp, float x)
{
    float lo, hi;
    lp_u_range(lp, x, &lo, &hi);
    return hi > lo ? hi : lo;
}

/* The turn in place's angular acceleration: alpha_max, or less where the
 * wheels' torque (Eqs. 28-30 at u = 0: r I alpha / L) would pass its limit. */
float amr_traj_turn_alpha(const amr_traj_limits_t *lim)
{
    float a_tau = lim->torque_max * lim->L / (lim->r * lim->I);
    return a_tau < lim->alpha_max ? a_tau : lim->alpha_max;
}

/* Duration of a turn in place by |dth| under the wheel limit, w_max and
 * amr_traj_turn_alpha (bang-bang, or trapezoidal when the rate is capped). */
float amr_traj_turn_time(const amr_traj_limits_t *lim, float dth, float *w_peak)
{
    float a = fabsf(dth), alpha = amr_traj_turn_alpha(lim);
    float wmax = 2.0f * lim->wheel_max / lim->L;
    if (lim->w_max < wmax) wmax = lim->w_max;
    float wp = sqrtf(a * alpha);
    if (wp <= wmax) {
        *w_peak = wp;
        return 2.0f * wp / alpha;
    }
    *w_peak = wmax;
    return a / wmax + wmax / alpha;
}

/* The speed profile of one leg (knots lg->knot0 ..): x_cap at each knot
 * from the curvature within one knot (curvature_speed) and the sample
 * check's caps; then TOPP-RA's passes: backward, the largest x from which
 * the leg can still stop at its end (stored in v); forward from rest, the
 * largest feasible acceleration that stays within it. */
void amr_traj_leg_profile(amr_traj_t *tr, const amr_leg_t *lg)
{
    const uint32_t nk = lg->n_knots;
    float *v = &tr->v[lg->knot0];
    const uint16_t *cap = &tr->cap[lg->knot0];
    lp_t lp;
    for (uint32_t i = 0; i < nk; ++i) { /* x caps, kept in t for now */
        float s = lg->s_begin + lg->ds * (float)i;
        float vc = amr_traj_curvature_speed(&tr->lim, max_curvature(tr, s - lg->ds, s + lg->ds));
        float vcap = tr->lim.v_max * (float)cap[i] / 65535.0f;
        if (cap[i] != 0u && vcap < vc) vc = vcap;
        tr->t[lg->knot0 + i] = vc * vc;
    }
    v[nk - 1] = 0.0f;
    for (uint32_t i = nk - 1; i-- > 0;) {
        float s = lg->s_begin + lg->ds * (float)i;
        lp_interval(tr, s, lg->ds, tr->t[lg->knot0 + i], v[i + 1], &lp);
        v[i] = lp_max_x(&lp);
    }
    float x = 0.0f;
    for (uint32_t i = 0; i + 1 < nk; ++i) {
        float s = lg->s_begin + lg->ds * (float)i;
        float x_next_hi = v[i + 1];
        lp_interval(tr, s, lg->ds, tr->t[lg->knot0 + i], x_next_hi, &lp);
        float xn = x + 2.0f * lg->ds * lp_max_u(&lp, x);
        xn = xn < x_next_hi ? xn : x_next_hi;
        v[i] = sqrtf(x);
        x = xn > 0.0f ? xn : 0.0f;
    }
    v[nk - 1] = 0.0f;
}

void amr_traj_accel_range(const amr_traj_t *tr, float s, float v, float *lo, float *hi)
{
    lp_t lp;
    lp.n_lo = lp.n_up = 0;
    lp.xmax = 1e30f;
    lp_add(&lp, 1.0f, 0.0f, -tr->lim.a_max, tr->lim.a_max);
    for (unsigned side = 0; side < 2u; ++side) {
        float k, dk;
        curvature_at(tr, s, side ? 1.0f : -1.0f, &k, &dk);
        lp_point(&lp, &tr->lim, k, dk, 0.0f, 0.0f);
    }
    lp_u_range(&lp, v * v, lo, hi);
}
