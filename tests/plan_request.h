/* A planner request for the suites (test_complete, test_slices): map,
 * start, goal and clearance; the default planner (HFAMCPSO, seed 1), every
 * other field zero (the defaults). */
#ifndef AMR_TESTS_PLAN_REQUEST_H
#define AMR_TESTS_PLAN_REQUEST_H

#include <string.h>

#include "amr/planner.h"

static inline amr_plan_request_t plan_request(const amr_map_t *m, float sx, float sy, float gx,
                                              float gy, float c)
{
    amr_plan_request_t r;
    memset(&r, 0, sizeof r);
    r.map = m;
    r.start[0] = sx;
    r.start[1] = sy;
    r.goal[0] = gx;
    r.goal[1] = gy;
    r.clearance = c;
    r.algo = AMR_ALGO_HFAMCPSO;
    r.seed = 1;
    return r;
}

#endif
