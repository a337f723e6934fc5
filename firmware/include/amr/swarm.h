/* The paper's five metaheuristics over one path encoding.
 *
 * A particle is a path of K intermediate waypoints between the fixed start
 * and goal: 2K coordinates in metres, (x1, y1, ..., xK, yK). Cost is the
 * Eq. 6 length of start -> w1 -> ... -> wK -> goal plus a penalty that grows
 * with the number and depth of colliding segments (amr/cost.h).
 *
 * Every algorithm is an instance (amr_swarm_t, caller-owned, may live in
 * .bss) with its own PRNG, stepped one iteration at a time so that firmware
 * can interleave planning with other work and publish convergence. */
#ifndef AMR_SWARM_H
#define AMR_SWARM_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/cost.h"
#include "amr/err.h"
#include "amr/rng.h"

#define AMR_MAX_DIM (2 * AMR_MAX_WAYPOINTS)

typedef enum {
    AMR_ALGO_PSO = 0,  /* Eq. 8 linearly decreasing inertia, constant C, Eqs. 13-14 */
    AMR_ALGO_CPSO,     /* + chaotic inertia, Eqs. 7-9 */
    AMR_ALGO_MCPSO,    /* + chaotic acceleration, Eqs. 10-12 */
    AMR_ALGO_FA,       /* firefly algorithm, Eqs. 15-18 (corrected) */
    AMR_ALGO_HFAMCPSO, /* hybrid, Eqs. 19-21 (velocity form) */
    AMR_ALGO_GA,       /* the genetic algorithm baseline (amr/baselines.h), same encoding */
    AMR_ALGO_COUNT
} amr_algo_t;

/* Where a coordinate that leaves its bounds goes. Eq. 14 has no bounds
 * (AMR_WALLS_NONE: a waypoint outside the map is a colliding one and the
 * cost's penalty says so); STOP is the usual PSO practice. */
typedef enum {
    AMR_WALLS_STOP = 0, /* clamped to the bound, that velocity component zeroed */
    AMR_WALLS_CLAMP,    /* clamped to the bound, the velocity kept */
    AMR_WALLS_NONE      /* unbounded */
} amr_walls_t;

/* The printed forms of the errata (DESIGN.md 5), bits of .printed: set,
 * the optimizer runs the equation as printed, to show it failing. */
#define AMR_PRINTED_EQ7 0x01u  /* Z(k+1) = mu Z(k) (1 - Z(0)): grows as 2.8^k */
#define AMR_PRINTED_EQ18 0x02u /* x_i + beta (x_i - x_j) + alpha eps: away from the brighter */
#define AMR_PRINTED_EQ21 0x04u /* x(t+1) = W x(t) + ...: no velocity, pulled to the origin */
#define AMR_PRINTED_ALL 0x07u

/* The swarm algorithms of this file are the ones below AMR_ALGO_GA. */
#define AMR_ALGO_SWARM_COUNT AMR_ALGO_GA

/* "pso", "cpso", ..., "ga"; NULL for an unknown value. */
const char *amr_algo_name(amr_algo_t algo);
/* Returns AMR_ERR_ARG for an unknown name. */
amr_err_t amr_algo_parse(const char *name, amr_algo_t *out);

typedef struct {
    amr_algo_t algo;
    uint16_t particles;   /* 2 .. AMR_MAX_PARTICLES */
    uint16_t iterations;  /* 1 .. AMR_MAX_ITERATIONS (T_max) */
    uint32_t seed;
    /* Table 2 */
    float z0, mu;         /* logistic map, Eq. 7: 0.3, 4 */
    float w_min, w_max;   /* Eq. 8: 0.4, 0.7 */
    float c_min, c_max;   /* Eq. 10: 1, 2 */
    float c_const;        /* PSO and CPSO acceleration C1 = C2: 2 */
    float beta0, gamma;   /* Eq. 16: 2, 1 (gamma on normalised coordinates) */
    float alpha;          /* Eq. 18 / 21 randomisation: 0.5 */
    float alpha_final;    /* alpha is annealed geometrically to alpha*alpha_final
                             over T_max (Yang's FA reference code: 1e-4/0.9);
                             1 keeps it constant */
    float r_fixed;        /* r1 of Eq. 13: < 0 uniform [0,1] per dimension (Table 1);
                             else the fixed value (the text's 0.9) */
    float r2_fixed;       /* r2 likewise */
    float vmax_frac;      /* velocity clamp, fraction of the bound range: 0.2;
                             0: none (the paper) */
    float alpha_scale;    /* metres per unit of alpha eps (Eqs. 18, 21); 0: the
                             coordinate's bound range (ours) */
    uint8_t walls;        /* amr_walls_t: AMR_WALLS_STOP */
    uint8_t printed;      /* AMR_PRINTED_* bits: 0 (the corrected forms) */
    /* Initialisation: NULL -> every waypoint uniform in the map (the paper);
     * else particle 0 is init_path (K waypoints, 2K floats) and the others
     * are it plus uniform noise of +- init_spread metres per coordinate. */
    const float *init_path;
    float init_spread;
} amr_swarm_params_t;

