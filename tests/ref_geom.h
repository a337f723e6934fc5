/* Independent double-precision geometric reference for the tests: visits
 * every occupied cell (no candidate band) and measures segment-to-square
 * distance as the minimum of segment-to-edge distances, a different
 * formulation from the checker's vertex/box one. */
#ifndef AMR_REF_GEOM_H
#define AMR_REF_GEOM_H

#include <math.h>

#include "amr/map.h"

static inline double seg_seg_d(double ax, double ay, double bx, double by, double cx, double cy,
                        double dx, double dy);

static inline double pt_seg_d(double px, double py, double ax, double ay, double bx, double by)
{
    double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy, t = 0.0;
    if (l2 > 0) {
        t = ((px - ax) * ux + (py - ay) * uy) / l2;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
    }
    double ex = ax + t * ux - px, ey = ay + t * uy - py;
    return sqrt(ex * ex + ey * ey);
}

static inline double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

static inline int segs_intersect(double ax, double ay, double bx, double by, double cx, double cy,
                          double dx, double dy)
{
    double d1 = cross(bx - ax, by - ay, cx - ax, cy - ay);
    double d2 = cross(bx - ax, by - ay, dx - ax, dy - ay);
    double d3 = cross(dx - cx, dy - cy, ax - cx, ay - cy);
    double d4 = cross(dx - cx, dy - cy, bx - cx, by - cy);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

static inline double seg_seg_d(double ax, double ay, double bx, double by, double cx, double cy,
                        double dx, double dy)
{
    if (segs_intersect(ax, ay, bx, by, cx, cy, dx, dy)) return 0.0;
    double m = pt_seg_d(ax, ay, cx, cy, dx, dy);
    m = fmin(m, pt_seg_d(bx, by, cx, cy, dx, dy));
    m = fmin(m, pt_seg_d(cx, cy, ax, ay, bx, by));
    m = fmin(m, pt_seg_d(dx, dy, ax, ay, bx, by));
    return m;
}

/* Distance from a segment to a closed square (0 if it touches or enters). */
static inline double ref_seg_square(double ax, double ay, double bx, double by, double x0, double y0,
                             double s)
{
    if (ax >= x0 && ax <= x0 + s && ay >= y0 && ay <= y0 + s) return 0.0;
    double xs[5] = {x0, x0 + s, x0 + s, x0, x0};
    double ys[5] = {y0, y0, y0 + s, y0 + s, y0};
    double m = INFINITY;
    for (int k = 0; k < 4; ++k) m = fmin(m, seg_seg_d(ax, ay, bx, by, xs[k], ys[k], xs[k + 1], ys[k + 1]));
    return m;
}

/* Minimum clearance over all occupied cells (and the map boundary). */
static inline double ref_clearance(const amr_map_t *m, double ax, double ay, double bx, double by)
{
    double best = INFINITY;
    double ox = m->origin_x, oy = m->origin_y, r = m->resolution;
    for (int cy = 0; cy < m->height; ++cy)
        for (int cx = 0; cx < m->width; ++cx)
            if (amr_map_occupied(m, cx, cy))
                best = fmin(best, ref_seg_square(ax, ay, bx, by, ox + cx * r, oy + cy * r, r));
    return best;
}

static inline double ref_boundary(const amr_map_t *m, double ax, double ay, double bx, double by)
{
    double x0 = m->origin_x, y0 = m->origin_y;
    double x1 = x0 + m->width * (double)m->resolution, y1 = y0 + m->height * (double)m->resolution;
    double d = INFINITY;
    double px[2] = {ax, bx}, py[2] = {ay, by};
    for (int i = 0; i < 2; ++i) {
        d = fmin(d, fmin(fmin(px[i] - x0, x1 - px[i]), fmin(py[i] - y0, y1 - py[i])));
    }
    return d;
}

/* Depth of a segment inside the UNION of occupied squares (c = 0): scans
 * points along it (a reference only, never the checker); a point inside an
 * occupied cell is as deep as its distance to the nearest free square of
 * the 3 x 3 neighbourhood (res when there is none). */
static inline double ref_union_depth(const amr_map_t *m, double ax, double ay, double bx, double by)
{
    double best = 0.0, r = m->resolution;
    for (int i = 0; i <= 4000; ++i) {
        double t = i / 4000.0;
        double px = ax + t * (bx - ax) - m->origin_x, py = ay + t * (by - ay) - m->origin_y;
        int cx = (int)floor(px / r), cy = (int)floor(py / r);
        if (!amr_map_occupied(m, cx, cy)) continue;
        double d = r;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int nx = cx + dx, ny = cy + dy;
                if (nx < 0 || ny < 0 || nx >= m->width || ny >= m->height || amr_map_occupied(m, nx, ny)) continue;
                double ex = fmax(fmax(nx * r - px, px - (nx + 1) * r), 0.0);
                double ey = fmax(fmax(ny * r - py, py - (ny + 1) * r), 0.0);
                d = fmin(d, sqrt(ex * ex + ey * ey));
            }
        best = fmax(best, d);
    }
    return best;
}

