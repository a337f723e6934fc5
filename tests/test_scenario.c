/* Check suite for the scenario loader (sim_host/scenario_load.c) and the
 * MovingAI benchmark readers (sim_host/movingai.c), and a scenario whose
 * map is a MovingAI .map, loaded and run through amr_sim.
 *
 * Every fixture is written by the test itself into AMR_TEST_TMP, so each
 * case shows the exact bytes it feeds the loader. Expected MovingAI grids
 * are written out by hand in map rows (row 0 = bottom), independently of
 * the loader's flip. */
#include <check.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check_loop.h"
#include "host_config.h"
#include "loader_check.h"
#include "map_load.h"
#include "movingai.h"
#include "scenario_load.h"

/* A knob's value as text (AMR_SCN_PAPER_MAX_DEPTH is a plain number). */
#define SCN_STR_(x) #x
#define SCN_STR(x) SCN_STR_(x)

/* ------------------------------------------------------------------ */
/* Scenario helpers                                                    */

static void scn_ok(const char *name, amr_scenario_t *s)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_scenario_load(tmp_path(path, name), s, msg, sizeof msg);
    ck_assert_msg(rc == AMR_OK, "loading %s: rc %d: %s", path, (int)rc, msg);
    ck_assert_str_eq(msg, "");
}

/* Loads TMP/name, expects rc and a message naming the file (file) and
 * containing keyword; out must be left zeroed. */
static void scn_fail(const char *name, amr_err_t want, const char *file, const char *keyword)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_scenario_t *s = malloc(sizeof *s);
    ck_assert_ptr_nonnull(s);
    memset(s, 0xa5, sizeof *s);
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_scenario_load(tmp_path(path, name), s, msg, sizeof msg);
    ck_assert_msg(rc == want, "%s: rc %d, expected %d (%s)", name, (int)rc, (int)want, msg);
    ck_assert_msg(all_zero(s, sizeof *s), "%s: out not zeroed on failure", name);
    free(s);
    assert_msg(name, msg, file, keyword);
}

/* The smallest valid scenario's parts. */
#define S_MAP "map: case.yaml\n"
#define S_R0 "  - id: 0\n    start: [1.0, 2.0]\n    goal: [3.0, 4.0]\n"
#define S_ROBOTS "robots:\n" S_R0
#define S_MIN S_MAP S_ROBOTS
#define S_EV "  - t: 1.0\n    action: appear\n    rect: [0, 0, 1, 1]\n"
/* a robot whose fields are given by the case */
#define S_ROBOT(body) S_MAP "robots:\n  - " body "\n"
#define S_EVENT(body) S_MIN "events:\n  - " body "\n"
#define R_ID "id: 0\n    "
#define R_START "start: [1, 2]\n    "
#define R_GOAL "goal: [3, 4]\n    "
#define E_T "t: 1\n    "
#define E_ACT "action: vanish\n    "
#define E_RECT "rect: [0, 0, 1, 1]\n    "

/* ------------------------------------------------------------------ */
/* Valid scenarios                                                     */

START_TEST(test_scn_full_round_trip)
{
    char dir[PATH_LEN];
    char want[PATH_LEN];
    ensure_dir(AMR_TEST_TMP);
    ensure_dir(tmp_path(dir, "sub"));
    write_text("sub/full.yaml",
               "name: case_b\n"
               "description: >\n"
               "  Two robots, one goal (Table 8).\n"
               "map: ../maps/case_b.yaml\n"
               "clearance: 0.2\n"
               "robots:\n"
               "  - id: 0\n"
               "    start: [1.35, 3.70]\n"
               "    goal: [4.50, 6.50]\n"
               "    planner: hfamcpso\n"
               "  - goal: [4.5, 6.5]\n" /* any order of fields */
               "    start: [5.80, 2.50, -1.5707963]\n"
               "    id: 7\n"
               "events:\n"
               "  - t: 0\n"
               "    action: appear\n"
               "    rect: [2.0, 3.0, 2.5, 4.0]\n"
               "  - t: 5.0\n"
               "    action: vanish\n"
               "    rect: [-1, -2.5, 1e1, 4]\n"
               "  - {t: 5, action: appear, rect: [0, 0, 0.05, 0.05]}\n"
               "paper:\n"
               "  table: 8\n"
               "  best: {hfamcpso: [4.440, 4.206], pso: [4.9, null]}\n");
    amr_scenario_t s;
    scn_ok("sub/full.yaml", &s);
    ck_assert_str_eq(s.name, "case_b");
    ck_assert_str_eq(s.map_path, tmp_path(want, "sub/../maps/case_b.yaml"));
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_ROS);
    ck_assert(s.clearance == 0.2f);
    ck_assert_uint_eq(s.n_robots, 2);
    ck_assert_int_eq(s.robot[0].id, 0);
    ck_assert(s.robot[0].start[0] == 1.35f && s.robot[0].start[1] == 3.70f);
    ck_assert(!s.robot[0].has_theta);
    ck_assert(s.robot[0].start_theta == 0.0f);
    ck_assert(s.robot[0].goal[0] == 4.5f && s.robot[0].goal[1] == 6.5f);
    ck_assert_str_eq(s.robot[0].planner, "hfamcpso");
    ck_assert_int_eq(s.robot[1].id, 7);
    ck_assert(s.robot[1].start[0] == 5.8f && s.robot[1].start[1] == 2.5f);
    ck_assert(s.robot[1].has_theta);
    ck_assert(s.robot[1].start_theta == -1.5707963f);
    ck_assert(s.robot[1].goal[0] == 4.5f && s.robot[1].goal[1] == 6.5f);
    ck_assert_str_eq(s.robot[1].planner, "");
    ck_assert_uint_eq(s.n_events, 3);
    ck_assert(s.event[0].t == 0.0f && s.event[0].appear);
    ck_assert(s.event[0].rect[0] == 2.0f && s.event[0].rect[1] == 3.0f);
    ck_assert(s.event[0].rect[2] == 2.5f && s.event[0].rect[3] == 4.0f);
    ck_assert(s.event[1].t == 5.0f && !s.event[1].appear);
    ck_assert(s.event[1].rect[0] == -1.0f && s.event[1].rect[1] == -2.5f);
    ck_assert(s.event[1].rect[2] == 10.0f && s.event[1].rect[3] == 4.0f);
    ck_assert(s.event[2].t == 5.0f && s.event[2].appear); /* equal times are fine */
    ck_assert(s.event[2].rect[2] == 0.05f && s.event[2].rect[3] == 0.05f);
}
END_TEST

START_TEST(test_scn_defaults)
{
    write_text("min.yaml", S_MIN);
    amr_scenario_t s;
    memset(&s, 0x5a, sizeof s); /* everything must be set by the loader */
    scn_ok("min.yaml", &s);
    ck_assert_str_eq(s.name, "");
    ck_assert(s.clearance == AMR_SCN_DEFAULT_CLEARANCE);
    ck_assert(s.clearance == 0.15f);
    ck_assert_uint_eq(s.n_robots, 1);
    ck_assert_int_eq(s.robot[0].id, 0);
    ck_assert(!s.robot[0].has_theta && s.robot[0].start_theta == 0.0f);
    ck_assert_str_eq(s.robot[0].planner, "");
    ck_assert_uint_eq(s.n_events, 0);
    ck_assert(all_zero(&s.robot[1], sizeof s.robot - sizeof s.robot[0]));
    ck_assert(all_zero(s.event, sizeof s.event));

    /* events: [] is no events; clearance 0 and -0 are >= 0 */
    write_text("min2.yaml", S_MIN "events: []\nclearance: 0\n");
    scn_ok("min2.yaml", &s);
    ck_assert_uint_eq(s.n_events, 0);
    ck_assert(s.clearance == 0.0f);
    write_text("min3.yaml", S_MIN "clearance: -0.0\n");
    scn_ok("min3.yaml", &s);
    ck_assert(s.clearance == 0.0f);
}
END_TEST