/* Table 2 defaults for an algorithm (particles 50, iterations 100;
 * particles AMR_DEFAULT_PARTICLES: fewer in a build that holds fewer). */
void amr_swarm_params_default(amr_swarm_params_t *par, amr_algo_t algo);

/* The named parameters of `amr_sim ... --set` (docs/equations.md, "Named
 * parameters"): each addition to the paper's algorithm and each erratum,
 * with the paper's value (paper mode) or ours (default mode). */
typedef struct amr_tuning {
    float vmax;          /* vmax_frac */
    float alpha;         /* Eqs. 18, 21 */
    float alpha_final;   /* alpha at T_max over alpha, geometric; 1: constant */
    float alpha_scale;   /* as amr_swarm_params_t */
    float r1, r2;        /* Eq. 13: < 0 uniform; else the fixed value */
    amr_penalty_t penalty; /* amr/cost.h */
    uint8_t walls;       /* amr_walls_t */
    uint8_t printed;     /* AMR_PRINTED_* */
} amr_tuning_t;

/* paper: vmax 0, walls none, alpha 0.5 constant in the paper's units
 * (alpha_scale 0.01 m: its maps are in centimetres), r1, r2 uniform,
 * penalty 1, 1, the corrected errata. Else ours: vmax 0.2, walls stop,
 * alpha annealed to 1e-4/0.9 of itself, alpha eps times the range. */
void amr_tuning_default(amr_tuning_t *t, bool paper);

/* Every value finite and in range (amr_swarm_params_t's rules). */
bool amr_tuning_ok(const amr_tuning_t *t);

/* The swarm's share of t into par. */
void amr_swarm_params_tune(amr_swarm_params_t *par, const amr_tuning_t *t);

typedef struct {
    /* state */
    float x[AMR_MAX_PARTICLES][AMR_MAX_DIM];
    float v[AMR_MAX_PARTICLES][AMR_MAX_DIM];
    float pbest[AMR_MAX_PARTICLES][AMR_MAX_DIM];
    float pcost[AMR_MAX_PARTICLES];
    float cost[AMR_MAX_PARTICLES]; /* last evaluation; except for FA, exact only when
                                      * below pcost (else a value >= pcost) */
    float gbest[AMR_MAX_DIM];
    float gcost;
    float lo[AMR_MAX_DIM], hi[AMR_MAX_DIM]; /* per-coordinate bounds */
    float scale;      /* normalisation length for FA distances (metres) */
    float z;          /* chaotic variable Z(iter) */
    float alpha;      /* current randomisation */
    float alpha_decay;
    amr_rng_t rng;
    amr_swarm_params_t par;
    const amr_problem_t *prob;
    uint16_t dim;
    uint32_t iter;           /* completed iterations */
    uint32_t evaluations;
    uint32_t best_iteration; /* iteration at which gbest was found (0: init) */
    float *history;          /* caller-owned: best cost after each iteration */
    uint32_t history_cap;
} amr_swarm_t;

/* Validates the parameters and evaluates the initial swarm. history may be
 * NULL (cap 0); otherwise history[i] receives the best cost after iteration
 * i + 1, for i < history_cap. */
amr_err_t amr_swarm_init(amr_swarm_t *s, const amr_problem_t *prob,
                         const amr_swarm_params_t *par, float *history,
                         uint32_t history_cap);

/* One iteration. Returns true while iterations remain. */
bool amr_swarm_step(amr_swarm_t *s);

/* init, then step to T_max. */
amr_err_t amr_swarm_run(amr_swarm_t *s, const amr_problem_t *prob,
                        const amr_swarm_params_t *par, float *history,
                        uint32_t history_cap);

/* Next value of the logistic map, Eq. 7 (corrected): mu z (1 - z). Values
 * that would stall the map (0, 0.25, 0.5, 0.75, 1 and their float
 * neighbours in the absorbing orbits) are nudged, see docs/equations.md. */
float amr_logistic_next(float z, float mu);

/* Eq. 8: w_max - (w_max - w_min) / t_max * iter (also Eq. 10 for C). */
float amr_linear_decrease(float hi, float lo, uint32_t t_max, uint32_t iter);

#endif
