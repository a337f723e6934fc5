/* Breadth-first flood over the resolution graph (amr/flood.h). */
#include "amr/flood.h"

#include <math.h>
#include <string.h>

#include "amr/collide.h"
#include "amr/planes.h"

/* --- bit planes (amr/planes.h) --- */
static bool bit(const amr_flood_t *f, const uint32_t *p, uint32_t u, uint32_t v)
{
    return amr_planes_bit(&f->g, p, u, v);
}
static void set_bit(const amr_flood_t *f, uint32_t *p, uint32_t u, uint32_t v)
{
    amr_planes_set(&f->g, p, u, v);
}

/* Layer code of (u, v): 1 + layer mod 3, 0 when not reached. */
static uint32_t code(const amr_flood_t *f, uint32_t u, uint32_t v)
{
    return (uint32_t)bit(f, f->lab0, u, v) | ((uint32_t)bit(f, f->lab1, u, v) << 1);
}
static void set_code(amr_flood_t *f, uint32_t u, uint32_t v, uint32_t c)
{
    if (c & 1u) set_bit(f, f->lab0, u, v);
    if (c & 2u) set_bit(f, f->lab1, u, v);
}
static uint32_t layer_code(uint32_t layer) { return 1u + layer % 3u; }


/* --- geometry: (u, v) cells to the map's --- */
static void centre(const amr_flood_t *f, uint32_t u, uint32_t v, float *px, float *py)
{
    const amr_map_t *m = f->g.prob->map;
    uint32_t x, y;
    amr_planes_xy(&f->g, u, v, &x, &y);
    *px = m->origin_x + ((float)x + 0.5f) * m->resolution;
    *py = m->origin_y + ((float)y + 0.5f) * m->resolution;
}

static bool sees(amr_flood_t *f, float ax, float ay, float bx, float by)
{
    f->checks++;
    return amr_segment_free(f->g.prob->map, ax, ay, bx, by, f->g.prob->clearance);
}

/* The (u, v) cell containing world point p (clamped into the map). */
static void cell_of(const amr_flood_t *f, const float p[2], int32_t *u, int32_t *v)
{
    const amr_map_t *m = f->g.prob->map;
    float fx = (p[0] - m->origin_x) / m->resolution, fy = (p[1] - m->origin_y) / m->resolution;
    int32_t x = fx < 0.0f ? 0 : (int32_t)fx, y = fy < 0.0f ? 0 : (int32_t)fy;
    x = x >= (int32_t)m->width ? (int32_t)m->width - 1 : x;
    y = y >= (int32_t)m->height ? (int32_t)m->height - 1 : y;
    *u = f->g.transposed ? y : x;
    *v = f->g.transposed ? x : y;
}

/* The nodes of the 3 x 3 cells around p that p sees: list of (u, v). */
static uint32_t ring(amr_flood_t *f, const float p[2], uint32_t out[9][2])
{
    int32_t cu, cv;
    cell_of(f, p, &cu, &cv);
    uint32_t k = 0;
    for (int32_t dv = -1; dv <= 1; ++dv) {
        for (int32_t du = -1; du <= 1; ++du) {
            int32_t u = cu + du, v = cv + dv;
            if (u < 0 || v < 0 || u >= (int32_t)f->g.nu || v >= (int32_t)f->g.nv ||
                !bit(f, f->node, (uint32_t)u, (uint32_t)v)) {
                continue;
            }
            float qx, qy;
            centre(f, (uint32_t)u, (uint32_t)v, &qx, &qy);
            if (sees(f, p[0], p[1], qx, qy)) {
                out[k][0] = (uint32_t)u;
                out[k][1] = (uint32_t)v;
                ++k;
            }
        }
    }
    return k;
}

/* The frontier window: rows r0..r1, words k0..k1 of the last layer. */
typedef struct {
    uint32_t r0, r1, k0, k1;
} window_t;

/* Word k of row v of the cells whose layer code has bits x0, x1 clear
 * (x = 0xFFFFFFFF where the code's bit is 0): 0 outside the planes. */
static uint32_t fw(const amr_flood_t *f, int64_t v, int64_t k, uint32_t x0, uint32_t x1)
{
    if (v < 0 || v >= (int64_t)f->g.nv || k < 0 || k >= (int64_t)f->g.wpr) {
        return 0;
    }
    uint32_t i = (uint32_t)v * f->g.wpr + (uint32_t)k;
    return (f->lab0[i] ^ x0) & (f->lab1[i] ^ x1);
}

