/* amr_sim plan and amr_sim demo: one path as JSON, and the paper's five
 * optimizers beside the default planner over several seeds (Table 3). */
#include "plan.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/mission.h"
#include "amr/planner.h"
#include "clock.h"
#include "cost.h"
#include "errors.h"
#include "json_out.h"
#include "options.h"
#include "planners.h"
#include "ranges.h"
#include "robot_load.h"
#include "stats.h"

static const char k_plan_help_text[] =
    "usage: amr_sim plan --map FILE --start X,Y --goal X,Y [options]\n"
    "\n"
    "Plans a collision-free path and prints one JSON object on stdout:\n"
    "  algorithm, seed, success, length (m), waypoints [[x,y],...] from start\n"
    "  to goal, best_iteration, iterations, evaluations, plan_ms, and more.\n"
    "\n"
    "options:\n"
    "  --map FILE        the map, one of:\n"
    "                    - ROS map_server YAML naming its image: PGM (P5 or P2,\n"
    "                      8- or 16-bit) or PNG (any colour type and depth);\n"
    "                      occupancy as map_server computes it (trinary, scale,\n"
    "                      raw; unknown counts as occupied)\n"
    "                    - MovingAI grid: a FILE.map, or any file whose first\n"
    "                      line is 'type octile'; 1 m cells, origin (0, 0),\n"
    "                      '.', 'G', 'S' free, anything else an obstacle\n"
    "  --start X,Y       start, metres in the map frame\n"
    "  --goal X,Y        goal, metres in the map frame\n"
    "  --algo NAME       pso, cpso, mcpso, fa, hfamcpso (default), or a baseline:\n"
    "                    ga (genetic algorithm, same encoding), astar (8-connected\n"
    "                    grid), thetastar (any-angle), visgraph (exact L*)\n"
    "  --seed N          PRNG seed, 0..4294967295 (default 1)\n"
    "  --clearance C     metres kept from every obstacle and the map border,\n"
    "                    [0, " HOST_STR(HOST_CLEARANCE_MAX) "] (default 0.15 = robot radius L/2 0.125\n"
    "                    + margin 0.025)\n"
    "  --particles P     swarm size, 2..%d (default 50)\n"
    "  --iterations T    iterations, 1..%d (default 100)\n"
    "  --waypoints K     intermediate waypoints, 1..%d (default: paper 6,\n"
    "                    otherwise chosen from the seed path)\n"
    "  --paper           the paper-faithful optimizer: random initialisation,\n"
    "                    Table 2 parameters, no seeding and no refinement\n"
    "  --polish          default mode: run the swarm on the path even where the\n"
    "                    corridor stage left it nothing to gain (it runs anyway\n"
    "                    with --cost, or when the corridor stage failed)\n"
    "  --history         add \"history\": best cost after each iteration\n"
    "  --tracking-margin M  plan as 'amr_sim run' plans (its mission's planner, one\n"
    "                    of pso, cpso, mcpso, fa, hfamcpso, ga): at the clearance +\n"
    "                    M + 0.01 m fillet slack, else + M, else the clearance;\n"
    "                    bends merged for the trajectory's fillets. M in\n"
    "                    [0, " HOST_STR(HOST_CLEARANCE_MAX) "]; run's margin is 0.05, so with\n"
    "                    --tracking-margin 0.05 the waypoints are the path run\n"
    "                    drives (and 'run --path' takes this JSON). Adds\n"
    "                    tracking_margin, planning_clearance, trajectory_clearance\n"
    "  --robot-model FILE  the robot run drives (robots/README.md; default the\n"
    "                    paper's): its wheel base merges the bends with\n"
    "                    --tracking-margin, its body weighs --cost energy, as in\n"
    "                    run; echoed as \"robot_model\"\n"
    "  --cost SPEC       objective of the swarm planners and ga instead of the\n"
    "                    length, e.g. length=1,energy=30 (terms: length,\n"
    "                    clearance, smooth, energy, each at most once; weights\n"
    "                    in [0, " HOST_STR(HOST_WEIGHT_MAX) "]; docs/equations.md); adds\n"
    "                    \"objective\": its weights, the path's terms and value\n"
    "  --memory MODE     host (default): workspaces sized for the map (the\n"
    "                    default planner seeds from Theta* over every cell);\n"
    "                    firmware: the core's fixed memory only, as on the\n"
    "                    target (coarse lattice, flood fallback), same answers\n"
    "  -h, --help        this text\n"
    "\n"
    "exit status: 0 path found; 2 no path: the default planner and the grid\n"
    "baselines say why on stderr (start or goal blocked, or not connected\n"
    "through the free cells: searched exhaustively); 1 bad input, usage or a\n"
    "capacity exceeded (named with its limit and value)\n";
