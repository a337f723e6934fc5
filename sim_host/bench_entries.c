#include "bench_entries.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/collide.h"
#include "errors.h"
#include "file_open.h"
#include "json_out.h"
#include "movingai.h"
#include "options.h"
#include "output.h"
#include "scenario_load.h"
#include "stats.h"

/* One path as a JSON line of --paths; a path json_print refuses (its one
 * line is out) fails the bench and ends the file. */
static void write_path_json(entry_bench_t *b, uint32_t line, const char *algo, const float *xy,
                            uint32_t n)
{
    if (b->refused) {
        return;
    }
    json_t *j = json_object();
    jset(j, "line", json_integer(line));
    jset(j, "algorithm", jstr(algo));
    jset(j, "waypoints", jpoints(xy, n));
    b->refused = json_print(b->paths, &b->paths_err, j) != EXIT_SUCCESS;
}

/* One CSV row, every text field quoted where it needs it (RFC 4180). */
static void csv_row(entry_bench_t *b, uint32_t line, const char *map, const float s[2],
                    const float g[2], double octile, const char *algo, const char *status,
                    const char *reason, double len, double lstar, double ms, const char *seed,
                    int corridor)
{
    FILE *f = b->csv;
    int *e = &b->csv_err;
    if (f == NULL) {
        return;
    }
    out_printf(f, e, "%u,", (unsigned)line);
    out_csv_field(f, e, map, ',');
    out_printf(f, e, "%.9g,%.9g,%.9g,%.9g,%.9g,", (double)s[0], (double)s[1], (double)g[0],
               (double)g[1], octile);
    out_csv_field(f, e, algo, ',');
    out_csv_field(f, e, status, ',');
    out_csv_field(f, e, reason, ',');
    out_printf(f, e, "%.9g,%.9g,%.9g,%.9g,%.6f,", len, lstar, len / lstar, len / octile, ms);
    out_csv_field(f, e, seed, ',');
    out_printf(f, e, "%d\n", corridor);
}

/* The benchmark's own check: A* without corner cutting at c = 0 against
 * the stated octile optimum. */
static void octile_check(entry_bench_t *b, const amr_plan_request_t *req, uint32_t line,
                         const char *map_name, const char *map_path, double octile)
{
    char msg[MSG_LEN] = "";
    host_result_t res;
    amr_plan_request_t r0 = *req;
    r0.clearance = 0.0f;
    amr_err_t err = host_plan("astar-octile", &r0, b->memory, NULL, 0, &res);
    double alen = err == AMR_OK ? (double)res.length : (double)NAN;
    double diff = alen - octile;
    bool ok = err == AMR_OK && fabs(diff) <= 1e-4 * fmax(1.0, octile);
    b->agree += ok;
    if (err == AMR_OK && fabs(diff) > b->worst) b->worst = fabs(diff);
    if (err != AMR_OK) b->worst = (double)INFINITY;
    if (err != AMR_OK) {
        host_plan_reason("astar", err, &res, &r0, map_path, msg, sizeof msg);
    }
    csv_row(b, line, map_name, r0.start, r0.goal, octile, "astar-octile",
            err == AMR_OK ? "ok" : (err == AMR_ERR_NO_PATH ? "no_path" : "error"), msg, alen,
            (double)NAN, res.ms, "", 0);
}

/* L* from visgraph (its run is also visgraph's row when listed): the
 * result, with its path copied out of the baselines' buffer, which the next
 * plans reuse. */
static amr_err_t lstar_of(entry_bench_t *b, const amr_plan_request_t *req, host_result_t *vis)
{
    static float *vis_path;
    static uint32_t vis_cap;
    amr_err_t err = host_plan("visgraph", req, b->memory, NULL, 0, vis);
    if (vis->n > vis_cap) {
        float *grown = realloc(vis_path, sizeof(float) * 2u * vis->n);
        if (grown == NULL) {
            vis->n = 0;
            return AMR_ERR_CAPACITY;
        }
        vis_path = grown;
        vis_cap = vis->n;
    }
    if (vis->n > 0) {
        memcpy(vis_path, vis->path, sizeof(float) * 2u * vis->n);
        vis->path = vis_path;
    }
    return err;
}

/* One algorithm's result on an entry into its statistics; its CSV status
 * ("ok", "no_path", "error") and the reason of a failure in msg. */
