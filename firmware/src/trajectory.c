/* Smooth timed reference through a planned polyline; see amr/trajectory.h. */
#include "amr/trajectory.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/mathf.h"

#define CHORD_ANGLE 0.15f /* rad per chord of the inscribed check polyline */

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

/* --- the spiral pair -------------------------------------------------- */

/* Gauss-Legendre, 6 nodes on [0, 1]: the integrals of cos and sin of a
 * heading quadratic in s over half a spiral (a turn of at most pi / 2) to
 * float precision. */
static const float GL_X[6] = {0.033765242898424f, 0.169395306766868f, 0.380690406958402f,
                              0.619309593041598f, 0.830604693233132f, 0.966234757101576f};
static const float GL_W[6] = {0.085662246189585f, 0.180380786524069f, 0.233956967286346f,
                              0.233956967286346f, 0.180380786524069f, 0.085662246189585f};

/* Heading gained from a spiral's start at u along it (peak curvature K,
 * half length lh). */
static float spiral_turned(float K, float lh, float u)
{
    if (u <= lh) {
        return 0.5f * K * u * u / lh;
    }
    float w = 2.0f * lh - u;
    w = w > 0.0f ? w : 0.0f;
    return K * lh - 0.5f * K * w * w / lh;
}

/* The displacement over [u0, u1] of the spiral starting on heading h0
 * (both ends within one half: the heading is quadratic there). */
static void spiral_move(float h0, float K, float lh, float u0, float u1, float *dx, float *dy)
{
    float sx = 0.0f, sy = 0.0f, du = u1 - u0;
    for (unsigned i = 0; i < 6u; ++i) {
        float h = h0 + spiral_turned(K, lh, u0 + du * GL_X[i]);
        sx += GL_W[i] * amr_cosf(h);
        sy += GL_W[i] * amr_sinf(h);
    }
    *dx = sx * du;
    *dy = sy * du;
}

/* The point at u along the spiral (x0, y0, h0, K, lh). */
static void spiral_at(float x0, float y0, float h0, float K, float lh, float u, float *x, float *y)
{
    float dx, dy;
    float a = u < lh ? u : lh;
    spiral_move(h0, K, lh, 0.0f, a, &dx, &dy);
    *x = x0 + dx;
    *y = y0 + dy;
    if (u > lh) {
        spiral_move(h0, K, lh, lh, u, &dx, &dy);
        *x += dx;
        *y += dy;
    }
}

/* Tangent length over half length of the symmetric pair turning by
 * a = |dth|: d = lh (Fc + Fs tan(a / 2)), Fc, Fs the integrals over
 * [0, 1] of cos and sin of (a / 2) t^2 (the end of the first half, in
 * units of lh, in the frame of the entry line). */
static float spiral_tangent_ratio(float a)
{
    float dx, dy;
    spiral_move(0.0f, a, 1.0f, 0.0f, 1.0f, &dx, &dy); /* K lh = a: K = a, lh = 1 */
    return dx + dy * amr_sinf(0.5f * a) / amr_cosf(0.5f * a);
}

float amr_traj_spiral_peak(float dth, float r)
{
    float a = fabsf(dth);
    if (!(a > 0.0f) || !(a < AMR_PI_F) || !(r > 0.0f)) {
        return 0.0f;
    }
    float d = r * amr_sinf(0.5f * a) / amr_cosf(0.5f * a);
    float lh = d / spiral_tangent_ratio(a);
    return a / lh; /* the pair turns by K lh */
}

/* The largest speed a curvature k allows: v_max, each wheel's speed
 * v (1 + |k| L / 2) <= wheel_max, and |k| v <= w_max. */
static float curvature_speed(const amr_traj_limits_t *lim, float k)
{
    k = fabsf(k);
    float v = lim->wheel_max / (1.0f + 0.5f * k * lim->L);
    if (v > lim->v_max) v = lim->v_max;
    if (k * v > lim->w_max) v = lim->w_max / k;
    return v;
}

/* (1 - cos(k h / 2)) / k: how far a curve of curvature at most k departs
 * from the chord of an arc length h of it. */
