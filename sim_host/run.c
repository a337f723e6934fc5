/* amr_sim run: the firmware's mission (plan -> track -> arrived) on the
 * host port's kinematic plant, in simulated time, and a JSON summary; one
 * robot from --map/--start/--goal, or the robots and events of a scenario
 * file. Both are one world of sim.h: `run --map` is a one-robot scenario. */
#include "run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/baselines.h"
#include "amr/mathf.h"
#include "errors.h"
#include "options.h"
#include "path_load.h"
#include "sim.h"
#include "sim_json.h"
#include "sim_remote.h"
#include "ranges.h"

static const char k_run_usage[] =
    "usage: amr_sim run --map FILE --start X,Y --goal X,Y [options]\n"
    "       amr_sim run --scenario FILE [--robot ID] [options]\n"
    "\n"
    "Plans with the firmware's mission, builds the smooth timed reference and\n"
    "drives it on the kinematic plant (Eqs. 3-5) at Ts = 0.2 s in simulated\n"
    "time, then prints one JSON summary.\n"
    "\n"
    "--map FILE: as for 'amr_sim plan': a ROS map_server YAML naming a PGM (8- or\n"
    "  16-bit) or PNG image, or a MovingAI grid (FILE.map, or a first line\n"
    "  'type octile'; 1 m cells, origin (0, 0)). The summary: success, state,\n"
    "  planned_length, driven_length, final_error, max_cross_track,\n"
    "  max_tracking_error, duration_s, peak_wheel_torque [left, right],\n"
    "  peak_wheel_speed, driven_collision_free, replans, faults, ...\n"
    "--scenario FILE: the robots of a scenario file (maps/scenarios/*.yaml; its\n"
    "  map, clearance, robots and timed events): each robot is its own firmware\n"
    "  mission with its own HAL context and LCM channels AMR<id>/PATH, TRAJ,\n"
    "  STATE, WHEEL_CMD, CONVERGENCE, EVENT (and the plant's AMR<id>/TRUTH). The robots\n"
    "  see each other only through the STATE messages they publish (one period\n"
    "  late) and keep 2 x clearance apart: a robot never steps closer to a peer\n"
    "  than that plus a latency margin, yields to a moving robot of lower id\n"
    "  within 1 m, and stops short of a goal that a parked robot occupies\n"
    "  (docs/fleet.md). Timed events (an obstacle appears or vanishes) change\n"
    "  the map at their time; a mission whose path ahead becomes blocked\n"
    "  replans from where it is. The summary: success, scenario,\n"
    "  min_separation, required_separation, obstacle_collision_free,\n"
    "  events_applied, ticks, duration_s, robots: [the summary of --map per\n"
    "  robot, with id, blocked_replans, peer_holds, peer_reports_rejected,\n"
    "  peer_stale_periods, arrived_short, torque_energy, wheel_work and the\n"
    "  objective's terms].\n"
    "--robot-model FILE: the robots' body and limits (robots/README.md; default the\n"
    "  paper's robot, robots/paper.yaml, built in); overrides a scenario's\n"
    "  robot_model; echoed as \"robot_model\" in the summary.\n"
    "\n";
static const char k_run_options[] =
    "options: those of 'amr_sim plan' (--algo NAME: pso, cpso, mcpso, fa,\n"
    "  hfamcpso (default) or ga, for the robots of a scenario that name no\n"
    "  planner; --seed, --clearance (overrides a scenario's), --particles,\n"
    "  --iterations, --waypoints, --paper, --polish, --memory, --cost: the\n"
    "  summary's \"objective\" is the planned path's at the planning\n"
    "  clearance), and\n"
    "  --heading TH      initial heading, rad, |TH| <= " HOST_STR(HOST_HEADING_MAX) " (one turn; default:\n"
    "                    aligned with the path; with --scenario, of the robots\n"
    "                    whose start has none)\n"
    "  --plan-units N    work units the mission plans per control period while\n"
    "                    the robot holds (default 500; 0: the whole plan and\n"
    "                    its trajectory in one period, as before slicing)\n"
    "  --replan-at N     ask every robot's mission to replan from where it is\n"
    "                    before its step N (counted from 1) if it is tracking\n"
    "                    then (amr_mission_replan; the target's replan_at=N)\n"
    "  --tracker-gain G  fraction of the pose error corrected per period, (0, 1];\n"
    "                    default 1 (deadbeat, exact on the noise-free plant; at\n"
    "                    most 0.3 while the odometry shows lost commands). The\n"
    "                    defaults are the robust settings (docs/reports/robustness.md);\n"
    "                    pose noise is filtered (--pose-filter), command delay\n"
    "                    compensated (--fault delay=N sets the actuation delay)\n";
