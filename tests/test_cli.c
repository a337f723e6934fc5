/* amr_sim's command line (DESIGN.md section 3): JSON on stdout, exit 0 / 2
 * / 1, one line on stderr naming what is wrong. Runs the built binary on
 * maps written into the test's scratch directory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "amr/config.h"
#include "amr_check.h"
#include "json_out.h"
#include "output.h"

#define TMP AMR_TEST_TMP
static char g_out[1 << 16];
static char g_err[1 << 12];

/* Runs amr_sim with args; captures stdout and stderr; returns exit code. */
static int run(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s %s >%s/out.txt 2>%s/err.txt", AMR_SIM_PATH, args, TMP, TMP);
    int st = system(cmd);
    ck_assert(WIFEXITED(st));
    char path[512];
    FILE *f;
    snprintf(path, sizeof path, "%s/out.txt", TMP);
    f = fopen(path, "rb");
    size_t n = fread(g_out, 1, sizeof g_out - 1, f);
    g_out[n] = '\0';
    fclose(f);
    snprintf(path, sizeof path, "%s/err.txt", TMP);
    f = fopen(path, "rb");
    n = fread(g_err, 1, sizeof g_err - 1, f);
    g_err[n] = '\0';
    fclose(f);
    return WEXITSTATUS(st);
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; ++s) n += *s == '\n';
    return n;
}

/* 4 x 3 m at 0.1 m: a wall at x in [1.5, 2.5) from y = 0 to 2 m, and a
 * closed box around (3.5, 2.5) for unreachable goals. */
static void write_maps(void)
{
    mkdir(TMP, 0755);
    enum { W = 40, H = 30 };
    static unsigned char img[H][W];
    for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c) {
            int y = H - 1 - r; /* image row 0 is the top */
            int wall = c >= 15 && c < 25 && y < 20;
            int box = (c == 30 || c == 38) && y >= 20 && y <= 28;
            box = box || ((y == 20 || y == 28) && c >= 30 && c <= 38);
            img[r][c] = (wall || box) ? 0 : 254;
        }
    char path[512];
    snprintf(path, sizeof path, "%s/m.pgm", TMP);
    FILE *f = fopen(path, "wb");
    fprintf(f, "P5\n%d %d\n255\n", W, H);
    fwrite(img, 1, sizeof img, f);
    fclose(f);
    snprintf(path, sizeof path, "%s/m.yaml", TMP);
    f = fopen(path, "w");
    fprintf(f, "image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
    fclose(f);
}

#define MAP "--map " TMP "/m.yaml"

START_TEST(plan_json_fields_and_success)
{
    write_maps();
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 3"), 0);
    const char *keys[] = {"\"algorithm\": \"hfamcpso\"", "\"seed\": 3", "\"success\": true",
                          "\"length\": ", "\"waypoints\": [[0.5, 0.5], ", "[3.5, 0.5]]",
                          "\"best_iteration\": ", "\"iterations\": ", "\"evaluations\": ",
                          "\"plan_ms\": "};
    for (unsigned i = 0; i < sizeof keys / sizeof keys[0]; ++i)
        ck_assert_msg(strstr(g_out, keys[i]) != NULL, "missing %s in %s", keys[i], g_out);
    ck_assert_int_eq(count_lines(g_out), 1);
    ck_assert_str_eq(g_err, "");
}
END_TEST

START_TEST(each_algorithm_and_paper_mode)
{
    write_maps();
    const char *algos[] = {"pso", "cpso", "mcpso", "fa", "hfamcpso"};
    for (int i = 0; i < 5; ++i) {
        char args[1024];
        snprintf(args, sizeof args, "plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --algo %s --paper --history", algos[i]);
        int rc = run(args);
        ck_assert_msg(rc == 0 || rc == 2, "%s rc %d", algos[i], rc);
        ck_assert(strstr(g_out, rc == 0 ? "\"success\": true" : "\"success\": false") != NULL);
        ck_assert(strstr(g_out, "\"history\": [") != NULL);
        char evals[48]; /* the default swarm over 100 iterations and the initial one */
        snprintf(evals, sizeof evals, "\"evaluations\": %u", (unsigned)(AMR_DEFAULT_PARTICLES * 101u));
        ck_assert_msg(strstr(g_out, evals) != NULL, "%s: no %s in %s", algos[i], evals, g_out);
    }
}
END_TEST

