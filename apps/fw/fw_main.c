/* The firmware image for the mps2-an386 board: the mission of the host's
 * `amr_sim run` (plan, smooth, track) on the emulated board, or one plan
 * (`amr_sim plan`), selected by the semihosting command line (QEMU
 * -append):
 *
 *   plan key=value ...    one plan; prints the result, float bits in hex
 *   run  key=value ...    the mission to the goal; telemetry framed on
 *                         UART0, a summary at the end
 *
 *   map=NAME        a map linked into flash (apps/fw/rom_maps.txt, by
 *                   tools/amrtools/map2c.py): case_a (the first, the default),
 *                   warehouse_256, fallback_maze (the completeness fixture)
 *   start=X,Y goal=X,Y   metres (default: the map's mission in the same
 *                   list, Case A's (0.75, 7.5) -> (4.7, 3.0))
 *   algo=NAME seed=N clearance=C particles=N iterations=N waypoints=N paper=0|1
 *   plan_units=N    run: work units planned per period (amr_sim run
 *                   --plan-units; 0: the whole plan in one period)
 *   replan_at=N     run: a replan asked for before step N (--replan-at)
 *   slice=N         plan: in slices of N work units (amr_plan_step); the
 *                   plan is amr_plan's, the longest slice printed
 *
 * Every float is printed as its IEEE-754 bits (0x%08x) so that the target
 * test compares the host's and the target's answers bit for bit.
 * Instructions are counted with SysTick under QEMU -icount shift=0 (one
 * 25 MHz cycle = 40 instructions). Exit status: 0 success, 2 no path or
 * did not arrive, 1 bad command line, 3 fault (board_fault, the port's).
 *
 * The application of the cortex_m port (apps/fw): the port gives the HAL,
 * the start-up and the end of the program; this file gives main. */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "amr/map.h"
#include "amr/map_rom.h"
#include "amr/mathf.h"
#include "amr/drive.h"
#include "amr/mission.h"
#include "amr/planner.h"
#include "amr/robot_model.h"
#include "board.h"
#include "hal_cortex_m.h"
#include "semihost.h"
#include "startup.h"

#define INSN_PER_CYCLE 40u /* QEMU -icount shift=0: 1 ns per instruction, 25 MHz clock */
/* What one period allows a 168 MHz part (about one instruction a cycle):
 * 168 MHz x Ts, in instructions; the port counts the periods beyond it. */
#define PERIOD_BUDGET_INSN ((uint32_t)(168000000.0f * AMR_CONTROL_PERIOD_S + 0.5f))
#define MAX_TICKS 6000u

typedef struct {
    bool run;
    const amr_map_rom_t *rom;
    float start[2], goal[2];
    bool have_start, have_goal;
    amr_plan_request_t req;
    bool have_plan_units;  /* run: plan_units=N (work units a period; else the default) */
    uint32_t plan_units;   /* plan: slice=N plans in slices of N units (0: amr_plan) */
    uint32_t replan_at;    /* run: replan_at=N asks for a replan before step N */
} fw_args_t;

/* Everything big lives here, in .bss: the mission (its planner workspace
 * included), the map view, the HAL context. */
static amr_mission_t g_mission;
static hal_ctx_t g_hal;
static amr_map_t g_map;
/* The map's block summary (amr_map_attach_blocks), built at start-up: 1 KiB
 * for the largest map linked, 256 x 256 cells. */
static uint8_t g_map_blocks[AMR_MAP_BLOCK_BYTES(256, 256)];

/* --- command line ---------------------------------------------------- */

/* A decimal number: [-]digits[.digits], at most 15 significant digits, so
 * that mantissa / 10^k in double is exact before its one rounding and then
 * (float) gives what the host's (float)strtod gives. */
static bool parse_float(const char *s, size_t n, float *out)
{
    size_t i = 0;
    bool neg = false;
    if (i < n && (s[i] == '-' || s[i] == '+')) {
        neg = s[i] == '-';
        ++i;
    }
    uint64_t mant = 0;
    int digits = 0, frac = 0;
    bool dot = false, any = false;
    for (; i < n; ++i) {
        char c = s[i];
        if (c == '.' && !dot) {
            dot = true;
            continue;
        }
        if (c < '0' || c > '9') {
            return false;
        }
        any = true;
        if (mant != 0u || c != '0') {
            ++digits;
        }
        if (digits > 15) {
            return false;
        }
        mant = mant * 10u + (uint64_t)(c - '0');
        if (dot) {
            ++frac;
        }
    }
    if (!any || frac > 22) {
        return false;
    }
    double p = 1.0;
    for (int k = 0; k < frac; ++k) {
        p *= 10.0;
    }
    double v = (double)mant / p;
    *out = (float)(neg ? -v : v);
    return true;
}

