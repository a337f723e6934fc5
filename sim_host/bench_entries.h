/* amr_sim bench --movingai FILE.scen | --map FILE --queries FILE.csv: the
 * planners on every entry of a MovingAI benchmark scenario (against the
 * stated octile optimum) or of a query list, against L*: a CSV row per
 * entry and algorithm, paths as JSON lines, a summary per algorithm. */
#ifndef AMR_HOST_BENCH_ENTRIES_H
#define AMR_HOST_BENCH_ENTRIES_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "amr/planner.h"
#include "planners.h"

#define BENCH_MAX_ALGOS 16

/* Per algorithm: what it did over the entries. */
typedef struct {
    uint32_t run, solved, no_path, not_run, errors, longer_than_astar;
    double *ratio;  /* L / L* per solved entry with an L* */
    double *ms;     /* plan time per solved entry */
    uint32_t n_ratio, n_ms;
} entry_stat_t;

/* What a benchmark over entries shares: the algorithms, their statistics,
 * the outputs. The caller sets algos, na, lstar, base, clearance, memory. */
typedef struct {
    const char **algos;
    unsigned na;
    bool lstar;                    /* L* from visgraph for every entry */
    const amr_plan_request_t *base;
    float clearance;
    host_memory_t memory;
    FILE *csv, *paths;
    int csv_err, paths_err;        /* errno of the first failed write (output.h) */
    bool refused;                  /* a path json_print refused: exit 1 */
    entry_stat_t st[BENCH_MAX_ALGOS];
    uint32_t done, agree;          /* entries; A* agreeing with the stated octile optimum */
    double worst;                  /* the largest |A* - octile| */
} entry_bench_t;

/* For each entry of the .scen (its map beside it): A* with the benchmark's
 * rule (no corner cutting, c = 0) against the stated octile optimum, and
 * every algorithm of b at b->clearance. limit 0: every entry. Exit status:
 * 0, 2 when A* disagrees with a stated optimum, 1 bad input. */
int bench_movingai(const char *scen_path, uint32_t limit, const char *csv_path,
                   const char *paths_path, entry_bench_t *b);

/* One query a line of q_path, "sx,sy,gx,gy" in metres ('#' starts a
 * comment, blank lines are skipped), on map_path: every algorithm of b at
 * b->clearance against L*. Exit status 0, or 1 for bad input. */
int bench_queries(const char *map_path, const char *q_path, uint32_t limit, const char *csv_path,
                  const char *paths_path, entry_bench_t *b);

#endif