START_TEST(same_seed_same_output)
{
    write_maps();
    static char first[sizeof g_out];
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 9"), 0);
    /* plan_ms differs between runs: compare up to it */
    char *cut = strstr(g_out, "\"plan_ms\"");
    ck_assert_ptr_nonnull(cut);
    *cut = '\0';
    strcpy(first, g_out);
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 9"), 0);
    cut = strstr(g_out, "\"plan_ms\"");
    *cut = '\0';
    ck_assert_str_eq(first, g_out);
}
END_TEST

START_TEST(unreachable_goal_exit_2)
{
    write_maps();
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.4,2.4"), 2);
    ck_assert(strstr(g_out, "\"success\": false") != NULL);
    ck_assert(strstr(g_out, "\"proof\": \"not_connected\"") != NULL);
    ck_assert(strstr(g_err, "no path: start and goal are not connected") != NULL);
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.4,2.4 --memory firmware"), 2);
    ck_assert(strstr(g_err, "not connected") != NULL);
    ck_assert_int_eq(run("plan " MAP " --start 0.5,0.5 --goal 3.4,2.4 --paper"), 2);
}
END_TEST

/* A blocked start or goal is a proved "no path": exit 2, the JSON with
 * "proof", and one line on stderr saying which endpoint. */
START_TEST(blocked_endpoints_exit_2_with_proof)
{
    write_maps();
    const struct {
        const char *args, *proof, *words;
    } k[] = {
        {"plan " MAP " --start 2,1 --goal 3.5,0.5", "start_blocked", "no path: the start (2, 1)"},
        {"plan " MAP " --start 0.5,0.5 --goal 1.45,0.5", "goal_blocked", "no path: the goal (1.45"},
        {"plan " MAP " --start 2,1 --goal 3.5,0.5 --algo astar", "start_blocked", "the start"},
        {"plan " MAP " --start 0.5,0.5 --goal 1.45,0.5 --algo visgraph", "goal_blocked", "the goal"},
    };
    for (unsigned i = 0; i < sizeof k / sizeof k[0]; ++i) {
        int rc = run(k[i].args);
        ck_assert_msg(rc == 2, "'%s': exit %d (stderr: %s)", k[i].args, rc, g_err);
        ck_assert_msg(strstr(g_out, k[i].proof) != NULL, "'%s': no %s in %s", k[i].args,
                      k[i].proof, g_out);
        ck_assert_msg(count_lines(g_err) == 1 && strstr(g_err, k[i].words) != NULL,
                      "'%s': stderr %s", k[i].args, g_err);
        ck_assert(strstr(g_err, "clearance") != NULL);
    }
}
END_TEST

/* A capacity exceeded is exit 1 with one line naming the planner, what was
 * exceeded, the limit and the need: a maze path of more points than the
 * firmware's memory holds (--memory firmware); with host memory it plans. */
START_TEST(capacity_names_planner_limit_and_value)
{
    const char *maze = "plan --map " AMR_SOURCE_DIR "/maps/fallback_maze.yaml --start 0.15,6.15 "
                       "--goal 6.15,0.15 --clearance 0";
    char args[512];
    snprintf(args, sizeof args, "%s --memory firmware", maze);
    int rc = run(args);
    ck_assert_msg(rc == 1, "exit %d: %s", rc, g_err);
    ck_assert_int_eq(count_lines(g_err), 1);
    char holds[64];
    snprintf(holds, sizeof holds, "path points, the workspace holds %u", (unsigned)AMR_PLAN_MAX_POINTS);
    ck_assert_msg(strstr(g_err, "hfamcpso: the request needs ") != NULL &&
                      strstr(g_err, holds) != NULL,
                  "%s", g_err);
    ck_assert_int_eq(run(maze), 0);
}
END_TEST

/* Each bad input: exit 1, nothing on stdout, one line on stderr that
 * contains the expected words. */
