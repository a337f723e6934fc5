#include "options.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cost.h"
#include "ranges.h"
#include "scenario_load.h"
#include "tuning.h"

enum {
    O_MAP = 256, O_START, O_GOAL, O_CLEARANCE, O_ALGO, O_SEED, O_PARTICLES, O_ITERATIONS,
    O_WAYPOINTS, O_PAPER, O_POLISH, O_HISTORY, O_COST, O_MEMORY, O_SEEDS, O_SCENARIO, O_SET,
    O_TRACKING_MARGIN, O_ROBOT_MODEL, O_ROBOT,
    O_MAX_TIME, O_PEER_TIMEOUT, O_PEER_DROP, O_REALTIME, O_UNTIMED, O_LOG, O_REFERENCE_CSV, O_LCM_URL, O_HEADING, O_TRACKER_GAIN, O_PLAN_UNITS, O_REPLAN_AT, O_PATH, O_FAULT,
    O_FAULT_SEED, O_FAULT_OPTION, O_ALGOS, O_LSTAR, O_CSV, O_MD, O_PATHS, O_MOVINGAI, O_QUERIES,
    O_LIMIT, O_SEED0, O_SIZES
};

#define P (1u << CMD_PLAN)
#define D (1u << CMD_DEMO)
#define R (1u << CMD_RUN)
#define B (1u << CMD_BENCH)

typedef struct {
    const char *name;
    int has_arg;
    int id;
    unsigned cmds; /* bit (1 << host_cmd_t) per command that takes it */
} opt_def_t;

/* Every option of every command. */
static const opt_def_t k_opts[] = {
    {"help", no_argument, 'h', P | D | R | B},
    {"map", required_argument, O_MAP, P | D | R | B},
    {"start", required_argument, O_START, P | D | R | B},
    {"goal", required_argument, O_GOAL, P | D | R | B},
    {"clearance", required_argument, O_CLEARANCE, P | D | R | B},
    {"algo", required_argument, O_ALGO, P | R},
    {"seed", required_argument, O_SEED, P | R},
    {"particles", required_argument, O_PARTICLES, P | R | B},
    {"iterations", required_argument, O_ITERATIONS, P | R | B},
    {"waypoints", required_argument, O_WAYPOINTS, P | R | B},
    {"paper", no_argument, O_PAPER, P | R | B},
    {"polish", no_argument, O_POLISH, P | R | B},
    {"history", no_argument, O_HISTORY, P},
    {"tracking-margin", required_argument, O_TRACKING_MARGIN, P},
    {"cost", required_argument, O_COST, P | R | B},
    {"set", required_argument, O_SET, P | R | B},
    {"memory", required_argument, O_MEMORY, P | D | R | B},
    {"seeds", required_argument, O_SEEDS, D | B},
    {"scenario", required_argument, O_SCENARIO, R | B},
    {"robot-model", required_argument, O_ROBOT_MODEL, P | R | B},
    {"robot", required_argument, O_ROBOT, R},
    {"max-time", required_argument, O_MAX_TIME, R},
    {"peer-timeout", required_argument, O_PEER_TIMEOUT, R},
    {"peer-drop", required_argument, O_PEER_DROP, R},
    {"realtime", no_argument, O_REALTIME, R},
    {"untimed", no_argument, O_UNTIMED, R},
    {"log", required_argument, O_LOG, R},
    {"reference-csv", required_argument, O_REFERENCE_CSV, R},
    {"lcm-url", required_argument, O_LCM_URL, R},
    {"heading", required_argument, O_HEADING, R},
    {"tracker-gain", required_argument, O_TRACKER_GAIN, R},
    {"plan-units", required_argument, O_PLAN_UNITS, R},
    {"replan-at", required_argument, O_REPLAN_AT, R},
    {"path", required_argument, O_PATH, R},
    {"fault", required_argument, O_FAULT, R},
    {"fault-seed", required_argument, O_FAULT_SEED, R},
    {"actuation-delay", required_argument, O_FAULT_OPTION, R},
    {"pose-filter", required_argument, O_FAULT_OPTION, R},
    {"motor-limit", required_argument, O_FAULT_OPTION, R},
    {"odometry", required_argument, O_FAULT_OPTION, R},
    {"algos", required_argument, O_ALGOS, B},
    {"lstar", required_argument, O_LSTAR, B},
    {"csv", required_argument, O_CSV, B},
    {"md", required_argument, O_MD, B},
    {"paths", required_argument, O_PATHS, B},
    {"movingai", required_argument, O_MOVINGAI, B},
    {"queries", required_argument, O_QUERIES, B},
    {"limit", required_argument, O_LIMIT, B},
    {"seed0", required_argument, O_SEED0, B},
    {"sizes", no_argument, O_SIZES, B},
};
#define N_OPTS (sizeof k_opts / sizeof k_opts[0])