/* One wavefront step from the cells of `layer` (within window *w) to the
 * unreached nodes next to them; *w becomes the new layer's window. Returns
 * the number of words that gained cells. */
static uint32_t step(amr_flood_t *f, uint32_t layer, window_t *w)
{
    const uint32_t cl = layer_code(layer), cn = layer_code(layer + 1u);
    const uint32_t x0 = (cl & 1u) ? 0u : 0xFFFFFFFFu, x1 = (cl & 2u) ? 0u : 0xFFFFFFFFu;
    uint32_t grew = 0;
    int64_t lo = (int64_t)w->r0 - 1, hi = (int64_t)w->r1 + 1;
    int64_t klo = (int64_t)w->k0 - 1, khi = (int64_t)w->k1 + 1;
    lo = lo < 0 ? 0 : lo;
    hi = hi >= (int64_t)f->g.nv ? (int64_t)f->g.nv - 1 : hi;
    klo = klo < 0 ? 0 : klo;
    khi = khi >= (int64_t)f->g.wpr ? (int64_t)f->g.wpr - 1 : khi;
    window_t nw = {UINT32_MAX, 0, UINT32_MAX, 0};
    for (int64_t v = lo; v <= hi; ++v) {
        /* F(v), F(v - 1), F(v + 1) at words k - 1, k, k + 1, rolled along */
        uint32_t fl = fw(f, v, klo - 1, x0, x1), fm = fw(f, v, klo, x0, x1);
        uint32_t dl = fw(f, v - 1, klo - 1, x0, x1), dm = fw(f, v - 1, klo, x0, x1);
        uint32_t ul = fw(f, v + 1, klo - 1, x0, x1), um = fw(f, v + 1, klo, x0, x1);
        for (int64_t k = klo; k <= khi; ++k) {
            uint32_t fr = fw(f, v, k + 1, x0, x1), dr = fw(f, v - 1, k + 1, x0, x1);
            uint32_t ur = fw(f, v + 1, k + 1, x0, x1);
            if ((fl | fm | fr | dl | dm | dr | ul | um | ur) != 0) {
                uint32_t i = (uint32_t)v * f->g.wpr + (uint32_t)k;
                uint32_t cm = f->corner[i];
                uint32_t cr = k + 1 < (int64_t)f->g.wpr ? f->corner[i + 1] : 0u;
                uint32_t cum = v + 1 < (int64_t)f->g.nv ? f->corner[i + f->g.wpr] : 0u;
                uint32_t cur = v + 1 < (int64_t)f->g.nv && k + 1 < (int64_t)f->g.wpr
                                   ? f->corner[i + f->g.wpr + 1] : 0u;
                /* shl: bit u-1 to u; shr: bit u+1 to u */
#define SHL(m, l) (((m) << 1) | ((l) >> 31))
#define SHR(m, r) (((m) >> 1) | ((r) << 31))
                uint32_t nb = SHL(fm, fl) | SHR(fm, fr) | dm | um;
                nb |= SHL(dm, dl) & cm;               /* from (u-1, v-1): point (u, v) */
                nb |= SHR(dm, dr) & SHR(cm, cr);      /* from (u+1, v-1): point (u+1, v) */
                nb |= SHR(um, ur) & SHR(cum, cur);    /* from (u+1, v+1): point (u+1, v+1) */
                nb |= SHL(um, ul) & cum;              /* from (u-1, v+1): point (u, v+1) */
#undef SHL
#undef SHR
                nb &= f->node[i] & ~(f->lab0[i] | f->lab1[i]);
                if (nb != 0) {
                    if (cn & 1u) f->lab0[i] |= nb;
                    if (cn & 2u) f->lab1[i] |= nb;
                    for (uint32_t b = nb; b != 0; b &= b - 1u) {
                        f->reached++;
                    }
                    ++grew;
                    nw.r0 = (uint32_t)v < nw.r0 ? (uint32_t)v : nw.r0;
                    nw.r1 = (uint32_t)v > nw.r1 ? (uint32_t)v : nw.r1;
                    nw.k0 = (uint32_t)k < nw.k0 ? (uint32_t)k : nw.k0;
                    nw.k1 = (uint32_t)k > nw.k1 ? (uint32_t)k : nw.k1;
                }
            }
            fl = fm;
            fm = fr;
            dl = dm;
            dm = dr;
            ul = um;
            um = ur;
        }
    }
    *w = nw;
    return grew;
}