static float sagitta(float k, float h)
{
    float ang = 0.5f * k * h;
    if (ang > 0.5f * AMR_PI_F) ang = 0.5f * AMR_PI_F;
    return k > 0.0f ? (1.0f - amr_cosf(ang)) / k : 0.0f;
}

/* Is the spiral pair of size r at corner (vx, vy) (entered along
 * (ux, uy) on heading h_in, turning by dth) free at clearance c, and so
 * are the chords of one period the robot drives along it? Its inscribed
 * polyline (an even number of chords, one vertex at the peak) is checked
 * at c + the chords' sagitta bound + the driven chords' own. */
static bool spiral_free(const amr_map_t *map, float c, float vx, float vy, float ux, float uy,
                        float h_in, float dth, float r, const amr_traj_limits_t *lim)
{
    float a = fabsf(dth);
    float d = r * amr_sinf(0.5f * a) / amr_cosf(0.5f * a);
    float lh = d / spiral_tangent_ratio(a);
    float K = a / lh;
    uint32_t m = 2u * ((uint32_t)(a / CHORD_ANGLE) / 2u + 1u);
    float h = 2.0f * lh / (float)m;
    float v_peak = curvature_speed(lim, K);
    float sag = sagitta(K, h) + sagitta(K, v_peak * lim->ts);
    float Ks = dth > 0.0f ? K : -K;
    float px = vx - d * ux, py = vy - d * uy;
    for (uint32_t k = 0; k < m; ++k) {
        float dx, dy;
        spiral_move(h_in, Ks, lh, h * (float)k, h * (float)(k + 1u), &dx, &dy);
        if (!amr_segment_free(map, px, py, px + dx, py + dy, c + sag)) {
            return false;
        }
        px += dx;
        py += dy;
    }
    return true;
}

/* Bisection steps after the halving search found a free size. */
#define FILLET_BISECTIONS 6u

