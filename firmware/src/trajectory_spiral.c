/* Smooth timed reference: the spiral pairs at the corners (see
 * amr/trajectory.h): their points, the check of a corner's pair against
 * the map, the size search, and the distance to a pair. */
#include <math.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/trajectory.h"
#include "trajectory_priv.h"

#define CHORD_ANGLE 0.15f /* rad per chord of the inscribed check polyline */

/* Gauss-Legendre, 6 nodes on [0, 1]: the integrals of cos and sin of a
 * heading quadratic in s over half a spiral (a turn of at most pi / 2) to
 * float precision. */
static const float GL_X[6] = {0.033765242898424f, 0.169395306766868f, 0.380690406958402f,
                              0.619309593041598f, 0.830604693233132f, 0.966234757101576f};
static const float GL_W[6] = {0.085662246189585f, 0.180380786524069f, 0.233956967286346f,
                              0.233956967286346f, 0.180380786524069f, 0.085662246189585f};

/* Heading gained from a spiral's start at u along it (peak curvature K,
 * half length lh). */
float amr_traj_spiral_turned(float K, float lh, float u)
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
void amr_traj_spiral_move(float h0, float K, float lh, float u0, float u1, float *dx, float *dy)
{
    float sx = 0.0f, sy = 0.0f, du = u1 - u0;
    for (unsigned i = 0; i < 6u; ++i) {
        float h = h0 + amr_traj_spiral_turned(K, lh, u0 + du * GL_X[i]);
        sx += GL_W[i] * amr_cosf(h);
        sy += GL_W[i] * amr_sinf(h);
    }
    *dx = sx * du;
    *dy = sy * du;
}

/* The point at u along the spiral (x0, y0, h0, K, lh). */
void amr_traj_spiral_at(float x0, float y0, float h0, float K, float lh, float u, float *x, float *y)
{
    float dx, dy;
    float a = u < lh ? u : lh;
    amr_traj_spiral_move(h0, K, lh, 0.0f, a, &dx, &dy);
    *x = x0 + dx;
    *y = y0 + dy;
    if (u > lh) {
        amr_traj_spiral_move(h0, K, lh, lh, u, &dx, &dy);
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
    amr_traj_spiral_move(0.0f, a, 1.0f, 0.0f, 1.0f, &dx, &dy); /* K lh = a: K = a, lh = 1 */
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
float amr_traj_curvature_speed(const amr_traj_limits_t *lim, float k)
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
    float v_peak = amr_traj_curvature_speed(lim, K);
    float sag = sagitta(K, h) + sagitta(K, v_peak * lim->ts);
    float Ks = dth > 0.0f ? K : -K;
    float px = vx - d * ux, py = vy - d * uy;
    for (uint32_t k = 0; k < m; ++k) {
        float dx, dy;
        amr_traj_spiral_move(h_in, Ks, lh, h * (float)k, h * (float)(k + 1u), &dx, &dy);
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

/* Nearest point of a spiral piece to (x, y): the nearest vertex of its
 * inscribed polyline (4 chords), then Newton on (P(u) - X) . T(u) = 0
 * (derivative 1 + k (P - X) . N); the ends as candidates too. */
float amr_traj_spiral_distance(const amr_piece_t *p, float x, float y)
{
    /* the inscribed polyline's vertices, every quarter (the peak is one,
     * so each quarter lies within one half: amr_traj_spiral_move) */
    const float lh = 0.5f * p->length, h = 0.25f * p->length;
    float nx[5], ny[5];
    nx[0] = p->x0;
    ny[0] = p->y0;
    float best = amr_normf(x - nx[0], y - ny[0]), u = 0.0f;
    for (unsigned k = 0; k < 4u; ++k) {
        float dx, dy;
        amr_traj_spiral_move(p->heading0, p->curvature, lh, h * (float)k, h * (float)(k + 1u), &dx, &dy);
        nx[k + 1u] = nx[k] + dx;
        ny[k + 1u] = ny[k] + dy;
        float d = amr_normf(x - nx[k + 1u], y - ny[k + 1u]);
        if (d < best) {
            best = d;
            u = h * (float)(k + 1u);
        }
    }
    /* Newton from the nearest vertex, each point integrated from the
     * vertex below it */
    for (unsigned it = 0; it < 5u; ++it) {
        unsigned k = (unsigned)(u / h);
        k = k > 3u ? 3u : k;
        float qx, qy, kap, dk;
        amr_traj_spiral_move(p->heading0, p->curvature, lh, h * (float)k, u, &qx, &qy);
        qx += nx[k];
        qy += ny[k];
        float hd = p->heading0 + amr_traj_spiral_turned(p->curvature, lh, u);
        float tx = amr_cosf(hd), ty = amr_sinf(hd);
        amr_traj_piece_curvature(p, u, &kap, &dk);
        float ex = qx - x, ey = qy - y;
        float f = ex * tx + ey * ty, df = 1.0f + kap * (-ex * ty + ey * tx);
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
    return best;
}