static const char k_run_options2[] =
    "  --path PLAN.json  drive this path instead of planning one: the waypoints of\n"
    "                    the JSON 'amr_sim plan' printed (with --tracking-margin\n"
    "                    0.05 that is the path a plain run drives), 2 .. 34 points,\n"
    "                    each segment free at the clearance (the exact check);\n"
    "                    --start and --goal default to its ends (given, they must\n"
    "                    be them, within 1e-4 m); replans plan as usual. A bad\n"
    "                    file, field or segment: one line naming them, exit 1\n"
    "  --max-time S      simulated seconds before giving up, (0, " HOST_STR(HOST_TIME_MAX) "] (default 4000,\n"
    "                    600 with --scenario)\n"
    "  --robot ID        run only this robot of the scenario; the others are\n"
    "                    separate processes on the same --lcm-url (required\n"
    "                    then, e.g. udpm://239.255.76.67:7667?ttl=0)\n"
    "  --peer-timeout S  --robot: wall seconds to wait for a peer's STATE, (0, " HOST_STR(HOST_TIME_MAX) "]\n"
    "                    (default 10); a peer that made the wait run out is absent\n"
    "                    (peer_timeouts): not waited for, its last STATE a stale\n"
    "                    obstacle, until it sends again (at most one timeout a run\n"
    "                    for a silent peer)\n"
    "  --realtime        one period per Ts of wall time (0.2 s: 5 Hz), as a robot\n"
    "                    runs; late_periods counts those that ran late\n"
    "  --untimed         robots do not time their references around the shared\n"
    "                    trajectories of the robots of higher priority: the peer\n"
    "                    rules and moving aside alone (docs/fleet.md)\n"
    "  --peer-drop P     drop each peer STATE a robot receives with probability P,\n"
    "                    [0, 0.9] (default 0; seeded --fault-seed)\n"
    "  --log FILE.lcm    write every message into an LCM log file\n"
    "  --reference-csv FILE  host only: write every reference the missions build\n"
    "                    (each robot, first plan and replans) sampled at 1 kHz of\n"
    "                    trajectory time by amr_traj_sample, one CSV row a sample:\n"
    "                    robot,traj,built_s,t,x,y,theta,v,w,s (sim_host/ref_csv.h)\n"
    "  --lcm-url URL     publish live (default " AMR_LCM_DEFAULT_URL ",\n"
    "                    best effort; none with --scenario; 'none' to switch it off)\n"
    SIM_FAULTS_HELP;
static const char k_run_faults[] =
    "\n"
    "Faults act in the host port between the firmware and the plant (of every\n"
    "robot: robot i's fault streams are seeded --fault-seed + i); the firmware\n"
    "sees noisy poses, the plant and the summary keep the truth. The motor\n"
    "driver's watchdog stops the wheels when the command it holds is older\n"
    "than 2 Ts. The mission lets the reference wait for a robot more than\n"
    "0.04 m behind it and replans from where it is when it drifts more than\n"
    "0.08 m off the reference or misses the goal by the timeout (\"replans\" in\n"
    "the summary; \"faults\", \"commands_dropped\", \"watchdog_trips\" too).\n"
    "\n"
    "The planner keeps clearance + 0.05 m (the tracking margin) + 0.01 m (room for\n"
    "the trajectory's fillets), the trajectory clearance + 0.05 m; the driven path\n"
    "is checked at the clearance itself.\n"
    "exit status: 0 every robot arrived collision-free (and the robots kept\n"
    "apart); 2 no path, or a robot did not arrive; 1 bad input or usage\n";
static const char *const k_run_help[] = {k_run_usage, k_run_options, k_run_options2, k_run_faults,
                                         NULL};

#define RUN_MAX_TIME 4000.0f      /* s, run --map */
#define RUN_PATH_END_TOL 1e-4f    /* m: --start / --goal against the ends of --path */
#define SCENARIO_MAX_TIME 600.0f  /* s, run --scenario */