static void defaults(options_t *o)
{
    memset(o, 0, sizeof *o);
    o->req.algo = AMR_ALGO_HFAMCPSO;
    o->algo = "hfamcpso";
    o->req.seed = 1;
    o->req.clearance = 0.15f;
    o->robot = -1;
    o->peer_timeout = 10.0f;
    o->seed0 = 1;
    sim_faults_init(&o->faults);
}

static bool algo_option(const char *opt, const char *v, host_cmd_t cmd, options_t *o, char *msg,
                        size_t len)
{
    unsigned kinds = cmd == CMD_RUN ? HOST_ALGO_MISSION : HOST_ALGO_ANY;
    if (!host_algo_known(v, kinds)) {
        char list[256];
        snprintf(msg, len, "%s: unknown algorithm '%s' (%s)", opt, v, host_algo_list(kinds, list, sizeof list));
        return false;
    }
    o->algo = v;
    o->have_algo = true;
    if (amr_algo_parse(v, &o->req.algo) != AMR_OK) {
        o->req.algo = AMR_ALGO_HFAMCPSO; /* "default" and the baselines (host_plan) */
    }
    return true;
}

static bool bounded_float(const char *opt, const char *v, float lo, float hi, bool lo_open,
                          float *out, char *msg, size_t len)
{
    if (!cli_float(opt, v, out, msg, len)) {
        return false;
    }
    if (lo_open ? !(*out > lo && *out <= hi) : !(*out >= lo && *out <= hi)) {
        snprintf(msg, len, "%s: '%s' is not in %s%g, %g]", opt, v, lo_open ? "(" : "[", (double)lo,
                 (double)hi);
        return false;
    }
    return true;
}

/* The value v of a problem option id (named opt on the command line). */
static bool read_problem(int id, const char *opt, const char *v, host_cmd_t cmd, options_t *o,
                         char *msg, size_t len)
{
    uint32_t u = 0;
    switch (id) {
    case O_MAP: o->map = v; return true;
    case O_START: o->have_start = true; return cli_pair(opt, v, o->start, msg, len);
    case O_GOAL: o->have_goal = true; return cli_pair(opt, v, o->goal, msg, len);
    case O_CLEARANCE:
        o->have_clearance = true;
        return bounded_float(opt, v, 0.0f, HOST_CLEARANCE_MAX, false, &o->req.clearance, msg, len);
    case O_ALGO: return algo_option(opt, v, cmd, o, msg, len);
    case O_SEED: return cli_uint(opt, v, 0, UINT32_MAX, &o->req.seed, msg, len);
    case O_PARTICLES:
        if (!cli_uint(opt, v, 2, AMR_MAX_PARTICLES, &u, msg, len)) return false;
        o->req.particles = (uint16_t)u;
        return true;
    case O_ITERATIONS:
        if (!cli_uint(opt, v, 1, AMR_MAX_ITERATIONS, &u, msg, len)) return false;
        o->req.iterations = (uint16_t)u;
        return true;
    case O_WAYPOINTS:
        if (!cli_uint(opt, v, 1, AMR_MAX_WAYPOINTS, &u, msg, len)) return false;
        o->req.waypoints = (uint16_t)u;
        return true;
    case O_COST:
        o->have_cost = cost_parse(opt, v, &o->objective, msg, len);
        return o->have_cost;
    case O_MEMORY:
        if (strcmp(v, "host") == 0 || strcmp(v, "firmware") == 0) {
            o->memory = v[0] == 'h' ? HOST_MEMORY_HOST : HOST_MEMORY_FIRMWARE;
            return true;
        }
        snprintf(msg, len, "%s: unknown value '%s' (host, firmware)", opt, v);
        return false;
    case O_SEEDS: return cli_uint(opt, v, 1, OPT_MAX_SEEDS, &o->seeds, msg, len);
    case O_SCENARIO:
        if (o->n_scenarios >= (cmd == CMD_RUN ? 1u : OPT_MAX_FILES)) {
            snprintf(msg, len, "%s: more than %u files", opt, cmd == CMD_RUN ? 1u : OPT_MAX_FILES);
            return false;
        }
        o->scenario[o->n_scenarios++] = v;
        return true;
    case O_SET: return host_set_parse(&o->set, opt, v, cmd == CMD_RUN, msg, len);
    case O_ROBOT_MODEL: o->robot_model = v; return true; /* loaded by run and bench */
    case O_TRACKING_MARGIN:
        o->have_tracking_margin = true;
        return bounded_float(opt, v, 0.0f, HOST_CLEARANCE_MAX, false, &o->tracking_margin, msg, len);
    default: break;
    }
    snprintf(msg, len, "%s: not an option of this command", opt);
    return false;
}

