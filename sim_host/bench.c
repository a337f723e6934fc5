#include "bench.h"
#include "bench_entries.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amr/baselines.h"
#include "amr/collide.h"
#include "errors.h"
#include "file_open.h"
#include "json_out.h"
#include "movingai.h"
#include "options.h"
#include "output.h"
#include "planners.h"
#include "robot_load.h"
#include "scenario_load.h"
#include "stats.h"

#define MAX_PROBLEMS 64
#define MAX_ALGOS BENCH_MAX_ALGOS

static amr_objective_t g_bench_obj; /* --cost; the terms of every run are reported */

static const char k_bench_help_text[] =
    "usage: amr_sim bench (--scenario FILE ... | --map FILE --start X,Y --goal X,Y)\n"
    "       amr_sim bench --movingai FILE.scen [--limit N] [--algos LIST] [--paths FILE]\n"
    "       amr_sim bench --map FILE --queries FILE.csv [--limit N] [--algos LIST] [--paths FILE]\n"
    "       amr_sim bench --sizes\n"
    "                     [--algos LIST] [--seeds N] [--seed0 S] [--lstar ALGO|none]\n"
    "                     [--paper] [--particles P] [--iterations T] [--waypoints K]\n"
    "                     [--clearance C] [--cost SPEC] [--csv FILE] [--md FILE]\n"
    "                     [--memory host|firmware] [--robot-model FILE]\n"
    "\n"
    "Runs every algorithm of LIST (comma-separated, default: all) on every\n"
    "problem (each robot of each scenario file is one problem; a scenario's map\n"
    "and --map take what 'amr_sim plan --map' takes: map_server YAML with a PGM\n"
    "or PNG image, or a MovingAI .map) for seeds\n"
    "S .. S+N-1 (default 1 .. 30). L* per problem comes from the exact planner\n"
    "ALGO (default visgraph when built in; 'none' to skip).\n"
    "\n"
    "--csv FILE  one row per run: algorithm,problem,map,robot,seed,solved,length,\n"
    "            lstar,ratio,best_iteration,iterations,evaluations,time_ms, and every\n"
    "            term of the objective for the path: term_length, term_clearance,\n"
    "            term_smooth, term_energy (docs/fleet.md)\n"
    "--cost SPEC objective of the swarm planners, e.g. length=1,energy=30\n"
    "            (length, clearance, smooth, energy; default length=1)\n"
    "--robot-model FILE  the robot description (robots/README.md) whose body and\n"
    "            limits the energy term uses (term_energy, --cost energy); default\n"
    "            a scenario's robot_model, else the paper's robot (robots/paper.yaml)\n"
    "--md FILE   per problem: success rate, best, mean +- std, worst, median best\n"
    "            iteration, median time (default: stdout)\n"
    "--movingai  MovingAI benchmark: for each entry of the .scen (its .map\n"
    "            beside it, as the entry names it, or in the .scen's directory), A*\n"
    "            with the benchmark's rule (no corner cutting, c = 0, 1 m cells)\n"
    "            against the stated octile optimum, and with --algos every\n"
    "            algorithm of LIST at --clearance (default 0 here) against L*\n"
    "            (visgraph; --lstar none skips it) and the octile optimum; CSV\n"
    "            rows per entry and algorithm with the status (ok, no_path,\n"
    "            not_run, error) and its reason; --paths FILE writes every\n"
    "            path found as a JSON line; a summary per algorithm on stdout;\n"
    "            exit 2 when A* disagrees with any stated optimum\n"
    "--queries   with --map: one query a line, sx,sy,gx,gy in metres; the rows and\n"
    "            the summary of --movingai without the octile check, at --clearance\n"
    "            (default 0.15)\n"
    "--memory    the default planner's memory: host (sized for the map) or\n"
    "            firmware (the core's fixed memory, as on the target)\n"
    "--sizes     print the planners' fixed workspace sizes (bytes) as JSON and exit\n"
    "Progress goes to stderr when it is a terminal.\n"
    "exit status: 0 done (whatever the planners found), 1 bad input or usage\n";
static const char *const k_bench_help[] = {k_bench_help_text, NULL};