static void bad(const char *args, const char *want1, const char *want2)
{
    int rc = run(args);
    ck_assert_msg(rc == 1, "'%s': exit %d (stderr: %s)", args, rc, g_err);
    ck_assert_msg(g_out[0] == '\0', "'%s': stdout not empty", args);
    ck_assert_msg(count_lines(g_err) == 1, "'%s': stderr is not one line: %s", args, g_err);
    ck_assert_msg(strstr(g_err, want1) != NULL, "'%s': '%s' not in: %s", args, want1, g_err);
    if (want2) ck_assert_msg(strstr(g_err, want2) != NULL, "'%s': '%s' not in: %s", args, want2, g_err);
}

START_TEST(bad_inputs_exit_1_with_one_line)
{
    write_maps();
    bad("", "usage", NULL);
    bad("fly", "unknown command", "fly");
    bad("plan --start 1,1 --goal 2,2", "--map", NULL);
    bad("plan " MAP " --goal 2,2", "--start", NULL);
    bad("plan " MAP " --start 1,1", "--goal", NULL);
    bad("plan " MAP " --start 1 --goal 3.5,0.5", "--start", "'1'");
    bad("plan " MAP " --start abc,1 --goal 3.5,0.5", "--start", "abc");
    bad("plan " MAP " --start nan,1 --goal 3.5,0.5", "--start", "nan");
    bad("plan " MAP " --start 0.5,inf --goal 3.5,0.5", "--start", "inf");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5,1", "--goal", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed -1", "--seed", "-1");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 1x", "--seed", "1x");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 99999999999", "--seed", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --particles 1", "--particles", "'1'");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --particles 51", "--particles", "51");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --iterations 0", "--iterations", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --waypoints 0", "--waypoints", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --clearance -0.1", "--clearance", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --clearance nan", "--clearance", NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --algo astarz", "--algo", "astarz");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --frobnicate 1", "unknown option", "--frobnicate");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed", "--seed", "missing");
    bad("plan " MAP " --start -1,0.5 --goal 3.5,0.5", "--start", "outside the map");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,9", "--goal", "outside the map");
    bad("plan --map /nonexistent/x.yaml --start 0.5,0.5 --goal 3.5,0.5", "/nonexistent/x.yaml", NULL);
}
END_TEST

START_TEST(help_exit_0)
{
    ck_assert_int_eq(run("--help"), 0);
    ck_assert(strstr(g_out, "plan") != NULL);
    ck_assert_int_eq(run("plan --help"), 0);
    ck_assert(strstr(g_out, "--clearance") != NULL && strstr(g_out, "exit status") != NULL);
    ck_assert_int_eq(run("demo --help"), 0);
}
END_TEST

START_TEST(run_fault_options)
{
    write_maps();
    const char *ok = "run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --lcm-url none";
    char args[1024];
    snprintf(args, sizeof args, "%s --fault slip=0.1 --fault drop=0.2 --fault-seed 3", ok);
    ck_assert_int_eq(run(args), 0);
    ck_assert(strstr(g_out, "\"replans\": ") != NULL && strstr(g_out, "\"slip\": 0.1") != NULL);
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault slip=0.7", "--fault", "slip=0.7");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault drop=1", "--fault", "drop=1");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault delay=6", "--fault", "delay=6");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault saturate=0", "--fault", "saturate=0");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault noise=abc", "--fault", "abc");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault wobble=1", "--fault", "wobble");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --fault-seed -2", "--fault-seed", "-2");
    ck_assert_int_eq(run("run --help"), 0);
    ck_assert(strstr(g_out, "--fault SPEC") != NULL && strstr(g_out, "--fault-seed") != NULL);
}
END_TEST

/* The number after "key": in g_out, from position from on. */
static double json_num(const char *from, const char *key)
{
    const char *p = strstr(from, key);
    ck_assert_msg(p != NULL, "missing %s in %s", key, g_out);
    return strtod(p + strlen(key), NULL);
}

/* --cost on plan and run: the objective's weights, the path's terms and a
 * value that is their weighted sum; refused for the grid baselines, bad
 * weights and terms named in the message; absent without --cost. */