static const char *const k_plan_help[] = {k_plan_help_text, NULL};

static const char k_demo_help_text[] =
    "usage: amr_sim demo --map FILE --start X,Y --goal X,Y [--seeds N] [--clearance C]\n"
    "\n"
    "Runs PSO, CPSO, MCPSO, FA and HFAMCPSO in paper mode and the default\n"
    "planner on one map for seeds 1..N (default 10) and prints a Table-3-style\n"
    "comparison: best and median length, best iteration, evaluations, time.\n"
    "--map takes what 'amr_sim plan' takes (map_server YAML with a PGM or PNG\n"
    "image, or a MovingAI .map).\n";
static const char *const k_demo_help[] = {k_demo_help_text, NULL};

static amr_planner_t g_planner; /* host-side instance (the firmware keeps its own) */
static float g_history[AMR_MAX_ITERATIONS];

static json_t *plan_json(const options_t *o, const host_result_t *r, bool history)
{
    const amr_plan_request_t *req = &o->req;
    json_t *j = json_object();
    jset(j, "algorithm", jstr(o->algo));
    jset(j, "seed", json_integer(req->seed));
    jset(j, "paper", json_boolean(req->paper));
    jset(j, "set", o->set.text[0] != '\0' ? jstr(o->set.text) : json_null());
    jset(j, "success", json_boolean(r->success));
    jset(j, "length", jreal((double)r->length));
    jset(j, "waypoints", jpoints(r->path, r->n));
    jset(j, "best_iteration", json_integer(r->best_iteration));
    jset(j, "iterations", json_integer(r->iterations));
    jset(j, "evaluations", json_integer(r->evaluations));
    jset(j, "search_checks", json_integer(r->search_checks));
    jset(j, "optimizer_waypoints", json_integer(r->waypoints));
    jset(j, "best_cost", jreal((double)r->best_cost));
    jset(j, "clearance", jreal((double)req->clearance));
    jset(j, "plan_ms", jreal(r->ms));
    amr_algo_t core_algo;
    bool core = strcmp(o->algo, "default") == 0 || amr_algo_parse(o->algo, &core_algo) == AMR_OK;
    if (!req->paper && core) {
        jset(j, "seed_search", jstr(host_seed_name(r->seed_kind)));
        jset(j, "seed_length", jreal((double)r->seed_length));
        jset(j, "corridor", json_boolean(r->corridor));
    }
    if (!r->success) {
        jset(j, "proof", jstr(host_proof_name(r->proof)));
    }
    if (history) {
        json_t *h = json_array();
        for (uint32_t i = 0; i < r->iterations && i < AMR_MAX_ITERATIONS; ++i) {
            json_array_append_new(h, jreal((double)g_history[i]));
        }
        jset(j, "history", h);
    }
    if (o->have_cost) {
        jset(j, "objective", cost_objective_json(&o->objective, req->map, req->clearance, r->path, r->n));
    }
    return j;
}

/* --tracking-margin: the path as a mission plans it (amr_mission_plan_path),
 * into out like host_plan's answer; *plan_c and *traj_c its clearances. */