typedef struct {
    char name[96];
    char map[AMR_SCN_PATH_LEN];
    char robot_model[AMR_SCN_PATH_LEN]; /* its scenario's robot_model, "" none */
    float start[2], goal[2], clearance;
    int robot;
    amr_host_map_t hm;
    float lstar; /* NAN when unknown */
} problem_t;

typedef struct {
    double length, ms;
    uint32_t best_it;
    bool ok;
} run_t;

/* The outputs of a seed bench, each with the errno of its first failed
 * write (output.h). */
typedef struct {
    FILE *csv, *md; /* csv NULL without --csv; md stdout without --md */
    int csv_err, md_err;
} bench_out_t;

static problem_t g_prob[MAX_PROBLEMS];
static run_t g_runs[OPT_MAX_SEEDS];

static bool add_scenario(const char *path, uint32_t *np, float clearance_override, bool have_c,
                         char *msg, size_t len)
{
    static amr_scenario_t sc;
    if (amr_scenario_load(path, &sc, msg, len) != AMR_OK) {
        return false;
    }
    for (uint32_t r = 0; r < sc.n_robots; ++r) {
        if (*np >= MAX_PROBLEMS) {
            snprintf(msg, len, "--scenario: more than %d problems", MAX_PROBLEMS);
            return false;
        }
        problem_t *p = &g_prob[(*np)++];
        memset(p, 0, sizeof *p);
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        if (sc.n_robots > 1) {
            snprintf(p->name, sizeof p->name, "%s#%d", sc.name[0] ? sc.name : base, (int)sc.robot[r].id);
        } else {
            snprintf(p->name, sizeof p->name, "%s", sc.name[0] ? sc.name : base);
        }
        snprintf(p->map, sizeof p->map, "%s", sc.map_path);
        snprintf(p->robot_model, sizeof p->robot_model, "%s", sc.robot_model);
        p->start[0] = sc.robot[r].start[0];
        p->start[1] = sc.robot[r].start[1];
        p->goal[0] = sc.robot[r].goal[0];
        p->goal[1] = sc.robot[r].goal[1];
        p->clearance = have_c ? clearance_override : sc.clearance;
        p->robot = (int)sc.robot[r].id;
    }
    return true;
}

/* The objective's body and limits (the terms of every run, and --cost's
 * energy term): the robot description file, or the built-in with NULL.
 * -1 or the exit status. */
static int bench_robot(const char *file)
{
    static host_robot_t r;
    char msg[MSG_LEN];
    if (file == NULL) {
        host_robot_builtin(&r);
    } else if (host_robot_load(file, &r, msg, sizeof msg) != AMR_OK) {
        return usage_error(msg);
    }
    amr_objective_set_robot(&g_bench_obj, &r.model);
    return -1;
}

/* --robot-model, else the problem's scenario's robot_model, else NULL. */
static const char *problem_robot(const options_t *o, const problem_t *p)
{
    return o->robot_model != NULL ? o->robot_model : p->robot_model[0] != '\0' ? p->robot_model : NULL;
}

/* Splits LIST on commas into algos (validated). */
static bool parse_algos(char *list, const char **algos, unsigned *n, char *msg, size_t len)
{
    *n = 0;
    for (char *tok = strtok(list, ","); tok != NULL; tok = strtok(NULL, ",")) {
        if (!host_algo_known(tok, HOST_ALGO_ANY)) {
            char names[256];
            snprintf(msg, len, "--algos: unknown algorithm '%s' (%s)", tok,
                     host_algo_list(HOST_ALGO_ANY, names, sizeof names));
            return false;
        }
        if (*n >= MAX_ALGOS) {
            snprintf(msg, len, "--algos: more than %d algorithms", MAX_ALGOS);
            return false;
        }
        algos[(*n)++] = tok;
    }
    if (*n == 0) {
        snprintf(msg, len, "--algos: empty list");
        return false;
    }
    return true;
}


/* The problems of a seed bench: each robot of each --scenario, then
 * --map/--start/--goal. */