/* The value v of an option of run. */
static bool read_run(int id, const char *opt, const char *v, options_t *o, char *msg, size_t len)
{
    uint32_t u = 0;
    switch (id) {
    case O_ROBOT:
        if (!cli_uint(opt, v, 0, AMR_SCN_MAX_ROBOTS - 1, &u, msg, len)) return false;
        o->robot = (int32_t)u;
        return true;
    case O_MAX_TIME: return bounded_float(opt, v, 0.0f, HOST_TIME_MAX, true, &o->max_time, msg, len);
    case O_PEER_TIMEOUT:
        return bounded_float(opt, v, 0.0f, HOST_TIME_MAX, true, &o->peer_timeout, msg, len);
    case O_PEER_DROP: return bounded_float(opt, v, 0.0f, 0.9f, false, &o->peer_drop, msg, len);
    case O_LOG: o->log = v; return true;
    case O_REFERENCE_CSV: o->reference_csv = v; return true;
    case O_LCM_URL: o->lcm_url = v; return true;
    case O_HEADING:
        o->have_heading = true;
        return bounded_float(opt, v, -(float)HOST_HEADING_MAX, (float)HOST_HEADING_MAX, false,
                             &o->heading, msg, len);
    case O_TRACKER_GAIN: return bounded_float(opt, v, 0.0f, 1.0f, true, &o->tracker_gain, msg, len);
    case O_PLAN_UNITS:
        o->have_plan_units = true;
        return cli_uint(opt, v, 0, 100000000u, &o->plan_units, msg, len);
    case O_REPLAN_AT: return cli_uint(opt, v, 1, UINT32_MAX, &o->replan_at, msg, len);
    case O_PATH: o->path = v; return true;
    case O_FAULT: return sim_faults_parse(&o->faults, opt, v, msg, len);
    case O_FAULT_SEED: return cli_uint(opt, v, 0, UINT32_MAX, &o->faults.hal.seed, msg, len);
    case O_FAULT_OPTION: return sim_faults_option(&o->faults, opt, v, msg, len);
    default: break;
    }
    snprintf(msg, len, "%s: not an option of this command", opt);
    return false;
}