START_TEST(test_scn_capacity_limits)
{
    /* exactly AMR_SCN_MAX_ROBOTS robots (ids in any order) and 32 events; a 63-byte name,
     * a 15-byte planner */
    char text[16384];
    size_t n = (size_t)snprintf(text, sizeof text,
                                S_MAP "name: %s\nrobots:\n",
                                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_");
    for (int i = 0; i < AMR_SCN_MAX_ROBOTS; ++i) {
        n += (size_t)snprintf(text + n, sizeof text - n,
                              "  - {id: %d, start: [%d, 0.5], goal: [0.5, %d], planner: "
                              "abcdefghijklmno}\n",
                              AMR_SCN_MAX_ROBOTS - 1 - i, i, i);
    }
    n += (size_t)snprintf(text + n, sizeof text - n, "events:\n");
    for (int i = 0; i < AMR_SCN_MAX_EVENTS; ++i) {
        n += (size_t)snprintf(text + n, sizeof text - n,
                              "  - {t: %d.5, action: %s, rect: [%d, 0, %d, 1]}\n", i / 2,
                              i % 2 ? "vanish" : "appear", i, i + 1);
    }
    ck_assert_uint_lt(n, sizeof text);
    write_text("cap_ok.yaml", text);
    amr_scenario_t s;
    scn_ok("cap_ok.yaml", &s);
    ck_assert_uint_eq(strlen(s.name), 63);
    ck_assert_uint_eq(s.n_robots, AMR_SCN_MAX_ROBOTS);
    ck_assert_uint_eq(s.n_events, AMR_SCN_MAX_EVENTS);
    for (int i = 0; i < AMR_SCN_MAX_ROBOTS; ++i) {
        ck_assert_int_eq(s.robot[i].id, AMR_SCN_MAX_ROBOTS - 1 - i);
        ck_assert(s.robot[i].start[0] == (float)i && s.robot[i].goal[1] == (float)i);
        ck_assert_str_eq(s.robot[i].planner, "abcdefghijklmno");
    }
    for (int i = 0; i < AMR_SCN_MAX_EVENTS; ++i) {
        ck_assert(s.event[i].t == (float)(i / 2) + 0.5f);
        ck_assert(s.event[i].appear == (i % 2 == 0));
        ck_assert(s.event[i].rect[0] == (float)i && s.event[i].rect[2] == (float)(i + 1));
    }

    /* one more of each is a capacity error naming the field */
    char *p = strstr(text, "events:\n");
    ck_assert_ptr_nonnull(p);
    char over[16384];
    size_t head = (size_t)(p - text);
    memcpy(over, text, head);
    snprintf(over + head, sizeof over - head,
             "  - {id: 3, start: [0, 0], goal: [1, 1]}\n%s", p);
    write_text("cap_robots.yaml", over);
    char want[96];
    snprintf(want, sizeof want, "field 'robots': more than %d robots", AMR_SCN_MAX_ROBOTS);
    scn_fail("cap_robots.yaml", AMR_ERR_CAPACITY, "cap_robots.yaml", want);
    /* the first id past the capacity */
    snprintf(over, sizeof over, S_MAP "robots:\n  - {id: %d, start: [0, 0], goal: [1, 1]}\n",
             AMR_SCN_MAX_ROBOTS);
    write_text("cap_id.yaml", over);
    snprintf(want, sizeof want, "field 'robots[0].id': value '%d' is outside 0..%d",
             AMR_SCN_MAX_ROBOTS, AMR_SCN_MAX_ROBOTS - 1);
    scn_fail("cap_id.yaml", AMR_ERR_FORMAT, "cap_id.yaml", want);
    snprintf(over, sizeof over, "%s  - {t: 99, action: appear, rect: [0, 0, 1, 1]}\n", text);
    write_text("cap_events.yaml", over);
    scn_fail("cap_events.yaml", AMR_ERR_CAPACITY, "cap_events.yaml",
             "field 'events': more than 32 events");
}
END_TEST

START_TEST(test_scn_map_paths)
{
    char dir[PATH_LEN];
    char want[PATH_LEN];
    char text[PATH_LEN + 256];
    amr_scenario_t s;
    ensure_dir(AMR_TEST_TMP);
    ensure_dir(tmp_path(dir, "sub"));

    /* relative to the scenario's directory, not the working directory */
    write_text("sub/rel.yaml", "map: maps/x.yaml\n" S_ROBOTS);
    scn_ok("sub/rel.yaml", &s);
    ck_assert_str_eq(s.map_path, tmp_path(want, "sub/maps/x.yaml"));
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_ROS);

    /* absolute: as given */
    snprintf(text, sizeof text, "map: %s\n" S_ROBOTS, tmp_path(want, "abs.yml"));
    write_text("sub/abs.yaml", text);
    scn_ok("sub/abs.yaml", &s);
    ck_assert_str_eq(s.map_path, want);
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_ROS);

    /* a MovingAI map, with a dot in a directory name */
    write_text("sub/mai.yaml", "map: ../bench.v2/arena.map\n" S_ROBOTS);
    scn_ok("sub/mai.yaml", &s);
    ck_assert_str_eq(s.map_path, tmp_path(want, "sub/../bench.v2/arena.map"));
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_MOVINGAI);

    /* a scenario path without a directory: the map path as given */
    char cwd[PATH_LEN];
    char msg[MSG_LEN];
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    ck_assert_int_eq(chdir(AMR_TEST_TMP "/sub"), 0);
    amr_err_t rc = amr_scenario_load("rel.yaml", &s, msg, sizeof msg);
    ck_assert_int_eq(chdir(cwd), 0);
    ck_assert_msg(rc == AMR_OK, "%s", msg);
    ck_assert_str_eq(s.map_path, "maps/x.yaml");

    /* the directory plus the value must fit map_path */
    memset(text, 0, sizeof text);
    memcpy(text, "map: ", 5);
    memset(text + 5, 'a', 4080); /* fits alone, not after the directory */
    memcpy(text + 4085, ".yaml\n" S_ROBOTS, strlen(".yaml\n" S_ROBOTS));
    write_text("sub/long.yaml", text);
    scn_fail("sub/long.yaml", AMR_ERR_FORMAT, "sub/long.yaml", "field 'map': value 'aaaa");
    scn_fail("sub/long.yaml", AMR_ERR_FORMAT, "sub/long.yaml", "...': path is too long");
    memset(text + 5, 'a', 4200);
    memcpy(text + 4205, ".yaml\n" S_ROBOTS, strlen(".yaml\n" S_ROBOTS));
    write_text("sub/long2.yaml", text);
    scn_fail("sub/long2.yaml", AMR_ERR_FORMAT, "sub/long2.yaml",
             "field 'map': value 'aaaa");
    scn_fail("sub/long2.yaml", AMR_ERR_FORMAT, "sub/long2.yaml", "longer than 4095 bytes");
}
END_TEST

START_TEST(test_scn_paper_skipped)
{
    /* Nested mappings and sequences, flow and block, scalars of every
     * style, anchors, complex keys, and keys that would be unknown or
     * duplicate anywhere else: none of it is looked at. */
    static const char *const paper =
        "paper:\n"
        "  source: \"Table 8\"\n"
        "  robots: not the robots field\n"
        "  robots: [duplicates, are, not, checked, here]\n"
        "  best: {hfamcpso: [4.440, 4.206], pso: [4.9, ~], ga: {}}\n"
        "  runs:\n"
        "    - {seed: 1, length: 4.5, notes: 'ok: yes'}\n"
        "    - - [1, 2, [3, [4, [5]]]]\n"
        "      - {a: {b: {c: [d, {e: f}]}}}\n"
        "    - &anchor {x: 1}\n"
        "    - []\n"
        "  ? [complex, key]\n"
        "  : value\n"
        "  ? {another: key}\n"
        "  : [v]\n"
        "  text: |\n"
        "    multi: line\n"
        "    - not a sequence\n"
        "  folded: >-\n"
        "    folded\n"
        "    text\n"
        "  nan: .nan\n"
        "  empty:\n";
    char text[2048];
    amr_scenario_t s;
    /* at the end */
    snprintf(text, sizeof text, S_MIN "%s", paper);
    write_text("paper_end.yaml", text);
    scn_ok("paper_end.yaml", &s);
    ck_assert_uint_eq(s.n_robots, 1);
    /* at the start, then more fields */
    snprintf(text, sizeof text, "%s" S_MIN "clearance: 0.3\nevents:\n" S_EV, paper);
    write_text("paper_start.yaml", text);
    scn_ok("paper_start.yaml", &s);
    ck_assert(s.clearance == 0.3f);
    ck_assert_uint_eq(s.n_events, 1);
    ck_assert_uint_eq(s.n_robots, 1);
    /* in the middle, in flow style */
    write_text("paper_flow.yaml",
               "{map: m.yaml, paper: {a: [1, {b: 2}], c: {d: [[], {}]}}, robots: [{id: 3, "
               "start: [0, 0], goal: [1, 1]}]}\n");
    scn_ok("paper_flow.yaml", &s);
    ck_assert_int_eq(s.robot[0].id, 3);
    /* an empty paper mapping */
    write_text("paper_empty.yaml", S_MIN "paper: {}\n");
    scn_ok("paper_empty.yaml", &s);
    /* nesting up to the limit is fine */
    char deep[512];
    size_t n = (size_t)snprintf(deep, sizeof deep, S_MIN "paper: {a: ");
    for (int i = 0; i < AMR_SCN_PAPER_MAX_DEPTH - 1; ++i) {
        deep[n++] = '[';
    }
    for (int i = 0; i < AMR_SCN_PAPER_MAX_DEPTH - 1; ++i) {
        deep[n++] = ']';
    }
    memcpy(deep + n, "}\n", 3);
    write_text("paper_deep_ok.yaml", deep);
    scn_ok("paper_deep_ok.yaml", &s);
}
END_TEST

START_TEST(test_scn_yaml_styles)
{
    /* Flow mapping at the top, quoted numbers, comments, CRLF, document
     * markers, integers and exponents as coordinates, anchors that are
     * never used, a block sequence for start. */
    write_text("style1.yaml",
               "%YAML 1.1\r\n---\r\n# comment\r\n"
               "{\"name\": 'quoted name', map: \"m.map\", clearance: \"1.5e-1\",\r\n"
               " robots: [{id: &i 2, start: [\"-1\", +2e0, .5], goal: [3., 4]}]} # end\r\n"
               "...\r\n");
    amr_scenario_t s;
    scn_ok("style1.yaml", &s);
    ck_assert_str_eq(s.name, "quoted name");
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_MOVINGAI);
    ck_assert(s.clearance == 0.15f);
    ck_assert_int_eq(s.robot[0].id, 2);
    ck_assert(s.robot[0].start[0] == -1.0f && s.robot[0].start[1] == 2.0f);
    ck_assert(s.robot[0].has_theta && s.robot[0].start_theta == 0.5f);
    ck_assert(s.robot[0].goal[0] == 3.0f && s.robot[0].goal[1] == 4.0f);

    write_text("style2.yaml", "map: m.yaml\nrobots:\n- id: 1\n  start:\n  - 0.25\n  - 0.75\n"
                              "  goal: [1, 1]\n  planner: \"astar\"\n");
    scn_ok("style2.yaml", &s);
    ck_assert(s.robot[0].start[0] == 0.25f && s.robot[0].start[1] == 0.75f);
    ck_assert_str_eq(s.robot[0].planner, "astar");
    /* a UTF-8 name is bytes */
    write_text("style3.yaml", S_MIN "name: \"caf\xc3\xa9\"\n");
    scn_ok("style3.yaml", &s);
    ck_assert_str_eq(s.name, "caf\xc3\xa9");
}
END_TEST

