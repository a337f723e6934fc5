/* PSO, CPSO, MCPSO, FA and HFAMCPSO over the waypoint encoding.
 * Equation numbers are the paper's; docs/equations.md maps each to this
 * file and its tests, and records the errata of DESIGN.md section 5. */
#include "amr/swarm.h"

#include <math.h>
#include <string.h>

#include "amr/mathf.h"
#include "simd.h"

static const char *const k_names[AMR_ALGO_COUNT] = {"pso", "cpso", "mcpso", "fa", "hfamcpso", "ga"};

const char *amr_algo_name(amr_algo_t algo)
{
    return (unsigned)algo < AMR_ALGO_COUNT ? k_names[algo] : NULL;
}

amr_err_t amr_algo_parse(const char *name, amr_algo_t *out)
{
    if (name == NULL || out == NULL) {
        return AMR_ERR_ARG;
    }
    for (int i = 0; i < AMR_ALGO_COUNT; ++i) {
        if (strcmp(name, k_names[i]) == 0) {
            *out = (amr_algo_t)i;
            return AMR_OK;
        }
    }
    return AMR_ERR_ARG;
}

void amr_swarm_params_default(amr_swarm_params_t *par, amr_algo_t algo)
{
    memset(par, 0, sizeof *par);
    par->algo = algo;
    par->particles = AMR_DEFAULT_PARTICLES;
    par->iterations = 100;
    par->seed = 1;
    par->z0 = 0.3f;
    par->mu = 4.0f;
    par->w_min = 0.4f;
    par->w_max = 0.7f;
    par->c_min = 1.0f;
    par->c_max = 2.0f;
    par->c_const = 2.0f;
    par->beta0 = 2.0f;
    par->gamma = 1.0f;
    par->alpha = 0.5f;
    par->alpha_final = 1e-4f / 0.9f;
    par->r_fixed = -1.0f;
    par->r2_fixed = -1.0f;
    par->vmax_frac = 0.2f;
    par->alpha_scale = 0.0f;
    par->walls = AMR_WALLS_STOP;
    par->printed = 0;
    par->init_path = NULL;
    par->init_spread = 0.0f;
}

void amr_tuning_default(amr_tuning_t *t, bool paper)
{
    memset(t, 0, sizeof *t);
    t->vmax = paper ? 0.0f : 0.2f;
    t->alpha = 0.5f;
    t->alpha_final = paper ? 1.0f : 1e-4f / 0.9f;
    t->alpha_scale = paper ? 0.01f : 0.0f;
    t->r1 = -1.0f;
    t->r2 = -1.0f;
    t->penalty.segment = 1.0f;
    t->penalty.cell = 1.0f;
    t->walls = (uint8_t)(paper ? AMR_WALLS_NONE : AMR_WALLS_STOP);
    t->printed = 0;
}

static bool r_ok(float r)
{
    return r < 0.0f || r <= 1.0f;
}

bool amr_tuning_ok(const amr_tuning_t *t)
{
    const float f[] = {t->vmax, t->alpha, t->alpha_final, t->alpha_scale, t->r1, t->r2,
                       t->penalty.segment, t->penalty.cell};
    for (unsigned i = 0; i < sizeof f / sizeof f[0]; ++i) {
        if (!amr_isfinitef(f[i])) {
            return false;
        }
    }
    return t->vmax >= 0.0f && t->alpha >= 0.0f && t->alpha_final > 0.0f &&
           t->alpha_final <= 1.0f && t->alpha_scale >= 0.0f && r_ok(t->r1) && r_ok(t->r2) &&
           t->penalty.segment >= 0.0f && t->penalty.cell >= 0.0f &&
           t->walls <= AMR_WALLS_NONE && (t->printed & ~AMR_PRINTED_ALL) == 0;
}

void amr_swarm_params_tune(amr_swarm_params_t *par, const amr_tuning_t *t)
{
    par->vmax_frac = t->vmax;
    par->alpha = t->alpha;
    par->alpha_final = t->alpha_final;
    par->alpha_scale = t->alpha_scale;
    par->r_fixed = t->r1;
    par->r2_fixed = t->r2;
    par->walls = t->walls;
    par->printed = t->printed;
}

float amr_logistic_next(float z, float mu)
{
    float n = mu * z * (1.0f - z);
    /* In float the map can land on 0 (absorbing), on 0.75 (a fixed point),
     * or on 1 and 0.5 (which lead to 0). Nudge off them to a fixed
     * irrational-looking value so the sequence stays chaotic and
     * deterministic. */
    if (!(n > 1e-6f && n < 1.0f - 1e-6f) || n == 0.75f || n == 0.5f || n == 0.25f) {
        n = 0.3141593f;
    }
    return n;
}