static amr_err_t mission_plan(const options_t *o, const host_robot_t *robot, host_result_t *out,
                              float *plan_c, float *traj_c)
{
    static amr_plan_result_t res;
    memset(out, 0, sizeof *out);
    if (host_planner_prepare(&g_planner, o->req.map, o->memory) != AMR_OK) {
        out->cap_what = "memory";
        return AMR_ERR_CAPACITY;
    }
    amr_mission_config_t cfg; /* the robot a run drives: its wheel base merges the bends */
    amr_mission_config_default(&cfg, o->req.map);
    amr_mission_config_set_robot(&cfg, &robot->model);
    double t0 = now_ms();
    amr_err_t err = amr_mission_plan_path(&g_planner, &o->req, o->tracking_margin, cfg.robot.L,
                                          g_history, AMR_MAX_ITERATIONS, &res, plan_c, traj_c);
    out->ms = now_ms() - t0;
    out->success = err == AMR_OK;
    out->length = res.length;
    out->path = res.path;
    out->n = res.success ? res.n_points : 0;
    out->best_cost = res.best_cost;
    out->best_iteration = res.best_iteration;
    out->iterations = res.iterations;
    out->evaluations = res.evaluations;
    out->search_checks = res.search_checks;
    out->waypoints = res.waypoints;
    out->proof = res.proof;
    out->seed_kind = res.seed_kind;
    out->seed_length = res.seed_length;
    out->corridor = res.corridor;
    if (err == AMR_ERR_CAPACITY) {
        bool merged = res.success; /* the path was found, but has too many corners to drive */
        out->cap_what = merged ? "path points (a mission drives AMR_TRAJ_MAX_POINTS)"
                        : res.cap_kind == AMR_CAP_PATH_POINTS ? "path points" : "cells";
        out->cap_limit = merged ? AMR_TRAJ_MAX_POINTS : res.cap_limit;
        out->cap_need = merged ? res.n_points : res.cap_need;
        out->success = false;
    }
    return err;
}

/* plan --tracking-margin with a planner a run does not take: one line. */
static int margin_algo_error(const char *algo)
{
    char msg[MSG_LEN], list[256];
    snprintf(msg, sizeof msg, "--tracking-margin: plans as a run's mission does, with %s (not %s)",
             host_algo_list(HOST_ALGO_MISSION, list, sizeof list), algo);
    return usage_error(msg);
}

int cmd_plan(int argc, char **argv)
{
    static options_t o;
    int rc = parse_options(argc, argv, CMD_PLAN, k_plan_help, &o);
    if (rc >= 0) {
        return rc;
    }
    static host_robot_t robot; /* --robot-model, else the paper's: the robot run drives */
    char msg[MSG_LEN];
    if (o.robot_model == NULL) {
        host_robot_builtin(&robot);
    } else if (host_robot_load(o.robot_model, &robot, msg, sizeof msg) != AMR_OK) {
        return usage_error(msg);
    }
    if (o.have_cost) {
        amr_objective_set_robot(&o.objective, &robot.model);
    }
    amr_host_map_t hm;
    if (load_map(o.map, &hm) != EXIT_SUCCESS) {
        return EXIT_FAILURE;
    }
    o.req.map = &hm.map;
    host_result_t res;
    float plan_c = o.req.clearance, traj_c = o.req.clearance;
    if (o.have_tracking_margin && !host_algo_known(o.algo, HOST_ALGO_MISSION)) {
        amr_host_map_free(&hm);
        return margin_algo_error(o.algo);
    }
    amr_err_t err = o.have_tracking_margin
                        ? mission_plan(&o, &robot, &res, &plan_c, &traj_c)
                        : host_plan(o.algo, &o.req, o.memory, g_history, AMR_MAX_ITERATIONS, &res);
    if (err == AMR_ERR_CAPACITY) {
        host_plan_reason(o.algo, err, &res, &o.req, o.map, msg, sizeof msg);
        amr_host_map_free(&hm);
        return usage_error(msg);
    }
    if (err != AMR_OK && err != AMR_ERR_NO_PATH && err != AMR_ERR_BLOCKED) {
        rc = request_error(err, &o.req, o.map);
        amr_host_map_free(&hm);
        return rc;
    }
    json_t *out = plan_json(&o, &res, o.history);
    if (o.have_tracking_margin) {
        jset(out, "tracking_margin", jreal((double)o.tracking_margin));
        jset(out, "planning_clearance", jreal((double)plan_c));
        jset(out, "trajectory_clearance", jreal((double)traj_c));
    }
    jset(out, "robot_model", host_robot_json(&robot));
    if (json_print_stdout(out) != EXIT_SUCCESS) {
        amr_host_map_free(&hm);
        return EXIT_FAILURE; /* its line is out */
    }
    if (!res.success) {
        host_plan_reason(o.algo, err, &res, &o.req, o.map, msg, sizeof msg);
        fprintf(stderr, "amr_sim: %s\n", msg);
    }
    amr_host_map_free(&hm);
    return res.success ? EXIT_SUCCESS : EXIT_NOPATH;
}