float amr_traj_fillet_radius(const amr_map_t *map, float c, float vx, float vy, float h_in,
                             float dth, float r0, const amr_traj_limits_t *lim)
{
    float ux = amr_cosf(h_in), uy = amr_sinf(h_in);
    float a = fabsf(dth);
    if (!(amr_traj_spiral_peak(dth, 1.0f) > 0.0f)) {
        return 0.0f;
    }
    /* the size whose half length is AMR_TRAJ_MIN_SPIRAL (lh is
     * proportional to the size) */
    float r_min = AMR_TRAJ_MIN_SPIRAL * spiral_tangent_ratio(a) * amr_cosf(0.5f * a) /
                  amr_sinf(0.5f * a);
    if (r_min < AMR_TRAJ_MIN_FILLET) r_min = AMR_TRAJ_MIN_FILLET;
    for (float r = r0; r >= r_min; r *= 0.5f) {
        if (!spiral_free(map, c, vx, vy, ux, uy, h_in, dth, r, lim)) {
            continue;
        }
        /* Between this size and the blocked one twice as large, the
         * largest free one a few bisection steps find: a corner the path
         * wraps at its clearance takes the curve of that clearance. */
        float lo = r, hi = 2.0f * r;
        for (unsigned k = 0; r < r0 && k < FILLET_BISECTIONS; ++k) {
            float mid = 0.5f * (lo + hi);
            if (spiral_free(map, c, vx, vy, ux, uy, h_in, dth, mid, lim)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return lo;
    }
    return 0.0f;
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

/* Curvature and its slope at u along piece p (the slope of the half u is
 * in; at the peak, the first half's). */
static void piece_curvature(const amr_piece_t *p, float u, float *k, float *dk)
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

static uint32_t piece_at(const amr_traj_t *tr, float s);

/* Curvature and slope at arc length s, on the side of s towards s + dir
 * (dir > 0: the piece or half after s; otherwise the one before). */
static void curvature_at(const amr_traj_t *tr, float s, float dir, float *k, float *dk)
{
    if (tr->n_pieces == 0u) {
        *k = *dk = 0.0f;
        return;
    }
    float probe = s + (dir > 0.0f ? 1e-6f : -1e-6f) * (1.0f + fabsf(s));
    const amr_piece_t *p = &tr->piece[piece_at(tr, probe)];
    float dk_side;
    float u = probe - p->s0;
    piece_curvature(p, u, k, &dk_side);
    *dk = dk_side;
    /* the curvature itself is continuous: take it at s exactly */
    float dummy;
    u = s - p->s0;
    if (u < 0.0f) u = 0.0f;
    if (u > p->length) u = p->length;
    piece_curvature(p, u, k, &dummy);
}

/* The largest |curvature| over [s_lo, s_hi]: at the ends of each piece's
 * part in it, and at a spiral's peak inside. */
static float max_curvature(const amr_traj_t *tr, float s_lo, float s_hi)
{
    float kmax = 0.0f;
    for (uint32_t i = tr->n_pieces > 0u ? piece_at(tr, s_lo) : 0u; i < tr->n_pieces; ++i) {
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
            piece_curvature(p, a, &k, &dk);
            piece_curvature(p, b, &kb, &dk);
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
    for (uint32_t i = tr->n_pieces > 0u ? piece_at(tr, s_a) : 0u; i < tr->n_pieces; ++i) {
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
static void interval_curvature(const amr_traj_t *tr, float s_knot, float s_next, float frac,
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
        for (uint32_t i = piece_at(tr, s_a); i < tr->n_pieces && tr->piece[i].s0 <= s_b; ++i) {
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

/* The largest feasible acceleration at x (at least the smallest). */
static float lp_max_u(const lp_t *lp, float x)
{
    float up = 1e30f, lo = -1e30f;
    for (uint32_t k = 0; k < lp->n_up; ++k) {
        float u = lp->up_p[k] + lp->up_q[k] * x;
        up = u < up ? u : up;
    }
    for (uint32_t j = 0; j < lp->n_lo; ++j) {
        float u = lp->lo_p[j] + lp->lo_q[j] * x;
        lo = u > lo ? u : lo;
    }
    return up > lo ? up : lo;
}

/* The turn in place's angular acceleration: alpha_max, or less where the
 * wheels' torque (Eqs. 28-30 at u = 0: r I alpha / L) would pass its limit. */
static float turn_alpha(const amr_traj_limits_t *lim)
{
    float a_tau = lim->torque_max * lim->L / (lim->r * lim->I);
    return a_tau < lim->alpha_max ? a_tau : lim->alpha_max;
}

/* Duration of a turn in place by |dth| under the wheel limit, w_max and
 * turn_alpha (bang-bang, or trapezoidal when the rate is capped). */
static float turn_time(const amr_traj_limits_t *lim, float dth, float *w_peak)
{
    float a = fabsf(dth), alpha = turn_alpha(lim);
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
static void leg_profile(amr_traj_t *tr, const amr_leg_t *lg)
{
    const uint32_t nk = lg->n_knots;
    float *v = &tr->v[lg->knot0];
    const uint16_t *cap = &tr->cap[lg->knot0];
    lp_t lp;
    for (uint32_t i = 0; i < nk; ++i) { /* x caps, kept in t for now */
        float s = lg->s_begin + lg->ds * (float)i;
        float vc = curvature_speed(&tr->lim, max_curvature(tr, s - lg->ds, s + lg->ds));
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
        leg_profile(tr, lg);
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
        lg->turn_duration = turn[k] != 0.0f ? turn_time(lim, turn[k], &wp) : 0.0f;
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
 * shrunk until free (amr_traj_fillet_radius); a corner none fits stays
 * sharp. */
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

/* Caps the speed at half its present value at the knots within one knot
 * of the arc-length range [s_a, s_b] of a chord that collides. */
static void halve_speed_near(amr_traj_t *tr, float s_a, float s_b)
{
    for (uint32_t j = 0; j < tr->n_legs; ++j) {
        const amr_leg_t *lg = &tr->leg[j];
        for (uint32_t i = 0; i < lg->n_knots; ++i) {
            float s = lg->s_begin + lg->ds * (float)i;
            if (s >= s_a - lg->ds && s <= s_b + lg->ds) {
                float cur = tr->v[lg->knot0 + i];
                float half = 0.5f * (cur > 1e-3f ? cur : 1e-3f) / tr->lim.v_max * 65535.0f;
                tr->cap[lg->knot0 + i] = (uint16_t)(half < 1.0f ? 1.0f : half); /* rounded down */
            }
        }
    }
}

/* The timing, then the check of the chords the robot drives between the
 * samples at k ts: where one collides, the speed near it is halved and
 * the profile rebuilt, for at most 12 rounds (then AMR_ERR_NO_PATH). */
static amr_err_t time_and_check_chords(amr_traj_t *tr, const amr_map_t *map, float c,
                                       const legs_t *legs)
{
    const float ts = tr->lim.ts;
    amr_err_t err = build_profile(tr, legs->len, legs->turn, legs->n);
    /* The samples are recomputed from the curve (sin, cos), a few 1e-7 m
     * off a path that may touch the clearance exactly: check the chords
     * with DESIGN.md's float allowance (they stay within 1e-5 m of c). */
    const float c_chord = c > 8e-6f ? c - 8e-6f : 0.0f;
    for (uint32_t round = 0; err == AMR_OK; ++round) {
        bool clear = true;
        amr_traj_ref_t a, b;
        amr_traj_sample(tr, 0.0f, &a);
        for (uint32_t k = 1; !a.done; ++k) {
            amr_traj_sample(tr, (float)k * ts, &b);
            if (!amr_segment_free(map, a.x, a.y, b.x, b.y, c_chord)) {
                clear = false;
                halve_speed_near(tr, a.s, b.s);
            }
            a = b;
        }
        if (clear) {
            break;
        }
        if (round >= 12) {
            return AMR_ERR_NO_PATH;
        }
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
        !(lim->L > 0.0f) || !(lim->fillet_max >= 0.0f) || !(lim->ts > 0.0f)) {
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

static uint32_t piece_at(const amr_traj_t *tr, float s);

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
    const amr_piece_t *p = &tr->piece[piece_at(tr, s)];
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
    spiral_at(p->x0, p->y0, p->heading0, p->curvature, lh, u, x, y);
    *heading = amr_wrap_pi(p->heading0 + spiral_turned(p->curvature, lh, u));
    piece_curvature(p, u, curvature, &dk);
}

void amr_traj_sample(const amr_traj_t *tr, float t, amr_traj_ref_t *ref)
{
    memset(ref, 0, sizeof *ref);
    float k;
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
        bool last = j + 1 == tr->n_legs;
        if (t <= lg->t_end || last) {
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
            float acc = (v[hi] * v[hi] - v[lo] * v[lo]) / (2.0f * lg->ds);
            float s, vel;
            if (v[lo] + v[hi] > 1e-9f && dt > 0.0f) {
                /* constant acceleration, by the fraction of the interval's
                 * stored duration: continuous where two intervals meet
                 * although the knots' times are rounded floats */
                float phi = tau / dt, dv = v[hi] - v[lo];
                s = 2.0f * lg->ds * phi * (v[lo] + 0.5f * dv * phi) / (v[lo] + v[hi]);
                vel = v[lo] + dv * phi;
                acc = dv / dt;
            } else { /* 0 -> 0 over ds: triangle at a_max */
                float a = tr->lim.a_max, half = 0.5f * dt;
                s = tau <= half ? 0.5f * a * tau * tau : lg->ds - 0.5f * a * (dt - tau) * (dt - tau);
                vel = tau <= half ? a * tau : a * (dt - tau);
            }
            if (s > lg->ds) s = lg->ds;
            if (vel < 0.0f) vel = 0.0f; /* rounding at the end of a braking interval */
            ref->s = lg->s_begin + lg->ds * (float)lo + s;
            amr_traj_point(tr, ref->s, &ref->x, &ref->y, &ref->theta, &k);
            float dk = 0.0f;
            interval_curvature(tr, lg->s_begin + lg->ds * (float)lo,
                               lg->s_begin + lg->ds * (float)(lo + 1u), s / lg->ds, &k, &dk);
            ref->v = vel;
            ref->w = k * vel;
            ref->a = v[lo] + v[hi] > 1e-9f && dt > 0.0f
                         ? acc
                         : (tau <= 0.5f * dt ? tr->lim.a_max : -tr->lim.a_max);
            ref->kappa = k;
            ref->dkappa = dk;
            ref->alpha = dk * vel * vel + k * ref->a;
            return;
        }
        if (t < lg->t_end + lg->turn_duration) {
            /* turning in place at the leg's end */
            float send = lg->s_begin + lg->ds * (float)(lg->n_knots - 1);
            ref->s = send;
            amr_traj_point(tr, send - 1e-6f, &ref->x, &ref->y, &ref->theta, &k);
            float wp;
            float T = turn_time(&tr->lim, lg->turn_after, &wp);
            float tau = t - lg->t_end, a = turn_alpha(&tr->lim);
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
            return;
        }
    }
}

/* Index of the last piece with s0 <= s, or 0. */
static uint32_t piece_at(const amr_traj_t *tr, float s)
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

/* Nearest point of a spiral piece to (x, y): the nearest vertex of its
 * inscribed polyline (8 chords), then Newton on (P(u) - X) . T(u) = 0
 * (derivative 1 + k (P - X) . N); the ends as candidates too. */
static float spiral_distance(const amr_piece_t *p, float x, float y)
{
    const float lh = 0.5f * p->length, h = p->length / 8.0f;
    float px = p->x0, py = p->y0, best = amr_normf(x - px, y - py), u = 0.0f;
    for (unsigned k = 0; k < 8u; ++k) {
        float dx, dy;
        spiral_move(p->heading0, p->curvature, lh, h * (float)k, h * (float)(k + 1u), &dx, &dy);
        px += dx;
        py += dy;
        float d = amr_normf(x - px, y - py);
        if (d < best) {
            best = d;
            u = h * (float)(k + 1u);
        }
    }
    for (unsigned it = 0; it < 4u; ++it) {
        float qx, qy, k, dk;
        spiral_at(p->x0, p->y0, p->heading0, p->curvature, lh, u, &qx, &qy);
        float hd = p->heading0 + spiral_turned(p->curvature, lh, u);
        float tx = amr_cosf(hd), ty = amr_sinf(hd);
        piece_curvature(p, u, &k, &dk);
        float ex = qx - x, ey = qy - y;
        float f = ex * tx + ey * ty, df = 1.0f + k * (-ex * ty + ey * tx);
        float d = amr_normf(ex, ey);
        if (d < best) best = d;
        if (!(df > 0.1f)) {
            break; /* near a centre of curvature: keep the best found */
        }
        float un = u - f / df;
        un = un < 0.0f ? 0.0f : (un > p->length ? p->length : un);
        if (fabsf(un - u) < 1e-7f) {
            break;
        }
        u = un;
    }
    float qx, qy;
    spiral_at(p->x0, p->y0, p->heading0, p->curvature, lh, u, &qx, &qy);
    float d = amr_normf(qx - x, qy - y);
    return d < best ? d : best;
}

static float piece_distance(const amr_piece_t *p, float x, float y)
{
    if (p->kind == AMR_PIECE_LINE) {
        float ux = amr_cosf(p->heading0), uy = amr_sinf(p->heading0);
        float t = (x - p->x0) * ux + (y - p->y0) * uy;
        t = t < 0.0f ? 0.0f : (t > p->length ? p->length : t);
        return amr_normf(x - (p->x0 + t * ux), y - (p->y0 + t * uy));
    }
    return spiral_distance(p, x, y);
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
    return distance_over(tr, x, y, piece_at(tr, s_lo), piece_at(tr, s_hi));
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
    float x = v * v, up = 1e30f, dn = -1e30f;
    for (uint32_t k = 0; k < lp.n_up; ++k) {
        float u = lp.up_p[k] + lp.up_q[k] * x;
        up = u < up ? u : up;
    }
    for (uint32_t j = 0; j < lp.n_lo; ++j) {
        float u = lp.lo_p[j] + lp.lo_q[j] * x;
        dn = u > dn ? u : dn;
    }
    *lo = dn;
    *hi = up;
}