float amr_linear_decrease(float hi, float lo, uint32_t t_max, uint32_t iter)
{
    return hi - (hi - lo) / (float)t_max * (float)iter;
}

static bool params_ok(const amr_swarm_params_t *p)
{
    const float f[] = {p->z0, p->mu, p->w_min, p->w_max, p->c_min, p->c_max, p->c_const,
                       p->beta0, p->gamma, p->alpha, p->alpha_final, p->r_fixed, p->r2_fixed,
                       p->vmax_frac, p->alpha_scale, p->init_spread};
    for (unsigned i = 0; i < sizeof f / sizeof f[0]; ++i) {
        if (!amr_isfinitef(f[i])) {
            return false;
        }
    }
    return (unsigned)p->algo < AMR_ALGO_SWARM_COUNT && p->particles >= 2 &&
           p->particles <= AMR_MAX_PARTICLES && p->iterations >= 1 &&
           p->iterations <= AMR_MAX_ITERATIONS && p->z0 > 0.0f && p->z0 < 1.0f &&
           p->mu > 0.0f && p->mu <= 4.0f && p->alpha >= 0.0f && p->alpha_final > 0.0f &&
           p->vmax_frac >= 0.0f && p->alpha_scale >= 0.0f && p->walls <= AMR_WALLS_NONE &&
           (p->printed & ~AMR_PRINTED_ALL) == 0 && p->init_spread >= 0.0f && p->gamma >= 0.0f;
}

static void evaluate(amr_swarm_t *s, uint16_t p)
{
    s->cost[p] = amr_path_cost(s->prob, s->x[p], s->prob->waypoints, NULL);
    s->evaluations++;
}

/* An evaluation after the first, for the algorithms whose step does not
 * read cost[]: the cost only matters when it beats pcost[p] (and gcost <=
 * pcost[p]), so it is computed exactly below pcost[p] and otherwise only
 * far enough to show that it is not (cost[p] is then a value >= pcost[p]
 * and <= the cost). FA compares the fireflies' costs with each other and
 * gets them exactly. */
static void evaluate_step(amr_swarm_t *s, uint16_t p)
{
    if (s->par.algo == AMR_ALGO_FA) {
        evaluate(s, p);
        return;
    }
    s->cost[p] = amr_path_cost_below(s->prob, s->x[p], s->prob->waypoints, s->pcost[p]);
    s->evaluations++;
}

/* Personal and global bests after an evaluation pass. Strict improvement
 * only, so the reported best iteration is the first that reached it. */
static void update_bests(amr_swarm_t *s)
{
    for (uint16_t p = 0; p < s->par.particles; ++p) {
        if (s->cost[p] < s->pcost[p]) {
            s->pcost[p] = s->cost[p];
            memcpy(s->pbest[p], s->x[p], sizeof(float) * s->dim);
        }
        if (s->cost[p] < s->gcost) {
            s->gcost = s->cost[p];
            memcpy(s->gbest, s->x[p], sizeof(float) * s->dim);
            s->best_iteration = s->iter;
        }
    }
}