/* The value v of an option of bench. */
static bool read_bench(int id, const char *opt, const char *v, options_t *o, char *msg, size_t len)
{
    switch (id) {
    case O_ALGOS: o->algos = v; return true;
    case O_LSTAR:
        o->lstar = v;
        if (strcmp(v, "none") != 0 && !host_algo_known(v, HOST_ALGO_ANY)) {
            snprintf(msg, len, "%s: unknown algorithm '%s'", opt, v);
            return false;
        }
        return true;
    case O_CSV: o->csv = v; return true;
    case O_MD: o->md = v; return true;
    case O_PATHS: o->paths = v; return true;
    case O_MOVINGAI: o->movingai = v; return true;
    case O_QUERIES: o->queries = v; return true;
    case O_LIMIT: return cli_uint(opt, v, 1, OPT_MAX_ENTRIES, &o->limit, msg, len);
    case O_SEED0: return cli_uint(opt, v, 0, UINT32_MAX - OPT_MAX_SEEDS, &o->seed0, msg, len);
    default: break;
    }
    snprintf(msg, len, "%s: not an option of this command", opt);
    return false;
}

static bool read_value(int id, const char *opt, const char *v, host_cmd_t cmd, options_t *o,
                       char *msg, size_t len)
{
    if (id < O_ROBOT) {
        return read_problem(id, opt, v, cmd, o, msg, len);
    }
    return id < O_ALGOS ? read_run(id, opt, v, o, msg, len) : read_bench(id, opt, v, o, msg, len);
}

static void set_flag(int id, options_t *o)
{
    o->req.paper = o->req.paper || id == O_PAPER;
    o->req.polish = o->req.polish || id == O_POLISH;
    o->history = o->history || id == O_HISTORY;
    o->sizes = o->sizes || id == O_SIZES;
    o->realtime = o->realtime || id == O_REALTIME;
    o->untimed = o->untimed || id == O_UNTIMED;
}

/* --map FILE --start X,Y --goal X,Y */
static int need_problem(const options_t *o)
{
    if (o->map == NULL) {
        return usage_error("missing --map FILE (see --help)");
    }
    if (!o->have_start || !o->have_goal) {
        return usage_error(o->have_start ? "missing --goal X,Y (see --help)"
                                         : "missing --start X,Y (see --help)");
    }
    return -1;
}

/* What every command needs once its options are read. */
static int check_needs(host_cmd_t cmd, options_t *o)
{
    int rc = -1;
    if (cmd == CMD_RUN && o->n_scenarios > 0) {
        if (o->map != NULL || o->have_start || o->have_goal) {
            return usage_error("--scenario names the map, the starts and the goals: drop --map, "
                               "--start and --goal");
        }
        if (o->path != NULL) {
            return usage_error("--path: drives one robot: give --map, not --scenario");
        }
    } else if (cmd == CMD_RUN && o->path != NULL) {
        if (o->map == NULL) {
            return usage_error("missing --map FILE (see --help)"); /* start, goal: the path's */
        }
    } else if (cmd == CMD_BENCH) {
        bool other = o->n_scenarios > 0 || o->movingai != NULL || o->queries != NULL || o->sizes;
        if (o->map != NULL && o->queries == NULL && o->movingai == NULL) {
            rc = need_problem(o);
        } else if (o->map == NULL && !other) {
            return usage_error("nothing to run: give --scenario FILE or --map/--start/--goal (see --help)");
        }
    } else {
        rc = need_problem(o);
    }
    if (rc >= 0) {
        return rc;
    }
    if (o->set.waypoints != 0) {
        if (o->req.waypoints != 0) {
            return usage_error("--set K: the same as --waypoints: give one of them");
        }
        o->req.waypoints = o->set.waypoints;
    }
    if (host_set_resolve(&o->set, o->req.paper, &o->tuning)) {
        o->req.tuning = &o->tuning;
    }
    o->faults.hal.eq5_printed = o->set.eq5_printed;
    if (o->have_cost) {
        if (cmd != CMD_BENCH && !host_algo_known(o->algo, HOST_ALGO_COST)) {
            char msg[MSG_LEN], list[256];
            snprintf(msg, sizeof msg, "--cost: %s plans for length only (--cost applies to %s)",
                     o->algo, host_algo_list(HOST_ALGO_COST, list, sizeof list));
            return usage_error(msg);
        }
        o->req.objective = &o->objective;
    }
    o->req.start[0] = o->start[0];
    o->req.start[1] = o->start[1];
    o->req.goal[0] = o->goal[0];
    o->req.goal[1] = o->goal[1];
    return -1;
}