static const char *tally(entry_bench_t *b, unsigned a, amr_err_t err, const host_result_t *res,
                         const amr_plan_request_t *req, uint32_t line, const char *map_path,
                         double lstar, float *astar_len, char *msg, size_t len)
{
    entry_stat_t *s = &b->st[a];
    s->run++;
    msg[0] = '\0';
    if (err == AMR_OK && res->success) {
        double l = (double)res->length;
        s->solved++;
        s->ms[s->n_ms++] = res->ms;
        if (isfinite(lstar) && lstar > 0.0) {
            s->ratio[s->n_ratio++] = l / lstar;
        }
        if (strcmp(b->algos[a], "astar") == 0) {
            *astar_len = res->length;
        } else if (isfinite(*astar_len) && l > (double)*astar_len * (1.0 + 1e-6)) {
            s->longer_than_astar++;
        }
        if (b->paths) {
            write_path_json(b, line, b->algos[a], res->path, res->n);
        }
        return "ok";
    }
    bool no_path = err == AMR_ERR_NO_PATH || err == AMR_ERR_BLOCKED;
    if (no_path) s->no_path++; else s->errors++;
    host_plan_reason(b->algos[a], err, res, req, map_path, msg, len);
    return no_path ? "no_path" : "error";
}

/* One entry: the octile check (when octile is finite), L*, every algorithm. */
static void run_entry(entry_bench_t *b, amr_plan_request_t *req, uint32_t line,
                      const char *map_name, const char *map_path, double octile)
{
    char msg[MSG_LEN];
    ++b->done;
    if (isfinite(octile)) {
        octile_check(b, req, line, map_name, map_path, octile);
    }
    req->clearance = b->clearance;
    const amr_map_t *m = req->map;
    const bool blocked_s = !amr_point_free(m, req->start[0], req->start[1], b->clearance);
    const bool blocked_g = !amr_point_free(m, req->goal[0], req->goal[1], b->clearance);
    host_result_t vis, res;
    memset(&vis, 0, sizeof vis);
    amr_err_t vis_err = AMR_ERR_STATE;
    bool vis_listed = false;
    for (unsigned a = 0; a < b->na; ++a) vis_listed = vis_listed || strcmp(b->algos[a], "visgraph") == 0;
    double lstar = (double)NAN;
    if ((b->lstar || vis_listed) && !blocked_s && !blocked_g) {
        vis_err = lstar_of(b, req, &vis);
        lstar = vis_err == AMR_OK && vis.success ? (double)vis.length : (double)NAN;
    }
    float astar_len = NAN;
    for (unsigned a = 0; a < b->na; ++a) {
        if (blocked_s || blocked_g) {
            snprintf(msg, sizeof msg, "the %s is within the clearance %.9g m of an obstacle",
                     blocked_s ? "start" : "goal", (double)b->clearance);
            b->st[a].not_run++;
            csv_row(b, line, map_name, req->start, req->goal, octile, b->algos[a], "not_run",
                    msg, (double)NAN, lstar, 0.0, "", 0);
            continue;
        }
        amr_err_t err = vis_err;
        if (strcmp(b->algos[a], "visgraph") == 0) {
            res = vis;
        } else {
            err = host_plan(b->algos[a], req, b->memory, NULL, 0, &res);
        }
        const char *status = tally(b, a, err, &res, req, line, map_path, lstar, &astar_len, msg, sizeof msg);
        double l = strcmp(status, "ok") == 0 ? (double)res.length : (double)NAN;
        csv_row(b, line, map_name, req->start, req->goal, octile, b->algos[a], status, msg, l,
                lstar, res.ms, res.seed_kind == AMR_SEED_NONE ? "" : host_seed_name(res.seed_kind),
                res.corridor ? 1 : 0);
    }
}

/* Opens the outputs and the statistics; EXIT_SUCCESS or an exit status. */
static int entry_bench_open(entry_bench_t *b, size_t n, const char *csv_path,
                            const char *paths_path)
{
    char msg[MSG_LEN];
    for (unsigned a = 0; a < b->na; ++a) {
        b->st[a].ratio = calloc(n ? n : 1, sizeof(double));
        b->st[a].ms = calloc(n ? n : 1, sizeof(double));
        if (b->st[a].ratio == NULL || b->st[a].ms == NULL) {
            return usage_error("out of memory");
        }
    }
    int e = 0;
    if (csv_path != NULL && (b->csv = host_open_write(csv_path, &e)) == NULL) {
        snprintf(msg, sizeof msg, "--csv: cannot write '%s': %s", csv_path, host_open_error(e));
        return usage_error(msg);
    }
    if (paths_path != NULL && (b->paths = host_open_write(paths_path, &e)) == NULL) {
        snprintf(msg, sizeof msg, "--paths: cannot write '%s': %s", paths_path, host_open_error(e));
        return usage_error(msg);
    }
    if (b->csv) {
        out_printf(b->csv, &b->csv_err, "line,map,start_x,start_y,goal_x,goal_y,optimal,algorithm,status,reason,"
                        "length,lstar,ratio_lstar,ratio_octile,time_ms,seed_search,corridor\n");
    }
    return EXIT_SUCCESS;
}

