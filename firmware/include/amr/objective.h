/* A multi-objective path cost (issue 8): weights for the length of Eq. 6
 * (the default, and the paper's only objective), clearance, smoothness and
 * energy, evaluated on the planner's polyline start -> waypoints -> goal.
 *
 *   length     Eq. 6: the sum of the segment lengths, m
 *   clearance  sum over segments and over the occupied cells q within
 *              c + band of the segment of res * (1 - (d - c) / band)^2,
 *              d = the exact segment-to-square distance (clipped to >= c):
 *              grows as the path runs closer to more obstacle cells, m
 *   smooth     the total turning: sum over interior vertices of |phi|, the
 *              angle between consecutive segments, rad
 *   energy     the wheel torques of the inverse dynamic model (Eqs. 25-30)
 *              squared and integrated, sum over periods of
 *              (tau_r^2 + tau_l^2) Ts, as the controller will command them on
 *              the filleted reference of amr/trajectory.h, N^2 m^2 s. The
 *              torques are finite differences over Ts of chord-wise (v, w)
 *              commands (amr/tracker.h), so they are dominated by the steps
 *              of the turn rate where a line meets a fillet arc, not by the
 *              turning itself. Per interior vertex of turn phi >= 1e-5:
 *                R    = the trajectory's fillet radius before any shrinking
 *                       for obstacles: fillet_max, less where the tangent
 *                       length R tan(phi / 2) would pass half a segment (the
 *                       whole first/last one);
 *                v_a  = min(v_max, wheel_max / (1 + L / (2 R))), the arc's
 *                       wheel-limited speed (wheel_max = w_max L / 2);
 *                turn : ki^2 / (2 Ts) h^2 F(tau / Ts), ki = 2 r I / L, of
 *                       a turn-rate box of height h = v_a / R and duration
 *                       tau = R phi / v_a seen through one-period chords:
 *                       F(u) = u^2 (2 - u) (u <= 1), (4 - (2 - u)^3) / 3
 *                       (1 <= u <= 2), 4 / 3 beyond -- the expected sum of
 *                       the squared steps of the sampled rate over the
 *                       sampling phase, so 2 (phi / Ts)^2 for a short arc
 *                       (smooth in phi: a slight bend costs phi^2, not
 *                       sqrt(phi)) and 4/3 h^2 for a long one;
 *                dip  : (r M)^2 a_max (v_max - v_a), the slowing for the arc;
 *              a vertex whose R < AMR_OBJECTIVE_MIN_FILLET is a sharp
 *              corner (the trajectory stops and turns in place): the leg
 *              ends there and the turn costs ki^2 alpha_max w_p,
 *              w_p = min(w_max, sqrt(alpha_max phi)). Each leg (rest to
 *              rest, at a_max, peak speed v_p = min(v_max, sqrt(a_max l)))
 *              costs (r M)^2 a_max v_p. Not modelled: fillets the trajectory
 *              shrinks because they would pass an obstacle (a corner hugging
 *              an obstacle gets R near the clearance and a larger cost than
 *              this term says), speed caps of the chord check, arcs that
 *              follow each other closer than a period, and tracking
 *              feedback (docs/fleet.md).
 * cost = w_length length + w_clearance clearance + w_smooth smooth
 *        + w_energy energy; the collision penalty of cost.h comes on top.
 * The default objective is length alone; the planner then keeps the
 * length-only cost path exactly as it was (cost.h: objective NULL). */
#ifndef AMR_OBJECTIVE_H
#define AMR_OBJECTIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/cost.h"
#include "amr/err.h"
#include "amr/kinematics.h"
#include "amr/map.h"
#include "amr/trajectory.h"

typedef struct amr_objective {
    float w_length;      /* per m (1: Eq. 6) */
    float w_clearance;   /* per m of the clearance term */
    float w_smooth;      /* per rad of turning */
    float w_energy;      /* per N^2 m^2 s */
    float band;          /* m beyond the clearance where the clearance term acts (0.3) */
    amr_robot_params_t robot; /* the paper's robot */
    float v_max, a_max;       /* m/s, m/s^2 (0.4, 0.5: the trajectory's limits) */
    float w_max, alpha_max;   /* rad/s, rad/s^2 (4.8 = 2 x 0.6 / L, 2) */
    float fillet_max;         /* m, the trajectory's largest fillet (0.6) */
    float ts;                 /* s, the control period (0.2) */
} amr_objective_t;

/* Below this fillet radius (m) the trajectory keeps a corner sharp. */
#define AMR_OBJECTIVE_MIN_FILLET AMR_TRAJ_MIN_FILLET

typedef struct {
    float length, clearance, smooth, energy;
} amr_objective_terms_t;

/* Length only (w_length 1, the others 0), band 0.3, the paper's robot and
 * the default trajectory limits (amr_traj_limits_default). */
void amr_objective_default(amr_objective_t *o);

/* AMR_ERR_ARG unless the weights are finite and >= 0 with at least one
 * > 0, band > 0, the robot and limits finite and > 0 (fillet_max >= 0). */
amr_err_t amr_objective_check(const amr_objective_t *o);

/* True when only w_length is non-zero and it is 1: the plain Eq. 6 cost. */
bool amr_objective_is_length(const amr_objective_t *o);

/* The four terms of the polyline xy[0..2n) on map at clearance c. */
void amr_objective_terms(const amr_objective_t *o, const amr_map_t *map, float c,
                         const float *xy, uint32_t n, amr_objective_terms_t *t);

/* The weighted sum of terms. */
float amr_objective_value(const amr_objective_t *o, const amr_objective_terms_t *t);

/* The objective of start -> wp[0..k) -> goal of prob, given its length
 * (computed by the caller, amr_path_cost): what cost.c adds the collision
 * penalty to. */
float amr_objective_path_cost(const amr_objective_t *o, const amr_problem_t *prob,
                              const float *wp, uint16_t k, float length);

/* The objective of the polyline xy[0..2n) on prob's map at its clearance,
 * without the collision penalty: what the planner compares feasible
 * candidates by (the map-dependent parts only where weighted). */
float amr_objective_polyline_cost(const amr_objective_t *o, const amr_problem_t *prob,
                                  const float *xy, uint32_t n);

#endif
