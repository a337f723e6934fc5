#include "amr/cost.h"

#include <math.h>

#include "amr/collide.h"
#include "amr/mathf.h"
#include "amr/objective.h"

/* Per-segment cap on counted violations: enough to grade depth, bounded
 * so that a hopeless segment does not cost a full band walk. */
#define AMR_VIOLATION_CAP 64u

float amr_polyline_length(const float *xy, uint32_t n)
{
    /* Kahan-compensated: grid paths have a thousand segments, and a plain
     * float sum drifts by 1e-5 of the length. */
    float len = 0.0f, comp = 0.0f;
    for (uint32_t i = 0; i + 1 < n; ++i) {
        float y = amr_distf(xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]) - comp;
        float t = len + y;
        comp = (t - len) - y;
        len = t;
    }
    return len;
}

void amr_polyline_reverse(float *xy, uint32_t n)
{
    for (uint32_t i = 0; i < n / 2; ++i) {
        for (uint32_t k = 0; k < 2; ++k) {
            float t = xy[2 * i + k];
            xy[2 * i + k] = xy[2 * (n - 1 - i) + k];
            xy[2 * (n - 1 - i) + k] = t;
        }
    }
}

/* The penalty of amr_path_cost for bad segments and violations: with
 * weights >= 0, every operation rounds monotonically, so it never
 * decreases when bad or viol grows. */
typedef struct {
    float segment, cell; /* metres per bad segment, per violation */
} weights_t;

static weights_t weights_of(const amr_problem_t *prob)
{
    const amr_map_t *map = prob->map;
    weights_t w = {amr_map_width_m(map) + amr_map_height_m(map), map->resolution};
    if (prob->penalty != NULL) { /* times 1 is exact: the same bits as without */
        w.segment *= prob->penalty->segment;
        w.cell *= prob->penalty->cell;
    }
    return w;
}

static float penalty_of(const weights_t *w, uint32_t bad, uint32_t viol)
{
    return (float)bad * w->segment + (float)viol * w->cell;
}

/* The one cost pass behind amr_path_cost and amr_path_cost_below. The
 * lengths come first (in path order, as the sum always was), then the
 * collision checks: the cost is base + penalty, base the length or the
 * objective, and the order of the checks does not change bad or viol.
 *
 * With a finite bound, the pass stops as soon as the cost is proven to
 * reach it. After some segments, with bad and viol counted so far, the
 * final cost is at least base + penalty_of(bad, viol) (penalty_of and the
 * sum are monotone). Before a segment is checked, cap is the fewest
 * violations n (1 .. AMR_VIOLATION_CAP) with base + penalty_of(bad + 1,
 * viol + n) >= bound, if there is one: the segment is then counted up to
 * cap only, and a count of cap (the true count being cap or more) ends
 * the pass. A count below cap is the true one, as with the full cap. */
static float path_cost(const amr_problem_t *prob, const float *wp, uint16_t k,
                       amr_cost_terms_t *terms, float bound)
{
    const amr_map_t *map = prob->map;
    const weights_t wt = weights_of(prob);
    float len = 0.0f;
    float px = prob->start[0], py = prob->start[1];
    for (uint16_t i = 0; i <= k; ++i) {
        float qx = i < k ? wp[2 * i] : prob->goal[0];
        float qy = i < k ? wp[2 * i + 1] : prob->goal[1];
        len += amr_distf(px, py, qx, qy);
        px = qx;
        py = qy;
    }
    const float base =
        prob->objective != NULL ? amr_objective_path_cost(prob->objective, prob, wp, k, len) : len;
    uint32_t bad = 0, viol = 0;
    const bool bounded = terms == NULL; /* terms: always the full pass */
    if (bounded && base >= bound) {
        return base; /* <= the cost: the penalty is >= 0 */
    }
    px = prob->start[0];
    py = prob->start[1];
    for (uint16_t i = 0; i <= k; ++i) {
        float qx = i < k ? wp[2 * i] : prob->goal[0];
        float qy = i < k ? wp[2 * i + 1] : prob->goal[1];
        uint32_t cap = AMR_VIOLATION_CAP;
        bool ends = bounded && base + penalty_of(&wt, bad + 1u, viol + cap) >= bound;
        if (ends) {
            /* the fewest n with the bound reached: 1, the common case (one
             * more bad segment is enough), else bisection in lo .. cap */
            uint32_t lo = 2u;
            if (base + penalty_of(&wt, bad + 1u, viol + 1u) >= bound) {
                cap = 1u;
            }
            while (lo < cap) {
                uint32_t mid = lo + (cap - lo) / 2u;
                if (base + penalty_of(&wt, bad + 1u, viol + mid) >= bound) {
                    cap = mid;
                } else {
                    lo = mid + 1u;
                }
            }
        }
        uint32_t n = amr_segment_violations(map, px, py, qx, qy, prob->clearance, cap);
        if (n > 0) {
            ++bad;
            viol += n;
            if (ends && n >= cap) {
                return base + penalty_of(&wt, bad, viol); /* >= bound, <= the cost */
            }
        }
        px = qx;
        py = qy;
    }
    if (terms != NULL) {
        terms->length = len;
        terms->bad_segments = bad;
        terms->violations = viol;
    }
    return base + penalty_of(&wt, bad, viol);
}

float amr_path_cost(const amr_problem_t *prob, const float *wp, uint16_t k,
                    amr_cost_terms_t *terms)
{
    return path_cost(prob, wp, k, terms, INFINITY);
}

float amr_path_cost_below(const amr_problem_t *prob, const float *wp, uint16_t k, float bound)
{
    return path_cost(prob, wp, k, NULL, bound);
}

amr_err_t amr_problem_bounds(const amr_problem_t *prob, uint16_t max_waypoints, float *lo,
                             float *hi)
{
    if (prob == NULL || prob->map == NULL) {
        return AMR_ERR_ARG;
    }
    if (prob->waypoints < 1 || prob->waypoints > max_waypoints) {
        return AMR_ERR_CAPACITY;
    }
    if (!amr_isfinitef(prob->clearance) || prob->clearance < 0.0f) {
        return AMR_ERR_ARG;
    }
    const amr_map_t *m = prob->map;
    float c = prob->clearance;
    float xlo = m->origin_x + c, xhi = m->origin_x + amr_map_width_m(m) - c;
    float ylo = m->origin_y + c, yhi = m->origin_y + amr_map_height_m(m) - c;
    if (!(xlo <= xhi && ylo <= yhi)) {
        return AMR_ERR_ARG; /* clearance larger than half the map */
    }
    for (uint16_t d = 0; d < 2u * prob->waypoints; d += 2) {
        lo[d] = xlo;
        hi[d] = xhi;
        lo[d + 1] = ylo;
        hi[d + 1] = yhi;
    }
    return AMR_OK;
}