amr_err_t amr_swarm_init(amr_swarm_t *s, const amr_problem_t *prob,
                         const amr_swarm_params_t *par, float *history, uint32_t history_cap)
{
    if (s == NULL || prob == NULL || prob->map == NULL || par == NULL || !params_ok(par)) {
        return AMR_ERR_ARG;
    }
    if (history == NULL && history_cap != 0) {
        return AMR_ERR_ARG;
    }
    amr_err_t err = amr_problem_bounds(prob, AMR_MAX_WAYPOINTS, s->lo, s->hi);
    if (err != AMR_OK) {
        return err;
    }
    const amr_map_t *m = prob->map;
    s->par = *par;
    s->prob = prob;
    s->dim = (uint16_t)(2u * prob->waypoints);
    s->scale = amr_map_width_m(m) > amr_map_height_m(m) ? amr_map_width_m(m) : amr_map_height_m(m);
    s->z = par->z0;
    s->alpha = par->alpha;
    s->alpha_decay = par->alpha_final == 1.0f
                         ? 1.0f /* constant (Table 2) */
                         : amr_expf(amr_logf(par->alpha_final) / (float)par->iterations);
    s->history = history;
    s->history_cap = history_cap;
    s->iter = 0;
    s->evaluations = 0;
    s->best_iteration = 0;
    amr_rng_seed(&s->rng, par->seed);

    for (uint16_t p = 0; p < par->particles; ++p) {
        for (uint16_t d = 0; d < s->dim; ++d) {
            float u = amr_rng_uniform(&s->rng);
            float val;
            if (par->init_path == NULL) {
                val = s->lo[d] + u * (s->hi[d] - s->lo[d]);
            } else if (p == 0) {
                val = par->init_path[d];
            } else {
                val = par->init_path[d] + (2.0f * u - 1.0f) * par->init_spread;
            }
            s->x[p][d] = amr_clampf(val, s->lo[d], s->hi[d]);
            s->v[p][d] = 0.0f;
        }
        evaluate(s, p);
        memcpy(s->pbest[p], s->x[p], sizeof(float) * s->dim);
        s->pcost[p] = s->cost[p];
    }
    s->gcost = s->cost[0];
    memcpy(s->gbest, s->x[0], sizeof(float) * s->dim);
    update_bests(s);
    return AMR_OK;
}

/* Per-coordinate constants of a step, in locals so that the compiler need
 * not reload them after every store into the swarm (same values, same
 * results as computing them in place). */
typedef struct {
    float range[AMR_MAX_DIM]; /* hi - lo */
    float vmax[AMR_MAX_DIM];  /* velocity clamp: vmax_frac * (hi - lo); 0: none */
    float step[AMR_MAX_DIM];  /* unit of the random step alpha eps: range or alpha_scale */
    bool simd;                /* the usual practice (clamp, walls stop): move4 applies */
} step_consts_t;

static void step_consts(const amr_swarm_t *s, step_consts_t *k)
{
    for (uint16_t d = 0; d < s->dim; ++d) {
        k->range[d] = s->hi[d] - s->lo[d];
        k->vmax[d] = s->par.vmax_frac * k->range[d];
        k->step[d] = s->par.alpha_scale > 0.0f ? s->par.alpha_scale : k->range[d];
    }
    k->simd = s->par.vmax_frac > 0.0f && s->par.walls == AMR_WALLS_STOP;
}

/* A coordinate at x that leaves [lo, hi]: back to the bound unless the
 * walls are none. */
static float wall(float x, float lo, float hi, uint8_t walls)
{
    return walls != AMR_WALLS_NONE ? amr_clampf(x, lo, hi) : x;
}

/* Eq. 14 with the velocity clamp (vmax > 0) and the walls: with
 * AMR_WALLS_STOP a coordinate that hits a bound stops there and loses its
 * velocity component. */
static void move(float *xp, float *vp, float vmax, float lo, float hi, uint8_t walls)
{
    float v = vmax > 0.0f ? amr_clampf(*vp, -vmax, vmax) : *vp;
    float x = *xp + v; /* Eq. 14 */
    if (x < lo || x > hi) {
        x = wall(x, lo, hi, walls);
        v = walls == AMR_WALLS_STOP ? 0.0f : v;
    }
    *vp = v;
    *xp = x;
}

static float r_coeff(amr_swarm_t *s, float fixed)
{
    return fixed < 0.0f ? amr_rng_uniform(&s->rng) : fixed;
}

#if AMR_SIMD4
/* move() on coordinates d .. d + 3, with vv their new velocities. */
static inline void move4(float *x, float *v, uint16_t d, amr_v4f vv, const step_consts_t *k,
                         const amr_swarm_t *s)
{
    amr_v4f vmax = amr_v4_load(k->vmax + d);
    amr_v4f lo = amr_v4_load(s->lo + d), hi = amr_v4_load(s->hi + d);
    vv = amr_v4_clamp(vv, -vmax, vmax);
    amr_v4f nx = amr_v4_load(x + d) + vv; /* Eq. 14 */
    amr_v4_store(v + d, amr_v4_sel((nx < lo) | (nx > hi), amr_v4_splat(0.0f), vv));
    amr_v4_store(x + d, amr_v4_clamp(nx, lo, hi));
}
#endif