static int bench_problems(const options_t *o, uint32_t *np)
{
    char msg[MSG_LEN];
    *np = 0;
    for (uint32_t i = 0; i < o->n_scenarios; ++i) {
        if (!add_scenario(o->scenario[i], np, 0.0f, false, msg, sizeof msg)) {
            return usage_error(msg);
        }
    }
    if (o->map != NULL) {
        if (*np >= MAX_PROBLEMS) {
            return usage_error("too many problems");
        }
        problem_t *p = &g_prob[(*np)++];
        memset(p, 0, sizeof *p);
        const char *b = strrchr(o->map, '/');
        snprintf(p->name, sizeof p->name, "%s", b ? b + 1 : o->map);
        snprintf(p->map, sizeof p->map, "%s", o->map);
        p->start[0] = o->start[0];
        p->start[1] = o->start[1];
        p->goal[0] = o->goal[0];
        p->goal[1] = o->goal[1];
    }
    for (uint32_t i = 0; i < *np; ++i) {
        if (o->have_clearance || g_prob[i].clearance == 0.0f) {
            g_prob[i].clearance = o->have_clearance || (o->map != NULL && i == *np - 1)
                                      ? o->req.clearance : g_prob[i].clearance;
        }
    }
    int rc = -1;
    for (uint32_t i = 0; i < *np && rc < 0; ++i) {
        rc = bench_robot(problem_robot(o, &g_prob[i])); /* every model read before any output */
    }
    return rc;
}

/* One run's CSV row: the text fields quoted where they need it (RFC 4180). */
static void csv_run_row(bench_out_t *out, const char *algo, const problem_t *p,
                        const amr_plan_request_t *req, const host_result_t *res, double ratio,
                        const amr_objective_terms_t *tm)
{
    FILE *f = out->csv;
    int *e = &out->csv_err;
    out_csv_field(f, e, algo, ',');
    out_csv_field(f, e, p->name, ',');
    out_csv_field(f, e, p->map, ',');
    out_printf(f, e, "%d,%u,%d,%.9g,%.9g,%.9g,%u,%u,%u,%.6f,%.9g,%.9g,%.9g,%.9g\n", p->robot,
               (unsigned)req->seed, res->success ? 1 : 0,
               res->success ? (double)res->length : (double)NAN, (double)p->lstar, ratio,
               (unsigned)res->best_iteration, (unsigned)res->iterations,
               (unsigned)res->evaluations, res->ms, (double)tm->length, (double)tm->clearance,
               (double)tm->smooth, (double)tm->energy);
}

/* One algorithm on problem p for every seed: a CSV row per run, a Markdown
 * row of the statistics. Returns EXIT_SUCCESS or an exit status. */
static int bench_algo(const char *algo, problem_t *p, amr_plan_request_t *req, uint32_t seeds,
                      uint32_t seed0, host_memory_t memory, bench_out_t *out, bool tty)
{
    host_result_t res;
    uint32_t ok = 0;
    for (uint32_t s = 0; s < seeds; ++s) {
        req->seed = seed0 + s;
        amr_err_t e = host_plan(algo, req, memory, NULL, 0, &res);
        if (e != AMR_OK && e != AMR_ERR_NO_PATH) {
            return request_error(e, req, p->map);
        }
        run_t *r = &g_runs[s];
        r->ok = res.success;
        r->length = (double)res.length;
        r->ms = res.ms;
        r->best_it = res.best_iteration;
        ok += r->ok;
        if (out->csv) {
            double ratio = r->ok && isfinite(p->lstar) ? (double)res.length / (double)p->lstar : (double)NAN;
            /* every term of the objective (objective.h), whatever the weights */
            amr_objective_terms_t tm = {NAN, NAN, NAN, NAN};
            if (r->ok) {
                amr_objective_terms(&g_bench_obj, req->map, req->clearance, res.path, res.n, &tm);
            }
            csv_run_row(out, algo, p, req, &res, ratio, &tm);
        }
        if (tty) {
            fprintf(stderr, "\r%s: %s seed %u/%u   ", p->name, algo, (unsigned)(s + 1), (unsigned)seeds);
        }
    }
    static double lens[OPT_MAX_SEEDS], its[OPT_MAX_SEEDS], mss[OPT_MAX_SEEDS];
    uint32_t k = 0;
    double sum = 0.0, sum2 = 0.0, best = (double)INFINITY, worst = -(double)INFINITY;
    for (uint32_t s = 0; s < seeds; ++s) {
        mss[s] = g_runs[s].ms;
        if (!g_runs[s].ok) continue;
        lens[k] = g_runs[s].length;
        its[k] = g_runs[s].best_it;
        sum += lens[k];
        sum2 += lens[k] * lens[k];
        best = fmin(best, lens[k]);
        worst = fmax(worst, lens[k]);
        ++k;
    }
    double med_ms = host_median(mss, seeds);
    if (k == 0) {
        out_printf(out->md, &out->md_err, "| %s | 0/%u | - | - | - | - | - | %.2f |\n", algo, (unsigned)seeds, med_ms);
        return EXIT_SUCCESS;
    }
    double mean = sum / k, sd = k > 1 ? sqrt(fmax(0.0, (sum2 - k * mean * mean) / (k - 1))) : 0.0;
    char ratio[32] = "-";
    if (isfinite(p->lstar)) snprintf(ratio, sizeof ratio, "%.4f", best / (double)p->lstar);
    out_printf(out->md, &out->md_err, "| %s | %u/%u | %.4f | %.4f ± %.4f | %.4f | %s | %.0f | %.2f |\n", algo,
            (unsigned)ok, (unsigned)seeds, best, mean, sd, worst, ratio, host_median(its, k), med_ms);
    return EXIT_SUCCESS;
}