/* The summary per algorithm on stdout. */
static void entry_summary(const entry_bench_t *b, const char *what, bool octile, int *err)
{
    if (octile) {
        out_printf(stdout, err, "movingai %s: %u entries, %u agree with the stated optimum (within "
                   "1e-4 relative), worst |A* - optimal| %.9g cells\n", what, (unsigned)b->done,
                   (unsigned)b->agree, b->worst);
    } else {
        out_printf(stdout, err, "queries %s: %u entries\n", what, (unsigned)b->done);
    }
    for (unsigned a = 0; a < b->na; ++a) {
        const entry_stat_t *s = &b->st[a];
        double med_ms = host_percentile(s->ms, s->n_ms, 0.5);
        out_printf(stdout, err, "  %s: run %u, solved %u, no path %u, errors %u, not run %u",
                   b->algos[a], (unsigned)s->run, (unsigned)s->solved, (unsigned)s->no_path,
                   (unsigned)s->errors, (unsigned)s->not_run);
        if (s->n_ratio > 0) {
            out_printf(stdout, err, "; L/L* median %.6f, p95 %.6f, worst %.6f",
                       host_percentile(s->ratio, s->n_ratio, 0.5),
                       host_percentile(s->ratio, s->n_ratio, 0.95),
                       host_percentile(s->ratio, s->n_ratio, 1.0));
        }
        out_printf(stdout, err, "; longer than A* %u; median %.3f ms\n",
                   (unsigned)s->longer_than_astar, med_ms);
    }
}

/* Closes the outputs (a failed write is exit 1), prints the summary, frees. */
static int entry_bench_close(entry_bench_t *b, int rc, const char *what, bool octile,
                             const char *csv_path, const char *paths_path)
{
    rc = b->refused ? EXIT_FAILURE : rc;
    rc = out_close(b->csv, "--csv", csv_path, b->csv_err, rc);
    rc = out_close(b->paths, "--paths", paths_path, b->paths_err, rc);
    if (rc == EXIT_SUCCESS) {
        int err = 0;
        entry_summary(b, what, octile, &err);
        rc = out_close(stdout, NULL, NULL, err, rc);
        if (rc == EXIT_SUCCESS && octile && b->agree != b->done) {
            rc = EXIT_NOPATH;
        }
    }
    for (unsigned a = 0; a < b->na; ++a) {
        free(b->st[a].ratio);
        free(b->st[a].ms);
    }
    return rc;
}

/* The MovingAI benchmark: for each entry of the .scen, A* with the
 * benchmark's rule (no corner cutting, c = 0) against the stated octile
 * optimum, and every algorithm of --algos (plus visgraph for L*) at the
 * clearance given (default 0). */
int bench_movingai(const char *scen_path, uint32_t limit, const char *csv_path,
                          const char *paths_path, entry_bench_t *b)
{
    char msg[MSG_LEN];
    size_t n = 0;
    if (amr_movingai_scen_load(scen_path, NULL, 0, &n, msg, sizeof msg) != AMR_OK) {
        return usage_error(msg);
    }
    if (n > OPT_MAX_ENTRIES) {
        snprintf(msg, sizeof msg, "%s: more than %u entries", scen_path, OPT_MAX_ENTRIES);
        return usage_error(msg);
    }
    amr_movingai_scen_t *e = calloc(n ? n : 1, sizeof *e);
    if (e == NULL) {
        return usage_error("out of memory");
    }
    int rc = amr_movingai_scen_load(scen_path, e, n, &n, msg, sizeof msg) != AMR_OK
                 ? usage_error(msg) : entry_bench_open(b, n, csv_path, paths_path);
    char dir[AMR_SCN_PATH_LEN];
    snprintf(dir, sizeof dir, "%s", scen_path);
    char *slash = strrchr(dir, '/');
    if (slash) slash[1] = '\0'; else dir[0] = '\0';
    amr_host_map_t hm;
    memset(&hm, 0, sizeof hm);
    char loaded[AMR_SCN_PATH_LEN + AMR_MOVINGAI_NAME_LEN] = "";
    for (size_t i = 0; rc == EXIT_SUCCESS && i < n && (limit == 0 || b->done < limit); ++i) {
        const char *base_name = strrchr(e[i].map_name, '/');
        base_name = base_name ? base_name + 1 : e[i].map_name;
        char mp[AMR_SCN_PATH_LEN + AMR_MOVINGAI_NAME_LEN];
        if ((size_t)snprintf(mp, sizeof mp, "%s%s", dir, base_name) >= sizeof loaded) {
            snprintf(msg, sizeof msg, "%.200s:%u: map path too long", scen_path, (unsigned)e[i].line);
            rc = usage_error(msg);
            break;
        }
        if (strcmp(mp, loaded) != 0) {
            amr_host_map_free(&hm);
            if (amr_movingai_map_load(mp, 1.0, &hm, msg, sizeof msg) != AMR_OK) {
                rc = usage_error(msg);
                break;
            }
            snprintf(loaded, sizeof loaded, "%s", mp);
        }
        if (hm.map.width != e[i].map_width || hm.map.height != e[i].map_height) {
            snprintf(msg, sizeof msg, "%.200s:%u: map size %ux%u differs from %.200s (%ux%u)",
                     scen_path, (unsigned)e[i].line, (unsigned)e[i].map_width,
                     (unsigned)e[i].map_height, mp, (unsigned)hm.map.width,
                     (unsigned)hm.map.height);
            rc = usage_error(msg);
            break;
        }
        amr_plan_request_t req = *b->base;
        req.map = &hm.map;
        amr_movingai_cell_centre(&hm.map, e[i].start_x, e[i].start_y, req.start);
        amr_movingai_cell_centre(&hm.map, e[i].goal_x, e[i].goal_y, req.goal);
        run_entry(b, &req, e[i].line, base_name, mp, e[i].optimal_length);
    }
    amr_host_map_free(&hm);
    free(e);
    return entry_bench_close(b, rc, scen_path, true, csv_path, paths_path);
}