/* Worst clearance of a polyline: min over segments of ref_clearance and
 * the border distance. */
static inline double ref_polyline_clearance(const amr_map_t *m, const float *xy, unsigned n)
{
    double best = INFINITY;
    for (unsigned i = 0; i + 1 < n; ++i) {
        best = fmin(best, ref_clearance(m, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]));
        best = fmin(best, ref_boundary(m, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]));
    }
    return best;
}

/* The symmetric Euler-spiral pair at a corner, in double and by a method
 * of its own (midpoint integration of the heading, n steps), for checking
 * trajectory.c's pieces: entered at (vx, vy) - d (cos h, sin h) on heading
 * h, turning by dth (signed), its tangent points d = r tan(|dth| / 2) from
 * the vertex (r the size of amr_traj_fillet_radius). Each half turns
 * |dth| / 2 over lh with d = lh (Fc + Fs tan(|dth| / 2)) (Fc, Fs: the
 * integrals over [0, 1] of cos and sin of (|dth| / 2) t^2, by Simpson);
 * writes lh and the peak curvature, and the n + 1 points (x[i], y[i]) at
 * arc lengths 2 lh i / n when x, y are not NULL. */
static inline void ref_spiral_pair(double vx, double vy, double h, double dth, double r, int n,
                                   double *lh_out, double *peak_out, double *x, double *y)
{
    double a = fabs(dth), fc = 0.0, fs = 0.0;
    const int N = 2000;
    for (int i = 0; i <= N; ++i) {
        double t = (double)i / N, w = (i == 0 || i == N) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        fc += w * cos(0.5 * a * t * t);
        fs += w * sin(0.5 * a * t * t);
    }
    fc /= 3.0 * N;
    fs /= 3.0 * N;
    double d = r * tan(0.5 * a), lh = d / (fc + fs * tan(0.5 * a)), K = a / lh;
    double sg = dth > 0.0 ? 1.0 : -1.0;
    *lh_out = lh;
    *peak_out = K;
    if (x == NULL || y == NULL) {
        return;
    }
    double px = vx - d * cos(h), py = vy - d * sin(h), step = 2.0 * lh / n;
    x[0] = px;
    y[0] = py;
    for (int i = 0; i < n; ++i) {
        double u = (i + 0.5) * step; /* the heading at the step's middle */
        double turned = u <= lh ? 0.5 * K * u * u / lh
                                : K * lh - 0.5 * K * (2.0 * lh - u) * (2.0 * lh - u) / lh;
        px += step * cos(h + sg * turned);
        py += step * sin(h + sg * turned);
        x[i + 1] = px;
        y[i + 1] = py;
    }
}

#endif
