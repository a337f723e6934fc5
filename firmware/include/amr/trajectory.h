/* From a planned polyline to a smooth, timed reference (issues 4 and 15).
 *
 * Geometry: each corner of the polyline is replaced by a symmetric pair of
 * Euler spirals (clothoids) tangent to both segments: the curvature rises
 * linearly from 0 to its peak and falls back to 0, so it is continuous
 * along the whole curve (lines and spirals, a parametric curve, never
 * y(x)). Each spiral pair is checked against the map at the clearance: it
 * is free when the polyline inscribed in it is free at c + the sagitta
 * bound of its chords (a curve of curvature at most k departs from a chord
 * of arc length h by at most (1 - cos(k h / 2)) / k), which is
 * exact-conservative. A pair that collides is made smaller (and so
 * slower: the angular acceleration kappa' v^2 caps the speed at
 * sqrt(alpha_max / kappa')); one that cannot be made free leaves a sharp
 * corner, where the robot stops and turns in place.
 *
 * Timing: a time-optimal speed profile over arc length under every limit
 * of the robot (docs/equations.md, "Speed profile"): speed v_max,
 * tangential acceleration a_max, angular speed w_max, angular acceleration
 * alpha_max (w' = kappa' v^2 + kappa a), each wheel's speed
 * (v (1 + |kappa| L / 2) <= wheel_max) and each wheel's torque (Eqs.
 * 25-30 with the body's r, M, I). The reachability analysis of TOPP-RA
 * (Pham and Pham 2018) on the knots of each leg: a backward pass of the
 * largest controllable x = v^2 at each knot, then a forward pass of the
 * largest feasible acceleration, with the constraints of each knot
 * interval applied at both its ends and at every point inside where the
 * curvature's slope changes (exact for these pieces: there the angular
 * acceleration and the torques are linear in s). Zero at the start, the
 * goal and every sharp corner; turns in place under the wheel speed,
 * w_max, alpha_max and the torque limit. amr_traj_sample evaluates the
 * reference at any time.
 *
 * The robot drives straight chords between the samples at k Ts (Eqs. 3-5),
 * which near a tight corner can cut inside the curve. After timing, every
 * chord between consecutive samples is checked at the clearance; where one
 * collides the speed near it is halved and the profile rebuilt, until all
 * chords are free; AMR_ERR_NO_PATH if 12 rounds do not suffice. */
#ifndef AMR_TRAJECTORY_H
#define AMR_TRAJECTORY_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/err.h"
#include "amr/kinematics.h"
#include "amr/map.h"

/* AMR_TRAJ_MAX_POINTS and AMR_TRAJ_MAX_KNOTS (samples of the velocity
 * profile): amr/config.h */
#define AMR_TRAJ_MAX_PIECES (2 * AMR_TRAJ_MAX_POINTS)

typedef struct {
    float v_max;      /* m/s, platform */
    float a_max;      /* m/s^2, platform */
    float wheel_max;  /* m/s, each wheel */
    float alpha_max;  /* rad/s^2, turning in place */
    float fillet_max; /* m, largest fillet radius tried */
    float L;          /* wheel base, m */
    float ts;         /* control period, s: the plant drives straight chords
                         between samples, so curves keep their sagitta too */
    float w_max;      /* rad/s, platform angular speed */
    float torque_max; /* N m, each wheel (Eqs. 25-30) */
    float r, M, I;    /* the body for the torques: wheel radius m, mass kg,
                         moment of inertia kg m^2 */
} amr_traj_limits_t;

/* v_max 0.4, a_max 0.5, wheel_max 0.6, alpha_max 2, fillet_max 0.6, L 0.25,
 * ts AMR_CONTROL_PERIOD_S (0.2), w_max 4.8 (= 2 wheel_max / L), torque_max
 * 1.0, and the paper's body r 0.035, M 1.13, I 0.36. */
void amr_traj_limits_default(amr_traj_limits_t *lim);

/* Below this chord (m) between two samples a period's straight move is
 * driven on the reference's heading: its direction is ill-conditioned
 * (a lateral offset e turns it by e / d). The deadbeat tracker does so
 * (AMR_TRACKER_SHORT_CHORD), and the build's check of the periods' commands
 * reads them the same way. */
#define AMR_TRAJ_SHORT_CHORD 5e-3f

/* Below this size (m, see amr_traj_fillet_radius) a corner stays sharp. */
#define AMR_TRAJ_MIN_FILLET 0.005f
/* Nor is a spiral pair made whose half length would be below this (m):
 * through one so short the angular acceleration kappa' v^2 (kappa' =
 * |dth| / lh^2) allows only a crawl, which takes as long as stopping and
 * turning in place (2 sqrt(|dth| / alpha_max) either way) and would sit
 * inside one interval of the profile's knots. */
#define AMR_TRAJ_MIN_SPIRAL 0.03f