/* --queries FILE on --map MAP: one query a line, "sx,sy,gx,gy" in metres
 * ('#' starts a comment, blank lines are skipped); every algorithm of
 * --algos on each, at --clearance (default 0.15), against L*. */
int bench_queries(const char *map_path, const char *q_path, uint32_t limit,
                         const char *csv_path, const char *paths_path, entry_bench_t *b)
{
    char msg[MSG_LEN];
    int e = 0;
    FILE *qf = host_open_read(q_path, &e);
    if (qf == NULL) {
        snprintf(msg, sizeof msg, "--queries: cannot open '%s': %s", q_path, host_open_error(e));
        return usage_error(msg);
    }
    size_t n = 0;
    char line[512];
    while (fgets(line, sizeof line, qf) != NULL) ++n;
    rewind(qf);
    amr_host_map_t hm;
    memset(&hm, 0, sizeof hm);
    int rc = load_map(map_path, &hm);
    if (rc == EXIT_SUCCESS) {
        rc = entry_bench_open(b, n, csv_path, paths_path);
    }
    const char *base_name = strrchr(map_path, '/');
    base_name = base_name ? base_name + 1 : map_path;
    for (uint32_t ln = 1; rc == EXIT_SUCCESS && fgets(line, sizeof line, qf) != NULL &&
                          (limit == 0 || b->done < limit); ++ln) {
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        char *p = line;
        while (*p == ' ' || *p == '\t') ++p;
        if (*p == '\n' || *p == '\r' || *p == '\0') continue;
        float v[4];
        int used = 0;
        if (sscanf(p, "%f,%f,%f,%f%n", &v[0], &v[1], &v[2], &v[3], &used) != 4 ||
            strspn(p + used, " \t\r\n") != strlen(p + used) || !isfinite(v[0]) ||
            !isfinite(v[1]) || !isfinite(v[2]) || !isfinite(v[3])) {
            p[strcspn(p, "\r\n")] = '\0';
            snprintf(msg, sizeof msg, "%.200s:%u: expected sx,sy,gx,gy (metres), got '%.100s'",
                     q_path, (unsigned)ln, p);
            rc = usage_error(msg);
            break;
        }
        amr_plan_request_t req = *b->base;
        req.map = &hm.map;
        req.start[0] = v[0];
        req.start[1] = v[1];
        req.goal[0] = v[2];
        req.goal[1] = v[3];
        const float *bad = NULL;
        for (int k = 0; k < 2 && bad == NULL; ++k) {
            const float *q = k ? req.goal : req.start;
            if (!(q[0] >= hm.map.origin_x && q[0] <= hm.map.origin_x + amr_map_width_m(&hm.map) &&
                  q[1] >= hm.map.origin_y && q[1] <= hm.map.origin_y + amr_map_height_m(&hm.map))) {
                bad = q;
            }
        }
        if (bad != NULL) {
            snprintf(msg, sizeof msg, "%.200s:%u: (%.9g, %.9g) is outside the map %.200s", q_path,
                     (unsigned)ln, (double)bad[0], (double)bad[1], map_path);
            rc = usage_error(msg);
            break;
        }
        run_entry(b, &req, ln, base_name, map_path, (double)NAN);
    }
    fclose(qf);
    amr_host_map_free(&hm);
    return entry_bench_close(b, rc, q_path, false, csv_path, paths_path);
}