/* Problems x algorithms x seeds: CSV rows and a Markdown summary. */
static int bench_seeds(const options_t *o, const amr_plan_request_t *base, const char **algos,
                       unsigned na)
{
    char msg[MSG_LEN];
    uint32_t np = 0, seeds = o->seeds ? o->seeds : 30u;
    int rc = bench_problems(o, &np);
    if (rc >= 0) {
        return rc;
    }
    const char *lstar_algo = o->lstar != NULL ? o->lstar : "visgraph";
    FILE *csv = NULL, *md = stdout;
    int open_err = 0;
    if (o->csv != NULL && (csv = host_open_write(o->csv, &open_err)) == NULL) {
        snprintf(msg, sizeof msg, "--csv: cannot write '%s': %s", o->csv, host_open_error(open_err));
        return usage_error(msg);
    }
    if (o->md != NULL && (md = host_open_write(o->md, &open_err)) == NULL) {
        if (csv) fclose(csv);
        snprintf(msg, sizeof msg, "--md: cannot write '%s': %s", o->md, host_open_error(open_err));
        return usage_error(msg);
    }
    rc = EXIT_SUCCESS;
    bool tty = isatty(2);
    bench_out_t out = {csv, md, 0, 0};
    if (csv) {
        out_printf(csv, &out.csv_err, "algorithm,problem,map,robot,seed,solved,length,lstar,ratio,best_iteration,"
                     "iterations,evaluations,time_ms,term_length,term_clearance,term_smooth,"
                     "term_energy\n");
    }
    out_printf(md, &out.md_err, "# amr_sim bench\n\n%s mode; seeds %u..%u; L* from %s.\n",
            base->paper ? "Paper" : "Default", (unsigned)o->seed0, (unsigned)(o->seed0 + seeds - 1),
            lstar_algo);
    for (uint32_t pi = 0; pi < np && rc == EXIT_SUCCESS; ++pi) {
        problem_t *p = &g_prob[pi];
        const char *model = problem_robot(o, p);
        if (bench_robot(model) >= 0 || load_map(p->map, &p->hm) != EXIT_SUCCESS) {
            rc = EXIT_FAILURE;
            break;
        }
        amr_plan_request_t req = *base;
        req.map = &p->hm.map;
        req.start[0] = p->start[0];
        req.start[1] = p->start[1];
        req.goal[0] = p->goal[0];
        req.goal[1] = p->goal[1];
        req.clearance = p->clearance;
        p->lstar = NAN;
        host_result_t res;
        if (strcmp(lstar_algo, "none") != 0) {
            amr_err_t e = host_plan(lstar_algo, &req, o->memory, NULL, 0, &res);
            if (e == AMR_OK && res.success) {
                p->lstar = res.length;
            }
        }
        out_printf(md, &out.md_err, "\n## %s\n\nmap `%s`, start (%.3f, %.3f), goal (%.3f, %.3f), clearance %.3f m\n\n",
                p->name, p->map, (double)p->start[0], (double)p->start[1], (double)p->goal[0],
                (double)p->goal[1], (double)p->clearance);
        if (isfinite(p->lstar)) {
            out_printf(md, &out.md_err, "L* = %.4f m (%s)\n\n", (double)p->lstar, lstar_algo);
        }
        if (model != NULL) {
            out_printf(md, &out.md_err, "robot model `%s`\n\n", model);
        }
        out_printf(md, &out.md_err, "| algorithm | success | best (m) | mean ± std (m) | worst (m) | best/L* | "
                    "median best iter. | median time (ms) |\n");
        out_printf(md, &out.md_err, "|---|---|---|---|---|---|---|---|\n");
        for (unsigned ai = 0; ai < na && rc == EXIT_SUCCESS; ++ai) {
            rc = bench_algo(algos[ai], p, &req, seeds, o->seed0, o->memory, &out, tty);
        }
        amr_host_map_free(&p->hm);
    }
    if (tty) fputs("\n", stderr);
    rc = out_close(csv, "--csv", o->csv, out.csv_err, rc);
    return out_close(md, md == stdout ? NULL : "--md", o->md, out.md_err, rc);
}