/* run --map: the one robot of a scenario. */
static void one_robot(const options_t *o, amr_scenario_t *scn)
{
    memset(scn, 0, sizeof *scn);
    snprintf(scn->map_path, sizeof scn->map_path, "%s", o->map);
    scn->clearance = o->req.clearance;
    scn->n_robots = 1;
    amr_scn_robot_t *r = &scn->robot[0];
    r->start[0] = o->start[0];
    r->start[1] = o->start[1];
    r->goal[0] = o->goal[0];
    r->goal[1] = o->goal[1];
}

/* --path: the path to drive from its file into xy[0..2n); the start and
 * goal are its ends (--start and --goal, given, must be them); -1 or the
 * exit status. */
static int read_given(options_t *o, float *xy, uint32_t *n)
{
    char msg[MSG_LEN];
    if (!path_load(o->path, xy, AMR_TRAJ_MAX_POINTS, n, msg, sizeof msg)) {
        return usage_error(msg);
    }
    const float *ends[2] = {xy, xy + 2 * (*n - 1)};
    float *opt[2] = {o->start, o->goal};
    const bool have[2] = {o->have_start, o->have_goal};
    static const char *const name[2] = {"--start", "--goal"};
    for (unsigned k = 0; k < 2; ++k) {
        if (have[k] && !(amr_distf(ends[k][0], ends[k][1], opt[k][0], opt[k][1]) <= RUN_PATH_END_TOL)) {
            snprintf(msg, sizeof msg, "%s: field 'waypoints[%u]': (%.9g, %.9g) is not %s (%.9g, %.9g)",
                     o->path, k == 0 ? 0u : (unsigned)(*n - 1), (double)ends[k][0],
                     (double)ends[k][1], name[k], (double)opt[k][0], (double)opt[k][1]);
            return usage_error(msg);
        }
        if (!have[k]) {
            opt[k][0] = ends[k][0];
            opt[k][1] = ends[k][1];
        }
    }
    o->req.start[0] = o->start[0];
    o->req.start[1] = o->start[1];
    o->req.goal[0] = o->goal[0];
    o->req.goal[1] = o->goal[1];
    return -1;
}

/* --path: the one robot's mission drives xy (amr_mission_set_path); -1 or
 * the exit status. */
static int drive_given(const sim_world_t *w, const char *file, const float *xy, uint32_t n)
{
    uint32_t bad = 0;
    amr_err_t err = amr_mission_set_path(w->robot[0].m, xy, n, &bad);
    if (err == AMR_OK) {
        return -1;
    }
    char msg[MSG_LEN];
    const float *p = xy + 2 * (bad < n ? bad : 0u);
    if (err == AMR_ERR_BLOCKED && bad + 1u < n) {
        snprintf(msg, sizeof msg,
                 "%s: field 'waypoints[%u]': the segment (%.9g, %.9g) - (%.9g, %.9g) to "
                 "waypoints[%u] leaves %s or comes within the clearance %.9g m of an obstacle",
                 file, (unsigned)bad, (double)p[0], (double)p[1], (double)p[2], (double)p[3],
                 (unsigned)(bad + 1u), w->map_name, (double)w->clearance);
    } else if (err == AMR_ERR_ARG && bad > 0u && bad < n) {
        snprintf(msg, sizeof msg, "%s: field 'waypoints[%u]': (%.9g, %.9g) repeats the point before it",
                 file, (unsigned)bad, (double)p[0], (double)p[1]);
    } else {
        snprintf(msg, sizeof msg, "%s: field 'waypoints': not a path the mission drives (%s)", file,
                 amr_err_str(err));
    }
    return usage_error(msg);
}

/* A scenario robot's start and goal, checked as plan checks them (with
 * --path FILE, given_path, they are the path's ends: named as its). */