START_TEST(plan_and_run_with_cost)
{
    write_maps();
    const char *base = "plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --seed 2";
    char args[1024];
    snprintf(args, sizeof args, "%s --cost length=1,smooth=0.5,energy=30", base);
    ck_assert_int_eq(run(args), 0);
    const char *obj = strstr(g_out, "\"objective\": {\"weights\": {");
    ck_assert_msg(obj != NULL, "no objective in %s", g_out);
    ck_assert_double_eq(json_num(obj, "\"length\": "), 1.0);
    ck_assert_double_eq(json_num(obj, "\"smooth\": "), 0.5);
    ck_assert_double_eq(json_num(obj, "\"energy\": "), 30.0);
    const char *terms = strstr(obj, "\"terms\": {");
    ck_assert(terms != NULL);
    double len = json_num(terms, "\"length\": "), sm = json_num(terms, "\"smooth\": ");
    double en = json_num(terms, "\"energy\": "), value = json_num(terms, "\"value\": ");
    ck_assert_double_eq_tol(len, json_num(g_out, "\"length\": "), 1e-6);
    ck_assert_double_eq_tol(value, len + 0.5 * sm + 30.0 * en, 1e-5 * value);
    ck_assert(sm > 0.0 && en > 0.0); /* around the wall: turns, so both terms */
    ck_assert_int_eq(run(base), 0);
    ck_assert(strstr(g_out, "\"objective\"") == NULL);
    snprintf(args, sizeof args, "%s --algo ga --cost clearance=1", base);
    ck_assert_int_eq(run(args), 0);
    ck_assert(strstr(g_out, "\"objective\": {") != NULL);
    snprintf(args, sizeof args, "run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --lcm-url none --cost energy=30");
    ck_assert_int_eq(run(args), 0);
    ck_assert(strstr(g_out, "\"objective\": {\"weights\": {\"length\": 1") != NULL);
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --algo astar --cost energy=1", "--cost", "astar");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --cost energy=-1", "--cost", "negative");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --cost wiggle=1", "--cost", "wiggle");
    bad("plan " MAP " --start 0.5,0.5 --goal 3.5,0.5 --cost length=0", "--cost", "no positive weight");
    bad("run " MAP " --start 0.5,0.5 --goal 3.5,0.5 --cost energy", "--cost", "name=value");
    ck_assert_int_eq(run("plan --help"), 0);
    ck_assert(strstr(g_out, "--cost SPEC") != NULL);
}
END_TEST

/* The JSON writer against RFC 8259 spelled out by hand: quotes,
 * backslashes and control characters escaped, floats as "%.9g"; and it
 * parses back to the same strings. */
START_TEST(json_escapes_quotes_backslashes_and_control_characters)
{
    const char *name = "case \"a\" \\ tab\t nl\n bell\x07 caf\xc3\xa9";
    json_t *o = json_object();
    jset(o, "name", jstr(name));
    jset(o, "x", jreal((double)0.15f));
    jset(o, "p", jpoints((const float[]){1.0f, -2.5f}, 1));
    char msg[256];
    ck_assert(!json_refused(o, msg, sizeof msg));
    char *s = json_dumps(o, JSON_REAL_PRECISION(9) | JSON_PRESERVE_ORDER);
    ck_assert_ptr_nonnull(s);
    ck_assert_str_eq(s, "{\"name\": \"case \\\"a\\\" \\\\ tab\\t nl\\n bell\\u0007 caf\xc3\xa9\", "
                        "\"x\": 0.150000006, \"p\": [[1.0, -2.5]]}");
    json_error_t err;
    json_t *back = json_loads(s, 0, &err);
    ck_assert_ptr_nonnull(back);
    ck_assert_str_eq(json_string_value(json_object_get(back, "name")), name);
    json_decref(back);
    free(s);
    json_decref(o);
}
END_TEST

/* What JSON cannot hold is refused by name, never printed as null or as
 * U+FFFD (DESIGN.md 3): a non-finite number at the top, inside a robot,
 * inside the waypoints; a string that is not UTF-8. json_print writes
 * nothing of such an object and says exit 1. Built directly, since the
 * loaders refuse the inputs that could lead here. */