/* The greedy string pull, fed the walk's points from the goal back to the
 * start: a point is kept only when the next one cannot be seen from the
 * last kept one. Points are written goal first. */
typedef struct {
    float *xy;
    uint32_t cap, n, need;
    float ax, ay; /* last kept point */
    float px, py; /* last point fed */
    bool have_prev;
} pull_t;

static void pull_keep(pull_t *p, float x, float y)
{
    if (p->n < p->cap) {
        p->xy[2 * p->n] = x;
        p->xy[2 * p->n + 1] = y;
        p->n++;
    }
    p->need++;
    p->ax = x;
    p->ay = y;
}

static void pull_feed(amr_flood_t *f, pull_t *p, float x, float y)
{
    if (p->have_prev && !sees(f, p->ax, p->ay, x, y)) {
        pull_keep(p, p->px, p->py);
    }
    p->px = x;
    p->py = y;
    p->have_prev = true;
}

/* The neighbour of (u, v) in layer code `want` (8-connected, a diagonal
 * only across a free grid point) nearest to the start's cell (su, sv),
 * the first in a fixed order among equals; false when there is none. */
static bool lower_neighbour(const amr_flood_t *f, uint32_t u, uint32_t v, uint32_t want,
                            int32_t su, int32_t sv, uint32_t *bu, uint32_t *bv)
{
    int64_t best = -1;
    for (int32_t dv = -1; dv <= 1; ++dv) {
        for (int32_t du = -1; du <= 1; ++du) {
            int32_t qu = (int32_t)u + du, qv = (int32_t)v + dv;
            if ((du == 0 && dv == 0) || qu < 0 || qv < 0 || qu >= (int32_t)f->g.nu ||
                qv >= (int32_t)f->g.nv || code(f, (uint32_t)qu, (uint32_t)qv) != want) {
                continue;
            }
            if (du != 0 && dv != 0 &&
                !bit(f, f->corner, u + (du > 0 ? 1u : 0u), v + (dv > 0 ? 1u : 0u))) {
                continue;
            }
            int64_t eu = (int64_t)qu - su, ev = (int64_t)qv - sv;
            int64_t d2 = eu * eu + ev * ev;
            if (best < 0 || d2 < best) {
                best = d2;
                *bu = (uint32_t)qu;
                *bv = (uint32_t)qv;
            }
        }
    }
    return best >= 0;
}

/* Walks back from the goal-side node (u, v) of layer `layer` or earlier
 * to a layer-0 node, each step to a lower neighbour, string pulling as it
 * goes (p), then to the start. AMR_ERR_STATE if a step finds no lower
 * neighbour (never expected: the layers are consistent). */
static amr_err_t walk_back(amr_flood_t *f, const amr_problem_t *prob, pull_t *p, uint32_t u,
                           uint32_t v, uint32_t layer)
{
    int32_t su, sv;
    cell_of(f, prob->start, &su, &sv);
    /* the layer of the hit node: the walk needs it exactly */
    uint32_t d = layer;
    while (code(f, u, v) != layer_code(d)) {
        --d; /* reached in an earlier layer than the last one */
    }
    for (;;) {
        float cx, cy;
        centre(f, u, v, &cx, &cy);
        pull_feed(f, p, cx, cy);
        if (d == 0) {
            break;
        }
        if (!lower_neighbour(f, u, v, layer_code(d - 1u), su, sv, &u, &v)) {
            return AMR_ERR_STATE;
        }
        --d;
    }
    pull_feed(f, p, prob->start[0], prob->start[1]);
    pull_keep(p, prob->start[0], prob->start[1]);
    return AMR_OK;
}