/* PSO, CPSO, MCPSO: Eq. 13 with the algorithm's W, C1, C2. */
static void step_pso_family(amr_swarm_t *s, float w, float c1, float c2)
{
    step_consts_t k;
    step_consts(s, &k);
    const uint16_t n = s->par.particles, dim = s->dim;
    float r1[AMR_MAX_DIM], r2[AMR_MAX_DIM]; /* drawn r1, r2 per coordinate, in order */
    for (uint16_t p = 0; p < n; ++p) {
        float *x = s->x[p], *v = s->v[p];
        const float *pb = s->pbest[p];
        for (uint16_t d = 0; d < dim; ++d) {
            r1[d] = r_coeff(s, s->par.r_fixed);
            r2[d] = r_coeff(s, s->par.r2_fixed);
        }
        uint16_t d = 0;
#if AMR_SIMD4
        /* The same operations four coordinates at a time (simd.h). */
        const amr_v4f vw = amr_v4_splat(w), vc1 = amr_v4_splat(c1), vc2 = amr_v4_splat(c2);
        for (; k.simd && d + 4u <= dim; d += 4u) {
            amr_v4f vx = amr_v4_load(x + d);
            amr_v4f vv = vw * amr_v4_load(v + d) + vc1 * amr_v4_load(r1 + d) * (amr_v4_load(pb + d) - vx) +
                         vc2 * amr_v4_load(r2 + d) * (amr_v4_load(s->gbest + d) - vx); /* Eq. 13 */
            move4(x, v, d, vv, &k, s);
        }
#endif
        for (; d < dim; ++d) {
            v[d] = w * v[d] + c1 * r1[d] * (pb[d] - x[d]) + c2 * r2[d] * (s->gbest[d] - x[d]);
            move(&x[d], &v[d], k.vmax[d], s->lo[d], s->hi[d], s->par.walls);
        }
    }
}

/* FA: Eqs. 16-18 with the errata: r is the distance between whole solution
 * vectors in coordinates normalised by the map's larger side, and firefly
 * i moves TOWARD each brighter j (Yang's form). The O(n^2) pass: a pair
 * costs one distance over the vector, one exponential and, when j is
 * brighter, one move of i. */
static void step_fa(amr_swarm_t *s)
{
    step_consts_t k;
    step_consts(s, &k);
    const float inv = 1.0f / s->scale;
    const float beta0 = s->par.beta0, gamma = s->par.gamma, alpha = s->alpha;
    const float away = (s->par.printed & AMR_PRINTED_EQ18) ? -1.0f : 1.0f;
    const uint16_t n = s->par.particles, dim = s->dim;
    for (uint16_t i = 0; i < n; ++i) {
        float *xi = s->x[i];
        const float ci = s->cost[i];
        for (uint16_t j = 0; j < n; ++j) {
            if (!(s->cost[j] < ci)) {
                continue; /* only brighter (lower cost) fireflies attract */
            }
            const float *xj = s->x[j];
            float r2 = 0.0f;
            for (uint16_t d = 0; d < dim; ++d) {
                float e = (xi[d] - xj[d]) * inv;
                r2 += e * e; /* Eq. 17 over the whole vector */
            }
            float beta = beta0 * amr_expf_inline(-gamma * r2); /* Eq. 16 */
            for (uint16_t d = 0; d < dim; ++d) {
                float eps = amr_rng_uniform(&s->rng) - 0.5f;
                /* Eq. 18; printed: beta (x_i - x_j) */
                float x = xi[d] + beta * (away * (xj[d] - xi[d])) + alpha * eps * k.step[d];
                xi[d] = wall(x, s->lo[d], s->hi[d], s->par.walls);
            }
        }
    }
}

/* HFAMCPSO: Eqs. 19-21 in velocity form (DESIGN.md errata): MCPSO's
 * chaotic W and C1 = C2, attraction to pbest and gbest damped FA-style by
 * e^(-D^2) with D the per-coordinate normalised distance (Eqs. 19-20), and
 * the FA random step. */
