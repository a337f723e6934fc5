/* What trajectory.c, trajectory_spiral.c and trajectory_profile.c share;
 * not part of the API (amr/trajectory.h). */
#ifndef AMR_TRAJECTORY_PRIV_H
#define AMR_TRAJECTORY_PRIV_H

#include <stdint.h>

#include "amr/trajectory.h"

/* Spiral pairs (peak curvature K, half length lh): the heading gained at
 * u along it; the displacement over [u0, u1] within one half; the point at
 * u from the start (x0, y0, h0). */
float amr_traj_spiral_turned(float K, float lh, float u);
void amr_traj_spiral_move(float h0, float K, float lh, float u0, float u1, float *dx, float *dy);
void amr_traj_spiral_at(float x0, float y0, float h0, float K, float lh, float u, float *x,
                        float *y);
/* The distance from (x, y) to a spiral piece. */
float amr_traj_spiral_distance(const amr_piece_t *p, float x, float y);

/* The largest speed a curvature k allows: v_max, each wheel's speed, w_max. */
float amr_traj_curvature_speed(const amr_traj_limits_t *lim, float k);

/* Index of the last piece with s0 <= s, or 0. */
uint32_t amr_traj_piece_at(const amr_traj_t *tr, float s);
/* Curvature and its slope at u along piece p. */
void amr_traj_piece_curvature(const amr_piece_t *p, float u, float *k, float *dk);
/* Curvature and slope at the fraction frac of the knot interval [s_knot,
 * s_next], interpolated between its nodes. */
void amr_traj_interval_curvature(const amr_traj_t *tr, float s_knot, float s_next, float frac,
                                 float *k, float *dk);

/* Turns in place: the angular acceleration, and the duration of a turn by
 * dth with its peak rate. */
float amr_traj_turn_alpha(const amr_traj_limits_t *lim);
float amr_traj_turn_time(const amr_traj_limits_t *lim, float dth, float *w_peak);

/* The speed profile of one leg, into tr->v (tr->t used as scratch). */
void amr_traj_leg_profile(amr_traj_t *tr, const amr_leg_t *lg);

#endif