static int check_robot(const sim_world_t *w, const char *scn_path, uint32_t i,
                       const amr_scn_robot_t *sr, const amr_plan_request_t *base,
                       const char *given_path)
{
    char msg[MSG_LEN];
    amr_problem_t check = {&w->hm.map, {sr->start[0], sr->start[1]}, {sr->goal[0], sr->goal[1]},
                           w->clearance, 1, NULL, NULL};
    amr_err_t bad = amr_baseline_check(&check);
    if (bad == AMR_OK) {
        return -1;
    }
    if (given_path != NULL && bad == AMR_ERR_RANGE) {
        amr_problem_t first = check;
        first.goal[0] = sr->start[0]; /* the start alone */
        first.goal[1] = sr->start[1];
        bool start_bad = amr_baseline_check(&first) == AMR_ERR_RANGE;
        const float *p = start_bad ? sr->start : sr->goal;
        snprintf(msg, sizeof msg, "%s: field 'waypoints': its %s point (%.9g, %.9g) is outside the map %s",
                 given_path, start_bad ? "first" : "last", (double)p[0], (double)p[1], w->map_name);
        return usage_error(msg);
    }
    if (scn_path == NULL) {
        amr_plan_request_t req = *base;
        req.map = &w->hm.map;
        return request_error(bad, &req, w->map_name);
    }
    snprintf(msg, sizeof msg,
             "%s: robots[%u] (id %d): start (%.9g, %.9g) or goal (%.9g, %.9g) is outside the map "
             "or within the clearance %.9g m of an obstacle (%s)",
             scn_path, (unsigned)i, (int)sr->id, (double)sr->start[0], (double)sr->start[1],
             (double)sr->goal[0], (double)sr->goal[1], (double)w->clearance, amr_err_str(bad));
    return usage_error(msg);
}

/* The world's robots from scn and the options; -1 or the exit status. */
static int add_robots(sim_world_t *w, const amr_scenario_t *scn, const options_t *o,
                      const char *scn_path)
{
    char msg[MSG_LEN], why[MSG_LEN], list[128];
    for (uint32_t i = 0; i < scn->n_robots; ++i) {
        amr_scn_robot_t sr = scn->robot[i];
        if (sr.planner[0] != '\0' && !host_algo_known(sr.planner, HOST_ALGO_MISSION)) {
            snprintf(msg, sizeof msg, "%s: field 'robots[%u].planner': '%s' is not one of %s",
                     scn_path, (unsigned)i, sr.planner, host_algo_list(HOST_ALGO_MISSION, list, sizeof list));
            return usage_error(msg);
        }
        if (!sr.has_theta && o->have_heading) {
            sr.has_theta = true;
            sr.start_theta = o->heading;
        }
        int rc = check_robot(w, scn_path, i, &sr, &o->req, o->path);
        if (rc >= 0) {
            return rc;
        }
        if (sim_add_robot(w, &sr, &o->req, &o->faults, o->tracker_gain, o->memory, why, sizeof why) !=
            AMR_OK) {
            return usage_error(why);
        }
    }
    return -1;
}

/* The robots' description: --robot-model, else the scenario's
 * robot_model, else the built-in (the paper's robot); --cost's objective
 * gets its body and limits. -1 or the exit status. */
static int robot_model(sim_world_t *w, const amr_scenario_t *scn, options_t *o)
{
    char msg[MSG_LEN];
    const char *file = o->robot_model != NULL ? o->robot_model
                       : scn->robot_model[0] != '\0' ? scn->robot_model : NULL;
    if (file == NULL) {
        host_robot_builtin(&w->robot_model);
    } else if (host_robot_load(file, &w->robot_model, msg, sizeof msg) != AMR_OK) {
        return usage_error(msg);
    }
    if (o->have_cost) {
        amr_objective_set_robot(&o->objective, &w->robot_model.model);
    }
    return -1;
}

/* The world of the options: its map, robots, events and telemetry; -1 or
 * the exit status. */