static void step_hybrid(amr_swarm_t *s, float w, float c1, float c2)
{
    step_consts_t k;
    step_consts(s, &k);
    const float inv = 1.0f / s->scale, alpha = s->alpha;
    const uint16_t n = s->par.particles, dim = s->dim;
    const bool printed = (s->par.printed & AMR_PRINTED_EQ21) != 0;
    float e[2 * AMR_MAX_DIM]; /* the damping factors of one particle */
    float xi[AMR_MAX_DIM];    /* its random steps, drawn in coordinate order */
    for (uint16_t p = 0; p < n; ++p) {
        float *x = s->x[p], *v = s->v[p];
        const float *pb = s->pbest[p];
        for (uint16_t d = 0; d < dim; ++d) {
            float dp = (pb[d] - x[d]) * inv;       /* Eq. 19 */
            float dg = (s->gbest[d] - x[d]) * inv; /* Eq. 20 */
            e[d] = -dp * dp;
            e[dim + d] = -dg * dg;
            xi[d] = amr_rng_uniform(&s->rng) - 0.5f;
        }
        amr_expf_batch(e, e, 2u * dim); /* each x[d] is read before it moves */
        uint16_t d = 0;
#if AMR_SIMD4
        /* The same operations four coordinates at a time (simd.h). */
        const amr_v4f vw = amr_v4_splat(w), vc1 = amr_v4_splat(c1), vc2 = amr_v4_splat(c2);
        const amr_v4f va = amr_v4_splat(alpha);
        for (; k.simd && !printed && d + 4u <= dim; d += 4u) {
            amr_v4f vx = amr_v4_load(x + d), vp = amr_v4_load(pb + d);
            amr_v4f vg = amr_v4_load(s->gbest + d);
            amr_v4f vv = vw * amr_v4_load(v + d) + vc1 * amr_v4_load(e + d) * (vp - vx) +
                         vc2 * amr_v4_load(e + dim + d) * (vg - vx) +
                         va * amr_v4_load(xi + d) * amr_v4_load(k.step + d); /* Eq. 21 */
            move4(x, v, d, vv, &k, s);
        }
#endif
        for (; d < dim; ++d) {
            /* Eq. 21 on the velocity; printed, on the position (W x(t)) */
            float nv = w * (printed ? x[d] : v[d]) + c1 * e[d] * (pb[d] - x[d]) +
                       c2 * e[dim + d] * (s->gbest[d] - x[d]) + alpha * xi[d] * k.step[d];
            if (printed) {
                x[d] = wall(nv, s->lo[d], s->hi[d], s->par.walls);
                continue; /* no velocity: v stays 0 */
            }
            v[d] = nv;
            move(&x[d], &v[d], k.vmax[d], s->lo[d], s->hi[d], s->par.walls);
        }
    }
}

bool amr_swarm_step(amr_swarm_t *s)
{
    const amr_swarm_params_t *par = &s->par;
    if (s->iter >= par->iterations) {
        return false;
    }
    uint32_t it = s->iter + 1; /* the present iteration, 1 .. T_max */
    s->z = (par->printed & AMR_PRINTED_EQ7) ? par->mu * s->z * (1.0f - par->z0) /* as printed */
                                            : amr_logistic_next(s->z, par->mu); /* Eq. 7 */
    float w = amr_linear_decrease(par->w_max, par->w_min, par->iterations, it); /* Eq. 8 */
    switch (par->algo) {
    case AMR_ALGO_PSO:
        step_pso_family(s, w, par->c_const, par->c_const);
        break;
    case AMR_ALGO_CPSO:
        step_pso_family(s, w * s->z, par->c_const, par->c_const); /* Eq. 9 */
        break;
    case AMR_ALGO_MCPSO: {
        float c = amr_linear_decrease(par->c_max, par->c_min, par->iterations, it); /* Eq. 10 */
        float c1 = c * s->z;                                                      /* Eq. 11 */
        step_pso_family(s, w * s->z, c1, c1);                                     /* Eq. 12 */
        break;
    }
    case AMR_ALGO_FA:
        step_fa(s);
        break;
    case AMR_ALGO_HFAMCPSO: {
        float c = amr_linear_decrease(par->c_max, par->c_min, par->iterations, it);
        float c1 = c * s->z;
        step_hybrid(s, w * s->z, c1, c1);
        break;
    }
    case AMR_ALGO_GA:
    case AMR_ALGO_COUNT:
        break; /* rejected by amr_swarm_init */
    }
    s->iter = it;
    for (uint16_t p = 0; p < par->particles; ++p) {
        evaluate_step(s, p);
    }
    update_bests(s);
    if (s->history != NULL && it - 1 < s->history_cap) {
        s->history[it - 1] = s->gcost;
    }
    s->alpha *= s->alpha_decay;
    return s->iter < par->iterations;
}

amr_err_t amr_swarm_run(amr_swarm_t *s, const amr_problem_t *prob,
                        const amr_swarm_params_t *par, float *history, uint32_t history_cap)
{
    amr_err_t err = amr_swarm_init(s, prob, par, history, history_cap);
    if (err != AMR_OK) {
        return err;
    }
    while (amr_swarm_step(s)) {
    }
    return AMR_OK;
}
