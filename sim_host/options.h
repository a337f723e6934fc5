/* amr_sim's options (DESIGN.md 3): one table of every option, parsed with
 * getopt_long for the command at hand; a value is checked where it is read
 * and a bad one gets one line naming the option and the value. */
#ifndef AMR_HOST_OPTIONS_H
#define AMR_HOST_OPTIONS_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/objective.h"
#include "amr/planner.h"
#include "errors.h"
#include "faults.h"
#include "planners.h"
#include "tuning.h"

/* The commands; each option of the table names those that take it. */
typedef enum { CMD_PLAN = 0, CMD_DEMO, CMD_RUN, CMD_BENCH, CMD_COUNT } host_cmd_t;

#define OPT_MAX_FILES 64       /* --scenario of bench (repeatable) */
#define OPT_MAX_SEEDS 1000u    /* --seeds */
#define OPT_MAX_ENTRIES 100000u /* entries of a MovingAI .scen or --queries file */

typedef struct {
    /* the problem: plan, demo, run, bench */
    const char *map;
    float start[2], goal[2];
    bool have_start, have_goal, have_clearance;
    amr_plan_request_t req;  /* clearance, algo, seed, budget, paper, polish, objective */
    const char *algo;        /* --algo as given: a name of host_algos */
    bool have_algo;
    bool history;            /* plan --history */
    float tracking_margin;   /* plan --tracking-margin M: plans as a mission does */
    bool have_tracking_margin;
    bool have_cost;          /* --cost SPEC: req.objective points at objective */
    amr_objective_t objective;
    host_set_t set;          /* --set NAME=VALUE,...: what was given */
    amr_tuning_t tuning;     /* ... resolved: req.tuning points here when any was */
    host_memory_t memory;    /* --memory host|firmware */
    uint32_t seeds;          /* demo (default 10), bench (default 30) */
    /* --scenario: run takes one, bench any number */
    const char *scenario[OPT_MAX_FILES];
    uint32_t n_scenarios;
    const char *robot_model; /* --robot-model FILE (run, bench), NULL when not given */
    /* run */
    int32_t robot;           /* --robot ID, -1 when not given */
    float max_time;          /* s; 0 when not given */
    float peer_timeout;      /* s (default 10) */
    bool realtime;           /* --realtime */
    bool untimed;            /* --untimed: no timing around the robots of higher priority */
    float peer_drop;         /* probability a peer STATE is dropped on receipt, [0, 0.9] */
    const char *log;
    const char *reference_csv; /* --reference-csv FILE (ref_csv.h), NULL when not given */
    const char *lcm_url;
    float heading;
    bool have_heading;
    float tracker_gain;      /* 0: the mission's default */
    bool have_plan_units;    /* --plan-units: work units planned per period (0: all in one) */
    uint32_t plan_units;
    uint32_t replan_at;      /* --replan-at: the period a replan is asked for (0: none) */
    const char *path;        /* --path PLAN.json: the path to drive, NULL to plan */
    sim_faults_t faults;     /* --fault SPEC (repeatable), --fault-seed N, ... */
    /* bench */
    const char *algos;       /* --algos LIST, NULL when not given */
    const char *lstar;       /* --lstar ALGO|none, NULL when not given */
    const char *csv, *md, *paths, *movingai, *queries;
    uint32_t limit, seed0;
    bool sizes;
} options_t;

/* Parses argv[2..] for cmd: returns -1 to go on, or the exit status (help
 * printed: 0; a bad option or value: 1, its line printed). help is the
 * command's --help text, in parts (C99 strings are short), NULL-terminated:
 * printf formats that may use AMR_MAX_PARTICLES, AMR_MAX_ITERATIONS and
 * AMR_MAX_WAYPOINTS in that order. Checks what every command
 * needs (--map with --start and --goal, unless run --scenario or a bench
 * source), then sets req's start, goal and objective. */
int parse_options(int argc, char **argv, host_cmd_t cmd, const char *const help[], options_t *o);

#endif