static bool parse_u32(const char *s, size_t n, uint32_t *out)
{
    uint64_t v = 0;
    if (n == 0u || n > 10u) {
        return false;
    }
    for (size_t i = 0; i < n; ++i) {
        if (s[i] < '0' || s[i] > '9') {
            return false;
        }
        v = v * 10u + (uint64_t)(s[i] - '0');
    }
    if (v > 0xFFFFFFFFu) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

static bool parse_point(const char *s, size_t n, float p[2])
{
    for (size_t i = 0; i < n; ++i) {
        if (s[i] == ',') {
            return parse_float(s, i, &p[0]) && parse_float(s + i + 1, n - i - 1u, &p[1]);
        }
    }
    return false;
}

static bool key_is(const char *k, size_t kn, const char *name)
{
    return strlen(name) == kn && memcmp(k, name, kn) == 0;
}

static const amr_map_rom_t *find_map(const char *s, size_t n)
{
    for (uint32_t i = 0; i < amr_rom_map_count; ++i) {
        if (key_is(s, n, amr_rom_maps[i]->name)) {
            return amr_rom_maps[i];
        }
    }
    return NULL;
}

static int usage(const char *what, const char *tok, size_t n)
{
    sh_line_t l;
    sh_line_init(&l);
    sh_line_str(&l, "error: ");
    sh_line_str(&l, what);
    if (tok != NULL) {
        sh_line_str(&l, " '");
        char t[64];
        size_t m = n < sizeof t - 1u ? n : sizeof t - 1u;
        memcpy(t, tok, m);
        t[m] = '\0';
        sh_line_str(&l, t);
        sh_line_str(&l, "'");
    }
    sh_line_flush(&l);
    return 1;
}

/* One key=value of the command line (key kn bytes, value vn bytes): 1
 * read, 0 a bad value, -1 an unknown key. */
static int parse_key(fw_args_t *a, const char *tok, size_t kn, const char *v, size_t vn)
{
    uint32_t u = 0;
    char name[16];
    bool ok = true;
    if (key_is(tok, kn, "map")) {
        a->rom = find_map(v, vn);
        ok = a->rom != NULL;
    } else if (key_is(tok, kn, "start")) {
        ok = parse_point(v, vn, a->start);
        a->have_start = true;
    } else if (key_is(tok, kn, "goal")) {
        ok = parse_point(v, vn, a->goal);
        a->have_goal = true;
    } else if (key_is(tok, kn, "clearance")) {
        ok = parse_float(v, vn, &a->req.clearance) && a->req.clearance >= 0.0f;
    } else if (key_is(tok, kn, "algo")) {
        ok = vn < sizeof name;
        if (ok) {
            memcpy(name, v, vn);
            name[vn] = '\0';
            ok = amr_algo_parse(name, &a->req.algo) == AMR_OK;
        }
    } else if (key_is(tok, kn, "seed")) {
        ok = parse_u32(v, vn, &a->req.seed);
    } else if (key_is(tok, kn, "particles")) {
        ok = parse_u32(v, vn, &u) && u <= 0xFFFFu;
        a->req.particles = (uint16_t)u;
    } else if (key_is(tok, kn, "iterations")) {
        ok = parse_u32(v, vn, &u) && u <= 0xFFFFu;
        a->req.iterations = (uint16_t)u;
    } else if (key_is(tok, kn, "waypoints")) {
        ok = parse_u32(v, vn, &u) && u <= 0xFFFFu;
        a->req.waypoints = (uint16_t)u;
    } else if (key_is(tok, kn, "plan_units") || key_is(tok, kn, "slice")) {
        ok = parse_u32(v, vn, &a->plan_units) && a->plan_units <= 100000000u;
        a->have_plan_units = true;
    } else if (key_is(tok, kn, "replan_at")) {
        ok = parse_u32(v, vn, &a->replan_at) && a->replan_at > 0u;
    } else if (key_is(tok, kn, "paper")) {
        ok = parse_u32(v, vn, &u) && u <= 1u;
        a->req.paper = u == 1u;
    } else {
        return -1;
    }
    return ok ? 1 : 0;
}

static int parse_args(char *line, fw_args_t *a)
{
    memset(a, 0, sizeof *a);
    a->rom = amr_rom_map_count > 0u ? amr_rom_maps[0] : NULL; /* the list's first */
    a->req.clearance = 0.15f;
    a->req.algo = AMR_ALGO_HFAMCPSO;
    a->req.seed = 1u;
    int word = 0;
    char *p = line;
    while (*p != '\0') {
        while (*p == ' ') {
            ++p;
        }
        if (*p == '\0') {
            break;
        }
        char *tok = p;
        while (*p != '\0' && *p != ' ') {
            ++p;
        }
        size_t n = (size_t)(p - tok);
        ++word;
        if (word == 1) {
            continue; /* the program's name (QEMU: the -kernel file) */
        }
        if (word == 2) {
            if (key_is(tok, n, "run")) {
                a->run = true;
            } else if (!key_is(tok, n, "plan")) {
                return usage("unknown command (plan, run)", tok, n);
            }
            continue;
        }
        size_t kn = 0;
        while (kn < n && tok[kn] != '=') {
            ++kn;
        }
        if (kn == n) {
            return usage("expected key=value, got", tok, n);
        }
        const char *v = tok + kn + 1;
        size_t vn = n - kn - 1u;
        int rc = parse_key(a, tok, kn, v, vn);
        if (rc < 0) {
            return usage("unknown key", tok, kn);
        }
        bool ok = rc == 1;
        if (!ok) {
            return usage("bad value", tok, n);
        }
    }
    if (word < 2) {
        return usage("missing command (plan, run)", NULL, 0);
    }
    if (a->rom == NULL) {
        return usage("no map linked", NULL, 0);
    }
    return 0;
}

/* Where the command line gives no start or goal: the map's own mission
 * (rom_maps.txt, emitted into its amr_map_rom_t by map2c). */
static void default_points(fw_args_t *a)
{
    if (!a->have_start) {
        a->start[0] = a->rom->start[0];
        a->start[1] = a->rom->start[1];
    }
    if (!a->have_goal) {
        a->goal[0] = a->rom->goal[0];
        a->goal[1] = a->rom->goal[1];
    }
}

/* --- output ---------------------------------------------------------- */

static void kv_u32(sh_line_t *l, const char *k, uint32_t v)
{
    sh_line_str(l, " ");
    sh_line_str(l, k);
    sh_line_str(l, "=");
    sh_line_u32(l, v);
}

static void kv_u64(sh_line_t *l, const char *k, uint64_t v)
{
    sh_line_str(l, " ");
    sh_line_str(l, k);
    sh_line_str(l, "=");
    sh_line_u64(l, v);
}

static void kv_f32(sh_line_t *l, const char *k, float v)
{
    sh_line_str(l, " ");
    sh_line_str(l, k);
    sh_line_str(l, "=");
    sh_line_f32(l, v);
}

static void kv_str(sh_line_t *l, const char *k, const char *v)
{
    sh_line_str(l, " ");
    sh_line_str(l, k);
    sh_line_str(l, "=");
    sh_line_str(l, v);
}

/* The path on as many "path" lines as it needs (16 points a line, well
 * inside the line buffer). */
static void print_path(const amr_plan_result_t *r)
{
    sh_line_t l;
    uint32_t i = 0;
    do {
        sh_line_init(&l);
        sh_line_str(&l, "path");
        for (uint32_t k = 0; k < 16u && i < r->n_points; ++k, ++i) {
            sh_line_str(&l, " ");
            sh_line_f32(&l, r->path[2 * i]);
            sh_line_str(&l, ",");
            sh_line_f32(&l, r->path[2 * i + 1]);
        }
        sh_line_flush(&l);
    } while (i < r->n_points);
}

static void print_budget(void)
{
    sh_line_t l;
    sh_line_init(&l);
    sh_line_str(&l, "budget");
    kv_u32(&l, "stack_used", board_stack_used());
    kv_u32(&l, "stack_size", board_stack_size());
    kv_u32(&l, "mission_bytes", (uint32_t)sizeof g_mission);
    kv_u32(&l, "planner_bytes", (uint32_t)sizeof g_mission.planner);
    kv_u32(&l, "hal_bytes", (uint32_t)sizeof g_hal);
    sh_line_flush(&l);
}

/* The robot linked (amr_rom_robot), its floats' bits: the target test
 * compares them with the host's "robot_model". */
static void print_robot(void)
{
    const amr_robot_model_t *m = &amr_rom_robot;
    sh_line_t l;
    sh_line_init(&l);
    sh_line_str(&l, "robot");
    kv_str(&l, "name", amr_rom_robot_name);
    kv_f32(&l, "wheel_radius", m->body.r);
    kv_f32(&l, "axle_length", m->body.L);
    kv_f32(&l, "mass", m->body.M);
    kv_f32(&l, "inertia", m->body.I);
    kv_f32(&l, "speed", m->v_max);
    kv_f32(&l, "acceleration", m->a_max);
    kv_f32(&l, "angular_speed", m->w_max);
    kv_f32(&l, "angular_acceleration", m->alpha_max);
    kv_f32(&l, "wheel_speed", m->wheel_max);
    kv_f32(&l, "wheel_torque", m->torque_max);
    kv_f32(&l, "jerk", m->jerk_max);
    sh_line_flush(&l);
}

static void print_plan(const fw_args_t *a, amr_err_t rc, const amr_plan_result_t *r,
                       uint64_t insn)
{
    sh_line_t l;
    sh_line_init(&l);
    sh_line_str(&l, "plan");
    kv_str(&l, "map", a->rom->name);
    kv_str(&l, "algo", amr_algo_name(a->req.algo));
    kv_u32(&l, "seed", a->req.seed);
    kv_u32(&l, "paper", a->req.paper ? 1u : 0u);
    sh_line_str(&l, " rc=");
    sh_line_i32(&l, (int32_t)rc);
    kv_u32(&l, "success", r->success ? 1u : 0u);
    kv_f32(&l, "length", r->length);
    kv_f32(&l, "best_cost", r->best_cost);
    kv_u32(&l, "best_iteration", r->best_iteration);
    kv_u32(&l, "iterations", r->iterations);
    kv_u32(&l, "evaluations", r->evaluations);
    kv_u32(&l, "search_checks", r->search_checks);
    kv_u32(&l, "waypoints", r->waypoints);
    kv_u32(&l, "n_points", r->n_points);
    static const char *const seeds[] = {"none", "line", "thetastar", "lattice", "flood"};
    static const char *const proofs[] = {"none", "start_blocked", "goal_blocked", "not_connected"};
    kv_str(&l, "seed_search", (unsigned)r->seed_kind < 5u ? seeds[r->seed_kind] : "?");
    kv_str(&l, "proof", (unsigned)r->proof < 4u ? proofs[r->proof] : "?");
    kv_u64(&l, "insn", insn);
    sh_line_flush(&l);
    print_path(r);
}

/* --- modes ----------------------------------------------------------- */

static int do_plan(const fw_args_t *a)
{
    amr_plan_request_t req = a->req;
    req.map = &g_map;
    req.start[0] = a->start[0];
    req.start[1] = a->start[1];
    req.goal[0] = a->goal[0];
    req.goal[1] = a->goal[1];
    if (hal_cm_init(&g_hal, a->start[0], a->start[1], 0.0f, 0.5f, AMR_CONTROL_PERIOD_S,
                    MAX_TICKS) != AMR_OK) {
        board_fault("hal_cm_init");
    }
    amr_plan_result_t res;
    amr_planner_t *pl = &g_mission.planner;
    uint64_t c0 = hal_cm_cycles(&g_hal);
    amr_err_t rc;
    uint32_t slices = 0, units_max = 0;
    uint64_t slice_max = 0;
    if (a->plan_units == 0u) {
        rc = amr_plan(pl, &req, g_mission.history, AMR_MISSION_HISTORY, &res);
    } else {
        rc = amr_plan_begin(pl, &req, g_mission.history, AMR_MISSION_HISTORY, &res);
        while (rc == AMR_MORE) {
            uint32_t used = 0;
            uint64_t s0 = hal_cm_cycles(&g_hal);
            rc = amr_plan_step(pl, a->plan_units, &used);
            uint64_t d = (hal_cm_cycles(&g_hal) - s0) * INSN_PER_CYCLE;
            slice_max = d > slice_max ? d : slice_max;
            units_max = used > units_max ? used : units_max;
            ++slices;
        }
    }
    uint64_t c1 = hal_cm_cycles(&g_hal);
    print_plan(a, rc, &res, (c1 - c0) * INSN_PER_CYCLE);
    if (a->plan_units > 0u) {
        sh_line_t l;
        sh_line_init(&l);
        sh_line_str(&l, "slices");
        kv_u32(&l, "units", a->plan_units);
        kv_u32(&l, "count", slices);
        kv_u32(&l, "units_max", units_max);
        kv_u64(&l, "insn_max", slice_max);
        sh_line_flush(&l);
    }
    print_budget();
    if (rc == AMR_OK && res.success) {
        return 0;
    }
    return rc == AMR_ERR_NO_PATH ? 2 : 1;
}

/* The instructions of a run: the first plan (all its periods), and per
 * control step the step, the telemetry it sent (framing and the UART,
 * which a real board would hand to DMA) and the control without it;
 * apart, the tracking steps that timed the reference and shared it (TRAJ:
 * the first after each plan, and any re-timing), planning work that runs
 * inside a period; the planning steps (a slice each, every plan), and the
 * longest step of all. */
typedef struct {
    uint64_t plan, step_sum, step_max, send_sum, ctl_max, share_max;
    uint64_t plan_max, longest;
    uint32_t steps, share_steps, plan_steps;
} run_insn_t;

/* One step's d instructions (ds of them telemetry) into in: planned
 * whether it was a period of PLAN (a slice), prev and st the drive's
 * states before and after, traj whether it built or shared a reference,
 * first whether the first plan was still under way. */
static void count_step(run_insn_t *in, bool planned, amr_mission_state_t prev,
                       amr_mission_state_t st, bool traj, bool first, uint64_t d, uint64_t ds)
{
    in->longest = d > in->longest ? d : in->longest;
    if (planned) {
        in->plan += first ? d : 0u;
        in->plan_max = d > in->plan_max ? d : in->plan_max;
        ++in->plan_steps;
    } else if (prev == AMR_MISSION_TRACK && traj) {
        in->share_max = d > in->share_max ? d : in->share_max; /* timed and shared: planning */
        ++in->share_steps;
    } else if (prev == AMR_MISSION_TRACK && st == AMR_MISSION_TRACK) {
        in->step_sum += d; /* control steps only: a replan is a plan */
        in->step_max = d > in->step_max ? d : in->step_max;
        in->send_sum += ds;
        in->ctl_max = d - ds > in->ctl_max ? d - ds : in->ctl_max;
        ++in->steps;
    }
}

/* The run's summary lines ("run", "insn"), its path and the budget. */
static void print_run(const fw_args_t *a, const amr_drive_t *drive, const run_insn_t *in)
{
    amr_mission_state_t st = drive->st;
    float dx = g_hal.pose.x - a->goal[0], dy = g_hal.pose.y - a->goal[1];
    sh_line_t l;
    sh_line_init(&l);
    sh_line_str(&l, "run");
    kv_str(&l, "map", a->rom->name);
    kv_str(&l, "algo", amr_algo_name(a->req.algo));
    kv_u32(&l, "seed", a->req.seed);
    kv_str(&l, "state", amr_mission_state_name(st));
    kv_u32(&l, "ticks", g_hal.ticks);
    kv_u32(&l, "replans", g_mission.replans);
    kv_f32(&l, "x", g_hal.pose.x);
    kv_f32(&l, "y", g_hal.pose.y);
    kv_f32(&l, "theta", g_hal.pose.theta);
    kv_f32(&l, "final_error", sqrtf(dx * dx + dy * dy));
    kv_f32(&l, "planned_length", g_mission.plan.length);
    kv_f32(&l, "driven_length", drive->driven);
    kv_f32(&l, "max_cross_track", drive->max_ct);
    kv_f32(&l, "max_tracking_error", drive->max_te);
    kv_u32(&l, "frames", g_hal.frames_sent);
    kv_u32(&l, "uart_bytes", g_hal.bytes_sent);
    kv_u32(&l, "frame_errors", g_hal.frame_errors);
    kv_u32(&l, "telemetry_errors", g_mission.telemetry_errors);
    kv_u32(&l, "overruns", g_hal.overruns);
    kv_u32(&l, "budget_overruns", g_hal.budget_overruns);
    kv_u32(&l, "plan_periods", g_mission.plan_periods);
    kv_u32(&l, "watchdog_trips", g_hal.watchdog_trips);
    sh_line_flush(&l);
    sh_line_init(&l);
    sh_line_str(&l, "insn");
    kv_u64(&l, "plan", in->plan);
    kv_u32(&l, "control_steps", in->steps);
    kv_u64(&l, "step_mean", in->steps ? in->step_sum / in->steps : 0u);
    kv_u64(&l, "step_max", in->step_max);
    kv_u64(&l, "send_mean", in->steps ? in->send_sum / in->steps : 0u);
    kv_u64(&l, "control_mean", in->steps ? (in->step_sum - in->send_sum) / in->steps : 0u);
    kv_u64(&l, "control_max", in->ctl_max);
    kv_u32(&l, "share_steps", in->share_steps);
    kv_u64(&l, "share_max", in->share_max);
    kv_u32(&l, "plan_steps", in->plan_steps);
    kv_u64(&l, "plan_max", in->plan_max);
    kv_u64(&l, "longest", in->longest);
    kv_u64(&l, "period_work_max", (uint64_t)g_hal.work_max * INSN_PER_CYCLE);
    kv_u32(&l, "period_budget", PERIOD_BUDGET_INSN);
    sh_line_flush(&l);
    print_path(&g_mission.plan);
    print_robot();
    print_budget();
}

static int do_run(const fw_args_t *a)
{
    amr_mission_config_t cfg;
    amr_mission_config_default(&cfg, &g_map);
    amr_mission_config_set_robot(&cfg, &amr_rom_robot); /* robots/paper.yaml, by robot2c */
    cfg.plan = a->req;
    cfg.plan.map = &g_map;
    if (a->have_plan_units) {
        cfg.plan_units = a->plan_units;
    }
    if (hal_cm_init(&g_hal, a->start[0], a->start[1], 0.0f, cfg.robot.L, AMR_CONTROL_PERIOD_S,
                    MAX_TICKS) != AMR_OK) {
        board_fault("hal_cm_init");
    }
    if (amr_mission_init(&g_mission, &g_hal, &cfg) != AMR_OK ||
        amr_mission_set_goal(&g_mission, a->goal[0], a->goal[1]) != AMR_OK) {
        board_fault("mission init");
    }
    /* the period's steps of every application (amr/drive.h, as amr_sim
     * run): the first steps plan, a slice a period */
    amr_drive_t drive;
    amr_drive_init(&drive, g_hal.pose.x, g_hal.pose.y);
    drive.replan_at = a->replan_at;
    run_insn_t in;
    memset(&in, 0, sizeof in);
    hal_cm_set_budget(&g_hal, PERIOD_BUDGET_INSN / INSN_PER_CYCLE);
    bool ticking = true;
    do {
        uint64_t s0 = hal_cm_cycles(&g_hal), send0 = g_hal.send_cycles;
        amr_mission_state_t prev = drive.st;
        uint32_t trajs = g_mission.trajs, planning = g_mission.plan_periods;
        bool first = !drive.tracked;
        amr_drive_step(&drive, &g_mission);
        uint64_t d = (hal_cm_cycles(&g_hal) - s0) * INSN_PER_CYCLE;
        uint64_t ds = (g_hal.send_cycles - send0) * INSN_PER_CYCLE;
        count_step(&in, g_mission.plan_periods != planning, prev, drive.st,
                   g_mission.trajs != trajs, first, d, ds);
        float th;
        if (amr_drive_start_heading(&drive, &g_mission, &th)) {
            /* start aligned with the path, as amr_sim run does without --heading */
            hal_cm_set_pose(&g_hal, g_hal.pose.x, g_hal.pose.y, th);
        }
        ticking = amr_drive_period_passes(&drive) && hal_wait_tick(&g_hal) == AMR_OK;
        if (ticking) {
            amr_drive_settle(&drive, &g_mission, g_hal.pose.x, g_hal.pose.y);
        }
    } while (ticking && amr_drive_under_way(&drive));
    print_run(a, &drive, &in);
    return drive.st == AMR_MISSION_ARRIVED ? 0 : 2;
}

int main(void)
{
    /* QEMU's command line is the kernel's path and the -append string */
    static char line[512];
    fw_args_t a;
    int n = sh_cmdline(line, sizeof line);
    if (n < 0) {
        return usage("command line missing or longer than 511 bytes", NULL, 0);
    }
    int rc = parse_args(line, &a);
    if (rc != 0) {
        return rc;
    }
    default_points(&a);
    if (amr_map_init_rom(&g_map, a.rom->width, a.rom->height, a.rom->resolution, a.rom->origin_x,
                         a.rom->origin_y, a.rom->bits, a.rom->bytes) != AMR_OK ||
        amr_map_attach_blocks(&g_map, g_map_blocks, sizeof g_map_blocks) != AMR_OK) {
        board_fault("map");
    }
    return a.run ? do_run(&a) : do_plan(&a);
}