amr_err_t amr_flood_begin(amr_flood_t *f, const amr_problem_t *prob, float *path_xy,
                          uint32_t cap, uint32_t *n)
{
    if (f == NULL || prob == NULL || prob->map == NULL || path_xy == NULL || n == NULL ||
        cap < 2) {
        return AMR_ERR_ARG;
    }
    *n = 0;
    f->layers = 0;
    f->reached = 0;
    f->checks = 0;
    f->cap_limit = 0;
    f->cap_need = 0;
    f->hit = 9;
    f->ng = 0;
    f->path_xy = path_xy;
    f->cap = cap;
    amr_planes_setup(&f->g, prob);
    if ((uint64_t)f->g.nv * f->g.wpr > AMR_FLOOD_WORDS) {
        f->cap_limit = AMR_FLOOD_WORDS * 32u;
        f->cap_need = f->g.nv * f->g.wpr * 32u;
        return AMR_ERR_CAPACITY;
    }
    amr_planes_build(&f->g, f->node, f->corner, f->lab0, f->lab1);
    f->checks += f->g.checks;

    uint32_t seeds[9][2], goals[9][2];
    uint32_t ns = ring(f, prob->start, seeds);
    uint32_t ng = ring(f, prob->goal, goals);
    if (ns == 0 || ng == 0) {
        return AMR_ERR_NO_PATH; /* an endpoint sees no node */
    }
    window_t win = {UINT32_MAX, 0, UINT32_MAX, 0};
    for (uint32_t i = 0; i < ns; ++i) {
        if (code(f, seeds[i][0], seeds[i][1]) == 0) {
            set_code(f, seeds[i][0], seeds[i][1], layer_code(0));
            f->reached++;
        }
        uint32_t sv = seeds[i][1], sk = seeds[i][0] >> 5;
        win.r0 = sv < win.r0 ? sv : win.r0;
        win.r1 = sv > win.r1 ? sv : win.r1;
        win.k0 = sk < win.k0 ? sk : win.k0;
        win.k1 = sk > win.k1 ? sk : win.k1;
    }
    for (uint32_t i = 0; i < ng; ++i) {
        f->goals[i][0] = (uint16_t)goals[i][0]; /* sides of at most AMR_MAP_MAX_SIDE */
        f->goals[i][1] = (uint16_t)goals[i][1];
    }
    f->ng = (uint8_t)ng;
    f->win[0] = (uint16_t)win.r0;
    f->win[1] = (uint16_t)win.r1;
    f->win[2] = (uint16_t)win.k0;
    f->win[3] = (uint16_t)win.k1;
    return AMR_MORE;
}

/* The path walked back from the goal's ring node reached, and checked. */
static amr_err_t flood_path(amr_flood_t *f, uint32_t *n)
{
    const amr_problem_t *prob = f->g.prob;
    float *path_xy = f->path_xy;
    const uint32_t cap = f->cap;
    pull_t p = {path_xy, cap, 0, 0, prob->goal[0], prob->goal[1], 0.0f, 0.0f, false};
    pull_keep(&p, prob->goal[0], prob->goal[1]);
    amr_err_t err = walk_back(f, prob, &p, f->goals[f->hit][0], f->goals[f->hit][1], f->layers);
    if (err != AMR_OK) {
        return err;
    }
    if (p.need > cap) {
        f->cap_limit = cap;
        f->cap_need = p.need;
        *n = p.need;
        return AMR_ERR_CAPACITY;
    }
    amr_polyline_reverse(path_xy, p.n); /* written goal first */
    *n = p.n;
    return amr_polyline_free(prob->map, path_xy, p.n, prob->clearance) ? AMR_OK : AMR_ERR_STATE;
}

amr_err_t amr_flood_step(amr_flood_t *f, uint32_t max_layers, uint32_t *n)
{
    if (f == NULL || n == NULL || f->ng == 0) {
        return AMR_ERR_STATE;
    }
    *n = 0;
    if (f->hit < 9) {
        amr_err_t err = flood_path(f, n);
        f->ng = 0; /* done */
        return err;
    }
    /* Wavefront until a goal-side node is reached. */
    window_t win = {f->win[0], f->win[1], f->win[2], f->win[3]}; /* never empty here */
    uint32_t layer = f->layers;
    for (uint32_t made = 0;; ++made) {
        for (uint32_t i = 0; i < f->ng && f->hit == 9; ++i) {
            if (code(f, f->goals[i][0], f->goals[i][1]) != 0) {
                f->hit = (uint8_t)i;
            }
        }
        if (f->hit < 9 || made == max_layers) {
            break; /* the path in the next step; or more layers */
        }
        if (step(f, layer, &win) == 0) {
            f->ng = 0;
            return AMR_ERR_NO_PATH; /* the component is exhausted */
        }
        ++layer;
        f->layers = layer;
    }
    f->win[0] = (uint16_t)win.r0;
    f->win[1] = (uint16_t)win.r1;
    f->win[2] = (uint16_t)win.k0;
    f->win[3] = (uint16_t)win.k1;
    return AMR_MORE;
}

amr_err_t amr_flood_plan(amr_flood_t *f, const amr_problem_t *prob, float *path_xy,
                         uint32_t cap, uint32_t *n)
{
    amr_err_t err = amr_flood_begin(f, prob, path_xy, cap, n);
    while (err == AMR_MORE) {
        err = amr_flood_step(f, UINT32_MAX, n);
    }
    return err;
}
