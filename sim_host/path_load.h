/* run --path PLAN.json: the path `amr_sim plan` printed (its "waypoints",
 * [[x, y], ...]), read with jansson. Every error is one line naming the
 * file and the field (DESIGN.md 3). */
#ifndef AMR_HOST_PATH_LOAD_H
#define AMR_HOST_PATH_LOAD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* The points of file's "waypoints" into xy[0..2n), at most cap of them;
 * false with msg when the file is not JSON, not an object, says
 * "success": false, or its waypoints are missing, not pairs of finite
 * numbers, fewer than 2 or more than cap. */
bool path_load(const char *file, float *xy, uint32_t cap, uint32_t *n, char *msg, size_t len);

#endif