/* One row of the demo table: req's algorithm over seeds 1..seeds; -1, or
 * the exit status of a refused request. */
static int demo_row(const options_t *o, amr_plan_request_t req, const amr_map_t *map)
{
    static double len[OPT_MAX_SEEDS], ms[OPT_MAX_SEEDS];
    uint32_t ok = 0, evals = 0, best_it = 0;
    double best = 1e300;
    for (uint32_t s = 0; s < o->seeds; ++s) {
        req.seed = s + 1;
        amr_plan_result_t res;
        if (host_planner_prepare(&g_planner, map, o->memory) != AMR_OK) {
            return usage_error("out of memory for the planner's workspace");
        }
        double t0 = now_ms();
        amr_err_t err = amr_plan(&g_planner, &req, NULL, 0, &res);
        ms[s] = now_ms() - t0;
        if (err != AMR_OK && err != AMR_ERR_NO_PATH) {
            return request_error(err, &o->req, o->map);
        }
        len[ok] = (double)res.length;
        if (res.success) {
            if ((double)res.length < best) {
                best = (double)res.length;
                best_it = res.best_iteration;
            }
            ++ok;
        }
        evals = res.evaluations;
    }
    char name[32];
    snprintf(name, sizeof name, "%s%s", amr_algo_name(req.algo), req.paper ? "" : " (default)");
    double med_ms = host_median(ms, o->seeds);
    if (ok > 0) {
        printf("| %-19s | %3u/%-3u | %15.3f | %17.3f | %10u | %11u | %16.2f |\n", name,
               (unsigned)ok, (unsigned)o->seeds, best, host_median(len, ok), (unsigned)best_it,
               (unsigned)evals, med_ms);
    } else {
        printf("| %-19s | %3u/%-3u | %15s | %17s | %10s | %11u | %16.2f |\n", name, 0u,
               (unsigned)o->seeds, "-", "-", "-", (unsigned)evals, med_ms);
    }
    return -1;
}

int cmd_demo(int argc, char **argv)
{
    static options_t o;
    int rc = parse_options(argc, argv, CMD_DEMO, k_demo_help, &o);
    if (rc >= 0) {
        return rc;
    }
    o.seeds = o.seeds ? o.seeds : 10u;
    amr_host_map_t hm;
    if (load_map(o.map, &hm) != EXIT_SUCCESS) {
        return EXIT_FAILURE;
    }
    o.req.map = &hm.map;
    printf("Case: %s, start (%.3f, %.3f) -> goal (%.3f, %.3f), clearance %.3f m, seeds 1..%u\n",
           o.map, (double)o.start[0], (double)o.start[1], (double)o.goal[0], (double)o.goal[1],
           (double)o.req.clearance, (unsigned)o.seeds);
    printf("(paper mode: 50 particles x 100 iterations, K = 6, Table 2 parameters)\n\n");
    printf("| algorithm           | success | best length (m) | median length (m) | best iter. "
           "| evaluations | median time (ms) |\n");
    printf("|---------------------|---------|-----------------|-------------------|------------"
           "|-------------|------------------|\n");
    /* the paper's five in paper mode, then the default planner */
    for (int row = 0; row <= AMR_ALGO_SWARM_COUNT && rc < 0; ++row) {
        amr_plan_request_t req = o.req;
        req.algo = row < AMR_ALGO_SWARM_COUNT ? (amr_algo_t)row : AMR_ALGO_HFAMCPSO;
        req.paper = row < AMR_ALGO_SWARM_COUNT;
        rc = demo_row(&o, req, &hm.map);
    }
    if (rc < 0) {
        printf("\nPaper, Table 3 (best of several runs): PSO 7.508, CPSO 7.392, MCPSO 7.385, "
               "FA 7.436, HFAMCPSO 7.374 m\n"
               "Paper mode starts from random waypoints and often ends infeasible on maps with\n"
               "doorways; the default planner seeds the swarm from a coarse search and refines\n"
               "its answer (docs/equations.md). docs/reports/results.md compares both with the\n"
               "exact L*.\n");
        rc = EXIT_SUCCESS;
    }
    amr_host_map_free(&hm);
    return rc;
}