START_TEST(test_scn_msg_handling)
{
    char path[PATH_LEN];
    amr_scenario_t s;
    write_text("msg_ok.yaml", S_MIN);
    write_text("msg_bad.yaml", S_MIN "clearance: -1\n");
    ck_assert_int_eq(amr_scenario_load(tmp_path(path, "msg_ok.yaml"), &s, NULL, 0), AMR_OK);
    ck_assert_int_eq(amr_scenario_load(tmp_path(path, "msg_bad.yaml"), &s, NULL, 0),
                     AMR_ERR_FORMAT);
    ck_assert(all_zero(&s, sizeof s));
    /* a tiny buffer is filled and terminated, never overrun */
    char small[16];
    memset(small, '#', sizeof small);
    ck_assert_int_eq(amr_scenario_load(path, &s, small, 8), AMR_ERR_FORMAT);
    ck_assert_uint_eq(strlen(small), 7);
    for (size_t i = 8; i < sizeof small; ++i) {
        ck_assert_int_eq(small[i], '#');
    }
    char msg[MSG_LEN];
    ck_assert_int_eq(amr_scenario_load(NULL, &s, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert(all_zero(&s, sizeof s));
    ck_assert_int_eq(amr_scenario_load(path, NULL, msg, sizeof msg), AMR_ERR_ARG);
}
END_TEST

START_TEST(test_scn_exact_messages)
{
    char path[PATH_LEN];
    char want[PATH_LEN + 256];
    char msg[PATH_LEN + 256];
    amr_scenario_t s;
    static const struct {
        const char *name;
        const char *text;
        const char *tail;
    } cases[] = {
        {"ex1.yaml", S_MAP "robots:\n  - id: 0\n    start: [abc, 2]\n    goal: [3, 4]\n",
         "field 'robots[0].start[0]': value 'abc' is not a number"},
        {"ex2.yaml", S_MIN "clearance: -0.1\n", "field 'clearance': value '-0.1' must be >= 0"},
        {"ex3.yaml", S_ROBOTS, "missing field 'map'"},
        {"ex4.yaml", S_MIN "robots2: 1\n",
         "unknown field 'robots2' (expected name, description, map, robot_model, clearance, robots, events, "
         "paper)"},
        {"ex5.yaml", S_MIN "events:\n  - {t: 5, action: appear, rect: [0, 0, 1, 1]}\n"
                     "  - {t: 4.5, action: vanish, rect: [0, 0, 1, 1]}\n",
         "field 'events[1].t': value '4.5' is earlier than events[0].t '5' (times must be "
         "non-decreasing)"},
        {"ex6.yaml", S_MAP "robots:\n" S_R0 "  - {id: 0, start: [0, 0], goal: [1, 1]}\n",
         "field 'robots[1].id': value '0' is already the id of robots[0]"},
        {"ex7.yaml", S_EVENT("{t: 1, action: appear, rect: [2, 0, 1, 1]}"),
         "field 'events[0].rect': x0 2 is not less than x1 1 (empty rectangle)"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        write_text(cases[i].name, cases[i].text);
        ck_assert_int_eq(amr_scenario_load(tmp_path(path, cases[i].name), &s, msg, sizeof msg),
                         AMR_ERR_FORMAT);
        snprintf(want, sizeof want, "%s: %s", path, cases[i].tail);
        ck_assert_str_eq(msg, want);
    }
}
END_TEST

/* ------------------------------------------------------------------ */
/* Malformed scenarios                                                 */

typedef struct {
    const char *name;
    const char *text;
    amr_err_t rc;
    const char *keyword; /* names the field wherever there is one */
} scn_case_t;

static const scn_case_t SCN_CASES[] = {
    /* required fields */
    {"s_no_map.yaml", S_ROBOTS, AMR_ERR_FORMAT, "missing field 'map'"},
    {"s_no_robots.yaml", S_MAP "clearance: 0.1\n", AMR_ERR_FORMAT, "missing field 'robots'"},
    {"s_no_id.yaml", S_ROBOT(R_START R_GOAL), AMR_ERR_FORMAT, "missing field 'robots[0].id'"},
    {"s_no_start.yaml", S_ROBOT(R_ID R_GOAL), AMR_ERR_FORMAT, "missing field 'robots[0].start'"},
    {"s_no_goal.yaml", S_ROBOT(R_ID R_START), AMR_ERR_FORMAT, "missing field 'robots[0].goal'"},
    {"s_robot_empty.yaml", S_MAP "robots: [{}]\n", AMR_ERR_FORMAT, "missing field 'robots[0].id'"},
    {"s_no_t.yaml", S_EVENT(E_ACT E_RECT), AMR_ERR_FORMAT, "missing field 'events[0].t'"},
    {"s_no_action.yaml", S_EVENT(E_T E_RECT), AMR_ERR_FORMAT, "missing field 'events[0].action'"},
    {"s_no_rect.yaml", S_EVENT(E_T E_ACT), AMR_ERR_FORMAT, "missing field 'events[0].rect'"},
    {"s_second_robot.yaml", S_MAP "robots:\n" S_R0 "  - {id: 1, start: [0, 0]}\n",
     AMR_ERR_FORMAT, "missing field 'robots[1].goal'"},
    /* map */
    {"s_map_empty.yaml", "map:\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map': value is empty"},
    {"s_map_quoted_empty.yaml", "map: ''\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map': value is empty"},
    {"s_map_null.yaml", "map: ~\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map': value '~' is null"},
    {"s_map_null2.yaml", "map: null\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map': value 'null' is null"},
    {"s_map_seq.yaml", "map: [a.yaml]\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': expected a string, got a sequence"},
    {"s_map_map.yaml", "map: {a: b}\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': expected a string, got a mapping"},
    {"s_map_ext.yaml", "map: case.pgm\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': value 'case.pgm' is neither a map_server YAML file"},
    {"s_map_noext.yaml", "map: case\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map': value 'case' is neither"},
    {"s_map_dir_dot.yaml", "map: a.yaml/case\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map'"},
    {"s_map_case.yaml", "map: case.YAML\n" S_ROBOTS, AMR_ERR_FORMAT, "field 'map'"},
    {"s_map_ctrl.yaml", "map: \"a\\tb.yaml\"\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': value 'a?b.yaml' contains a control character"},
    {"s_map_nul.yaml", "map: \"a\\0b.yaml\"\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': value contains a NUL character"},
    {"s_map_utf8.yaml", "map: caf\xc3\xa9\n" S_ROBOTS, AMR_ERR_FORMAT,
     "field 'map': value 'caf?\?' is neither"}, /* bytes >= 0x80 quoted as '?' */
    /* name, description, planner */
    {"s_name_long.yaml",
     S_MIN "name: abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_x\n",
     AMR_ERR_FORMAT, "field 'name': value 'abcdefghij"},
    {"s_name_long2.yaml",
     S_MIN "name: abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_x\n",
     AMR_ERR_FORMAT, "is longer than 63 bytes"},
    {"s_name_empty.yaml", S_MIN "name: \"\"\n", AMR_ERR_FORMAT, "field 'name': value is empty"},
    {"s_name_seq.yaml", S_MIN "name: [a]\n", AMR_ERR_FORMAT, "field 'name': expected a string"},
    {"s_name_newline.yaml", S_MIN "name: \"a\\nb\"\n", AMR_ERR_FORMAT,
     "field 'name': value 'a?b' contains a control character"},
    {"s_desc_map.yaml", S_MIN "description: {a: 1}\n", AMR_ERR_FORMAT,
     "field 'description': expected a string, got a mapping"},
    {"s_desc_alias.yaml", "name: &n x\n" S_MIN "description: *n\n", AMR_ERR_FORMAT,
     "field 'description': aliases are not supported"},
    {"s_planner_long.yaml", S_ROBOT(R_ID R_START R_GOAL "planner: abcdefghijklmnop"),
     AMR_ERR_FORMAT, "field 'robots[0].planner': value 'abcdefghijklmnop' is longer than 15 bytes"},
    {"s_planner_seq.yaml", S_ROBOT(R_ID R_START R_GOAL "planner: [pso]"), AMR_ERR_FORMAT,
     "field 'robots[0].planner': expected a string, got a sequence"},
    {"s_planner_empty.yaml", S_ROBOT(R_ID R_START R_GOAL "planner:"), AMR_ERR_FORMAT,
     "field 'robots[0].planner': value is empty"},
    /* clearance */
    {"s_cl_abc.yaml", S_MIN "clearance: abc\n", AMR_ERR_FORMAT,
     "field 'clearance': value 'abc' is not a number"},
    {"s_cl_unit.yaml", S_MIN "clearance: 0.15m\n", AMR_ERR_FORMAT, "field 'clearance': value '0.15m'"},
    {"s_cl_empty.yaml", S_MIN "clearance:\n", AMR_ERR_FORMAT,
     "field 'clearance': value '' is not a number"},
    {"s_cl_tilde.yaml", S_MIN "clearance: ~\n", AMR_ERR_FORMAT, "field 'clearance': value '~'"},
    {"s_cl_hex.yaml", S_MIN "clearance: 0x1p-3\n", AMR_ERR_FORMAT, "field 'clearance'"},
    {"s_cl_space.yaml", S_MIN "clearance: \" 0.1\"\n", AMR_ERR_FORMAT, "field 'clearance'"},
    {"s_cl_exp.yaml", S_MIN "clearance: 1e\n", AMR_ERR_FORMAT, "field 'clearance': value '1e'"},
    {"s_cl_dot.yaml", S_MIN "clearance: .\n", AMR_ERR_FORMAT, "field 'clearance': value '.'"},
    {"s_cl_nan.yaml", S_MIN "clearance: nan\n", AMR_ERR_FORMAT,
     "field 'clearance': value 'nan' is not a finite number"},
    {"s_cl_dotnan.yaml", S_MIN "clearance: .NaN\n", AMR_ERR_FORMAT, "not a finite number"},
    {"s_cl_inf.yaml", S_MIN "clearance: .inf\n", AMR_ERR_FORMAT,
     "field 'clearance': value '.inf' is not a finite number"},
    {"s_cl_neginf.yaml", S_MIN "clearance: -Infinity\n", AMR_ERR_FORMAT, "not a finite number"},
    {"s_cl_overflow.yaml", S_MIN "clearance: 1e999\n", AMR_ERR_FORMAT,
     "field 'clearance': value '1e999' is not a finite number"},
    {"s_cl_float_range.yaml", S_MIN "clearance: 1e39\n", AMR_ERR_FORMAT,
     "field 'clearance': value '1e39' is out of range"},
    {"s_cl_neg.yaml", S_MIN "clearance: -0.1\n", AMR_ERR_FORMAT,
     "field 'clearance': value '-0.1' must be >= 0"},
    {"s_cl_seq.yaml", S_MIN "clearance: [0.1]\n", AMR_ERR_FORMAT,
     "field 'clearance': expected a number, got a sequence"},
    {"s_cl_alias.yaml", "name: &c x\n" S_MIN "clearance: *c\n", AMR_ERR_FORMAT,
     "field 'clearance': aliases are not supported"},
    /* robots */
    {"s_robots_scalar.yaml", S_MAP "robots: 3\n", AMR_ERR_FORMAT,
     "field 'robots': value '3' is not a sequence of robots"},
    {"s_robots_null.yaml", S_MAP "robots:\n", AMR_ERR_FORMAT, "field 'robots': value ''"},
    {"s_robots_map.yaml", S_MAP "robots: {id: 0}\n", AMR_ERR_FORMAT,
     "field 'robots': expected a sequence of robots, got a mapping"},
    {"s_robots_empty.yaml", S_MAP "robots: []\n", AMR_ERR_FORMAT,
     "field 'robots': value is empty (expected 1.."},
    {"s_robot_scalar.yaml", S_MAP "robots: [5]\n", AMR_ERR_FORMAT,
     "field 'robots[0]': value '5' is not a robot mapping"},
    {"s_robot_seq.yaml", S_MAP "robots:\n" S_R0 "  - [0, 1]\n", AMR_ERR_FORMAT,
     "field 'robots[1]': expected a robot mapping (id, start, goal), got a sequence"},
    {"s_robot_alias.yaml", S_MAP "robots:\n  - &r {id: 0, start: [0, 0], goal: [1, 1]}\n  - *r\n",
     AMR_ERR_FORMAT, "field 'robots[1]': aliases are not supported"},
    /* id */
    {"s_id_neg.yaml", S_ROBOT("id: -1\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '-1' is outside 0.."},
    {"s_id_127.yaml", S_ROBOT("id: 127\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '127' is outside 0.."},
    {"s_id_huge.yaml", S_ROBOT("id: 99999999999999999999999\n    " R_START R_GOAL),
     AMR_ERR_FORMAT, "is outside 0.."},
    {"s_id_float.yaml", S_ROBOT("id: 1.0\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '1.0' is not an integer"},
    {"s_id_abc.yaml", S_ROBOT("id: abc\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value 'abc' is not an integer"},
    {"s_id_octal.yaml", S_ROBOT("id: 07\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "value '07' is not an integer (no leading zeros)"},
    {"s_id_hex.yaml", S_ROBOT("id: 0x1\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '0x1'"},
    {"s_id_plus.yaml", S_ROBOT("id: +1\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '+1'"},
    {"s_id_empty.yaml", S_ROBOT("id:\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value ''"},
    {"s_id_minus.yaml", S_ROBOT("id: '-'\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': value '-'"},
    {"s_id_seq.yaml", S_ROBOT("id: [0]\n    " R_START R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].id': expected an integer, got a sequence"},
    {"s_id_dup.yaml", S_MAP "robots:\n  - {id: 3, start: [0, 0], goal: [1, 1]}\n"
                      "  - {id: 4, start: [0, 0], goal: [1, 1]}\n"
                      "  - {id: 3, start: [0, 0], goal: [1, 1]}\n",
     AMR_ERR_FORMAT, "field 'robots[2].id': value '3' is already the id of robots[0]"},
    /* start and goal */
    {"s_start_1.yaml", S_ROBOT(R_ID "start: [1]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': has 1 element, expected [x, y] or [x, y, theta]"},
    {"s_start_0.yaml", S_ROBOT(R_ID "start: []\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': has 0 elements"},
    {"s_start_4.yaml", S_ROBOT(R_ID "start: [1, 2, 3, 4]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': more than 3 elements"},
    {"s_start_scalar.yaml", S_ROBOT(R_ID "start: 1.0\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': value '1.0' is not a sequence [x, y] or [x, y, theta]"},
    {"s_start_str.yaml", S_ROBOT(R_ID "start: \"1, 2\"\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': value '1, 2' is not a sequence"},
    {"s_start_map.yaml", S_ROBOT(R_ID "start: {x: 1, y: 2}\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start': expected a sequence [x, y] or [x, y, theta], got a mapping"},
    {"s_start_nested.yaml", S_ROBOT(R_ID "start: [[1], 2]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[0]': expected a number, got a sequence"},
    {"s_start_nan.yaml", S_ROBOT(R_ID "start: [1, .nan]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[1]': value '.nan' is not a finite number"},
    {"s_start_theta_inf.yaml", S_ROBOT(R_ID "start: [1, 2, -.inf]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[2]': value '-.inf' is not a finite number"},
    {"s_start_abc.yaml", S_ROBOT(R_ID "start: [1, y]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[1]': value 'y' is not a number"},
    {"s_start_huge.yaml", S_ROBOT(R_ID "start: [1e39, 0]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[0]': value '1e39' is out of range"},
    {"s_start_alias.yaml", "name: &x n\n" S_ROBOT(R_ID "start: [*x, 0]\n    " R_GOAL),
     AMR_ERR_FORMAT, "field 'robots[0].start[0]': aliases are not supported"},
    {"s_start_nul.yaml", S_ROBOT(R_ID "start: [\"1\\0\", 0]\n    " R_GOAL), AMR_ERR_FORMAT,
     "field 'robots[0].start[0]': value contains a NUL character"},
    {"s_goal_3.yaml", S_ROBOT(R_ID R_START "goal: [1, 2, 0]"), AMR_ERR_FORMAT,
     "field 'robots[0].goal': more than 2 elements, expected [x, y]"},
    {"s_goal_1.yaml", S_ROBOT(R_ID R_START "goal: [1]"), AMR_ERR_FORMAT,
     "field 'robots[0].goal': has 1 element, expected [x, y]"},
    {"s_goal_null.yaml", S_ROBOT(R_ID R_START "goal:"), AMR_ERR_FORMAT,
     "field 'robots[0].goal': value '' is not a sequence [x, y]"},
    {"s_goal_bad.yaml", S_MAP "robots:\n" S_R0 "  - {id: 1, start: [0, 0], goal: [1, 1x]}\n",
     AMR_ERR_FORMAT, "field 'robots[1].goal[1]': value '1x' is not a number"},
    /* events */
    {"s_events_scalar.yaml", S_MIN "events: none\n", AMR_ERR_FORMAT,
     "field 'events': value 'none' is not a sequence of events"},
    {"s_events_null.yaml", S_MIN "events:\n", AMR_ERR_FORMAT, "field 'events': value ''"},
    {"s_events_map.yaml", S_MIN "events: {t: 1}\n", AMR_ERR_FORMAT,
     "field 'events': expected a sequence of events, got a mapping"},
    {"s_event_scalar.yaml", S_MIN "events: [1]\n", AMR_ERR_FORMAT,
     "field 'events[0]': value '1' is not an event mapping"},
    {"s_event_seq.yaml", S_MIN "events:\n" S_EV "  - [1, appear]\n", AMR_ERR_FORMAT,
     "field 'events[1]': expected an event mapping (t, action, rect), got a sequence"},
    {"s_t_neg.yaml", S_EVENT("t: -1\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': value '-1' must be >= 0"},
    {"s_t_nan.yaml", S_EVENT("t: NaN\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': value 'NaN' is not a finite number"},
    {"s_t_inf.yaml", S_EVENT("t: .Inf\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': value '.Inf' is not a finite number"},
    {"s_t_abc.yaml", S_EVENT("t: soon\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': value 'soon' is not a number"},
    {"s_t_huge.yaml", S_EVENT("t: 1e300\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': value '1e300' is out of range"},
    {"s_t_seq.yaml", S_EVENT("t: [1]\n    " E_ACT E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].t': expected a number, got a sequence"},
    {"s_t_decreasing.yaml",
     S_MIN "events:\n  - {t: 2, action: appear, rect: [0, 0, 1, 1]}\n"
     "  - {t: 3, action: appear, rect: [0, 0, 1, 1]}\n"
     "  - {t: 2.999999999, action: vanish, rect: [0, 0, 1, 1]}\n",
     AMR_ERR_FORMAT, "field 'events[2].t': value '2.999999999' is earlier than events[1].t '3'"},
    {"s_action_case.yaml", S_EVENT(E_T "action: Appear\n    " E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].action': value 'Appear' is not appear or vanish"},
    {"s_action_bad.yaml", S_EVENT(E_T "action: move\n    " E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].action': value 'move' is not appear or vanish"},
    {"s_action_empty.yaml", S_EVENT(E_T "action:\n    " E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].action': value ''"},
    {"s_action_seq.yaml", S_EVENT(E_T "action: [appear]\n    " E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].action': expected appear or vanish, got a sequence"},
    {"s_action_nul.yaml", S_EVENT(E_T "action: \"appear\\0\"\n    " E_RECT), AMR_ERR_FORMAT,
     "field 'events[0].action': value contains a NUL"},
    {"s_rect_3.yaml", S_EVENT(E_T E_ACT "rect: [0, 0, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect': has 3 elements, expected [x0, y0, x1, y1]"},
    {"s_rect_5.yaml", S_EVENT(E_T E_ACT "rect: [0, 0, 1, 1, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect': more than 4 elements"},
    {"s_rect_scalar.yaml", S_EVENT(E_T E_ACT "rect: 0"), AMR_ERR_FORMAT,
     "field 'events[0].rect': value '0' is not a sequence [x0, y0, x1, y1]"},
    {"s_rect_x_equal.yaml", S_EVENT(E_T E_ACT "rect: [1, 0, 1, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect': x0 1 is not less than x1 1 (empty rectangle)"},
    {"s_rect_x_reversed.yaml", S_EVENT(E_T E_ACT "rect: [2, 0, 1, 1]"), AMR_ERR_FORMAT,
     "x0 2 is not less than x1 1"},
    {"s_rect_y_equal.yaml", S_EVENT(E_T E_ACT "rect: [0, 0.5, 1, 0.5]"), AMR_ERR_FORMAT,
     "field 'events[0].rect': y0 0.5 is not less than y1 0.5"},
    {"s_rect_y_reversed.yaml", S_EVENT(E_T E_ACT "rect: [0, 3, 1, -3]"), AMR_ERR_FORMAT,
     "y0 3 is not less than y1 -3"},
    {"s_rect_float_equal.yaml", S_EVENT(E_T E_ACT "rect: [1, 0, 1.00000001, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect': x0 1 is not less than x1 1.00000001"},
    {"s_rect_nan.yaml", S_EVENT(E_T E_ACT "rect: [0, 0, nan, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect[2]': value 'nan' is not a finite number"},
    {"s_rect_inf.yaml", S_EVENT(E_T E_ACT "rect: [-inf, 0, 1, 1]"), AMR_ERR_FORMAT,
     "field 'events[0].rect[0]': value '-inf' is not a finite number"},
    /* unknown and duplicate fields */
    {"s_unknown_top.yaml", S_MIN "foo: 1\n", AMR_ERR_FORMAT, "unknown field 'foo'"},
    {"s_unknown_first.yaml", "robot: []\n" S_MIN, AMR_ERR_FORMAT, "unknown field 'robot'"},
    {"s_unknown_case.yaml", S_MIN "Clearance: 0.1\n", AMR_ERR_FORMAT, "unknown field 'Clearance'"},
    {"s_unknown_robot.yaml", S_ROBOT(R_ID R_START R_GOAL "speed: 1"), AMR_ERR_FORMAT,
     "unknown field 'robots[0].speed' (expected id, start, goal, planner)"},
    {"s_unknown_event.yaml", S_EVENT(E_T E_ACT E_RECT "duration: 2"), AMR_ERR_FORMAT,
     "unknown field 'events[0].duration' (expected t, action, rect)"},
    {"s_unknown_merge.yaml", S_MIN "<<: {clearance: 1}\n", AMR_ERR_FORMAT, "unknown field '<<'"},
    {"s_unknown_ctrl.yaml", S_MIN "\"a\\tb\": 1\n", AMR_ERR_FORMAT, "unknown field 'a?b'"},
    {"s_dup_map.yaml", S_MIN "map: other.yaml\n", AMR_ERR_FORMAT, "duplicate field 'map'"},
    {"s_dup_robots.yaml", S_MIN S_ROBOTS, AMR_ERR_FORMAT, "duplicate field 'robots'"},
    {"s_dup_clearance.yaml", S_MIN "clearance: 1\nclearance: 1\n", AMR_ERR_FORMAT,
     "duplicate field 'clearance'"},
    {"s_dup_name.yaml", S_MIN "name: a\nname: a\n", AMR_ERR_FORMAT, "duplicate field 'name'"},
    {"s_dup_events.yaml", S_MIN "events: []\nevents: []\n", AMR_ERR_FORMAT,
     "duplicate field 'events'"},
    {"s_dup_paper.yaml", S_MIN "paper: {}\npaper: {}\n", AMR_ERR_FORMAT, "duplicate field 'paper'"},
    {"s_dup_description.yaml", S_MIN "description: a\ndescription: b\n", AMR_ERR_FORMAT,
     "duplicate field 'description'"},
    {"s_dup_id.yaml", S_ROBOT(R_ID R_START R_GOAL "id: 1"), AMR_ERR_FORMAT,
     "duplicate field 'robots[0].id'"},
    {"s_dup_start.yaml", S_ROBOT(R_ID R_START R_GOAL "start: [1, 2]"), AMR_ERR_FORMAT,
     "duplicate field 'robots[0].start'"},
    {"s_dup_planner.yaml", S_ROBOT(R_ID R_START R_GOAL "planner: a\n    planner: b"),
     AMR_ERR_FORMAT, "duplicate field 'robots[0].planner'"},
    {"s_dup_rect.yaml", S_EVENT(E_T E_ACT E_RECT E_RECT), AMR_ERR_FORMAT,
     "duplicate field 'events[0].rect'"},
    {"s_key_seq.yaml", S_MIN "? [a, b]\n: 1\n", AMR_ERR_FORMAT,
     "a field name must be a string, got a sequence"},
    {"s_key_alias.yaml", "name: &k clearance\n" S_MIN "*k : 1\n", AMR_ERR_FORMAT,
     "a field name must be a string, got an alias"},
    {"s_key_robot_map.yaml", S_MAP "robots:\n  - {? {a: 1} : 2}\n", AMR_ERR_FORMAT,
     "robots[0]: a field name must be a string, got a mapping"},
    /* paper */
    {"s_paper_scalar.yaml", S_MIN "paper: 3\n", AMR_ERR_FORMAT,
     "field 'paper': value '3' is not a mapping"},
    {"s_paper_null.yaml", S_MIN "paper:\n", AMR_ERR_FORMAT, "field 'paper': value ''"},
    {"s_paper_seq.yaml", S_MIN "paper: [1, 2]\n", AMR_ERR_FORMAT,
     "field 'paper': expected a mapping, got a sequence"},
    {"s_paper_alias.yaml", S_MIN "paper:\n  a: &x [1]\n  b: *x\n", AMR_ERR_FORMAT,
     "field 'paper': alias at line 8: aliases are not supported"},
    {"s_paper_alias_undef.yaml", S_MIN "paper: {a: *nowhere}\n", AMR_ERR_FORMAT,
     "field 'paper': alias at line 6"},
    {"s_paper_alias_top.yaml", "name: &p x\n" S_MIN "paper: *p\n", AMR_ERR_FORMAT,
     "field 'paper': aliases are not supported"},
    {"s_paper_syntax.yaml", S_MIN "paper:\n  a: [1, 2\n  b: 3\n", AMR_ERR_FORMAT,
     "YAML syntax error"},
    {"s_paper_deep.yaml",
     S_MIN "paper: {a: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}\n",
     AMR_ERR_FORMAT,
     "field 'paper': nested deeper than " SCN_STR(AMR_SCN_PAPER_MAX_DEPTH) " levels at line 6"},
    {"s_paper_then_bad.yaml", S_MIN "paper: {a: [1, {b: 2}]}\nclearance: x\n", AMR_ERR_FORMAT,
     "field 'clearance': value 'x'"},
    /* document structure */
    {"s_empty.yaml", "", AMR_ERR_FORMAT, "empty file"},
    {"s_comment_only.yaml", "# nothing\n", AMR_ERR_FORMAT, "empty file"},
    {"s_empty_doc.yaml", "---\n", AMR_ERR_FORMAT, "empty document"},
    {"s_top_seq.yaml", "- map: a.yaml\n", AMR_ERR_FORMAT, "top level is a sequence"},
    {"s_top_scalar.yaml", "hello\n", AMR_ERR_FORMAT, "top level is a scalar"},
    {"s_top_alias.yaml", "*a\n", AMR_ERR_FORMAT, "top level is an alias"},
    {"s_two_docs.yaml", S_MIN "---\n" S_MIN, AMR_ERR_FORMAT, "more than one YAML document"},
    {"s_syntax.yaml", S_MAP "robots: [{id: 0, start: [0, 0], goal: [1, 1]}]]\n", AMR_ERR_FORMAT,
     "YAML syntax error at line 2, column"},
    {"s_syntax_eof.yaml", S_MAP "robots: [{id: 0,\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"s_syntax_colon.yaml", "map: a.yaml: b\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"s_tab.yaml", S_MAP "robots:\n\t- id: 0\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"s_bad_indent.yaml", S_ROBOTS "   planner: x\n" S_MAP, AMR_ERR_FORMAT,
     "YAML syntax error at line 5"},
    /* a deeper indent continues the plain scalar: the value is checked first */
    {"s_bad_indent2.yaml", S_MAP "robots:\n  - id: 0\n      start: [0, 0]\n", AMR_ERR_FORMAT,
     "field 'robots[0].id': value '0 start' is not an integer"},
    {"s_bad_utf8.yaml", S_MIN "name: \xc3\x28\n", AMR_ERR_FORMAT, "YAML error"},
};

START_TEST(test_scn_malformed)
{
    const scn_case_t *c = &SCN_CASES[_i];
    write_text(c->name, c->text);
    scn_fail(c->name, c->rc, c->name, c->keyword);
}
END_TEST

START_TEST(test_scn_nul_in_file)
{
    /* a NUL byte in the file itself (write_text would stop at it) */
    static const char text[] = S_MIN "name: a\0b\n";
    write_bytes("s_nul.yaml", text, sizeof text - 1);
    scn_fail("s_nul.yaml", AMR_ERR_FORMAT, "s_nul.yaml", "YAML error at byte");
}
END_TEST

START_TEST(test_scn_io_and_size)
{
    scn_fail("no_such_scenario.yaml", AMR_ERR_IO, "no_such_scenario.yaml", strerror(ENOENT));
    ensure_dir(AMR_TEST_TMP "/a_dir.yaml");
    scn_fail("a_dir.yaml", AMR_ERR_IO, "a_dir.yaml", "not a regular file");
    /* a huge file is refused without parsing it all: a valid scenario
     * followed by a large paper */
    size_t n = 600u * 1024u;
    char *big = malloc(n + 1);
    ck_assert_ptr_nonnull(big);
    size_t k = (size_t)snprintf(big, n, S_MIN "paper:\n");
    while (k + 32 < n) {
        k += (size_t)snprintf(big + k, n - k, "  k%lu: [1, 2, 3]\n", (unsigned long)k);
    }
    write_text("s_big.yaml", big);
    char larger[64];
    snprintf(larger, sizeof larger, "larger than %u bytes", (unsigned)AMR_SCN_YAML_MAX_BYTES);
    scn_fail("s_big.yaml", AMR_ERR_FORMAT, "s_big.yaml", larger);
    /* just under the limit is fine */
    memset(big, 0, n + 1);
    k = (size_t)snprintf(big, n, S_MIN "paper:\n");
    while (k + 40 < AMR_SCN_YAML_MAX_BYTES) {
        k += (size_t)snprintf(big + k, n - k, "  k%lu: [1, 2, 3]\n", (unsigned long)k);
    }
    write_text("s_big_ok.yaml", big);
    free(big);
    amr_scenario_t s;
    scn_ok("s_big_ok.yaml", &s);
    /* a control character in the file name does not break the one line */
    scn_fail("bad\nname.yaml", AMR_ERR_IO, "bad?name.yaml", "cannot open");
}
END_TEST

/* ------------------------------------------------------------------ */
/* MovingAI .map                                                       */

/* 5 x 3, top row first as in the file:
 *   y=0  . @ G T .
 *   y=1  S O . W @
 *   y=2  . . . . $     ('$' is some other printable: an obstacle) */
#define MAI_ROWS ".@GT.\nSO.W@\n....$\n"
#define MAI_HEADER "type octile\nheight 3\nwidth 5\nmap\n"

/* The same in map rows, bottom (y = 2) first. */
static const int MAI_GRID[3][5] = {
    {0, 0, 0, 0, 1}, /* cy 0 = y 2 */
    {0, 1, 0, 1, 1}, /* cy 1 = y 1 */
    {0, 1, 0, 1, 0}, /* cy 2 = y 0 */
};

static void mai_ok(const char *name, double res, amr_host_map_t *m)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_movingai_map_load(tmp_path(path, name), res, m, msg, sizeof msg);
    ck_assert_msg(rc == AMR_OK, "loading %s: rc %d: %s", path, (int)rc, msg);
    ck_assert_str_eq(msg, "");
    ck_assert_ptr_nonnull(m->storage);
    ck_assert_ptr_eq(m->map.bits, m->storage);
    ck_assert_str_eq(m->image_path, path);
}

static void mai_fail(const char *name, amr_err_t want, const char *keyword)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_host_map_t m;
    memset(&m, 0xa5, sizeof m);
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_movingai_map_load(tmp_path(path, name), 1.0, &m, msg, sizeof msg);
    ck_assert_msg(rc == want, "%s: rc %d, expected %d (%s)", name, (int)rc, (int)want, msg);
    ck_assert_ptr_null(m.storage);
    ck_assert_ptr_null(m.map.bits);
    assert_msg(name, msg, name, keyword);
    amr_host_map_free(&m);
}

START_TEST(test_mai_map_cell_by_cell)
{
    amr_host_map_t m;
    write_text("mai.map", MAI_HEADER MAI_ROWS);
    mai_ok("mai.map", AMR_MOVINGAI_DEFAULT_RESOLUTION, &m);
    assert_grid(&m, 5, 3, &MAI_GRID[0][0]);
    /* spot checks against the file, to pin the flip down */
    ck_assert(amr_map_occupied(&m.map, 1, 2));  /* (1, 0) '@' */
    ck_assert(!amr_map_occupied(&m.map, 2, 2)); /* (2, 0) 'G' */
    ck_assert(!amr_map_occupied(&m.map, 0, 1)); /* (0, 1) 'S' */
    ck_assert(amr_map_occupied(&m.map, 4, 0));  /* (4, 2) '$' */
    ck_assert(m.map.resolution == 1.0f);
    ck_assert(m.map.origin_x == 0.0f && m.map.origin_y == 0.0f);
    ck_assert(m.resolution == 1.0);
    ck_assert(m.origin[0] == 0.0 && m.origin[1] == 0.0 && m.origin[2] == 0.0);
    ck_assert_int_eq(m.mode, AMR_MAP_MODE_TRINARY);
    ck_assert_int_eq(m.negate, 0);

    /* cell centres: ((x + 0.5) res, (H - 1 - y + 0.5) res) */
    float xy[2];
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 0, 0, xy), AMR_OK);
    ck_assert(xy[0] == 0.5f && xy[1] == 2.5f);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 4, 2, xy), AMR_OK);
    ck_assert(xy[0] == 4.5f && xy[1] == 0.5f);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 5, 0, xy), AMR_ERR_RANGE);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 0, 3, xy), AMR_ERR_RANGE);
    ck_assert_int_eq(amr_movingai_cell_centre(NULL, 0, 0, xy), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 0, 0, NULL), AMR_ERR_ARG);
    amr_host_map_free(&m);
    ck_assert_ptr_null(m.storage);

    /* another resolution */
    mai_ok("mai.map", 0.25, &m);
    assert_grid(&m, 5, 3, &MAI_GRID[0][0]);
    ck_assert(m.map.resolution == 0.25f);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, 3, 1, xy), AMR_OK);
    ck_assert(xy[0] == 0.875f && xy[1] == 0.375f);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_mai_map_line_ends)
{
    static const char *const variants[][2] = {
        {"mai_crlf.map", "type octile\r\nheight 3\r\nwidth 5\r\nmap\r\n.@GT.\r\nSO.W@\r\n....$\r\n"},
        {"mai_noeol.map", MAI_HEADER ".@GT.\nSO.W@\n....$"},
        {"mai_noeol_cr.map", MAI_HEADER ".@GT.\nSO.W@\n....$\r"},
        {"mai_trailing.map", MAI_HEADER MAI_ROWS "\n\r\n\n"},
        {"mai_blanks.map", "type  octile \nheight\t3\nwidth 5\t\nmap \n" MAI_ROWS},
    };
    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; ++i) {
        amr_host_map_t m;
        write_text(variants[i][0], variants[i][1]);
        mai_ok(variants[i][0], 1.0, &m);
        assert_grid(&m, 5, 3, &MAI_GRID[0][0]);
        amr_host_map_free(&m);
    }
}
END_TEST

START_TEST(test_mai_map_large)
{
    /* 300 x 200 pseudo-random terrain: every row's flip, bit packing
     * across byte boundaries */
    enum { W = 300, H = 200 };
    static const char terrain[] = ".GS@OTW.";
    size_t cap = 64 + (size_t)(W + 1) * H;
    char *buf = malloc(cap);
    ck_assert_ptr_nonnull(buf);
    size_t n = (size_t)snprintf(buf, cap, "type octile\nheight %d\nwidth %d\nmap\n", H, W);
    size_t body = n;
    uint32_t s = 777u;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            s = s * 1103515245u + 12345u;
            buf[n++] = terrain[(s >> 24) % 8u];
        }
        buf[n++] = '\n';
    }
    write_bytes("mai_big.map", buf, n);
    amr_host_map_t m;
    mai_ok("mai_big.map", 0.05, &m);
    ck_assert_int_eq(m.map.width, W);
    ck_assert_int_eq(m.map.height, H);
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            char ch = buf[body + (size_t)y * (W + 1) + (size_t)x];
            bool want = !(ch == '.' || ch == 'G' || ch == 'S');
            LOOP_CHECK(&lc, amr_map_occupied(&m.map, x, H - 1 - y) == want, "(%d, %d) '%c': expected %s", x, y,
                       ch, want ? "occupied" : "free");
        }
    }
    LOOP_ASSERT(&lc);
    amr_host_map_free(&m);
    free(buf);
}
END_TEST

typedef struct {
    const char *name;
    const char *data;
    size_t len; /* 0: strlen */
    amr_err_t rc;
    const char *keyword;
} mai_case_t;

static const mai_case_t MAI_CASES[] = {
    {"m_empty.map", "", 0, AMR_ERR_FORMAT, "line 1: file ends before 'type octile'"},
    {"m_type_grid.map", "type grid\nheight 3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 1: field 'type': value 'grid' is not octile"},
    {"m_type_case.map", "type Octile\nheight 3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "field 'type': value 'Octile'"},
    {"m_type_key.map", "typ octile\nheight 3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 1: expected 'type octile', got 'typ octile'"},
    {"m_type_extra.map", "type octile 2\nheight 3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 1: expected 'type octile', got 'type octile 2'"},
    {"m_type_missing.map", "height 3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 1: expected 'type octile', got 'height 3'"},
    {"m_no_height.map", "type octile\nwidth 5\nheight 3\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 2: expected 'height N', got 'width 5'"},
    {"m_height_abc.map", "type octile\nheight abc\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 2: field 'height': value 'abc' is not a number"},
    {"m_height_neg.map", "type octile\nheight -3\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "field 'height': value '-3' is not a number"},
    {"m_height_float.map", "type octile\nheight 3.0\nwidth 5\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "field 'height': value '3.0' is not a number"},
    {"m_height_missing_value.map", "type octile\nheight\nwidth 5\nmap\n" MAI_ROWS, 0,
     AMR_ERR_FORMAT, "line 2: expected 'height N', got 'height'"},
    {"m_height_0.map", "type octile\nheight 0\nwidth 5\nmap\n", 0, AMR_ERR_FORMAT,
     "line 2: field 'height': value '0' must be at least 1"},
    {"m_width_0.map", "type octile\nheight 3\nwidth 0\nmap\n", 0, AMR_ERR_FORMAT,
     "line 3: field 'width': value '0' must be at least 1"},
    {"m_height_big.map", "type octile\nheight 4097\nwidth 5\nmap\n", 0, AMR_ERR_CAPACITY,
     "line 2: field 'height': value '4097' is too large"},
    {"m_width_big.map", "type octile\nheight 3\nwidth 100000\nmap\n", 0, AMR_ERR_CAPACITY,
     "line 3: field 'width': value '100000' is too large"},
    {"m_width_digits.map", "type octile\nheight 3\nwidth 99999999999999999999999\nmap\n", 0,
     AMR_ERR_CAPACITY, "field 'width': value '99999999999999999999999' is too large"},
    {"m_no_width.map", "type octile\nheight 3\nmap\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 3: expected 'width N', got 'map'"},
    {"m_no_map.map", "type octile\nheight 3\nwidth 5\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 4: expected 'map', got '.@GT.'"},
    {"m_map_extra.map", "type octile\nheight 3\nwidth 5\nmap now\n" MAI_ROWS, 0, AMR_ERR_FORMAT,
     "line 4: expected 'map', got 'map now'"},
    {"m_header_eof.map", "type octile\nheight 3\n", 0, AMR_ERR_FORMAT,
     "line 3: file ends before 'width N'"},
    {"m_header_only.map", MAI_HEADER, 0, AMR_ERR_FORMAT,
     "line 5: file ends after 0 of 3 rows (the height)"},
    {"m_rows_missing.map", MAI_HEADER ".@GT.\nSO.W@\n", 0, AMR_ERR_FORMAT,
     "line 7: file ends after 2 of 3 rows (the height)"},
    {"m_rows_missing_noeol.map", MAI_HEADER ".@GT.\nSO.W@", 0, AMR_ERR_FORMAT,
     "line 6: file ends after 2 of 3 rows"},
    {"m_row_short.map", MAI_HEADER ".@GT.\nSO.W\n....$\n", 0, AMR_ERR_FORMAT,
     "line 6 (row 1): 4 cells, expected 5 (the width)"},
    {"m_row_long.map", MAI_HEADER ".@GT.\nSO.W@\n....$.\n", 0, AMR_ERR_FORMAT,
     "line 7 (row 2): more than 5 cells, expected 5 (the width)"},
    {"m_row_long_last.map", MAI_HEADER ".@GT.\nSO.W@\n....$....", 0, AMR_ERR_FORMAT,
     "line 7 (row 2): more than 5 cells"},
    {"m_row_empty.map", MAI_HEADER ".@GT.\n\nSO.W@\n....$\n", 0, AMR_ERR_FORMAT,
     "line 6 (row 1): 0 cells, expected 5"},
    {"m_row_first_long.map", MAI_HEADER ".@GT..\nSO.W@\n....$\n", 0, AMR_ERR_FORMAT,
     "line 5 (row 0): more than 5 cells"},
    {"m_extra_row.map", MAI_HEADER MAI_ROWS ".....\n", 0, AMR_ERR_FORMAT,
     "line 8: extra data after the 3 rows of the map (the height)"},
    {"m_extra_after_blank.map", MAI_HEADER MAI_ROWS "\n\nx", 0, AMR_ERR_FORMAT,
     "line 10: extra data after the 3 rows"},
    {"m_extra_spaces.map", MAI_HEADER MAI_ROWS "  \n", 0, AMR_ERR_FORMAT, "line 8: extra data"},
    {"m_space_cell.map", MAI_HEADER ". GT.\nSO.W@\n....$\n", 0, AMR_ERR_FORMAT,
     "line 5 (row 0): character 0x20 at column 1 is not a map cell"},
    {"m_tab_cell.map", MAI_HEADER ".@GT.\nSO.W\t\n....$\n", 0, AMR_ERR_FORMAT,
     "line 6 (row 1): character 0x09 at column 4"},
    {"m_lone_cr.map", MAI_HEADER ".@\rT.\nSO.W@\n....$\n", 0, AMR_ERR_FORMAT,
     "line 5 (row 0): character 0x0d at column 2"},
    {"m_nul_cell.map", BYTES(MAI_HEADER ".@GT.\nSO\0W@\n....$\n"), AMR_ERR_FORMAT,
     "line 6 (row 1): character 0x00 at column 2"},
    {"m_high_cell.map", MAI_HEADER ".@GT.\nSO.W@\n...\xff$\n", 0, AMR_ERR_FORMAT,
     "line 7 (row 2): character 0xff at column 3"},
    {"m_header_long.map",
     "type octile\nheight 3333333333333333333333333333333333333333333333333333333333333333333333"
     "3333333333333333333333333333333333333333333333333333333333333333333333\nwidth 5\nmap\n", 0,
     AMR_ERR_FORMAT, "line 2: expected 'height N', got a line longer than 127 bytes"},
    {"m_header_nul.map", BYTES("type\0octile\nheight 3\nwidth 5\nmap\n"), AMR_ERR_FORMAT,
     "line 1: expected 'type octile', got 'type?octile'"},
    {"m_binary.map", BYTES("\x89PNG\r\n\x1a\n\0\0\0\rIHDR"), AMR_ERR_FORMAT,
     "line 1: expected 'type octile', got '?PNG'"},
};

START_TEST(test_mai_map_malformed)
{
    const mai_case_t *c = &MAI_CASES[_i];
    write_bytes(c->name, c->data, c->len != 0 ? c->len : strlen(c->data));
    mai_fail(c->name, c->rc, c->keyword);
}
END_TEST

START_TEST(test_mai_map_args_and_io)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_host_map_t m;
    write_text("mai_args.map", MAI_HEADER MAI_ROWS);
    tmp_path(path, "mai_args.map");
    static const double bad_res[] = {0.0, -1.0, 1e-60, 1e300, 1e-40, 9.9e-4, 100.5, 1e38};
    for (size_t i = 0; i < sizeof bad_res / sizeof bad_res[0]; ++i) {
        memset(&m, 0xa5, sizeof m);
        ck_assert_int_eq(amr_movingai_map_load(path, bad_res[i], &m, msg, sizeof msg),
                         AMR_ERR_ARG);
        ck_assert_ptr_null(m.storage);
        assert_msg("bad resolution", msg, "mai_args.map", "resolution");
    }
    ck_assert_int_eq(amr_movingai_map_load(path, NAN, &m, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_map_load(path, INFINITY, &m, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_map_load(NULL, 1.0, &m, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_map_load(path, 1.0, NULL, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_map_load(path, 1.0, &m, NULL, 0), AMR_OK);
    amr_host_map_free(&m);
    mai_fail("no_such.map", AMR_ERR_IO, strerror(ENOENT));
    ensure_dir(AMR_TEST_TMP "/a_dir.map");
    mai_fail("a_dir.map", AMR_ERR_IO, "not a regular file");
}
END_TEST

/* ------------------------------------------------------------------ */
/* MovingAI .scen                                                      */

static size_t scen_ok(const char *name, amr_movingai_scen_t *e, size_t cap)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    size_t n = 99;
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_movingai_scen_load(tmp_path(path, name), e, cap, &n, msg, sizeof msg);
    ck_assert_msg(rc == AMR_OK, "loading %s: rc %d: %s", path, (int)rc, msg);
    ck_assert_str_eq(msg, "");
    return n;
}

static void scen_fail(const char *name, size_t cap, amr_err_t want, const char *keyword)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_movingai_scen_t e[4];
    size_t n = 99;
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_movingai_scen_load(tmp_path(path, name), cap ? e : NULL, cap, &n, msg,
                                          sizeof msg);
    ck_assert_msg(rc == want, "%s: rc %d, expected %d (%s)", name, (int)rc, (int)want, msg);
    ck_assert_uint_eq(n, 0);
    assert_msg(name, msg, name, keyword);
}

#define SCEN_TEXT                                                  \
    "version 1\n"                                                  \
    "0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n"             \
    "3 arena.map 49 49 48 0 0 48 67.88225099\r\n"                  \
    "\n"                                                           \
    "  12\t  x.map 1 65535   0 65534 0 0 0.00000000e+00  \n"

START_TEST(test_scen_values)
{
    amr_movingai_scen_t e[4];
    write_text("ok.scen", SCEN_TEXT);
    memset(e, 0x5a, sizeof e);
    ck_assert_uint_eq(scen_ok("ok.scen", e, 4), 3);
    ck_assert_uint_eq(e[0].bucket, 0);
    ck_assert_str_eq(e[0].map_name, "maps/dao/arena.map");
    ck_assert_uint_eq(e[0].map_width, 49);
    ck_assert_uint_eq(e[0].map_height, 49);
    ck_assert_uint_eq(e[0].start_x, 1);
    ck_assert_uint_eq(e[0].start_y, 11);
    ck_assert_uint_eq(e[0].goal_x, 1);
    ck_assert_uint_eq(e[0].goal_y, 12);
    ck_assert(e[0].optimal_length == 1.0);
    ck_assert_uint_eq(e[0].line, 2);
    ck_assert_uint_eq(e[1].bucket, 3);
    ck_assert_str_eq(e[1].map_name, "arena.map");
    ck_assert_uint_eq(e[1].start_x, 48);
    ck_assert_uint_eq(e[1].start_y, 0);
    ck_assert_uint_eq(e[1].goal_x, 0);
    ck_assert_uint_eq(e[1].goal_y, 48);
    ck_assert(e[1].optimal_length == 67.88225099);
    ck_assert_uint_eq(e[1].line, 3);
    ck_assert_uint_eq(e[2].bucket, 12);
    ck_assert_str_eq(e[2].map_name, "x.map");
    ck_assert_uint_eq(e[2].map_width, 1);
    ck_assert_uint_eq(e[2].map_height, 65535);
    ck_assert_uint_eq(e[2].start_y, 65534);
    ck_assert(e[2].optimal_length == 0.0);
    ck_assert_uint_eq(e[2].line, 5);
    /* e[3] untouched */
    ck_assert_uint_eq(e[3].bucket, 0x5a5a5a5au);

    /* count only; an exact fit; version 1.0; no final newline; CRLF */
    ck_assert_uint_eq(scen_ok("ok.scen", NULL, 0), 3);
    ck_assert_uint_eq(scen_ok("ok.scen", e, 3), 3);
    write_text("ok2.scen", "version 1.0\r\n1 m.map 5 3 4 2 0 0 4.82842712");
    ck_assert_uint_eq(scen_ok("ok2.scen", e, 1), 1);
    ck_assert(e[0].optimal_length == 4.82842712);
    /* a header and nothing else: no entries */
    write_text("ok3.scen", "version 1\n");
    ck_assert_uint_eq(scen_ok("ok3.scen", e, 4), 0);
    ck_assert_uint_eq(scen_ok("ok3.scen", NULL, 0), 0);

    /* together with the map: entry cells to map-frame centres */
    write_text("scen_map.map", MAI_HEADER MAI_ROWS);
    write_text("scen_map.scen", "version 1\n0 scen_map.map 5 3 0 0 4 2 4.82842712\n");
    ck_assert_uint_eq(scen_ok("scen_map.scen", e, 1), 1);
    amr_host_map_t m;
    mai_ok("scen_map.map", 0.5, &m);
    ck_assert_uint_eq(e[0].map_width, m.map.width);
    ck_assert_uint_eq(e[0].map_height, m.map.height);
    float s[2], g[2];
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, e[0].start_x, e[0].start_y, s), AMR_OK);
    ck_assert_int_eq(amr_movingai_cell_centre(&m.map, e[0].goal_x, e[0].goal_y, g), AMR_OK);
    ck_assert(s[0] == 0.25f && s[1] == 1.25f);
    ck_assert(g[0] == 2.25f && g[1] == 0.25f);
    ck_assert(!amr_map_occupied(&m.map, 0, 2) && amr_map_occupied(&m.map, 4, 0));
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_scen_capacity_and_args)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_movingai_scen_t e[4];
    size_t n = 99;
    write_text("cap.scen", SCEN_TEXT);
    scen_fail("cap.scen", 2, AMR_ERR_CAPACITY,
              "line 5: more than 2 entries (the caller's capacity)");
    scen_fail("cap.scen", 1, AMR_ERR_CAPACITY, "line 3: more than 1 entries");
    tmp_path(path, "cap.scen");
    ck_assert_int_eq(amr_movingai_scen_load(path, e, 0, &n, msg, sizeof msg), AMR_ERR_CAPACITY);
    ck_assert_uint_eq(n, 0);
    ck_assert_int_eq(amr_movingai_scen_load(path, NULL, 2, &n, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_scen_load(NULL, e, 2, &n, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_scen_load(path, e, 4, NULL, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_movingai_scen_load(path, e, 4, &n, NULL, 0), AMR_OK);
    ck_assert_uint_eq(n, 3);
    scen_fail("no_such.scen", 4, AMR_ERR_IO, strerror(ENOENT));
    ensure_dir(AMR_TEST_TMP "/a_dir.scen");
    scen_fail("a_dir.scen", 4, AMR_ERR_IO, "not a regular file");
}
END_TEST

typedef struct {
    const char *name;
    const char *data;
    size_t len;
    const char *keyword;
} scen_case_t;

#define V1 "version 1\n"
#define GOOD_LINE "0 m.map 10 8 1 2 3 4 5.5\n"

static const scen_case_t SCEN_CASES[] = {
    {"c_empty.scen", "", 0, "line 1: file is empty, expected 'version 1'"},
    {"c_version2.scen", "version 2\n" GOOD_LINE, 0, "line 1: expected 'version 1', got 'version 2'"},
    {"c_version_word.scen", "Version 1\n" GOOD_LINE, 0, "line 1: expected 'version 1'"},
    {"c_version_extra.scen", "version 1 x\n" GOOD_LINE, 0, "got 'version 1 x'"},
    {"c_version_missing.scen", GOOD_LINE, 0, "line 1: expected 'version 1', got '0 m.map"},
    {"c_version_blank.scen", "\n" V1 GOOD_LINE, 0, "line 1: expected 'version 1', got ''"},
    {"c_fields_8.scen", V1 "0 m.map 10 8 1 2 3 4\n", 0,
     "line 2: 8 fields, expected 9 (bucket map_name"},
    {"c_fields_10.scen", V1 GOOD_LINE "0 m.map 10 8 1 2 3 4 5.5 6\n", 0,
     "line 3: more than 9 fields, expected 9"},
    {"c_fields_1.scen", V1 "hello\n", 0, "line 2: 1 field, expected 9"},
    {"c_bucket_neg.scen", V1 "-1 m.map 10 8 1 2 3 4 5.5\n", 0,
     "line 2: field 'bucket': value '-1' is not a non-negative integer"},
    {"c_width_abc.scen", V1 "0 m.map ten 8 1 2 3 4 5.5\n", 0,
     "line 2: field 'map_width': value 'ten' is not a non-negative integer"},
    {"c_width_0.scen", V1 "0 m.map 0 8 0 2 3 4 5.5\n", 0,
     "line 2: field 'map_width': value '0' is outside 1..65535"},
    {"c_height_big.scen", V1 "0 m.map 10 65536 1 2 3 4 5.5\n", 0,
     "line 2: field 'map_height': value '65536' is outside 1..65535"},
    {"c_height_huge.scen", V1 "0 m.map 10 99999999999999999999 1 2 3 4 5.5\n", 0,
     "field 'map_height': value '99999999999999999999' is outside"},
    {"c_sx_out.scen", V1 GOOD_LINE "0 m.map 10 8 10 2 3 4 5.5\n", 0,
     "line 3: field 'start_x': value '10' is outside the map (width 10)"},
    {"c_sy_out.scen", V1 "0 m.map 10 8 1 8 3 4 5.5\n", 0,
     "line 2: field 'start_y': value '8' is outside the map (height 8)"},
    {"c_gx_out.scen", V1 "0 m.map 10 8 1 2 11 4 5.5\n", 0,
     "field 'goal_x': value '11' is outside the map (width 10)"},
    {"c_gy_out.scen", V1 "0 m.map 10 8 1 2 3 4000000000000 5.5\n", 0,
     "field 'goal_y': value '4000000000000' is outside the map (height 8)"},
    {"c_sx_float.scen", V1 "0 m.map 10 8 1.5 2 3 4 5.5\n", 0,
     "field 'start_x': value '1.5' is not a non-negative integer"},
    {"c_gy_neg.scen", V1 "0 m.map 10 8 1 2 3 -4 5.5\n", 0, "field 'goal_y': value '-4'"},
    {"c_len_abc.scen", V1 "0 m.map 10 8 1 2 3 4 long\n", 0,
     "line 2: field 'optimal_length': value 'long' is not a finite number >= 0"},
    {"c_len_neg.scen", V1 "0 m.map 10 8 1 2 3 4 -1\n", 0, "field 'optimal_length': value '-1'"},
    {"c_len_nan.scen", V1 "0 m.map 10 8 1 2 3 4 nan\n", 0, "field 'optimal_length': value 'nan'"},
    {"c_len_inf.scen", V1 "0 m.map 10 8 1 2 3 4 inf\n", 0, "field 'optimal_length': value 'inf'"},
    {"c_len_overflow.scen", V1 "0 m.map 10 8 1 2 3 4 1e999\n", 0,
     "field 'optimal_length': value '1e999'"},
    {"c_len_hex.scen", V1 "0 m.map 10 8 1 2 3 4 0x10\n", 0, "field 'optimal_length': value '0x10'"},
    {"c_len_exp.scen", V1 "0 m.map 10 8 1 2 3 4 1e\n", 0, "field 'optimal_length': value '1e'"},
    {"c_len_comma.scen", V1 "0 m.map 10 8 1 2 3 4 5,5\n", 0, "field 'optimal_length': value '5,5'"},
    {"c_name_ctrl.scen", BYTES(V1 "0 m\x01.map 10 8 1 2 3 4 5.5\n"),
     "line 2: field 'map_name': value 'm?.map' is not a file name"},
    {"c_name_nul.scen", BYTES(V1 "0 m\0.map 10 8 1 2 3 4 5.5\n"),
     "field 'map_name': value 'm?.map' is not a file name"},
    {"c_nul_number.scen", BYTES(V1 "0 m.map 10 8 1\0 2 3 4 5.5\n"),
     "field 'start_x': value '1?' is not a non-negative integer"},
    {"c_line_after_blank.scen", V1 GOOD_LINE "\n\n" "0 m.map 10 8 1 2 3 4 x\n", 0,
     "line 5: field 'optimal_length'"},
    {"c_cr_only.scen", V1 "0 m.map 10 8 1 2 3 4 5.5\r\r\n", 0, "line 2: field 'optimal_length'"},
};

START_TEST(test_scen_malformed)
{
    const scen_case_t *c = &SCEN_CASES[_i];
    write_bytes(c->name, c->data, c->len != 0 ? c->len : strlen(c->data));
    scen_fail(c->name, 4, AMR_ERR_FORMAT, c->keyword);
}
END_TEST

START_TEST(test_scen_long_lines)
{
    /* a line longer than the reader's buffer; a map name over 255 bytes */
    size_t n = 6000;
    char *text = malloc(n + 64);
    ck_assert_ptr_nonnull(text);
    size_t k = (size_t)snprintf(text, n, V1 "0 ");
    memset(text + k, 'a', n - k - 1);
    text[n - 1] = '\0';
    write_text("c_long_line.scen", text);
    scen_fail("c_long_line.scen", 4, AMR_ERR_FORMAT, "line 2 is longer than 4095 bytes");
    memset(text + k, 'b', 300);
    snprintf(text + k + 300, 64, " 10 8 1 2 3 4 5.5\n");
    write_text("c_long_name.scen", text);
    scen_fail("c_long_name.scen", 4, AMR_ERR_FORMAT, "line 2: field 'map_name': value 'bbbb");
    scen_fail("c_long_name.scen", 4, AMR_ERR_FORMAT, "...' is too long");
    memset(text, 'v', 5000);
    text[5000] = '\0';
    write_text("c_long_version.scen", text);
    scen_fail("c_long_version.scen", 4, AMR_ERR_FORMAT,
              "line 1: expected 'version 1', got a line longer than 4095 bytes");
    free(text);
}
END_TEST

/* ------------------------------------------------------------------ */
/* A scenario whose map is a MovingAI .map, end to end                 */

static char g_out[1 << 15];
static char g_err[4096];

/* Runs amr_sim with args; returns its exit status; stdout and stderr in
 * g_out and g_err. */
static int run_sim(const char *args)
{
    char cmd[PATH_LEN * 2];
    char out_path[PATH_LEN];
    char err_path[PATH_LEN];
    tmp_path(out_path, "sim_out.txt");
    tmp_path(err_path, "sim_err.txt");
    snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", AMR_SIM_PATH, args, out_path, err_path);
    int st = system(cmd);
    ck_assert_msg(st != -1 && WIFEXITED(st), "amr_sim did not exit normally: %s", args);
    FILE *f = fopen(out_path, "rb");
    ck_assert_ptr_nonnull(f);
    size_t n = fread(g_out, 1, sizeof g_out - 1, f);
    g_out[n] = '\0';
    fclose(f);
    f = fopen(err_path, "rb");
    ck_assert_ptr_nonnull(f);
    n = fread(g_err, 1, sizeof g_err - 1, f);
    g_err[n] = '\0';
    fclose(f);
    return WEXITSTATUS(st);
}

/* 8 x 6 cells, a wall in column 3 from the bottom up to MovingAI row 1
 * (map y in [0, 5)), so a robot from (1.5, 1.5) to (6.5, 1.5) goes over it. */
#define ROOM_MAP "type octile\nheight 6\nwidth 8\nmap\n" \
                 "........\n"                           \
                 "...@....\n"                           \
                 "...@....\n"                           \
                 "...@....\n"                           \
                 "...T....\n"                           \
                 "...@....\n"
#define ROOM_ROBOTS "clearance: 0.2\nrobots:\n  - id: 0\n    start: [1.5, 1.5]\n" \
                    "    goal: [6.5, 1.5]\n"

START_TEST(test_scn_movingai_map_loads)
{
    /* the scenario names the .map relative to its own directory; the
     * plan path's loader reads it with 1 m cells and origin (0, 0) */
    char dir[PATH_LEN];
    char msg[MSG_LEN];
    ensure_dir(tmp_path(dir, "mai_scn"));
    ensure_dir(tmp_path(dir, "mai_scn/maps"));
    write_text("mai_scn/maps/room.map", ROOM_MAP);
    write_text("mai_scn/room.yaml", "name: room\nmap: maps/room.map\n" ROOM_ROBOTS);
    amr_scenario_t s;
    scn_ok("mai_scn/room.yaml", &s);
    ck_assert_int_eq(s.map_kind, AMR_SCN_MAP_MOVINGAI);
    ck_assert_int_eq(amr_host_map_format(s.map_path), AMR_HOST_MAP_MOVINGAI);
    amr_host_map_t m;
    ck_assert_msg(amr_host_map_load_any(s.map_path, &m, msg, sizeof msg) == AMR_OK, "%s", msg);
    ck_assert_int_eq(m.map.width, 8);
    ck_assert_int_eq(m.map.height, 6);
    ck_assert(m.map.resolution == 1.0f && m.map.origin_x == 0.0f && m.map.origin_y == 0.0f);
    for (int cy = 0; cy < 6; ++cy) {
        for (int cx = 0; cx < 8; ++cx) {
            ck_assert_msg(amr_map_occupied(&m.map, cx, cy) == (cx == 3 && cy < 5), "cell (%d, %d)",
                          cx, cy);
        }
    }
    ck_assert_uint_eq(amr_map_count_occupied(&m.map), 5);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_scn_movingai_map_runs)
{
    char dir[PATH_LEN];
    char path[PATH_LEN];
    char args[PATH_LEN + 256];
    ensure_dir(tmp_path(dir, "mai_run"));
    write_text("mai_run/room.map", ROOM_MAP);
    write_text("mai_run/room.yaml", "name: room\nmap: room.map\n" ROOM_ROBOTS);

    /* run --scenario drives the robot over the wall */
    snprintf(args, sizeof args, "run --scenario '%s' --lcm-url none",
             tmp_path(path, "mai_run/room.yaml"));
    ck_assert_msg(run_sim(args) == 0, "run --scenario: %s%s", g_err, g_out);
    ck_assert_msg(strstr(g_out, "\"success\": true") != NULL, "%s", g_out);

    /* bench --scenario plans it */
    snprintf(args, sizeof args,
             "bench --scenario '%s' --algos astar,visgraph --seeds 1 --lstar visgraph",
             path);
    ck_assert_msg(run_sim(args) == 0, "bench --scenario: %s", g_err);
    ck_assert_msg(strstr(g_out, "room") != NULL, "%s", g_out);

    /* a bad .map named by a scenario: exit 1, one line naming the .map */
    write_text("mai_run/bad.map", "type octile\nheight 6\nwidth 8\nmap\n........\n");
    write_text("mai_run/bad.yaml", "map: bad.map\n" ROOM_ROBOTS);
    snprintf(args, sizeof args, "run --scenario '%s' --lcm-url none",
             tmp_path(path, "mai_run/bad.yaml"));
    ck_assert_int_eq(run_sim(args), 1);
    ck_assert_msg(strchr(g_err, '\n') == g_err + strlen(g_err) - 1, "not one line: %s", g_err);
    ck_assert_msg(strstr(g_err, "mai_run/bad.map: line 6: file ends after 1 of 6 rows") != NULL,
                  "%s", g_err);
    snprintf(args, sizeof args, "bench --scenario '%s' --algos astar --seeds 1", path);
    ck_assert_int_eq(run_sim(args), 1);
    ck_assert_msg(strstr(g_err, "mai_run/bad.map: line 6") != NULL, "%s", g_err);
}
END_TEST

/* ------------------------------------------------------------------ */

static Suite *scenario_suite(void)
{
    Suite *s = suite_create("scenario");

    TCase *valid = tcase_create("scenario_valid");
    tcase_add_test(valid, test_scn_full_round_trip);
    tcase_add_test(valid, test_scn_defaults);
    tcase_add_test(valid, test_scn_capacity_limits);
    tcase_add_test(valid, test_scn_map_paths);
    tcase_add_test(valid, test_scn_paper_skipped);
    tcase_add_test(valid, test_scn_yaml_styles);
    tcase_add_test(valid, test_scn_msg_handling);
    tcase_add_test(valid, test_scn_exact_messages);
    suite_add_tcase(s, valid);

    TCase *bad = tcase_create("scenario_malformed");
    tcase_set_timeout(bad, 60);
    tcase_add_loop_test(bad, test_scn_malformed, 0,
                        (int)(sizeof SCN_CASES / sizeof SCN_CASES[0]));
    tcase_add_test(bad, test_scn_nul_in_file);
    tcase_add_test(bad, test_scn_io_and_size);
    suite_add_tcase(s, bad);

    TCase *map = tcase_create("movingai_map");
    tcase_add_test(map, test_mai_map_cell_by_cell);
    tcase_add_test(map, test_mai_map_line_ends);
    tcase_add_test(map, test_mai_map_large);
    tcase_add_loop_test(map, test_mai_map_malformed, 0,
                        (int)(sizeof MAI_CASES / sizeof MAI_CASES[0]));
    tcase_add_test(map, test_mai_map_args_and_io);
    suite_add_tcase(s, map);

    TCase *scen = tcase_create("movingai_scen");
    tcase_add_test(scen, test_scen_values);
    tcase_add_test(scen, test_scen_capacity_and_args);
    tcase_add_loop_test(scen, test_scen_malformed, 0,
                        (int)(sizeof SCEN_CASES / sizeof SCEN_CASES[0]));
    tcase_add_test(scen, test_scen_long_lines);
    suite_add_tcase(s, scen);

    TCase *mai_scn = tcase_create("scenario_movingai_map");
    tcase_add_test(mai_scn, test_scn_movingai_map_loads);
    tcase_add_test(mai_scn, test_scn_movingai_map_runs);
    tcase_set_timeout(mai_scn, 120);
    suite_add_tcase(s, mai_scn);

    return s;
}

int main(void)
{
    return run_suite(scenario_suite());
}