/* The size amr_traj_build gives the corner (vx, vy) entered on heading
 * h_in and turning by dth (signed, nonzero), as the radius r of the
 * circular fillet with the same tangent points (the spiral pair leaves
 * each segment r tan(|dth| / 2) from the vertex; its peak curvature is
 * amr_traj_spiral_peak(dth, r)): r0 (the largest the neighbouring segments
 * allow) halved, then bisected, until the spiral pair, and the chords of
 * one period the robot drives along it at its speed limit (lim's
 * wheel_max, w_max, L, v_max, ts), are free at clearance c; 0 (a sharp
 * corner) when none of at least AMR_TRAJ_MIN_FILLET, and of half length at
 * least AMR_TRAJ_MIN_SPIRAL, is. The planner's
 * energy term (objective.c)
 * asks the same question so that it sees the corner the trajectory will
 * drive. */
float amr_traj_fillet_radius(const amr_map_t *map, float c, float vx, float vy, float h_in,
                             float dth, float r0, const amr_traj_limits_t *lim);

/* The peak curvature (1/m, > 0) of the symmetric spiral pair turning by
 * |dth| (0 < |dth| < pi) whose tangent points are r tan(|dth| / 2) from
 * the vertex; 0 for a size or turn out of range. */
float amr_traj_spiral_peak(float dth, float r);

/* LINE: a straight segment. SPIRAL: a symmetric pair of Euler spirals:
 * over its first half (length / 2) the curvature rises linearly from 0 to
 * `curvature`, over the second it falls back to 0; it turns by
 * curvature * length / 2. */
typedef enum { AMR_PIECE_LINE = 0, AMR_PIECE_SPIRAL = 1 } amr_piece_kind_t;

typedef struct {
    amr_piece_kind_t kind;
    float x0, y0;     /* start point */
    float heading0;   /* heading at the start (rad) */
    float length;     /* arc length */
    float curvature;  /* peak curvature, signed, CCW positive (SPIRAL); 0 for LINE */
    float s0;         /* arc length at the piece's start */
} amr_piece_t;

/* A leg runs from one stop to the next (start, sharp corners, goal); its
 * knots are uniform in arc length and its speed is 0 at both ends. After
 * each leg but the last the robot turns in place by turn_after. */
typedef struct {
    uint32_t knot0, n_knots;
    float s_begin, ds;
    float t_begin, t_end;     /* of the motion along the leg */
    float turn_after;         /* rad */
    float turn_duration;      /* s */
} amr_leg_t;

typedef struct {
    amr_piece_t piece[AMR_TRAJ_MAX_PIECES];
    amr_leg_t leg[AMR_TRAJ_MAX_POINTS - 1];
    uint32_t n_legs;
    uint32_t n_pieces;
    float length;                       /* total arc length, m */
    uint32_t n_knots;
    float v[AMR_TRAJ_MAX_KNOTS];        /* speed at each knot of each leg */
    float t[AMR_TRAJ_MAX_KNOTS];        /* time at each knot, turns included */
    uint16_t cap[AMR_TRAJ_MAX_KNOTS];   /* extra speed caps from the sample check,
                                           in v_max / 65535 (0: none) */
    uint32_t slowdowns;                 /* rounds of the sample check that slowed down */
    float duration;                     /* s */
    uint32_t sharp_corners;             /* corners left unsmoothed */
    amr_traj_limits_t lim;
} amr_traj_t;

typedef struct {
    float x, y, theta;  /* reference pose */
    float v, w;         /* reference platform speed and turn rate */
    float s;            /* arc length reached */
    bool done;          /* t >= duration */
    float a;            /* tangential acceleration dv/dt, m/s^2 */
    float alpha;        /* angular acceleration dw/dt, rad/s^2 */
    float kappa;        /* curvature at s, 1/m (0 turning in place) */
    float dkappa;       /* its slope d kappa / ds, 1/m^2 */
} amr_traj_ref_t;

/* Builds the trajectory through xy[0..2n) (n >= 2 points, as the planner
 * returns them), checked against map at clearance c. */
amr_err_t amr_traj_build(amr_traj_t *tr, const amr_map_t *map, float c, const float *xy,
                         uint32_t n, const amr_traj_limits_t *lim);

/* The reference at time t (clamped to [0, duration]). */
void amr_traj_sample(const amr_traj_t *tr, float t, amr_traj_ref_t *ref);

/* The range [*lo, *hi] of tangential accelerations (m/s^2) that keep
 * every limit of tr->lim (a_max, alpha_max, each wheel's torque) at arc
 * length s moving at speed v >= 0, on either side of s where the
 * curvature's slope changes there; lo <= 0 <= hi while the speed is within
 * the profile's. For braking and resuming along the path (a governor of
 * the path speed). */
void amr_traj_accel_range(const amr_traj_t *tr, float s, float v, float *lo, float *hi);

/* Point, heading and curvature at arc length s. */
void amr_traj_point(const amr_traj_t *tr, float s, float *x, float *y, float *heading,
                    float *curvature);

/* Distance from (x, y) to the trajectory's curve (lines exactly; spirals
 * by their nearest point, Newton-refined from an inscribed polyline: to
 * well under 1e-5 m). */
float amr_traj_distance(const amr_traj_t *tr, float x, float y);

/* The same over the part of the curve whose arc length overlaps
 * [s_lo, s_hi] (the pieces that reach into it): the cross-track error near
 * where the reference is, at the cost of a few pieces. Never smaller than
 * amr_traj_distance. */
float amr_traj_distance_near(const amr_traj_t *tr, float x, float y, float s_lo, float s_hi);

#endif