/* The message for an option opt that this command does not take: another
 * command's ("--paper: not an option of demo", which always runs the
 * paper's five in paper mode), or none at all. */
static void not_here(const char *opt, host_cmd_t cmd, char *msg, size_t len)
{
    static const char *const names[CMD_COUNT] = {"plan", "demo", "run", "bench"};
    for (unsigned i = 0; i < N_OPTS; ++i) {
        if (strcmp(opt + 2, k_opts[i].name) == 0 && strncmp(opt, "--", 2) == 0) {
            snprintf(msg, len, "%s: not an option of %s%s (see --help)", opt, names[cmd],
                     cmd == CMD_DEMO && k_opts[i].id == O_PAPER
                         ? ": it always runs the paper's five in paper mode"
                         : "");
            return;
        }
    }
    snprintf(msg, len, "unknown option '%s' (see --help)", opt);
}

/* The option at argv[at] as typed (up to '='). */
static void typed(const char *arg, char *out, size_t len)
{
    snprintf(out, len, "%.*s", (int)strcspn(arg, "="), arg);
}

int parse_options(int argc, char **argv, host_cmd_t cmd, const char *const help[], options_t *o)
{
    defaults(o);
    struct option lo[N_OPTS + 1];
    const opt_def_t *def[N_OPTS];
    unsigned n = 0;
    for (unsigned i = 0; i < N_OPTS; ++i) {
        if (k_opts[i].cmds & (1u << cmd)) {
            lo[n] = (struct option){k_opts[i].name, k_opts[i].has_arg, NULL, k_opts[i].id};
            def[n++] = &k_opts[i];
        }
    }
    lo[n] = (struct option){NULL, 0, NULL, 0};
    char msg[MSG_LEN], opt[64];
    /* argv[1] is the command: getopt sees it as the program name */
    int ac = argc - 1;
    char **av = argv + 1;
    optind = 0; /* glibc: start afresh */
    opterr = 0;
    for (;;) {
        int at = optind == 0 ? 1 : optind, idx = -1;
        int c = getopt_long(ac, av, "+:h", lo, &idx);
        if (c == -1) {
            break;
        }
        typed(at < ac ? av[at] : "", opt, sizeof opt);
        if (c == '?' || (idx >= 0 && strcmp(opt + 2, lo[idx].name) != 0)) {
            /* unknown, or an abbreviation (not accepted: names are exact) */
            const char *flag = NULL;
            for (unsigned i = 0; i < n && c == '?' && strchr(av[at], '=') != NULL; ++i) {
                flag = def[i]->has_arg == no_argument && strcmp(opt + 2, def[i]->name) == 0 ? opt : flag;
            }
            if (flag != NULL) {
                snprintf(msg, sizeof msg, "%s: takes no value", flag);
            } else {
                not_here(opt, cmd, msg, sizeof msg);
            }
            return usage_error(msg);
        }
        if (c == ':') {
            snprintf(msg, sizeof msg, "%s: missing value", opt);
            return usage_error(msg);
        }
        if (c == 'h') {
            for (unsigned i = 0; help[i] != NULL; ++i) {
                printf(help[i], AMR_MAX_PARTICLES, AMR_MAX_ITERATIONS, AMR_MAX_WAYPOINTS);
            }
            if (cmd != CMD_DEMO) {
                host_set_help(stdout, cmd == CMD_RUN);
            }
            return EXIT_SUCCESS;
        }
        if (def[idx]->has_arg == no_argument) {
            set_flag(c, o);
        } else if (!read_value(c, opt, optarg, cmd, o, msg, sizeof msg)) {
            return usage_error(msg);
        }
    }
    if (optind < ac) {
        snprintf(msg, sizeof msg, "unexpected argument '%s' (see --help)", av[optind]);
        return usage_error(msg);
    }
    return check_needs(cmd, o);
}
