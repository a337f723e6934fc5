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
 *   energy     the wheel torques of the inverse dynamic model (Eqs. 27-30)
 *              integrated along a stop-turn-go reference of the polyline:
 *              each segment driven from rest to rest at a_max (peak speed
 *              v_p = min(v_max, sqrt(a_max l))), each corner turned in place
 *              at alpha_max (peak rate w_p = min(w_max, sqrt(alpha_max |phi|))).
 *              With piecewise-constant accelerations the integral of
 *              tau_r^2 + tau_l^2 is exact:
 *                segment: (r M)^2 a_max v_p;  turn: (2 r I / L)^2 alpha_max w_p
 *              in N^2 m^2 s (the resistive loss of a DC drive is that times
 *              R / k_t^2).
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

typedef struct amr_objective {
    float w_length;      /* per m (1: Eq. 6) */
    float w_clearance;   /* per m of the clearance term */
    float w_smooth;      /* per rad of turning */
    float w_energy;      /* per N^2 m^2 s */
    float band;          /* m beyond the clearance where the clearance term acts (0.3) */
    amr_robot_params_t robot; /* the paper's robot */
    float v_max, a_max;       /* m/s, m/s^2 (0.4, 0.5: the trajectory's limits) */
    float w_max, alpha_max;   /* rad/s, rad/s^2 (4.8 = 2 x 0.6 / L, 2) */
} amr_objective_t;

typedef struct {
    float length, clearance, smooth, energy;
} amr_objective_terms_t;

/* Length only (w_length 1, the others 0), band 0.3, the paper's robot and
 * the default trajectory limits. */
void amr_objective_default(amr_objective_t *o);

/* AMR_ERR_ARG unless the weights are finite and >= 0 with at least one
 * > 0, band > 0 and the robot and limits finite and > 0. */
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

#endif