static int setup(sim_world_t *w, amr_scenario_t *scn, options_t *o)
{
    char msg[MSG_LEN];
    const char *scn_path = o->n_scenarios > 0 ? o->scenario[0] : NULL;
    if (scn_path != NULL) {
        if (amr_scenario_load(scn_path, scn, msg, sizeof msg) != AMR_OK) {
            return usage_error(msg);
        }
    } else {
        one_robot(o, scn);
    }
    int rc = robot_model(w, scn, o);
    if (rc >= 0) {
        return rc;
    }
    /* the starts again at a --clearance wider than the file's, or for
     * another body than the paper robot's */
    const amr_robot_params_t *body = &w->robot_model.model.body;
    if (scn_path != NULL &&
        amr_scenario_check_body(scn, scn_path, o->have_clearance ? o->req.clearance : scn->clearance,
                                body, msg, sizeof msg) != AMR_OK) {
        return usage_error(msg);
    }
    bool found = o->robot < 0;
    for (uint32_t i = 0; i < scn->n_robots; ++i) {
        found = found || scn->robot[i].id == o->robot;
    }
    if (!found) {
        snprintf(msg, sizeof msg, "--robot: %s has no robot with id %d",
                 scn_path != NULL ? scn_path : "run --map (one robot, id 0)", (int)o->robot);
        return usage_error(msg);
    }
    if (load_map(scn->map_path, &w->hm) != EXIT_SUCCESS) {
        return EXIT_FAILURE;
    }
    w->map_name = scn->map_path;
    w->name = scn->name;
    w->clearance = o->have_clearance || scn_path == NULL ? o->req.clearance : scn->clearance;
    w->separation = amr_robot_separation(w->clearance, body);
    w->events = scn->event;
    w->n_events = scn->n_events;
    w->only = o->robot;
    w->peer_timeout_s = (double)o->peer_timeout;
    sim_drop_init(&w->drop, o->peer_drop, o->faults.hal.seed);
    w->realtime = o->realtime;
    w->untimed = o->untimed;
    w->plan_units_set = o->have_plan_units;
    w->plan_units = o->plan_units;
    w->replan_at = o->replan_at;
    w->set_text = o->set.text;
    float max_time = o->max_time > 0.0f ? o->max_time : scn_path != NULL ? SCENARIO_MAX_TIME : RUN_MAX_TIME;
    w->max_ticks = (uint32_t)(max_time / AMR_CONTROL_PERIOD_S);
    /* telemetry: one LCM handle and one log for the robots of this process */
    const char *url = o->lcm_url != NULL ? o->lcm_url : scn_path == NULL ? AMR_LCM_DEFAULT_URL : NULL;
    if (url != NULL && strcmp(url, "none") == 0) {
        url = NULL;
    }
    if (o->robot >= 0 && url == NULL) {
        return usage_error("--robot: needs --lcm-url URL to hear the other robots");
    }
    if (!lcm_out_open(&w->out, &w->robot[0].hal, url, o->log, msg, sizeof msg)) {
        /* the default live URL is best effort (multicast may be off) */
        if (o->lcm_url != NULL || url == NULL ||
            !lcm_out_open(&w->out, &w->robot[0].hal, NULL, o->log, msg, sizeof msg)) {
            return usage_error(msg);
        }
    }
    if (o->robot >= 0) {
        sim_remote_open(w);
    }
    return add_robots(w, scn, o, scn_path);
}

int cmd_run(int argc, char **argv)
{
    static options_t o;      /* o.objective outlives the missions that point at it */
    static amr_scenario_t scn;
    static sim_world_t w;
    static float given[2 * AMR_TRAJ_MAX_POINTS];
    uint32_t n_given = 0;
    int rc = parse_options(argc, argv, CMD_RUN, k_run_help, &o);
    if (rc >= 0) {
        return rc;
    }
    if (o.path != NULL && (rc = read_given(&o, given, &n_given)) >= 0) {
        return rc;
    }
    memset(&w, 0, sizeof w);
    rc = setup(&w, &scn, &o);
    if (rc < 0 && o.path != NULL) {
        rc = drive_given(&w, o.path, given, n_given);
    }
    static ref_csv_t ref;
    char msg[MSG_LEN];
    if (rc < 0 && !ref_csv_open(&ref, o.reference_csv, msg, sizeof msg)) {
        rc = usage_error(msg);
    }
    w.ref_csv = ref.f != NULL ? &ref : NULL;
    if (rc < 0) {
        sim_run(&w);
        json_t *j;
        if (o.n_scenarios > 0) {
            j = sim_world_json(&w, o.have_cost ? &o.objective : NULL);
        } else {
            j = sim_robot_json(&w, &w.robot[0]);
            jset(j, "path", o.path != NULL ? jstr(o.path) : json_null());
            sim_telemetry_json(&w, j);
            jset(j, "wall_ms", jreal(w.wall_ms));
        }
        jset(j, "robot_model", host_robot_json(&w.robot_model));
        rc = sim_world_success(&w) ? EXIT_SUCCESS : EXIT_NOPATH;
        if (json_print_stdout(j) != EXIT_SUCCESS) {
            rc = EXIT_FAILURE; /* its line is out */
        }
    }
    rc = ref_csv_close(&ref, rc);
    bool log_ok = lcm_out_close(&w.out);
    amr_host_map_free(&w.hm);
    if (!log_ok && rc != EXIT_FAILURE) {
        snprintf(msg, sizeof msg, "--log: write to '%s' failed: %s (the log is incomplete)", o.log,
                 strerror(w.out.log_err));
        return usage_error(msg);
    }
    return rc;
}
