#include "peer_cost.h"

#include <stdlib.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/config.h"
#include "amr/cost.h"
#include "map_load.h"

struct peer_problem {
    amr_host_map_t hm;
    amr_problem_t prob;
    uint64_t evals;
};

peer_problem_t *peer_open(const char *yaml_path, float sx, float sy, float gx, float gy,
                          float clearance, uint16_t waypoints, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (waypoints < 1 || waypoints > AMR_MAX_WAYPOINTS) {
        if (msg != NULL && msg_len > 0) {
            strncpy(msg, "waypoints: out of range 1..AMR_MAX_WAYPOINTS", msg_len - 1);
            msg[msg_len - 1] = '\0';
        }
        return NULL;
    }
    peer_problem_t *p = calloc(1, sizeof *p);
    if (p == NULL) {
        return NULL;
    }
    if (amr_host_map_load(yaml_path, &p->hm, msg, msg_len) != AMR_OK) {
        free(p);
        return NULL;
    }
    p->prob.map = &p->hm.map;
    p->prob.start[0] = sx;
    p->prob.start[1] = sy;
    p->prob.goal[0] = gx;
    p->prob.goal[1] = gy;
    p->prob.clearance = clearance;
    p->prob.waypoints = waypoints;
    return p;
}

void peer_close(peer_problem_t *p)
{
    if (p != NULL) {
        amr_host_map_free(&p->hm);
        free(p);
    }
}

void peer_bounds(const peer_problem_t *p, float *lo, float *hi)
{
    float l[2 * AMR_MAX_WAYPOINTS], h[2 * AMR_MAX_WAYPOINTS];
    (void)amr_problem_bounds(&p->prob, AMR_MAX_WAYPOINTS, l, h);
    memcpy(lo, l, sizeof(float) * 2u * p->prob.waypoints);
    memcpy(hi, h, sizeof(float) * 2u * p->prob.waypoints);
}

void peer_extent(const peer_problem_t *p, float out[5])
{
    const amr_map_t *m = &p->hm.map;
    out[0] = m->origin_x;
    out[1] = m->origin_y;
    out[2] = amr_map_width_m(m);
    out[3] = amr_map_height_m(m);
    out[4] = m->resolution;
}

float peer_cost(peer_problem_t *p, const float *wp, float *len, uint32_t *bad,
                uint32_t *viol)
{
    amr_cost_terms_t t;
    float c = amr_path_cost(&p->prob, wp, p->prob.waypoints, &t);
    p->evals++;
    if (len != NULL) {
        *len = t.length;
    }
    if (bad != NULL) {
        *bad = t.bad_segments;
    }
    if (viol != NULL) {
        *viol = t.violations;
    }
    return c;
}

void peer_cost_batch(peer_problem_t *p, const double *x, uint32_t n, double *out)
{
    const uint32_t d = 2u * p->prob.waypoints;
    float wp[2 * AMR_MAX_WAYPOINTS];
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; j < d; ++j) {
            wp[j] = (float)x[(size_t)i * d + j];
        }
        out[i] = (double)amr_path_cost(&p->prob, wp, p->prob.waypoints, NULL);
    }
    p->evals += n;
}

int peer_point_free(const peer_problem_t *p, float x, float y)
{
    return amr_point_free(&p->hm.map, x, y, p->prob.clearance);
}

int peer_segment_free(const peer_problem_t *p, float ax, float ay, float bx, float by)
{
    return amr_segment_free(&p->hm.map, ax, ay, bx, by, p->prob.clearance);
}

int peer_polyline_free(const peer_problem_t *p, const float *xy, uint32_t n)
{
    return amr_polyline_free(&p->hm.map, xy, n, p->prob.clearance);
}

uint64_t peer_evaluations(const peer_problem_t *p)
{
    return p->evals;
}