int cmd_bench(int argc, char **argv)
{
    static options_t o; /* o.objective outlives the plans that point at it */
    int rc = parse_options(argc, argv, CMD_BENCH, k_bench_help, &o);
    if (rc >= 0) {
        return rc;
    }
    if (o.sizes) {
        json_t *j = json_object();
        jset(j, "amr_planner_t", json_integer((json_int_t)sizeof(amr_planner_t)));
        jset(j, "amr_swarm_t", json_integer((json_int_t)sizeof(amr_swarm_t)));
        jset(j, "amr_search_t", json_integer((json_int_t)sizeof(amr_search_t)));
        jset(j, "amr_ga_t", json_integer((json_int_t)sizeof(amr_ga_t)));
        jset(j, "amr_grid_ws_t", json_integer((json_int_t)sizeof(amr_grid_ws_t)));
        jset(j, "amr_visgraph_ws_t", json_integer((json_int_t)sizeof(amr_visgraph_ws_t)));
        return json_print_stdout(j);
    }
    char msg[MSG_LEN];
    static char algo_buf[512];
    const char *algos[MAX_ALGOS];
    unsigned na = 0;
    for (unsigned i = 0; i < host_algo_count; ++i) algos[na++] = host_algos[i].name;
    if (o.algos != NULL) {
        snprintf(algo_buf, sizeof algo_buf, "%s", o.algos);
        if (!parse_algos(algo_buf, algos, &na, msg, sizeof msg)) {
            return usage_error(msg);
        }
    }
    /* the budget and mode of every plan; seeds and clearances per problem */
    amr_plan_request_t base;
    memset(&base, 0, sizeof base);
    base.particles = o.req.particles;
    base.iterations = o.req.iterations;
    base.waypoints = o.req.waypoints;
    base.paper = o.req.paper;
    base.polish = o.req.polish;
    base.tuning = o.req.tuning; /* --set: points into o */
    if (o.have_cost) {
        g_bench_obj = o.objective;
        base.objective = &g_bench_obj;
    } else {
        amr_objective_default(&g_bench_obj);
    }
    if (o.movingai != NULL || o.queries != NULL) {
        rc = bench_robot(o.robot_model);
        if (rc >= 0) {
            return rc;
        }
        static entry_bench_t eb;
        memset(&eb, 0, sizeof eb);
        eb.algos = algos;
        eb.na = o.algos != NULL ? na : 0;
        eb.lstar = o.algos != NULL && strcmp(o.lstar != NULL ? o.lstar : "visgraph", "none") != 0;
        eb.base = &base;
        eb.memory = o.memory;
        if (o.movingai != NULL) {
            eb.clearance = o.have_clearance ? o.req.clearance : 0.0f;
            return bench_movingai(o.movingai, o.limit, o.csv, o.paths, &eb);
        }
        if (o.map == NULL) {
            return usage_error("--queries: needs --map FILE");
        }
        eb.clearance = o.req.clearance;
        return bench_queries(o.map, o.queries, o.limit, o.csv, o.paths, &eb);
    }
    return bench_seeds(&o, &base, algos, na);
}
