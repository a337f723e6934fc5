/* Exact collision checking with clearance (DESIGN.md section 2).
 *
 * A segment is free when every point of it is at Euclidean distance >= c
 * from every occupied cell (a closed square) and the robot's disc of radius
 * c stays inside the map. With c = 0 a segment may touch cell edges and
 * corners but not cross an occupied cell's interior.
 *
 * The check is exact up to float rounding: it enumerates every cell whose
 * square can come within c of the segment (a superset: the capsule's band,
 * a row at a time, occupied cells picked out of 64-bit words of the map;
 * with the map's block summary, amr_map_attach_blocks, a block row at a
 * time, passing over rows whose candidate cells lie in free blocks only),
 * and decides each occupied one by the exact segment-to-square distance:
 * from closed forms (distance to the line, or to an endpoint, when the
 * whole square projects onto the segment's inside or beyond an end) when
 * they clear the threshold by a margin far above their rounding, else by
 * the reference test; cells whose centre is near enough to the segment to
 * be hits beyond doubt are counted a word at a time. Nothing is sampled
 * along the segment. With the map's clearance field (amr_map_attach_field)
 * a conservative trace along the segment first answers "free" for
 * segments provably far enough from every occupied cell, or narrows the
 * walk to the part it could not certify; the counts are the same with or
 * without it (docs/equations.md, "Clearance field"). Penetrations up
 * to AMR_COLLIDE_TOL are accepted (float32 rounding; DESIGN.md allows
 * 1e-5 m). */
#ifndef AMR_COLLIDE_H
#define AMR_COLLIDE_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/map.h"

/* True when the disc of radius c at (x, y) is free and inside the map. */
bool amr_point_free(const amr_map_t *map, float x, float y, float c);

/* True when the segment (ax, ay) -> (bx, by) is free at clearance c. */
bool amr_segment_free(const amr_map_t *map, float ax, float ay, float bx, float by, float c);

/* Graded measure of a segment's collision for optimizer penalties: the
 * number of occupied cells that come within c of it, plus one when its disc
 * leaves the map; 0 means free. Counting stops at max_count. */
uint32_t amr_segment_violations(const amr_map_t *map, float ax, float ay, float bx,
                                float by, float c, uint32_t max_count);

/* True when every segment of the polyline xy[0..2n) (n points) is free. */
bool amr_polyline_free(const amr_map_t *map, const float *xy, uint32_t n, float c);

/* Exact squared distance from segment (p0 -> p1) to the closed axis-aligned
 * box [bx0, bx1] x [by0, by1]; 0 when they intersect. Exposed for tests. */
float amr_segment_box_dist2(float p0x, float p0y, float p1x, float p1y,
                            float bx0, float by0, float bx1, float by1);

/* True when segment (p0 -> p1) meets the OPEN box (bx0, bx1) x (by0, by1). */
bool amr_segment_crosses_open_box(float p0x, float p0y, float p1x, float p1y,
                                  float bx0, float by0, float bx1, float by1);

#endif