START_TEST(json_refuses_non_finite_and_non_utf8_naming_the_field)
{
    char msg[256];
    json_t *o = json_object();
    jset(o, "success", json_true());
    jset(o, "length", jreal((double)INFINITY));
    ck_assert(json_refused(o, msg, sizeof msg));
    ck_assert_str_eq(msg, "internal: non-finite length");
    FILE *f = tmpfile();
    int werr = 0;
    ck_assert_int_eq(json_print(f, &werr, o), 1); /* and drops o */
    ck_assert_int_eq((int)ftell(f), 0);           /* nothing printed */
    fclose(f);

    o = json_object();
    json_t *robots = json_array(), *r = json_object();
    jset(r, "id", json_integer(0));
    jset(r, "final_error", jreal((double)NAN));
    json_array_append_new(robots, json_object());
    json_array_append_new(robots, r);
    jset(o, "robots", robots);
    ck_assert(json_refused(o, msg, sizeof msg));
    ck_assert_str_eq(msg, "internal: non-finite robots[1].final_error");
    json_decref(o);

    o = json_object();
    jset(o, "waypoints", jpoints((const float[]){1.0f, 2.0f, -INFINITY, 3.0f}, 2));
    ck_assert(json_refused(o, msg, sizeof msg));
    ck_assert_str_eq(msg, "internal: non-finite waypoints[1][0]");
    json_decref(o);

    o = json_object();
    jset(o, "scenario", jstr("ok"));
    jset(o, "map", jstr("maps/ab\xff" "cd\xc3.yaml"));
    ck_assert(json_refused(o, msg, sizeof msg));
    ck_assert_str_eq(msg, "map: 'maps/ab\\xffcd\\xc3.yaml' is not UTF-8 (JSON strings are Unicode)");
    json_decref(o);
}
END_TEST

/* A failed write is not lost: json_print keeps the errno of /dev/full and
 * out_close turns it into exit 1; an output that was fine keeps rc. */
START_TEST(json_print_to_dev_full_is_exit_1)
{
    FILE *full = fopen("/dev/full", "w");
    if (full == NULL) {
        return; /* no /dev/full here */
    }
    int werr = 0;
    json_t *o = json_object();
    jset(o, "x", jreal(1.0));
    ck_assert_int_eq(json_print(full, &werr, o), 0);
    ck_assert_int_eq(out_close(full, "--paths", "/dev/full", werr, 2), 1);
    FILE *f = tmpfile();
    ck_assert_int_eq(out_close(f, "--paths", "tmp", 0, 2), 2);
}
END_TEST

/* RFC 4180 fields: plain text as it is; a comma, quote, CR or LF quoted,
 * with quotes doubled; the separator after. */
START_TEST(csv_field_quotes_comma_quote_cr_lf)
{
    char buf[256];
    FILE *f = fmemopen(buf, sizeof buf, "w");
    ck_assert_ptr_nonnull(f);
    int err = 0;
    const char *in[] = {"plain", "a,b", "say \"hi\"", "cr\rlf\n", "", "\""};
    for (unsigned i = 0; i < sizeof in / sizeof in[0]; ++i) {
        out_csv_field(f, &err, in[i], i + 1 < sizeof in / sizeof in[0] ? ',' : '\n');
    }
    fclose(f);
    ck_assert_int_eq(err, 0);
    ck_assert_str_eq(buf, "plain,\"a,b\",\"say \"\"hi\"\"\",\"cr\rlf\n\",,\"\"\"\"\n");
}
END_TEST

static Suite *cli_suite(void)
{
    Suite *s = suite_create("cli");
    TCase *t = tcase_create("amr_sim");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, plan_json_fields_and_success);
    tcase_add_test(t, each_algorithm_and_paper_mode);
    tcase_add_test(t, same_seed_same_output);
    tcase_add_test(t, unreachable_goal_exit_2);
    tcase_add_test(t, blocked_endpoints_exit_2_with_proof);
    tcase_add_test(t, capacity_names_planner_limit_and_value);
    tcase_add_test(t, bad_inputs_exit_1_with_one_line);
    tcase_add_test(t, help_exit_0);
    tcase_add_test(t, run_fault_options);
    tcase_add_test(t, plan_and_run_with_cost);
    tcase_add_test(t, json_escapes_quotes_backslashes_and_control_characters);
    tcase_add_test(t, json_refuses_non_finite_and_non_utf8_naming_the_field);
    tcase_add_test(t, json_print_to_dev_full_is_exit_1);
    tcase_add_test(t, csv_field_quotes_comma_quote_cr_lf);
    suite_add_tcase(s, t);
    return s;
}

AMR_CHECK_MAIN(cli_suite)
