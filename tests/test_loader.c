/* Check suite for the ROS map_server loader (sim_host/map_load.c, the PNG
 * reader map_png.c) and the entry point for any map file,
 * amr_host_map_load_any, which amr_sim's --map goes through.
 *
 * Every fixture is written by the test itself into AMR_TEST_TMP, so each
 * case shows the exact bytes it feeds the loader. Expected grids are written
 * out by hand in map coordinates (row 0 = bottom), independently of the
 * loader's row flip. */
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
#include "loader_check.h"
#include "map_load.h"
#include "png_fixture.h"

/* ------------------------------------------------------------------ */
/* Fixtures                                                            */

/* A map_server YAML with every required field, pointing at image. */
static void write_yaml(const char *name, const char *image, const char *extra)
{
    char text[PATH_LEN + 1024];
    snprintf(text, sizeof text,
             "image: %s\n"
             "resolution: 0.05\n"
             "origin: [-1.5, 2.25, 0.0]\n"
             "occupied_thresh: 0.65\n"
             "free_thresh: 0.196\n"
             "%s",
             image, extra);
    write_text(name, text);
}

/* The 4 x 3 test image, top row first (as stored in the file). */
static const unsigned char GRID_PIXELS[3][4] = {
    {0, 255, 254, 0},
    {255, 0, 205, 100},
    {255, 255, 0, 255},
};

/* GRID_PIXELS with occupied_thresh 0.65, free_thresh 0.196, negate 0, in map
 * rows (row 0 = bottom = the image's last row). 205 (p = 0.19608) and 100
 * (p = 0.608) are unknown and stored as occupied. */
static const int GRID_TRINARY[3][4] = {
    {0, 0, 1, 0}, /* cy 0 = image row 2 */
    {0, 1, 1, 1}, /* cy 1 = image row 1 */
    {1, 0, 0, 1}, /* cy 2 = image row 0 */
};

/* The same with negate: 1 (p = v / 255): 100 (p = 0.39) is unknown. */
static const int GRID_NEGATE[3][4] = {
    {1, 1, 0, 1},
    {1, 0, 1, 1},
    {0, 1, 1, 0},
};

static void write_grid_p5(const char *name)
{
    static const char header[] = "P5\n4 3\n255\n";
    unsigned char buf[sizeof header - 1 + 12];
    memcpy(buf, header, sizeof header - 1);
    memcpy(buf + sizeof header - 1, GRID_PIXELS, 12);
    write_bytes(name, buf, sizeof buf);
}

/* Loads TMP/name; asserts success. */
static void load_ok(const char *name, amr_host_map_t *m)
{
    char path[PATH_LEN];
    char msg[512];
    tmp_path(path, name);
    memset(msg, 'x', sizeof msg);
    amr_err_t rc = amr_host_map_load(path, m, msg, sizeof msg);
    ck_assert_msg(rc == AMR_OK, "loading %s: rc %d: %s", path, (int)rc, msg);
    ck_assert_str_eq(msg, "");
    ck_assert_ptr_nonnull(m->storage);
    ck_assert_ptr_eq(m->map.bits, m->storage);
}

/* Loads TMP/name, expects rc, and checks that the message is one non-empty
 * line naming `file` and containing `keyword`, and that out is empty. */
static void load_fail(const char *name, amr_err_t want, const char *file, const char *keyword)
{
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_host_map_t m;
    memset(&m, 0xa5, sizeof m); /* the loader must not trust what is there */
    memset(msg, 'x', sizeof msg);
    tmp_path(path, name);
    amr_err_t rc = amr_host_map_load(path, &m, msg, sizeof msg);
    ck_assert_msg(rc == want, "%s: rc %d, expected %d (%s)", name, (int)rc, (int)want, msg);
    ck_assert_ptr_null(m.storage);
    ck_assert_ptr_null(m.map.bits);
    assert_msg(name, msg, file, keyword);
    amr_host_map_free(&m); /* safe on a failed load */
}

/* ------------------------------------------------------------------ */
/* Valid maps                                                          */

START_TEST(test_p5_grid_cell_by_cell)
{
    char want_path[PATH_LEN];
    amr_host_map_t m;
    write_grid_p5("grid.pgm");
    write_yaml("grid.yaml", "grid.pgm", "negate: 0\n");
    load_ok("grid.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    /* spot checks against the image itself, to pin the flip down */
    ck_assert(amr_map_occupied(&m.map, 0, 2));  /* image (0, 0) = 0, black */
    ck_assert(!amr_map_occupied(&m.map, 0, 0)); /* image (0, 2) = 255, white */
    ck_assert(amr_map_occupied(&m.map, 2, 0));  /* image (2, 2) = 0 */
    ck_assert_str_eq(m.image_path, tmp_path(want_path, "grid.pgm"));
    ck_assert(m.resolution == 0.05);
    ck_assert(m.map.resolution == 0.05f);
    ck_assert(m.origin[0] == -1.5 && m.origin[1] == 2.25 && m.origin[2] == 0.0);
    ck_assert(m.map.origin_x == -1.5f && m.map.origin_y == 2.25f);
    ck_assert(m.occupied_thresh == 0.65);
    ck_assert(m.free_thresh == 0.196);
    ck_assert_int_eq(m.negate, 0);
    ck_assert_int_eq(m.mode, AMR_MAP_MODE_TRINARY);
    amr_host_map_free(&m);
    ck_assert_ptr_null(m.storage);
    amr_host_map_free(&m); /* twice is fine */
}
END_TEST

START_TEST(test_p2_ascii)
{
    /* Same grid; irregular whitespace, a comment inside the raster. */
    write_text("grid_p2.pgm", "P2\n4 3\n255\n"
                              "0 255 254\t0\n"
                              "255   0 205 100 # comment in the raster\n"
                              "255\n255\r\n0 255");
    write_yaml("grid_p2.yaml", "grid_p2.pgm", "negate: 0\n");
    amr_host_map_t m;
    load_ok("grid_p2.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_negate)
{
    static const char *const spellings[] = {"1", "true", "True", "TRUE"};
    write_grid_p5("neg.pgm");
    for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; ++i) {
        char extra[64];
        amr_host_map_t m;
        snprintf(extra, sizeof extra, "negate: %s\n", spellings[i]);
        write_yaml("neg.yaml", "neg.pgm", extra);
        load_ok("neg.yaml", &m);
        ck_assert_int_eq(m.negate, 1);
        assert_grid(&m, 4, 3, &GRID_NEGATE[0][0]);
        amr_host_map_free(&m);
    }
}
END_TEST

START_TEST(test_negate_false_spellings)
{
    static const char *const spellings[] = {"0", "false", "False", "FALSE"};
    write_grid_p5("negf.pgm");
    for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; ++i) {
        char extra[64];
        amr_host_map_t m;
        snprintf(extra, sizeof extra, "negate: %s\n", spellings[i]);
        write_yaml("negf.yaml", "negf.pgm", extra);
        load_ok("negf.yaml", &m);
        ck_assert_int_eq(m.negate, 0);
        assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
        amr_host_map_free(&m);
    }
}
END_TEST

START_TEST(test_threshold_boundaries)
{
    /* occupied_thresh 0.6, free_thresh 0.2; p = (255 - v) / 255:
     *   v = 205: p = 50/255 = 0.196 < 0.2        -> free
     *   v = 204: p = 51/255 = 0.2 exactly        -> NOT free: unknown -> occupied
     *   v = 103: p = 152/255 = 0.596             -> unknown -> occupied
     *   v = 102: p = 153/255 = 0.6 exactly       -> NOT occupied: unknown -> occupied
     *   v = 101: p = 154/255 = 0.604 > 0.6       -> occupied
     * (the bit model stores unknown as occupied, so the last three look
     * alike; the free boundary is the one a cell can show). */
    static const unsigned char img[] = "P5 5 1 255\n\xcd\xcc\x67\x66\x65";
    static const int want[5] = {0, 1, 1, 1, 1};
    write_bytes("bound.pgm", img, sizeof img - 1);
    write_text("bound.yaml", "image: bound.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                             "occupied_thresh: 0.6\nfree_thresh: 0.2\nnegate: 0\n");
    amr_host_map_t m;
    load_ok("bound.yaml", &m);
    assert_grid(&m, 5, 1, want);
    amr_host_map_free(&m);

    /* free_thresh == occupied_thresh == 0.6: p = 0.6 is neither, so unknown
     * (occupied); p = 0.596 is free. */
    static const unsigned char img2[] = "P5 2 1 255\n\x66\x67";
    static const int want2[2] = {1, 0};
    write_bytes("bound2.pgm", img2, sizeof img2 - 1);
    write_text("bound2.yaml", "image: bound2.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                              "occupied_thresh: 0.6\nfree_thresh: 0.6\nnegate: 0\n");
    load_ok("bound2.yaml", &m);
    assert_grid(&m, 2, 1, want2);
    amr_host_map_free(&m);

    /* negate: p = v / 255; v = 51 is p = 0.2 exactly (not free), 50 free. */
    static const unsigned char img3[] = "P5 2 1 255\n\x33\x32";
    static const int want3[2] = {1, 0};
    write_bytes("bound3.pgm", img3, sizeof img3 - 1);
    write_text("bound3.yaml", "image: bound3.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                              "occupied_thresh: 0.6\nfree_thresh: 0.2\nnegate: 1\n");
    load_ok("bound3.yaml", &m);
    assert_grid(&m, 2, 1, want3);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_unknown_cells_are_occupied)
{
    /* 0.196 < p < 0.65 for every pixel but the last: all unknown. */
    static const unsigned char img[] = "P5 4 1 255\n\x96\xc8\xa0\xff";
    static const int want[4] = {1, 1, 1, 0};
    write_bytes("unk.pgm", img, sizeof img - 1);
    write_yaml("unk.yaml", "unk.pgm", "negate: 0\n");
    amr_host_map_t m;
    load_ok("unk.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
    /* scale mode stores the same bits (no grades in a bit map) */
    write_yaml("unk_scale.yaml", "unk.pgm", "negate: 0\nmode: scale\n");
    load_ok("unk_scale.yaml", &m);
    ck_assert_int_eq(m.mode, AMR_MAP_MODE_SCALE);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_mode_raw)
{
    /* raw: v is the occupancy in percent; free iff v/100 < free_thresh
     * (0.2 here); v > 100 (255 = unknown) is occupied; negate ignored. */
    static const unsigned char img[] = "P5 9 1 255\n"
                                       "\x00\x0a\x13\x14\x32\x64\x65\xfe\xff";
    static const int want[9] = {0, 0, 0, 1, 1, 1, 1, 1, 1};
    write_bytes("raw.pgm", img, sizeof img - 1);
    const char *base = "image: raw.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                       "occupied_thresh: 0.65\nfree_thresh: 0.2\nmode: raw\n";
    char text[512];
    amr_host_map_t m;
    snprintf(text, sizeof text, "%snegate: 0\n", base);
    write_text("raw.yaml", text);
    load_ok("raw.yaml", &m);
    ck_assert_int_eq(m.mode, AMR_MAP_MODE_RAW);
    assert_grid(&m, 9, 1, want);
    amr_host_map_free(&m);
    snprintf(text, sizeof text, "%snegate: 1\n", base);
    write_text("raw_neg.yaml", text);
    load_ok("raw_neg.yaml", &m);
    assert_grid(&m, 9, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_header_comments)
{
    /* Comments after the magic, between every token, ended by CR or LF,
     * and right after maxval (the comment's line end is the single
     * whitespace before the raster). */
    static const char header[] = "P5# after magic\n"
                                 "# a full line\n"
                                 "4# after width\r"
                                 "# another\n"
                                 "  3 # after height\n"
                                 "#before maxval\n"
                                 "255# right after maxval\n";
    unsigned char buf[sizeof header - 1 + 12];
    memcpy(buf, header, sizeof header - 1);
    memcpy(buf + sizeof header - 1, GRID_PIXELS, 12);
    write_bytes("comments.pgm", buf, sizeof buf);
    write_yaml("comments.yaml", "comments.pgm", "negate: 0\n");
    amr_host_map_t m;
    load_ok("comments.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);

    /* Raster bytes that look like '#', '\n' and ' ' are pixels, not text. */
    static const unsigned char img[] = "P5 4 1 255\n#\n \xff";
    static const int want[4] = {1, 1, 1, 0};
    write_bytes("hash.pgm", img, sizeof img - 1);
    write_yaml("hash.yaml", "hash.pgm", "negate: 0\n");
    load_ok("hash.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_maxval_15_scaling)
{
    /* maxval 15: v' = v * 255 / 15 = 17 v, p = (15 - v) / 15. With
     * free_thresh 0.2: v = 12 gives p = 0.2 exactly (not free); 13..15 free. */
    unsigned char buf[64];
    static const char header[] = "P5 16 1 15\n";
    memcpy(buf, header, sizeof header - 1);
    for (int v = 0; v < 16; ++v) {
        buf[sizeof header - 1 + (size_t)v] = (unsigned char)v;
    }
    write_bytes("m15.pgm", buf, sizeof header - 1 + 16);
    write_text("m15.yaml", "image: m15.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
    static const int want[16] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0};
    amr_host_map_t m;
    load_ok("m15.yaml", &m);
    assert_grid(&m, 16, 1, want);
    amr_host_map_free(&m);

    /* negate: p = v / 15; v = 3 is p = 0.2 exactly (not free). */
    write_text("m15n.yaml", "image: m15.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 1\n");
    static const int want_n[16] = {0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    load_ok("m15n.yaml", &m);
    assert_grid(&m, 16, 1, want_n);
    amr_host_map_free(&m);

    /* P2 with maxval 15 behaves the same. */
    write_text("m15a.pgm", "P2 16 1 15 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15\n");
    write_text("m15a.yaml", "image: m15a.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
    load_ok("m15a.yaml", &m);
    assert_grid(&m, 16, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_larger_map_rows)
{
    /* 300 x 200 pseudo-random pixels: checks every row's flip and the
     * bit packing across byte boundaries. With free_thresh 0.196,
     * p = (255 - v)/255 < 0.196 exactly when v >= 206 (255 - 206 = 49 <
     * 49.98 <= 50). */
    enum { W = 300, H = 200 };
    static const char header[] = "P5\n300 200\n255\n";
    size_t hl = sizeof header - 1;
    unsigned char *buf = malloc(hl + (size_t)W * H);
    ck_assert_ptr_nonnull(buf);
    memcpy(buf, header, hl);
    uint32_t s = 12345u;
    for (size_t i = 0; i < (size_t)W * H; ++i) {
        s = s * 1103515245u + 12345u;
        buf[hl + i] = (unsigned char)(s >> 24);
    }
    write_bytes("big.pgm", buf, hl + (size_t)W * H);
    write_yaml("big.yaml", "big.pgm", "negate: 0\n");
    amr_host_map_t m;
    load_ok("big.yaml", &m);
    ck_assert_int_eq(m.map.width, W);
    ck_assert_int_eq(m.map.height, H);
    loop_check_t lc = LOOP_CHECK_INIT;
    for (int row = 0; row < H; ++row) {
        for (int x = 0; x < W; ++x) {
            unsigned v = buf[hl + (size_t)row * W + (size_t)x];
            bool want = v < 206u;
            LOOP_CHECK(&lc, amr_map_occupied(&m.map, x, H - 1 - row) == want, "image (%d, %d) = %u: expected %s",
                       x, row, v, want ? "occupied" : "free");
        }
    }
    LOOP_ASSERT(&lc);
    amr_host_map_free(&m);
    free(buf);
}
END_TEST

START_TEST(test_yaml_styles)
{
    /* Flow mapping, quoted values, comments, CRLF, document markers,
     * yaw -0, an anchor (not an alias), no mode. */
    write_grid_p5("style.pgm");
    write_text("style1.yaml", "%YAML 1.1\r\n---\r\n# a comment\r\n"
                              "{\"image\": 'style.pgm', resolution: \"0.05\", "
                              "origin: [ -1.5 , 2.25, -0.0 ], occupied_thresh: &t 0.65,\r\n"
                              " free_thresh: 1.96e-1, negate: \"0\"}\r\n...\r\n");
    amr_host_map_t m;
    load_ok("style1.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    ck_assert(m.free_thresh == 0.196);
    ck_assert(m.origin[0] == -1.5);
    ck_assert_int_eq(m.mode, AMR_MAP_MODE_TRINARY);
    amr_host_map_free(&m);

    /* Block sequence for origin, mode trinary spelled out. */
    write_text("style2.yaml", "image: style.pgm\nresolution: .05\norigin:\n  - -1.5\n  - +2.25\n"
                              "  - 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"
                              "mode: trinary\n");
    load_ok("style2.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    ck_assert(m.origin[1] == 2.25);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_image_paths)
{
    char dir[PATH_LEN];
    char want[PATH_LEN];
    char img[PATH_LEN];
    amr_host_map_t m;
    ensure_dir(AMR_TEST_TMP);
    ensure_dir(tmp_path(dir, "sub"));
    write_grid_p5("paths.pgm");

    /* relative to the YAML file's directory, not the working directory */
    write_yaml("sub/rel.yaml", "../paths.pgm", "negate: 0\n");
    load_ok("sub/rel.yaml", &m);
    ck_assert_str_eq(m.image_path, tmp_path(want, "sub/../paths.pgm"));
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);

    /* absolute */
    write_yaml("sub/abs.yaml", tmp_path(img, "paths.pgm"), "negate: 0\n");
    load_ok("sub/abs.yaml", &m);
    ck_assert_str_eq(m.image_path, img);
    amr_host_map_free(&m);

    /* a YAML path with no directory part: the image is taken as given,
     * i.e. relative to the working directory, which is the YAML's */
    char cwd[PATH_LEN];
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    ck_assert_int_eq(chdir(AMR_TEST_TMP), 0);
    write_yaml("nodir.yaml", "paths.pgm", "negate: 0\n");
    char msg[512];
    amr_err_t rc = amr_host_map_load("nodir.yaml", &m, msg, sizeof msg);
    ck_assert_int_eq(chdir(cwd), 0);
    ck_assert_msg(rc == AMR_OK, "%s", msg);
    ck_assert_str_eq(m.image_path, "paths.pgm");
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_msg_handling)
{
    char path[PATH_LEN];
    amr_host_map_t m;
    write_grid_p5("msg.pgm");
    write_yaml("msg.yaml", "msg.pgm", "negate: 0\n");
    write_yaml("msg_bad.yaml", "msg.pgm", "negate: 7\n");

    /* no message buffer at all */
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "msg.yaml"), &m, NULL, 0), AMR_OK);
    amr_host_map_free(&m);
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "msg_bad.yaml"), &m, NULL, 0),
                     AMR_ERR_FORMAT);
    ck_assert_ptr_null(m.storage);

    /* a tiny buffer is filled and terminated, never overrun */
    char small[16];
    memset(small, '#', sizeof small);
    ck_assert_int_eq(amr_host_map_load(path, &m, small, 8), AMR_ERR_FORMAT);
    ck_assert_uint_eq(strlen(small), 7);
    for (size_t i = 8; i < sizeof small; ++i) {
        ck_assert_int_eq(small[i], '#');
    }

    /* NULL arguments */
    char msg[256];
    ck_assert_int_eq(amr_host_map_load(NULL, &m, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_ptr_null(m.storage);
    ck_assert_int_eq(amr_host_map_load(path, NULL, msg, sizeof msg), AMR_ERR_ARG);

    /* free is safe on NULL and on a zeroed struct */
    amr_host_map_free(NULL);
    memset(&m, 0, sizeof m);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_exact_messages)
{
    char path[PATH_LEN];
    char pgm[PATH_LEN];
    char want[PATH_LEN + 128];
    char msg[PATH_LEN + 256];
    amr_host_map_t m;

    write_grid_p5("exact.pgm");
    write_text("exact_res.yaml", "image: exact.pgm\nresolution: abc\norigin: [0, 0, 0]\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_res.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: field 'resolution': value 'abc' is not a number", path);
    ck_assert_str_eq(msg, want);

    write_text("exact_missing.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_missing.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: missing field 'image'", path);
    ck_assert_str_eq(msg, want);

    write_text("exact_p6.pgm", "P6\n4 3\n255\n");
    write_yaml("exact_p6.yaml", "exact_p6.pgm", "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_p6.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: bad magic 'P6' (expected P5, P2 or PNG)",
             tmp_path(pgm, "exact_p6.pgm"));
    ck_assert_str_eq(msg, want);

    write_bytes("exact_trunc.pgm", "P5\n4 3\n255\n\1\2\3\4\5", 16);
    write_yaml("exact_trunc.yaml", "exact_trunc.pgm", "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_trunc.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: truncated pixel data (got 5 of 12 bytes)",
             tmp_path(pgm, "exact_trunc.pgm"));
    ck_assert_str_eq(msg, want);
}
END_TEST

START_TEST(test_msg_masks_high_bytes)
{
    /* Quoted values show bytes >= 0x80 as '?', as they show control
     * characters: a binary image is not text, and a UTF-8 value cut at the
     * quoting limit would end in half a character. */
    char path[PATH_LEN];
    char pgm[PATH_LEN];
    char want[PATH_LEN + 128];
    char msg[PATH_LEN + 256];
    amr_host_map_t m;

    /* a JPEG named as the image: magic FF D8 */
    write_bytes("high.jpg", BYTES("\xff\xd8\xff\xe0\0\x10JFIF\0"));
    write_yaml("high_magic.yaml", "high.jpg", "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "high_magic.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: bad magic '?\?' (expected P5, P2 or PNG)",
             tmp_path(pgm, "high.jpg"));
    ck_assert_str_eq(msg, want);

    /* a UTF-8 value in the YAML */
    write_grid_p5("high.pgm");
    write_text("high_value.yaml", "image: high.pgm\nresolution: caf\xc3\xa9\norigin: [0, 0, 0]\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "high_value.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: field 'resolution': value 'caf?\?' is not a number", path);
    ck_assert_str_eq(msg, want);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Malformed YAML (one loop test per row)                              */

#define REQ_IMAGE "image: ok.pgm\n"
#define REQ_RES "resolution: 0.05\n"
#define REQ_ORIGIN "origin: [0.0, 0.0, 0.0]\n"
#define REQ_OCC "occupied_thresh: 0.65\n"
#define REQ_FREE "free_thresh: 0.196\n"
#define REQ_NEG "negate: 0\n"
#define ALL_BUT_IMAGE REQ_RES REQ_ORIGIN REQ_OCC REQ_FREE REQ_NEG
#define ALL_BUT_RES REQ_IMAGE REQ_ORIGIN REQ_OCC REQ_FREE REQ_NEG
#define ALL_BUT_ORIGIN REQ_IMAGE REQ_RES REQ_OCC REQ_FREE REQ_NEG
#define ALL_BUT_OCC REQ_IMAGE REQ_RES REQ_ORIGIN REQ_FREE REQ_NEG
#define ALL_BUT_FREE REQ_IMAGE REQ_RES REQ_ORIGIN REQ_OCC REQ_NEG
#define ALL_BUT_NEG REQ_IMAGE REQ_RES REQ_ORIGIN REQ_OCC REQ_FREE
#define ALL ALL_BUT_NEG REQ_NEG

typedef struct {
    const char *name; /* fixture file name */
    const char *text;
    amr_err_t rc;
    const char *keyword;
} yaml_case_t;

static const yaml_case_t YAML_CASES[] = {
    /* missing fields */
    {"y_no_image.yaml", ALL_BUT_IMAGE, AMR_ERR_FORMAT, "missing field 'image'"},
    {"y_no_res.yaml", ALL_BUT_RES, AMR_ERR_FORMAT, "missing field 'resolution'"},
    {"y_no_origin.yaml", ALL_BUT_ORIGIN, AMR_ERR_FORMAT, "missing field 'origin'"},
    {"y_no_occ.yaml", ALL_BUT_OCC, AMR_ERR_FORMAT, "missing field 'occupied_thresh'"},
    {"y_no_free.yaml", ALL_BUT_FREE, AMR_ERR_FORMAT, "missing field 'free_thresh'"},
    {"y_no_negate.yaml", ALL_BUT_NEG, AMR_ERR_FORMAT, "missing field 'negate'"},
    /* extra and duplicate fields */
    {"y_extra.yaml", ALL "resolutoin: 0.05\n", AMR_ERR_FORMAT, "unknown field 'resolutoin'"},
    {"y_extra_first.yaml", "foo: bar\n" ALL, AMR_ERR_FORMAT, "unknown field 'foo'"},
    {"y_merge_key.yaml", ALL "<<: {a: 1}\n", AMR_ERR_FORMAT, "unknown field '<<'"},
    {"y_dup.yaml", ALL REQ_RES, AMR_ERR_FORMAT, "duplicate field 'resolution'"},
    {"y_dup_mode.yaml", ALL "mode: raw\nmode: raw\n", AMR_ERR_FORMAT, "duplicate field 'mode'"},
    {"y_key_seq.yaml", ALL "? [a, b]\n: 1\n", AMR_ERR_FORMAT, "field name"},
    /* wrong types */
    {"y_res_seq.yaml", ALL_BUT_RES "resolution: [0.05]\n", AMR_ERR_FORMAT,
     "field 'resolution': expected a number, got a sequence"},
    {"y_res_map.yaml", ALL_BUT_RES "resolution: {a: 1}\n", AMR_ERR_FORMAT, "got a mapping"},
    {"y_image_seq.yaml", ALL_BUT_IMAGE "image: [ok.pgm]\n", AMR_ERR_FORMAT,
     "field 'image': expected a string, got a sequence"},
    {"y_image_empty.yaml", ALL_BUT_IMAGE "image:\n", AMR_ERR_FORMAT, "field 'image': value is empty"},
    {"y_image_nul.yaml", ALL_BUT_IMAGE "image: \"ok\\0.pgm\"\n", AMR_ERR_FORMAT, "NUL"},
    {"y_negate_seq.yaml", ALL_BUT_NEG "negate: [0]\n", AMR_ERR_FORMAT, "field 'negate'"},
    {"y_mode_seq.yaml", ALL "mode: [raw]\n", AMR_ERR_FORMAT, "field 'mode'"},
    {"y_alias.yaml", REQ_IMAGE "resolution: &r 0.05\n" REQ_ORIGIN REQ_OCC "free_thresh: *r\n" REQ_NEG,
     AMR_ERR_FORMAT, "field 'free_thresh': aliases are not supported"},
    /* resolution values */
    {"y_res_abc.yaml", ALL_BUT_RES "resolution: abc\n", AMR_ERR_FORMAT, "value 'abc' is not a number"},
    {"y_res_trailing.yaml", ALL_BUT_RES "resolution: 0.05m\n", AMR_ERR_FORMAT, "'0.05m' is not a number"},
    {"y_res_empty.yaml", ALL_BUT_RES "resolution:\n", AMR_ERR_FORMAT, "value '' is not a number"},
    {"y_res_tilde.yaml", ALL_BUT_RES "resolution: ~\n", AMR_ERR_FORMAT, "is not a number"},
    {"y_res_hex.yaml", ALL_BUT_RES "resolution: 0x1p-4\n", AMR_ERR_FORMAT, "is not a number"},
    {"y_res_space.yaml", ALL_BUT_RES "resolution: \" 0.05\"\n", AMR_ERR_FORMAT, "is not a number"},
    {"y_res_exp.yaml", ALL_BUT_RES "resolution: 1e\n", AMR_ERR_FORMAT, "is not a number"},
    {"y_res_nan.yaml", ALL_BUT_RES "resolution: nan\n", AMR_ERR_FORMAT, "'nan' is not a finite number"},
    {"y_res_dotnan.yaml", ALL_BUT_RES "resolution: .NaN\n", AMR_ERR_FORMAT, "not a finite number"},
    {"y_res_inf.yaml", ALL_BUT_RES "resolution: .inf\n", AMR_ERR_FORMAT, "not a finite number"},
    {"y_res_infinity.yaml", ALL_BUT_RES "resolution: +Infinity\n", AMR_ERR_FORMAT, "not a finite number"},
    {"y_res_overflow.yaml", ALL_BUT_RES "resolution: 1e999\n", AMR_ERR_FORMAT, "not a finite number"},
    {"y_res_neg.yaml", ALL_BUT_RES "resolution: -0.05\n", AMR_ERR_FORMAT, "'-0.05' must be > 0"},
    {"y_res_zero.yaml", ALL_BUT_RES "resolution: 0\n", AMR_ERR_FORMAT, "'0' must be > 0"},
    {"y_res_tiny.yaml", ALL_BUT_RES "resolution: 1e-60\n", AMR_ERR_FORMAT, "out of range"},
    {"y_res_huge.yaml", ALL_BUT_RES "resolution: 1e300\n", AMR_ERR_FORMAT, "out of range"},
    {"y_res_extent.yaml", ALL_BUT_RES "resolution: 1e38\n", AMR_ERR_FORMAT,
     "field 'resolution': value '1e38' is out of range [0.001, 100] m per cell"},
    /* the ranges of amr/map.h: 1e-40 overflowed an int32 in collide.c, 1e-30
     * gave length 0 between distinct points, 1e28 an infinite length */
    {"y_res_subnormal.yaml", ALL_BUT_RES "resolution: 1e-40\n", AMR_ERR_FORMAT,
     "field 'resolution': value '1e-40' is out of range [0.001, 100]"},
    {"y_res_1e-30.yaml", ALL_BUT_RES "resolution: 1e-30\n", AMR_ERR_FORMAT, "'1e-30' is out of range"},
    {"y_res_1e28.yaml", ALL_BUT_RES "resolution: 1e28\n", AMR_ERR_FORMAT, "'1e28' is out of range"},
    {"y_res_below_mm.yaml", ALL_BUT_RES "resolution: 0.00099\n", AMR_ERR_FORMAT, "out of range"},
    {"y_res_above_100.yaml", ALL_BUT_RES "resolution: 100.001\n", AMR_ERR_FORMAT, "out of range"},
    {"y_origin_far.yaml", ALL_BUT_ORIGIN "origin: [0.0, -1638.5, 0.0]\n", AMR_ERR_FORMAT,
     "field 'origin': element y -1638.5 is out of range: more than 32768 cells (1638.4 m at "
     "resolution 0.05) from 0"},
    {"y_origin_1e30.yaml", ALL_BUT_ORIGIN "origin: [1e30, 0.0, 0.0]\n", AMR_ERR_FORMAT,
     "field 'origin': element x 1e+30 is out of range"},
    /* origin */
    {"y_origin_2.yaml", ALL_BUT_ORIGIN "origin: [1.0, 2.0]\n", AMR_ERR_FORMAT,
     "field 'origin': has 2 elements"},
    {"y_origin_0.yaml", ALL_BUT_ORIGIN "origin: []\n", AMR_ERR_FORMAT, "has 0 elements"},
    {"y_origin_4.yaml", ALL_BUT_ORIGIN "origin: [1, 2, 0, 4]\n", AMR_ERR_FORMAT, "more than 3"},
    {"y_origin_nan_str.yaml", ALL_BUT_ORIGIN "origin: [a, 2, 0]\n", AMR_ERR_FORMAT,
     "field 'origin': element x: value 'a' is not a number"},
    {"y_origin_y_bad.yaml", ALL_BUT_ORIGIN "origin: [1, 2m, 0]\n", AMR_ERR_FORMAT,
     "element y: value '2m'"},
    {"y_origin_nan.yaml", ALL_BUT_ORIGIN "origin: [nan, 0, 0]\n", AMR_ERR_FORMAT, "not a finite"},
    {"y_origin_scalar.yaml", ALL_BUT_ORIGIN "origin: 1.0\n", AMR_ERR_FORMAT,
     "field 'origin': value '1.0' is not a sequence"},
    {"y_origin_map.yaml", ALL_BUT_ORIGIN "origin: {x: 1}\n", AMR_ERR_FORMAT, "got a mapping"},
    {"y_origin_nested.yaml", ALL_BUT_ORIGIN "origin: [[1], 2, 0]\n", AMR_ERR_FORMAT,
     "element x is a sequence"},
    {"y_origin_alias.yaml", REQ_IMAGE "resolution: &r 0.05\norigin: [*r, 0, 0]\n" REQ_OCC REQ_FREE
     REQ_NEG, AMR_ERR_FORMAT, "element x is an alias"},
    {"y_origin_huge.yaml", ALL_BUT_ORIGIN "origin: [1e39, 0, 0]\n", AMR_ERR_FORMAT, "out of range"},
    {"y_yaw.yaml", ALL_BUT_ORIGIN "origin: [0, 0, 0.5]\n", AMR_ERR_FORMAT,
     "yaw '0.5' is not 0: rotated maps are unsupported"},
    {"y_yaw_tiny.yaml", ALL_BUT_ORIGIN "origin: [0, 0, 1e-300]\n", AMR_ERR_FORMAT, "rotated"},
    /* thresholds */
    {"y_occ_big.yaml", ALL_BUT_OCC "occupied_thresh: 1.5\n", AMR_ERR_FORMAT,
     "field 'occupied_thresh': value '1.5' is outside [0, 1]"},
    {"y_occ_neg.yaml", ALL_BUT_OCC "occupied_thresh: -0.1\n", AMR_ERR_FORMAT, "outside [0, 1]"},
    {"y_occ_str.yaml", ALL_BUT_OCC "occupied_thresh: high\n", AMR_ERR_FORMAT, "not a number"},
    {"y_free_big.yaml", ALL_BUT_FREE "free_thresh: 2\n", AMR_ERR_FORMAT,
     "field 'free_thresh': value '2' is outside [0, 1]"},
    {"y_free_neg.yaml", ALL_BUT_FREE "free_thresh: -1\n", AMR_ERR_FORMAT, "outside [0, 1]"},
    {"y_free_gt_occ.yaml", ALL_BUT_FREE "free_thresh: 0.7\n", AMR_ERR_FORMAT,
     "field 'free_thresh': value 0.7 is greater than occupied_thresh 0.65"},
    /* negate and mode */
    {"y_negate_2.yaml", ALL_BUT_NEG "negate: 2\n", AMR_ERR_FORMAT,
     "field 'negate': value '2' is not 0, 1, true or false"},
    {"y_negate_yes.yaml", ALL_BUT_NEG "negate: yes\n", AMR_ERR_FORMAT, "field 'negate'"},
    {"y_negate_float.yaml", ALL_BUT_NEG "negate: 1.0\n", AMR_ERR_FORMAT, "field 'negate'"},
    {"y_mode_foo.yaml", ALL "mode: foo\n", AMR_ERR_FORMAT,
     "field 'mode': value 'foo' is not trinary, scale or raw"},
    {"y_mode_case.yaml", ALL "mode: Trinary\n", AMR_ERR_FORMAT, "field 'mode'"},
    /* document structure */
    {"y_empty.yaml", "", AMR_ERR_FORMAT, "empty"},
    {"y_comment_only.yaml", "# nothing here\n", AMR_ERR_FORMAT, "empty"},
    {"y_empty_doc.yaml", "---\n", AMR_ERR_FORMAT, "empty document"},
    {"y_top_seq.yaml", "- image: ok.pgm\n", AMR_ERR_FORMAT, "top level is a sequence"},
    {"y_top_scalar.yaml", "hello\n", AMR_ERR_FORMAT, "top level is a scalar"},
    {"y_two_docs.yaml", ALL "---\n" ALL, AMR_ERR_FORMAT, "more than one YAML document"},
    {"y_syntax.yaml", REQ_IMAGE REQ_RES "origin: [0, 0, 0]]\n", AMR_ERR_FORMAT,
     "YAML syntax error at line 3, column"},
    {"y_syntax_eof.yaml", REQ_IMAGE REQ_RES "origin: [0, 0,\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"y_syntax_late.yaml", REQ_IMAGE "origin: [0, 0, 0\n" REQ_RES, AMR_ERR_FORMAT,
     "element yaw: value '0 resolution' is not a number"},
    {"y_syntax2.yaml", "image: a: b\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"y_tab.yaml", "image: ok.pgm\n\tresolution: 0.05\n", AMR_ERR_FORMAT, "YAML syntax error"},
    {"y_bad_utf8.yaml", "image: \xc3\x28.pgm\n", AMR_ERR_FORMAT, "YAML error"},
    {"y_undefined_alias.yaml", "image: *nope\n", AMR_ERR_FORMAT, "alias"},
};

START_TEST(test_yaml_malformed)
{
    const yaml_case_t *c = &YAML_CASES[_i];
    write_grid_p5("ok.pgm");
    write_text(c->name, c->text);
    load_fail(c->name, c->rc, c->name, c->keyword);
}
END_TEST

START_TEST(test_yaml_io_and_size)
{
    /* missing file */
    load_fail("no_such_file.yaml", AMR_ERR_IO, "no_such_file.yaml", strerror(ENOENT));
    /* a directory is not a regular file (refused before any read) */
    ensure_dir(AMR_TEST_TMP "/a_dir.yaml");
    load_fail("a_dir.yaml", AMR_ERR_IO, "a_dir.yaml", "not a regular file");
    /* an oversized file is refused without parsing it all */
    size_t n = 200u * 1024u;
    char *big = malloc(n + 1);
    ck_assert_ptr_nonnull(big);
    memset(big, '#', n);
    for (size_t i = 79; i < n; i += 80) {
        big[i] = '\n';
    }
    big[n] = '\0';
    write_text("y_big.yaml", big);
    free(big);
    load_fail("y_big.yaml", AMR_ERR_FORMAT, "y_big.yaml", "larger than");
    /* a control character in the file name does not break the one line */
    load_fail("bad\nname.yaml", AMR_ERR_IO, "bad?name.yaml", "cannot open");
}
END_TEST

/* ------------------------------------------------------------------ */
/* Malformed PGM                                                       */

typedef struct {
    const char *name; /* image file name; the YAML is name + ".yaml" */
    const char *data;
    size_t len;       /* 0: strlen(data) */
    amr_err_t rc;
    const char *keyword;
} pgm_case_t;

static const pgm_case_t PGM_CASES[] = {
    {"p_p6.pgm", "P6\n4 3\n255\n", 0, AMR_ERR_FORMAT, "bad magic 'P6' (expected P5, P2 or PNG)"},
    {"p_p3.pgm", "P3\n4 3\n255\n", 0, AMR_ERR_FORMAT, "bad magic 'P3'"},
    {"p_bmp.pgm", "BM\0\0\0\0", 6, AMR_ERR_FORMAT, "bad magic 'BM'"},
    {"p_ctrl_magic.pgm", "\x01\n", 0, AMR_ERR_FORMAT, "bad magic '?\?'"},
    {"p_empty.pgm", "", 0, AMR_ERR_FORMAT, "bad magic: file is empty"},
    {"p_one_byte.pgm", "P", 0, AMR_ERR_FORMAT, "bad magic"},
    {"p_magic_only.pgm", "P5", 0, AMR_ERR_FORMAT, "truncated header (missing width)"},
    {"p_magic_glued.pgm", "P54 3 255\n", 0, AMR_ERR_FORMAT, "no whitespace after 'P5'"},
    {"p_width_x.pgm", "P5\nx 3\n255\n", 0, AMR_ERR_FORMAT, "width 'x' is not a number"},
    {"p_width_neg.pgm", "P5\n-4 3\n255\n", 0, AMR_ERR_FORMAT, "width '-'"},
    {"p_width_glued.pgm", "P5\n4x3\n255\n", 0, AMR_ERR_FORMAT, "width '4x'"},
    {"p_no_height.pgm", "P5\n4", 0, AMR_ERR_FORMAT, "truncated header (missing height)"},
    {"p_no_maxval.pgm", "P5 4 3", 0, AMR_ERR_FORMAT, "truncated header (missing maxval)"},
    {"p_comment_eof.pgm", "P5 4 3 # no maxval", 0, AMR_ERR_FORMAT, "missing maxval"},
    {"p_zero_w.pgm", "P5\n0 3\n255\n", 0, AMR_ERR_FORMAT, "width is 0"},
    {"p_zero_h.pgm", "P5\n4 0\n255\n", 0, AMR_ERR_FORMAT, "height is 0"},
    {"p_huge.pgm", "P5\n100000 100000\n255\n", 0, AMR_ERR_CAPACITY, "width 100000 is too large"},
    {"p_huge_h.pgm", "P5\n10 70000\n255\n", 0, AMR_ERR_CAPACITY, "height 70000 is too large"},
    {"p_65535.pgm", "P5\n65535 65535\n255\n", 0, AMR_ERR_CAPACITY, "width 65535 is too large"},
    {"p_side.pgm", "P5\n5000 10\n255\n", 0, AMR_ERR_CAPACITY, "width 5000 is too large"},
    {"p_side_h.pgm", "P5\n4096 4097\n255\n", 0, AMR_ERR_CAPACITY, "height 4097"},
    {"p_digits.pgm", "P5\n99999999999999999999999999999999 3\n255\n", 0, AMR_ERR_CAPACITY,
     "width 999999999999999999999999... is too large"},
    {"p_maxval0.pgm", "P5\n4 3\n0\n", 0, AMR_ERR_FORMAT, "maxval 0"},
    /* 16-bit: two bytes per sample, so 4 x 3 needs 24 */
    {"p_maxval256.pgm", "P5\n4 3\n256\n", 0, AMR_ERR_FORMAT, "got 0 of 24 bytes"},
    {"p_maxval65535.pgm", "P5\n4 3\n65535\n", 0, AMR_ERR_FORMAT, "got 0 of 24 bytes"},
    {"p_16_trunc.pgm", BYTES("P5\n4 3\n65535\n\0\0\0\0\0"), AMR_ERR_FORMAT,
     "truncated pixel data (got 5 of 24 bytes)"},
    {"p_16_odd.pgm", BYTES("P5\n2 1\n1000\n\x03\xe8\x03"), AMR_ERR_FORMAT, "got 3 of 4 bytes"},
    {"p_16_over.pgm", BYTES("P5\n2 1\n1000\n\x03\xe8\x03\xe9"), AMR_ERR_FORMAT,
     "pixel value 1001 at column 1, row 0 exceeds maxval 1000"},
    {"p_16_over_max.pgm", BYTES("P5\n1 1\n65534\n\xff\xff"), AMR_ERR_FORMAT,
     "pixel value 65535 at column 0, row 0 exceeds maxval 65534"},
    {"p_p2_16_over.pgm", "P2\n2 1\n1000\n1000 1001\n", 0, AMR_ERR_FORMAT,
     "pixel value 1001 at column 1, row 0 exceeds maxval 1000"},
    {"p_maxval65536.pgm", "P5\n4 3\n65536\n", 0, AMR_ERR_FORMAT,
     "bad header: maxval 65536 (must be 1..65535)"},
    {"p_maxval70000.pgm", "P5\n4 3\n70000\n", 0, AMR_ERR_FORMAT, "maxval 70000 (must be 1..65535)"},
    {"p_maxval_huge.pgm", "P5\n4 3\n99999999999\n", 0, AMR_ERR_FORMAT, "maxval 99999999999"},
    {"p_maxval_x.pgm", "P5\n4 3\n25x\n", 0, AMR_ERR_FORMAT, "maxval '25x'"},
    {"p_trunc.pgm", BYTES("P5\n4 3\n255\n\0\0\0\0\0"), AMR_ERR_FORMAT,
     "truncated pixel data (got 5 of 12 bytes)"},
    {"p_trunc_row.pgm", BYTES("P5\n4 3\n255\n\0\0\0\0\0\0\0\0\0\0\0"), AMR_ERR_FORMAT,
     "got 11 of 12 bytes"},
    {"p_no_raster.pgm", "P5\n4 3\n255\n", 0, AMR_ERR_FORMAT, "got 0 of 12 bytes"},
    {"p_no_ws_raster.pgm", "P5\n4 3\n255", 0, AMR_ERR_FORMAT, "got 0 of 12 bytes"},
    {"p_limit.pgm", "P5\n4096 4096\n255\n", 0, AMR_ERR_FORMAT, "got 0 of 16777216 bytes"},
    {"p_over_maxval.pgm", BYTES("P5\n4 3\n15\n\0\0\0\0\0\xc8\0\0\0\0\0\0"), AMR_ERR_FORMAT,
     "pixel value 200 at column 1, row 1 exceeds maxval 15"},
    {"p_p2_trunc.pgm", "P2\n4 3\n255\n0 0 0 0 0\n", 0, AMR_ERR_FORMAT,
     "truncated pixel data (got 5 of 12 values)"},
    {"p_p2_bad.pgm", "P2\n4 3\n255\n0 0 12x 0\n", 0, AMR_ERR_FORMAT,
     "bad pixel value '12x' at column 2, row 0"},
    {"p_p2_neg.pgm", "P2\n4 3\n255\n0 -1 0 0\n", 0, AMR_ERR_FORMAT, "bad pixel value '-'"},
    {"p_p2_over.pgm", "P2\n2 1\n255\n0 256\n", 0, AMR_ERR_FORMAT, "pixel value 256"},
    {"p_p2_huge_value.pgm", "P2\n2 1\n255\n0 99999999999999\n", 0, AMR_ERR_FORMAT,
     "pixel value 99999999999999 at column 1, row 0 exceeds maxval 255"},
};

START_TEST(test_pgm_malformed)
{
    const pgm_case_t *c = &PGM_CASES[_i];
    char yaml[256];
    write_bytes(c->name, c->data, c->len != 0 ? c->len : strlen(c->data));
    snprintf(yaml, sizeof yaml, "%s.yaml", c->name);
    write_yaml(yaml, c->name, "negate: 0\n");
    load_fail(yaml, c->rc, c->name, c->keyword);
}
END_TEST

START_TEST(test_pgm_io)
{
    /* missing image: IO, the message names the image and the YAML */
    write_yaml("p_missing.yaml", "does_not_exist.pgm", "negate: 0\n");
    load_fail("p_missing.yaml", AMR_ERR_IO, "does_not_exist.pgm", strerror(ENOENT));
    load_fail("p_missing.yaml", AMR_ERR_IO, "p_missing.yaml", "cannot open image");
    /* the image is a directory */
    ensure_dir(AMR_TEST_TMP "/a_dir.pgm");
    write_yaml("p_dir.yaml", "a_dir.pgm", "negate: 0\n");
    load_fail("p_dir.yaml", AMR_ERR_IO, "a_dir.pgm", "not a regular file");
}
END_TEST

/* ------------------------------------------------------------------ */
/* 16-bit PGM                                                          */

START_TEST(test_pgm16_full_precision)
{
    /* maxval 65535, two bytes per sample, most significant first. With
     * free_thresh 0.196, p = (65535 - v) / 65535 < 0.196 iff v > 52690.14:
     *   0x0000          p = 1        occupied
     *   0x00ff (255)    p = 0.996    occupied (read little-endian it would
     *                                be 0xff00 = 65280, free)
     *   0xcdd2 (52690)  p = 0.196002 not free
     *   0xcdd3 (52691)  p = 0.195987 free: the 16 bits count. Reduced to 8
     *                   bits (52691 >> 8 = 205, or round(52691 / 257) =
     *                   205) it would be p = 50/255 = 0.19608, not free.
     *   0xffff          p = 0        free */
    static const unsigned char img[] = "P5\n5 1\n65535\n"
                                       "\x00\x00\x00\xff\xcd\xd2\xcd\xd3\xff\xff";
    static const int want[5] = {1, 1, 1, 0, 0};
    amr_host_map_t m;
    write_bytes("p16.pgm", img, sizeof img - 1);
    write_yaml("p16.yaml", "p16.pgm", "negate: 0\n");
    load_ok("p16.yaml", &m);
    assert_grid(&m, 5, 1, want);
    amr_host_map_free(&m);

    /* The same values as P2 (ASCII), with a comment and a line break. */
    write_text("p16a.pgm", "P2\n5 1\n65535\n0 255 # sixteen bits\n52690 52691\n65535\n");
    write_yaml("p16a.yaml", "p16a.pgm", "negate: 0\n");
    load_ok("p16a.yaml", &m);
    assert_grid(&m, 5, 1, want);
    amr_host_map_free(&m);

    /* negate: p = v / 65535 < 0.196 iff v < 12844.86 */
    write_text("p16n.pgm", "P2 4 1 65535 0 12844 12845 65535\n");
    write_yaml("p16n.yaml", "p16n.pgm", "negate: 1\n");
    static const int want_n[4] = {0, 0, 1, 1};
    load_ok("p16n.yaml", &m);
    assert_grid(&m, 4, 1, want_n);
    amr_host_map_free(&m);

    /* A 300 x 2 16-bit raster: every column's bytes land in their cell. */
    enum { W = 300 };
    static const char header[] = "P5 300 2 65535\n";
    unsigned char buf[sizeof header - 1 + 4 * W];
    memcpy(buf, header, sizeof header - 1);
    int wide_want[2 * W];
    for (int i = 0; i < 2 * W; ++i) {
        unsigned v = (unsigned)(i * 7919u) % 65536u;
        buf[sizeof header - 1 + 2 * i] = (unsigned char)(v >> 8);
        buf[sizeof header - 1 + 2 * i + 1] = (unsigned char)(v & 0xffu);
        int row = i / W, col = i % W;
        /* map row 0 is the image's last row */
        wide_want[(1 - row) * W + col] = !(v > 52690u);
    }
    write_bytes("p16w.pgm", buf, sizeof buf);
    write_yaml("p16w.yaml", "p16w.pgm", "negate: 0\n");
    load_ok("p16w.yaml", &m);
    assert_grid(&m, W, 2, wide_want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_pgm16_other_maxval)
{
    /* maxval 1000 (two bytes per sample): p = (1000 - v) / 1000 as one
     * division, so v = 804 is p = 0.196 exactly: not free (unknown); 805
     * free. map_server (GraphicsMagick, 16-bit quanta) agrees on both:
     * q = round(65535 v / 1000) gives p = 0.1960021 and 0.1949874. */
    static const unsigned char img[] = "P5 4 1 1000\n\x00\x00\x03\x24\x03\x25\x03\xe8";
    static const int want[4] = {1, 1, 0, 0};
    amr_host_map_t m;
    write_bytes("p1000.pgm", img, sizeof img - 1);
    write_yaml("p1000.yaml", "p1000.pgm", "negate: 0\n");
    load_ok("p1000.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
    write_text("p1000a.pgm", "P2 4 1 1000 0 804 805 1000\n");
    write_yaml("p1000a.yaml", "p1000a.pgm", "negate: 0\n");
    load_ok("p1000a.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
    /* maxval 256 is already two bytes per sample */
    static const unsigned char img256[] = "P5 2 1 256\n\x01\x00\x00\x01";
    static const int want256[2] = {0, 1};
    write_bytes("p256.pgm", img256, sizeof img256 - 1);
    write_yaml("p256.yaml", "p256.pgm", "negate: 0\n");
    load_ok("p256.yaml", &m);
    assert_grid(&m, 2, 1, want256);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_pgm16_raw)
{
    /* raw mode goes to 8 bits as map_server does: v' = round(255 v / M),
     * halves up, then free iff v' / 100 < free_thresh.
     * M = 65535, free_thresh 0.196: v' <= 19 is free.
     *   4883 = 19 * 257 -> 19 free; 5011 -> 19.498 -> 19 free;
     *   5012 -> 19.502 -> 20 not free.
     * M = 1000, free_thresh 0.255: v' <= 25 is free.
     *   99 -> 25.245 -> 25 free; 100 -> 25.5 exactly -> 26 (halves up, as
     *   map_server's std::round of 6554 / 257 = 25.502 gives) not free. */
    amr_host_map_t m;
    write_text("raw16.pgm", "P2 4 1 65535 4883 5011 5012 65535\n");
    write_text("raw16.yaml", "image: raw16.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 1\nmode: raw\n");
    static const int want[4] = {0, 0, 1, 1};
    load_ok("raw16.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
    static const unsigned char img[] = "P5 3 1 1000\n\x00\x63\x00\x64\x00\x00";
    write_bytes("raw1000.pgm", img, sizeof img - 1);
    write_text("raw1000.yaml", "image: raw1000.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                               "occupied_thresh: 0.65\nfree_thresh: 0.255\nnegate: 0\nmode: raw\n");
    static const int want1000[3] = {0, 1, 0};
    load_ok("raw1000.yaml", &m);
    assert_grid(&m, 3, 1, want1000);
    amr_host_map_free(&m);
}
END_TEST

/* ------------------------------------------------------------------ */
/* PNG: every colour type against an independent reference             */

/* The reference is nav2's map_server (map_io.cpp, Humble) over
 * GraphicsMagick with 16-bit quanta, which is what Debian and Ubuntu
 * build: every sample becomes a quantum q in 0..65535 (a d-bit sample s is
 * s * 65535 / (2^d - 1), exact for d = 1, 2, 4, 8, 16; a palette entry's
 * 8-bit colour times 257), the shade is the mean of the R, G, B quanta
 * (plus the alpha quantum in trinary mode when the image has alpha: an
 * alpha channel or a tRNS chunk), over 65535. Thresholds are kept as the
 * exact fractions the YAML spells (free_thresh 0.196 = 49/250), and the
 * comparison p < free_thresh is done in integers: map_server's double
 * arithmetic can land an ulp either side of an exact tie, the loader's one
 * division of exact integers cannot. Raw mode is map_server's literal
 * double formula, round(shade * 255): no pixel's shade * 255 is within
 * 1e-3 of a half there. The bit model keeps free vs not free (unknown is
 * occupied), which is what is compared, cell by cell. */
#define FREE_NUM 49u  /* free_thresh 0.196 */
#define FREE_DEN 250u
#define QMAX 65535u

typedef enum { R_TRINARY, R_NEGATE, R_SCALE, R_RAW, R_COUNT } rule_t;

static const char *const RULE_YAML[R_COUNT] = {
    "negate: 0\n", "negate: 1\n", "negate: 0\nmode: scale\n", "negate: 0\nmode: raw\n"};

static bool ref_free(rule_t rule, const uint32_t q[4], bool has_alpha)
{
    uint64_t sum = (uint64_t)q[0] + q[1] + q[2];
    if (rule == R_RAW) {
        double shade = ((double)sum / 3.0) / (double)QMAX;
        double v = round(shade * 255.0);
        return v <= 100.0 && v * FREE_DEN < FREE_NUM * 100.0;
    }
    if (rule == R_SCALE && has_alpha && q[3] != QMAX) {
        return false; /* not opaque: unknown */
    }
    uint64_t n = 3;
    if (rule != R_SCALE && has_alpha) {
        sum += q[3];
        n = 4;
    }
    uint64_t den = QMAX * n;
    uint64_t num = rule == R_NEGATE ? sum : den - sum; /* p = num / den */
    return num * FREE_DEN < (uint64_t)FREE_NUM * den;
}

/* The quanta of pixel i of s: R, G, B, A; *has_alpha as GraphicsMagick's
 * matte flag (an alpha channel, or a tRNS chunk). */
static void ref_quanta(const png_spec_t *s, size_t i, uint32_t q[4], bool *has_alpha)
{
    int ch = png_spec_channels(s->color_type);
    const uint16_t *p = s->samples + i * (size_t)ch;
    uint32_t scale = QMAX / ((1u << s->bit_depth) - 1u);
    *has_alpha = s->color_type == PNG_COLOR_TYPE_GRAY_ALPHA ||
                 s->color_type == PNG_COLOR_TYPE_RGB_ALPHA || s->trans != NULL ||
                 s->trans_color != NULL;
    q[3] = QMAX;
    switch (s->color_type) {
    case PNG_COLOR_TYPE_PALETTE: {
        const png_color *c = &s->palette[p[0]];
        q[0] = c->red * 257u;
        q[1] = c->green * 257u;
        q[2] = c->blue * 257u;
        if (s->trans != NULL && p[0] < s->n_trans) {
            q[3] = s->trans[p[0]] * 257u;
        }
        break;
    }
    case PNG_COLOR_TYPE_GRAY:
    case PNG_COLOR_TYPE_GRAY_ALPHA:
        q[0] = q[1] = q[2] = p[0] * scale;
        if (ch == 2) {
            q[3] = p[1] * scale;
        } else if (s->trans_color != NULL && p[0] == s->trans_color->gray) {
            q[3] = 0;
        }
        break;
    default: /* RGB, RGBA */
        q[0] = p[0] * scale;
        q[1] = p[1] * scale;
        q[2] = p[2] * scale;
        if (ch == 4) {
            q[3] = p[3] * scale;
        } else if (s->trans_color != NULL && p[0] == s->trans_color->red &&
                   p[1] == s->trans_color->green && p[2] == s->trans_color->blue) {
            q[3] = 0;
        }
        break;
    }
}

/* Writes s as TMP/name.png, loads it under every rule and compares every
 * cell with the reference; returns how many cells the reference calls
 * free under trinary (so a case can check it is not trivial). */
static unsigned check_png_case(const char *name, const png_spec_t *s)
{
    char png[PATH_LEN];
    char yaml[PATH_LEN];
    snprintf(png, sizeof png, "%s.png", name);
    png_fixture_write(png, s);
    unsigned n_free = 0;
    for (int r = 0; r < R_COUNT; ++r) {
        snprintf(yaml, sizeof yaml, "%s_%d.yaml", name, r);
        write_yaml(yaml, png, RULE_YAML[r]);
        amr_host_map_t m;
        load_ok(yaml, &m);
        ck_assert_int_eq(m.map.width, (int)s->w);
        ck_assert_int_eq(m.map.height, (int)s->h);
        for (uint32_t row = 0; row < s->h; ++row) {
            for (uint32_t x = 0; x < s->w; ++x) {
                uint32_t q[4];
                bool has_alpha = false;
                ref_quanta(s, (size_t)row * s->w + x, q, &has_alpha);
                bool want_free = ref_free((rule_t)r, q, has_alpha);
                n_free += r == R_TRINARY && want_free;
                /* image row 0 is the top, map row 0 the bottom */
                bool occ = amr_map_occupied(&m.map, (int32_t)x, (int32_t)(s->h - 1u - row));
                ck_assert_msg(occ == !want_free,
                              "%s, rule %d: pixel (%u, %u) quanta (%u, %u, %u, %u)%s: "
                              "expected %s",
                              name, r, (unsigned)x, (unsigned)row, (unsigned)q[0],
                              (unsigned)q[1], (unsigned)q[2], (unsigned)q[3],
                              has_alpha ? " with alpha" : "", want_free ? "free" : "not free");
            }
        }
        amr_host_map_free(&m);
    }
    return n_free;
}

static uint32_t g_lcg = 2463534242u;

static uint32_t lcg(void)
{
    g_lcg = g_lcg * 1664525u + 1013904223u;
    return g_lcg >> 8;
}

/* Samples for a w x h image of the given type: the first `n_fixed`
 * samples from `fixed`, the rest pseudo-random in 0..2^depth-1, biased
 * half of the time towards the light end, where free_thresh is. */
static uint16_t *make_samples(uint32_t w, uint32_t h, int color_type, int depth,
                              const uint16_t *fixed, size_t n_fixed)
{
    size_t n = (size_t)w * h * (size_t)png_spec_channels(color_type);
    uint16_t *v = malloc(n * sizeof *v);
    ck_assert_ptr_nonnull(v);
    uint32_t top = (1u << depth) - 1u;
    for (size_t i = 0; i < n; ++i) {
        uint32_t r = lcg() % (top + 1u);
        if (lcg() % 2u == 0u) {
            r = top - r / 5u; /* within the top fifth */
        }
        v[i] = (uint16_t)(i < n_fixed ? fixed[i] : r);
    }
    return v;
}

/* Writes the PNG of s and a YAML naming it (extra: more YAML fields),
 * loads it and compares every cell with want (w x h, 1 = occupied). */
static void png_case(const char *png, const png_spec_t *s, const char *yaml, const char *extra,
                     int w, int h, const int *want)
{
    amr_host_map_t m;
    png_fixture_write(png, s);
    write_yaml(yaml, png, extra);
    load_ok(yaml, &m);
    assert_grid(&m, w, h, want);
    amr_host_map_free(&m);
}

START_TEST(test_png_gray)
{
    /* gray 8: every value once; 1, 2 and 4 bits: every value, as libpng
     * writes them packed; interlaced too */
    static const int depths[] = {8, 4, 2, 1};
    for (size_t k = 0; k < sizeof depths / sizeof depths[0]; ++k) {
        int d = depths[k];
        uint32_t n = 1u << d;
        uint16_t all[256];
        for (uint32_t i = 0; i < n; ++i) {
            all[i] = (uint16_t)i;
        }
        png_spec_t s = {16, 17, PNG_COLOR_TYPE_GRAY, d, PNG_INTERLACE_NONE, NULL, NULL, 0, NULL, 0,
                        NULL};
        uint16_t *v = make_samples(s.w, s.h, s.color_type, d, all, n);
        s.samples = v;
        char name[64];
        snprintf(name, sizeof name, "gray%d", d);
        ck_assert_uint_gt(check_png_case(name, &s), 0);
        s.interlace = PNG_INTERLACE_ADAM7;
        snprintf(name, sizeof name, "gray%d_i", d);
        check_png_case(name, &s);
        free(v);
    }
    /* gray 16 */
    static const uint16_t near[] = {0, 255, 52690, 52691, 65535, 52685, 52736, 12845};
    png_spec_t s = {23, 19, PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE, NULL, NULL, 0, NULL, 0,
                    NULL};
    uint16_t *v = make_samples(s.w, s.h, s.color_type, 16, near, sizeof near / sizeof near[0]);
    s.samples = v;
    ck_assert_uint_gt(check_png_case("gray16", &s), 0);
    free(v);
}
END_TEST

START_TEST(test_png_gray16_precision)
{
    /* The 16-bit decision by hand: 52690 is not free, 52691 is (p =
     * 0.196002 and 0.195987); an 8-bit reduction would make both 205,
     * p = 0.19608, not free. */
    static const uint16_t v[4] = {52690, 52691, 0x00ff, 0xffff};
    static const int want[4] = {1, 0, 1, 0};
    png_spec_t s = {4, 1, PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE, v, NULL, 0, NULL, 0, NULL};
    png_fixture_write("g16p.png", &s);
    write_yaml("g16p.yaml", "g16p.png", "negate: 0\n");
    amr_host_map_t m;
    load_ok("g16p.yaml", &m);
    assert_grid(&m, 4, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_png_alpha_by_hand)
{
    /* map_server's alpha rules, written out (gray + alpha, 8 bits):
     *   trinary averages alpha in as a fourth channel:
     *     (255, 255) white opaque       p = 0                  free
     *     (255, 0)   white transparent  p = 1 - 765/1020 = 0.25 unknown
     *     (0, 0)     black transparent  p = 1                  occupied
     *     (0, 255)   black opaque       p = 0.75               occupied
     *     (240, 255)                    p = 1 - 975/1020 = 0.044 free
     *     (240, 128)                    p = 1 - 848/1020 = 0.169 free
     *     (240, 100)                    p = 1 - 820/1020 = 0.196078 unknown
     *   scale: anything not fully opaque is unknown, the rest by colour:
     *     (255, 254) unknown; (240, 255) free; (255, 0) unknown
     *   raw: alpha ignored, v = gray: (19, 0) free (0.19 < 0.196), (20, 255)
     *     not free, (0, 0) free. */
    static const uint16_t ga[] = {255, 255, 255, 0, 0, 0, 0, 255, 240, 255, 240, 128, 240, 100};
    static const int want_trinary[7] = {0, 1, 1, 1, 0, 0, 1};
    png_spec_t s = {7, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_NONE, ga, NULL, 0, NULL, 0,
                    NULL};
    png_case("ga_hand.png", &s, "ga_hand.yaml", "negate: 0\n", 7, 1, want_trinary);

    static const uint16_t ga2[] = {255, 254, 240, 255, 255, 0};
    static const int want_scale[3] = {1, 0, 1};
    png_spec_t s2 = {3, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_NONE, ga2, NULL, 0, NULL, 0,
                     NULL};
    png_case("ga_scale.png", &s2, "ga_scale.yaml", "negate: 0\nmode: scale\n", 3, 1, want_scale);

    static const uint16_t ga3[] = {19, 0, 20, 255, 0, 0};
    static const int want_raw[3] = {0, 1, 0};
    png_spec_t s3 = {3, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_NONE, ga3, NULL, 0, NULL, 0,
                     NULL};
    png_case("ga_raw.png", &s3, "ga_raw.yaml", "negate: 0\nmode: raw\n", 3, 1, want_raw);

    /* RGB: the mean of the channels, not a luminance: (255, 255, 150) is
     * p = 1 - 660/765 = 0.137, free; (150, 255, 255) the same. A
     * luminance (0.299 R + 0.587 G + 0.114 B) would make them 0.047 and
     * 0.124. (255, 255, 105): p = 150/765 = 0.196078, not free. */
    static const uint16_t rgb[] = {255, 255, 150, 150, 255, 255, 255, 255, 105};
    static const int want_rgb[3] = {0, 0, 1};
    png_spec_t s4 = {3, 1, PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, rgb, NULL, 0, NULL, 0, NULL};
    png_case("rgb_hand.png", &s4, "rgb_hand.yaml", "negate: 0\n", 3, 1, want_rgb);
}
END_TEST

START_TEST(test_png_color_types)
{
    /* gray + alpha, RGB, RGBA at 8 and 16 bits, odd sizes, some
     * interlaced; the first pixels pinned at the interesting corners */
    static const uint16_t fixed8[] = {255, 255, 255, 255, 255, 0, 0, 0, 0, 0, 255, 204, 204, 205};
    static const uint16_t fixed16[] = {65535, 65535, 65535, 65535, 52690, 52691, 52691, 65535};
    static const struct {
        const char *name;
        int color_type;
        int depth;
        uint32_t w, h;
        int interlace;
    } cases[] = {
        {"ga8", PNG_COLOR_TYPE_GRAY_ALPHA, 8, 31, 17, PNG_INTERLACE_NONE},
        {"ga16", PNG_COLOR_TYPE_GRAY_ALPHA, 16, 13, 9, PNG_INTERLACE_NONE},
        {"rgb8", PNG_COLOR_TYPE_RGB, 8, 37, 23, PNG_INTERLACE_NONE},
        {"rgb16", PNG_COLOR_TYPE_RGB, 16, 19, 11, PNG_INTERLACE_NONE},
        {"rgba8", PNG_COLOR_TYPE_RGB_ALPHA, 8, 29, 31, PNG_INTERLACE_NONE},
        {"rgba16", PNG_COLOR_TYPE_RGB_ALPHA, 16, 17, 13, PNG_INTERLACE_NONE},
        {"rgba8_i", PNG_COLOR_TYPE_RGB_ALPHA, 8, 29, 31, PNG_INTERLACE_ADAM7},
        {"rgba16_i", PNG_COLOR_TYPE_RGB_ALPHA, 16, 9, 5, PNG_INTERLACE_ADAM7},
        {"rgb8_1x1_i", PNG_COLOR_TYPE_RGB, 8, 1, 1, PNG_INTERLACE_ADAM7},
        {"ga8_3x2_i", PNG_COLOR_TYPE_GRAY_ALPHA, 8, 3, 2, PNG_INTERLACE_ADAM7}, /* empty passes */
        {"rgb8_1x9_i", PNG_COLOR_TYPE_RGB, 8, 1, 9, PNG_INTERLACE_ADAM7},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        bool d16 = cases[k].depth == 16;
        uint16_t *v = make_samples(cases[k].w, cases[k].h, cases[k].color_type, cases[k].depth,
                                   d16 ? fixed16 : fixed8,
                                   d16 ? sizeof fixed16 / sizeof fixed16[0]
                                       : sizeof fixed8 / sizeof fixed8[0]);
        png_spec_t s = {cases[k].w, cases[k].h, cases[k].color_type, cases[k].depth,
                        cases[k].interlace, v, NULL, 0, NULL, 0, NULL};
        unsigned n_free = check_png_case(cases[k].name, &s);
        if (cases[k].w * cases[k].h > 20u) {
            ck_assert_msg(n_free > 0, "%s: no free cell: the case tests little", cases[k].name);
        }
        free(v);
    }
}
END_TEST

START_TEST(test_png_palette_and_trns)
{
    /* 8-bit palette of 256 random colours, 60 of them with tRNS alphas */
    png_color pal[256];
    png_byte trans[60];
    for (int i = 0; i < 256; ++i) {
        pal[i].red = (png_byte)(255u - lcg() % 40u);
        pal[i].green = (png_byte)(255u - lcg() % 80u);
        pal[i].blue = (png_byte)(i < 128 ? 255u - lcg() % 60u : lcg() % 256u);
    }
    for (int i = 0; i < 60; ++i) {
        trans[i] = (png_byte)(i % 3 == 0 ? 255u : lcg() % 256u);
    }
    uint16_t idx[256];
    for (int i = 0; i < 256; ++i) {
        idx[i] = (uint16_t)i;
    }
    png_spec_t s = {16, 16, PNG_COLOR_TYPE_PALETTE, 8, PNG_INTERLACE_NONE, idx, pal, 256, trans,
                    60, NULL};
    ck_assert_uint_gt(check_png_case("pal8_trns", &s), 0);
    s.interlace = PNG_INTERLACE_ADAM7;
    check_png_case("pal8_trns_i", &s);

    /* 4-bit palette, no tRNS: 16 entries, all used, and more pixels */
    uint16_t *v = make_samples(11, 7, PNG_COLOR_TYPE_PALETTE, 4, idx, 16);
    png_spec_t s4 = {11, 7, PNG_COLOR_TYPE_PALETTE, 4, PNG_INTERLACE_NONE, v, pal + 100, 16, NULL,
                     0, NULL};
    check_png_case("pal4", &s4);
    /* 1-bit palette: black and white */
    static const png_color bw[2] = {{0, 0, 0}, {255, 255, 255}};
    s4.bit_depth = 1;
    s4.palette = bw;
    s4.n_palette = 2;
    for (size_t i = 0; i < 77; ++i) {
        v[i] = (uint16_t)(v[i] & 1u);
    }
    ck_assert_uint_gt(check_png_case("pal1", &s4), 0);
    free(v);

    /* tRNS colour keys: gray 8, gray 16, RGB 8 */
    png_color_16 key;
    memset(&key, 0, sizeof key);
    key.gray = 250;
    static const uint16_t g8[] = {250, 250, 251, 255, 0, 249};
    png_spec_t k8 = {6, 1, PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, g8, NULL, 0, NULL, 0, &key};
    check_png_case("gray8_key", &k8);
    key.gray = 60000;
    static const uint16_t g16[] = {60000, 60001, 65535, 0};
    png_spec_t k16 = {4, 1, PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE, g16, NULL, 0, NULL, 0,
                      &key};
    check_png_case("gray16_key", &k16);
    key.red = 255;
    key.green = 255;
    key.blue = 254;
    static const uint16_t c8[] = {255, 255, 254, 255, 255, 255, 254, 255, 255, 0, 0, 0};
    png_spec_t kc = {4, 1, PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, c8, NULL, 0, NULL, 0, &key};
    check_png_case("rgb8_key", &kc);

    /* by hand: a transparent white key pixel in trinary is (765 + 0) / 1020,
     * p = 0.25, unknown; the opaque 251 next to it is free */
    key.gray = 250;
    static const int want[2] = {1, 0};
    static const uint16_t g2[] = {250, 251};
    png_spec_t kh = {2, 1, PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, g2, NULL, 0, NULL, 0, &key};
    png_fixture_write("key_hand.png", &kh);
    write_yaml("key_hand.yaml", "key_hand.png", "negate: 0\n");
    amr_host_map_t m;
    load_ok("key_hand.yaml", &m);
    assert_grid(&m, 2, 1, want);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_png_geometry)
{
    /* The PNG path shares the YAML's resolution and origin, the row flip
     * and the relative image path with PGM: the 4 x 3 grid as a PNG. */
    uint16_t v[12];
    for (int i = 0; i < 12; ++i) {
        v[i] = GRID_PIXELS[i / 4][i % 4];
    }
    png_spec_t s = {4, 3, PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, v, NULL, 0, NULL, 0, NULL};
    char dir[PATH_LEN];
    char want_path[PATH_LEN];
    ensure_dir(tmp_path(dir, "pngdir"));
    png_fixture_write("pngdir/grid.png", &s);
    write_yaml("grid_png.yaml", "pngdir/grid.png", "negate: 0\n");
    amr_host_map_t m;
    load_ok("grid_png.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    ck_assert_str_eq(m.image_path, tmp_path(want_path, "pngdir/grid.png"));
    ck_assert(m.map.resolution == 0.05f);
    ck_assert(m.map.origin_x == -1.5f && m.map.origin_y == 2.25f);
    amr_host_map_free(&m);
    /* the content decides, not the name: a PNG named .pgm, a PGM named .png */
    png_case("really_png.pgm", &s, "really_png.yaml", "negate: 1\n", 4, 3, &GRID_NEGATE[0][0]);
    write_grid_p5("really_pgm.png");
    write_yaml("really_pgm.yaml", "really_pgm.png", "negate: 0\n");
    load_ok("really_pgm.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);
}
END_TEST

START_TEST(test_png_ancillary_chunks_skipped)
{
    /* Nothing but IHDR, PLTE, tRNS, IDAT and IEND changes a pixel for
     * map_server, so the loader reads nothing else: gamma, sBIT, bKGD, an
     * ICC profile that is not one, text, a zTXt that would inflate to
     * 16 MiB, a private chunk; the grid is that of the plain image. */
    png_stream_t s = {NULL, 0, 0};
    png_stream_signature(&s);
    png_ihdr(&s, 4, 3, 8, 0, 0);
    static const unsigned char gama[4] = {0, 0, 0x3a, 0x98}; /* 0.15 */
    png_chunk(&s, "gAMA", gama, 4, 0);
    png_chunk(&s, "sBIT", "\x03", 1, 0);
    png_chunk(&s, "bKGD", "\0\0", 2, 0);
    png_chunk(&s, "iCCP", "icc\0\0not a zlib stream", 23, 0);
    png_chunk(&s, "tEXt", "Comment\0a map", 14, 0);
    /* zTXt: keyword, NUL, method 0, then 16 MiB of zeros deflated */
    size_t big = 16u << 20;
    unsigned char *zeros = calloc(big, 1);
    ck_assert_ptr_nonnull(zeros);
    uLongf z_len = compressBound((uLong)big);
    unsigned char *z = malloc(9 + z_len);
    ck_assert_ptr_nonnull(z);
    memcpy(z, "Comment\0\0", 9);
    ck_assert_int_eq(compress2(z + 9, &z_len, zeros, (uLong)big, 9), Z_OK);
    free(zeros);
    png_chunk(&s, "zTXt", z, (uint32_t)(9 + z_len), 0);
    free(z);
    png_chunk(&s, "prVt", "private", 7, 0);
    /* the 4 x 3 grid's pixels */
    unsigned char raw[3 * 5];
    for (int r = 0; r < 3; ++r) {
        raw[r * 5] = 0;
        memcpy(raw + r * 5 + 1, GRID_PIXELS[r], 4);
    }
    uLongf raw_z_len = compressBound(sizeof raw);
    unsigned char raw_z[64];
    ck_assert_uint_le(raw_z_len, sizeof raw_z);
    ck_assert_int_eq(compress(raw_z, &raw_z_len, raw, sizeof raw), Z_OK);
    png_chunk(&s, "IDAT", raw_z, (uint32_t)raw_z_len, 0);
    png_chunk(&s, "tEXt", "After\0the image", 15, 0);
    png_iend(&s);
    png_stream_write("ancillary.png", &s, s.len);
    png_stream_free(&s);
    write_yaml("ancillary.yaml", "ancillary.png", "negate: 0\n");
    amr_host_map_t m;
    load_ok("ancillary.yaml", &m);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    amr_host_map_free(&m);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Malformed PNG                                                       */

typedef enum {
    B_SIG_SHORT,   /* 5 bytes of the signature */
    B_SIG_CRLF,    /* signature with CR LF turned into LF */
    B_SIG_BAD,     /* 0x89 'P' then garbage */
    B_IHDR_SHORT,  /* ends inside IHDR */
    B_FIRST_IDAT,  /* first chunk is not IHDR */
    B_IHDR_LEN,    /* IHDR of 12 bytes */
    B_IHDR_CRC,    /* IHDR with a bad CRC */
    B_IDAT_CRC,    /* IDAT with a bad CRC */
    B_TEXT_CRC,    /* an ancillary chunk with a bad CRC */
    B_CUT_IDAT,    /* the file ends inside IDAT */
    B_NO_IEND,     /* the file ends after IDAT */
    B_W0,          /* width 0 */
    B_H0,          /* height 0 */
    B_W_SIDE,      /* width 4097: over AMR_MAP_MAX_SIDE */
    B_H_SIDE,      /* 4096 x 4097: over AMR_HOST_MAP_MAX_CELLS too */
    B_HUGE,        /* 2^31-1 x 2^31-1, a valid CRC */
    B_OVER_PNG,    /* 0xffffffff wide: over the PNG limit */
    B_DEPTH,       /* gray with bit depth 3 */
    B_COLOR,       /* colour type 5 */
    B_NO_PLTE,     /* palette image without PLTE */
    B_ZLIB,        /* IDAT that is not zlib data */
    B_FEW_ROWS,    /* IDAT with 2 of 3 rows */
    B_NO_IDAT,     /* IHDR then IEND */
    B_LIMIT_EMPTY, /* 4096 x 4096 (the limit exactly) with 1 row of data */
    B_HUGE_CHUNK,  /* a text chunk stating 2^31 - 2 bytes, in a short file */
    B_COUNT
} bad_png_t;

static const struct {
    const char *name;
    amr_err_t rc;
    const char *keyword;
} BAD_PNG[B_COUNT] = {
    {"b_sig_short.png", AMR_ERR_FORMAT, "truncated PNG (the file ends after 5 bytes, in the signature)"},
    {"b_sig_crlf.png", AMR_ERR_FORMAT, "bad PNG signature (its line-end bytes were changed"},
    {"b_sig_bad.png", AMR_ERR_FORMAT, "bad PNG signature"},
    {"b_ihdr_short.png", AMR_ERR_FORMAT, "truncated PNG (the file ends after 20 bytes, in the IHDR"},
    {"b_first_idat.png", AMR_ERR_FORMAT, "the first chunk is 'IDAT'"},
    {"b_ihdr_len.png", AMR_ERR_FORMAT, "the first chunk is 'IHDR' (12 bytes), expected IHDR (13 bytes)"},
    {"b_ihdr_crc.png", AMR_ERR_FORMAT, "bad PNG: IHDR: CRC error"},
    {"b_idat_crc.png", AMR_ERR_FORMAT, "bad PNG: IDAT: CRC error"},
    {"b_text_crc.png", AMR_ERR_FORMAT, "tEXt: CRC error"},
    {"b_cut_idat.png", AMR_ERR_FORMAT, "truncated PNG (the file ends after"},
    {"b_no_iend.png", AMR_ERR_FORMAT, "truncated PNG"},
    {"b_w0.png", AMR_ERR_FORMAT, "bad PNG header: width is 0"},
    {"b_h0.png", AMR_ERR_FORMAT, "bad PNG header: height is 0"},
    {"b_w_side.png", AMR_ERR_CAPACITY, "width 4097 is too large (the map model's largest side is 4096"},
    {"b_h_side.png", AMR_ERR_CAPACITY, "height 4097 is too large"},
    {"b_huge.png", AMR_ERR_CAPACITY, "width 2147483647 is too large"},
    {"b_over_png.png", AMR_ERR_FORMAT, "width 4294967295 is more than the PNG limit of 2147483647"},
    {"b_depth.png", AMR_ERR_FORMAT, "bad PNG header: Invalid bit depth"},
    {"b_color.png", AMR_ERR_FORMAT, "bad PNG header: Invalid color type"},
    {"b_no_plte.png", AMR_ERR_FORMAT, "bad PNG: "},
    {"b_zlib.png", AMR_ERR_FORMAT, "bad PNG: IDAT: "},
    {"b_few_rows.png", AMR_ERR_FORMAT, "Not enough image data"},
    {"b_no_idat.png", AMR_ERR_FORMAT, "bad PNG: "},
    {"b_limit_empty.png", AMR_ERR_FORMAT, "Not enough image data"},
    {"b_huge_chunk.png", AMR_ERR_FORMAT, "truncated PNG (the file ends after"},
};

/* Builds BAD_PNG[which] into TMP/its name. */
static void write_bad_png(bad_png_t which)
{
    png_stream_t s = {NULL, 0, 0};
    size_t cut = 0; /* 0: the whole stream */
    png_stream_signature(&s);
    switch (which) {
    case B_SIG_SHORT:
        cut = 5;
        break;
    case B_SIG_CRLF: {
        static const unsigned char lf[7] = {0x89, 'P', 'N', 'G', '\n', 0x1a, '\n'};
        s.len = 0;
        png_stream_add(&s, lf, sizeof lf);
        png_ihdr(&s, 4, 3, 8, 0, 0);
        break;
    }
    case B_SIG_BAD:
        s.len = 0;
        png_stream_add(&s, "\x89PNX\r\n\x1a\n", 8);
        png_ihdr(&s, 4, 3, 8, 0, 0);
        break;
    case B_IHDR_SHORT:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        cut = 20;
        break;
    case B_FIRST_IDAT:
        png_idat_gray8(&s, 4, 3, 255, 0);
        png_ihdr(&s, 4, 3, 8, 0, 0);
        break;
    case B_IHDR_LEN: {
        unsigned char d[12] = {0, 0, 0, 4, 0, 0, 0, 3, 8, 0, 0, 0};
        png_chunk(&s, "IHDR", d, sizeof d, 0);
        png_stream_add(&s, "\0\0\0\0\0\0\0\0\0\0\0\0", 12);
        break;
    }
    case B_IHDR_CRC:
        png_ihdr(&s, 4, 3, 8, 0, 0x100u);
        break;
    case B_IDAT_CRC:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_idat_gray8(&s, 4, 3, 255, 1u);
        break;
    case B_TEXT_CRC:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_chunk(&s, "tEXt", "Comment\0map", 11, 0x80000000u);
        png_idat_gray8(&s, 4, 3, 255, 0);
        break;
    case B_CUT_IDAT:
        png_ihdr(&s, 40, 30, 8, 0, 0);
        png_idat_gray8(&s, 40, 30, 255, 0);
        cut = s.len - 6; /* inside the IDAT data */
        break;
    case B_NO_IEND:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_idat_gray8(&s, 4, 3, 255, 0);
        break;
    case B_W0:
        png_ihdr(&s, 0, 3, 8, 0, 0);
        break;
    case B_H0:
        png_ihdr(&s, 4, 0, 8, 0, 0);
        break;
    case B_W_SIDE:
        png_ihdr(&s, 4097, 1, 8, 0, 0);
        png_idat_gray8(&s, 4097, 1, 255, 0);
        break;
    case B_H_SIDE:
        png_ihdr(&s, 4096, 4097, 8, 0, 0);
        break;
    case B_HUGE:
        png_ihdr(&s, 0x7fffffffu, 0x7fffffffu, 8, 0, 0);
        break;
    case B_OVER_PNG:
        png_ihdr(&s, 0xffffffffu, 1, 8, 0, 0);
        break;
    case B_DEPTH:
        png_ihdr(&s, 4, 3, 3, 0, 0);
        break;
    case B_COLOR:
        png_ihdr(&s, 4, 3, 8, 5, 0);
        break;
    case B_NO_PLTE:
        png_ihdr(&s, 4, 3, 8, 3, 0);
        png_idat_gray8(&s, 4, 3, 0, 0);
        break;
    case B_ZLIB:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_chunk(&s, "IDAT", "not zlib data", 13, 0);
        break;
    case B_FEW_ROWS:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_idat_gray8(&s, 4, 2, 255, 0);
        break;
    case B_NO_IDAT:
        png_ihdr(&s, 4, 3, 8, 0, 0);
        break;
    case B_LIMIT_EMPTY:
        png_ihdr(&s, 4096, 4096, 8, 0, 0);
        png_idat_gray8(&s, 4096, 1, 255, 0);
        break;
    case B_HUGE_CHUNK: {
        /* found by fuzz_map_png: libpng 1.6 only warns about a chunk over
         * its user limit and then allocates the stated length */
        unsigned char hdr[8] = {0x7f, 0xff, 0xff, 0xfe, 'i', 'T', 'X', 't'};
        png_ihdr(&s, 4, 3, 8, 0, 0);
        png_stream_add(&s, hdr, sizeof hdr);
        png_stream_add(&s, "Comment\0\0\0\0\0text", 16);
        cut = s.len;
        break;
    }
    case B_COUNT:
    default:
        break;
    }
    if (which != B_NO_IEND && cut == 0) {
        png_iend(&s);
    }
    png_stream_write(BAD_PNG[which].name, &s, cut != 0 ? cut : s.len);
    png_stream_free(&s);
}

START_TEST(test_png_malformed)
{
    char yaml[256];
    write_bad_png((bad_png_t)_i);
    snprintf(yaml, sizeof yaml, "%s.yaml", BAD_PNG[_i].name);
    write_yaml(yaml, BAD_PNG[_i].name, "negate: 0\n");
    load_fail(yaml, BAD_PNG[_i].rc, BAD_PNG[_i].name, BAD_PNG[_i].keyword);
}
END_TEST

START_TEST(test_png_exact_messages)
{
    char path[PATH_LEN];
    char png[PATH_LEN];
    char want[PATH_LEN + 128];
    char msg[PATH_LEN + 256];
    amr_host_map_t m;
    write_bad_png(B_IDAT_CRC);
    write_yaml("exact_crc.yaml", BAD_PNG[B_IDAT_CRC].name, "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_crc.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want, "%s: bad PNG: IDAT: CRC error",
             tmp_path(png, BAD_PNG[B_IDAT_CRC].name));
    ck_assert_str_eq(msg, want);
    write_bad_png(B_HUGE);
    write_yaml("exact_huge.yaml", BAD_PNG[B_HUGE].name, "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_huge.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_CAPACITY);
    snprintf(want, sizeof want,
             "%s: width 2147483647 is too large (the map model's largest side is 4096 cells)",
             tmp_path(png, BAD_PNG[B_HUGE].name));
    ck_assert_str_eq(msg, want);
    /* a two-byte file that starts like a PNG */
    write_bytes("two.png", "\x89P", 2);
    write_yaml("exact_two.yaml", "two.png", "negate: 0\n");
    ck_assert_int_eq(amr_host_map_load(tmp_path(path, "exact_two.yaml"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    snprintf(want, sizeof want,
             "%s: truncated PNG (the file ends after 2 bytes, in the signature)",
             tmp_path(png, "two.png"));
    ck_assert_str_eq(msg, want);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Any map file: MovingAI through the plan path's loader               */

START_TEST(test_load_any_movingai)
{
    /* A .map handed to the entry point --map uses: 1 m cells, origin
     * (0, 0), MovingAI row 0 at the top. */
    char path[PATH_LEN];
    char msg[MSG_LEN];
    amr_host_map_t m;
    static const char grid[] = "type octile\nheight 3\nwidth 4\nmap\n"
                               "@...\n" /* MovingAI y 0 = map row 2 */
                               ".T..\n"
                               "...@\n";
    static const int want[3][4] = {
        {0, 0, 0, 1},
        {0, 1, 0, 0},
        {1, 0, 0, 0},
    };
    write_text("any.map", grid);
    ck_assert_int_eq(amr_host_map_format(tmp_path(path, "any.map")), AMR_HOST_MAP_MOVINGAI);
    memset(msg, 'x', sizeof msg);
    ck_assert_int_eq(amr_host_map_load_any(path, &m, msg, sizeof msg), AMR_OK);
    ck_assert_str_eq(msg, "");
    assert_grid(&m, 4, 3, &want[0][0]);
    ck_assert(m.map.resolution == 1.0f);
    ck_assert(m.map.origin_x == 0.0f && m.map.origin_y == 0.0f);
    ck_assert_str_eq(m.image_path, path);
    amr_host_map_free(&m);

    /* by content: a first line "type octile" (blanks and CRLF allowed),
     * whatever the name */
    static const char *const octile_names[] = {"grid.txt", "grid_crlf", "grid.yaml"};
    static const char *const octile_text[] = {
        "type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...@\n",
        " type\toctile \r\nheight 3\r\nwidth 4\r\nmap\r\n@...\r\n.T..\r\n...@\r\n",
        "type  octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...@",
    };
    for (size_t i = 0; i < 3; ++i) {
        write_text(octile_names[i], octile_text[i]);
        ck_assert_int_eq(amr_host_map_format(tmp_path(path, octile_names[i])),
                         AMR_HOST_MAP_MOVINGAI);
        ck_assert_msg(amr_host_map_load_any(path, &m, msg, sizeof msg) == AMR_OK, "%s: %s",
                      octile_names[i], msg);
        assert_grid(&m, 4, 3, &want[0][0]);
        amr_host_map_free(&m);
    }

    /* everything else is map_server YAML */
    write_grid_p5("any.pgm");
    write_yaml("any.yaml", "any.pgm", "negate: 0\n");
    ck_assert_int_eq(amr_host_map_format(tmp_path(path, "any.yaml")), AMR_HOST_MAP_ROS);
    ck_assert_int_eq(amr_host_map_load_any(path, &m, msg, sizeof msg), AMR_OK);
    assert_grid(&m, 4, 3, &GRID_TRINARY[0][0]);
    ck_assert(m.map.resolution == 0.05f);
    amr_host_map_free(&m);
    static const char *const not_octile[] = {"type octile2\n", "typeoctile\n", "type\n",
                                             "# type octile\n", "type octile x\n", "type: octile\n"};
    for (size_t i = 0; i < sizeof not_octile / sizeof not_octile[0]; ++i) {
        write_text("not_octile.txt", not_octile[i]);
        ck_assert_msg(amr_host_map_format(tmp_path(path, "not_octile.txt")) == AMR_HOST_MAP_ROS,
                      "'%s' taken for MovingAI", not_octile[i]);
    }
    /* a missing file: the YAML loader's message; a missing .map: MovingAI's */
    ck_assert_int_eq(amr_host_map_format(tmp_path(path, "missing.yml")), AMR_HOST_MAP_ROS);
    ck_assert_int_eq(amr_host_map_load_any(path, &m, msg, sizeof msg), AMR_ERR_IO);
    assert_msg("missing.yml", msg, "missing.yml", strerror(ENOENT));
    ck_assert_int_eq(amr_host_map_load_any(tmp_path(path, "missing.map"), &m, msg, sizeof msg),
                     AMR_ERR_IO);
    assert_msg("missing.map", msg, "missing.map", "cannot open");
    ck_assert_int_eq(amr_host_map_format(NULL), AMR_HOST_MAP_ROS);
    ck_assert_int_eq(amr_host_map_load_any(NULL, &m, msg, sizeof msg), AMR_ERR_ARG);
    ck_assert_int_eq(amr_host_map_load_any(path, NULL, msg, sizeof msg), AMR_ERR_ARG);

    /* a bad .map: one line naming the file, the line and the value */
    write_text("bad_any.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
    ck_assert_int_eq(amr_host_map_load_any(tmp_path(path, "bad_any.map"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    assert_msg("bad_any.map", msg, "bad_any.map", "line 6 (row 1): 2 cells, expected 3");
    ck_assert_ptr_null(m.storage);
    write_text("bad_any.txt", "type octile\nheight x\n");
    ck_assert_int_eq(amr_host_map_load_any(tmp_path(path, "bad_any.txt"), &m, msg, sizeof msg),
                     AMR_ERR_FORMAT);
    assert_msg("bad_any.txt", msg, "bad_any.txt", "line 2: field 'height': value 'x'");
}
END_TEST

/* ------------------------------------------------------------------ */
/* amr_sim itself: exit 1 and one line for every bad input             */

static char g_sim_err[4096];

/* Runs amr_sim with args; returns its exit status, stderr in g_sim_err. */
static int run_sim(const char *args)
{
    char cmd[PATH_LEN * 2];
    char err_path[PATH_LEN];
    tmp_path(err_path, "sim_err.txt");
    snprintf(cmd, sizeof cmd, "%s %s >/dev/null 2>%s", AMR_SIM_PATH, args, err_path);
    int st = system(cmd);
    ck_assert_msg(st != -1 && WIFEXITED(st), "amr_sim did not exit normally: %s", args);
    FILE *f = fopen(err_path, "rb");
    ck_assert_ptr_nonnull(f);
    size_t n = fread(g_sim_err, 1, sizeof g_sim_err - 1, f);
    g_sim_err[n] = '\0';
    fclose(f);
    return WEXITSTATUS(st);
}

/* amr_sim plan --map TMP/map: exit 1 and exactly one line
 * "amr_sim: ..." naming `file` and holding `keyword`. */
static void sim_refuses(const char *map, const char *file, const char *keyword)
{
    char args[PATH_LEN + 128];
    char path[PATH_LEN];
    snprintf(args, sizeof args, "plan --map '%s' --start 0.5,0.5 --goal 1.5,1.5",
             tmp_path(path, map));
    ck_assert_int_eq(run_sim(args), 1);
    size_t len = strlen(g_sim_err);
    ck_assert_msg(len > 0 && g_sim_err[len - 1] == '\n' && strchr(g_sim_err, '\n') == g_sim_err + len - 1,
                  "%s: stderr is not one line: '%s'", map, g_sim_err);
    ck_assert_msg(strncmp(g_sim_err, "amr_sim: ", 9) == 0, "%s: '%s'", map, g_sim_err);
    ck_assert_msg(strstr(g_sim_err, file) != NULL, "%s: does not name %s: %s", map, file,
                  g_sim_err);
    ck_assert_msg(strstr(g_sim_err, keyword) != NULL, "%s: lacks '%s': %s", map, keyword,
                  g_sim_err);
}

START_TEST(test_sim_bad_maps)
{
    char yaml[256];
    for (int i = 0; i < B_COUNT; ++i) {
        write_bad_png((bad_png_t)i);
        snprintf(yaml, sizeof yaml, "sim_%s.yaml", BAD_PNG[i].name);
        write_yaml(yaml, BAD_PNG[i].name, "negate: 0\n");
        sim_refuses(yaml, BAD_PNG[i].name, BAD_PNG[i].keyword);
    }
    write_bytes("sim_p16.pgm", BYTES("P5\n4 3\n65535\n\0\0\0\0\0"));
    write_yaml("sim_p16.yaml", "sim_p16.pgm", "negate: 0\n");
    sim_refuses("sim_p16.yaml", "sim_p16.pgm", "got 5 of 24 bytes");
    write_text("sim_p2.pgm", "P2 2 1 65535 0 65536\n");
    write_yaml("sim_p2.yaml", "sim_p2.pgm", "negate: 0\n");
    sim_refuses("sim_p2.yaml", "sim_p2.pgm", "pixel value 65536 at column 1, row 0 exceeds maxval");
    write_text("sim_bad.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
    sim_refuses("sim_bad.map", "sim_bad.map", "line 6 (row 1)");
    write_text("sim_bad_octile.txt", "type octile\nheight 0\n");
    sim_refuses("sim_bad_octile.txt", "sim_bad_octile.txt", "field 'height'");
    /* before the fix: a .map went to the YAML parser */
    write_text("sim_yaml.map", "image: x.pgm\n");
    sim_refuses("sim_yaml.map", "sim_yaml.map", "line 1: expected 'type octile', got 'image: x.pgm'");

    /* run, demo and bench load --map the same way */
    static const char *const commands[] = {"run --lcm-url none", "demo --seeds 1",
                                           "bench --algos astar --seeds 1"};
    char args[PATH_LEN + 128];
    char path[PATH_LEN];
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i) {
        snprintf(args, sizeof args, "%s --map '%s' --start 0.5,0.5 --goal 1.5,1.5", commands[i],
                 tmp_path(path, "sim_b_idat_crc.png.yaml"));
        ck_assert_msg(run_sim(args) == 1, "%s: %s", commands[i], g_sim_err);
        ck_assert_msg(strchr(g_sim_err, '\n') == g_sim_err + strlen(g_sim_err) - 1 &&
                          strstr(g_sim_err, "b_idat_crc.png: bad PNG: IDAT: CRC error") != NULL,
                      "%s: '%s'", commands[i], g_sim_err);
        snprintf(args, sizeof args, "%s --map '%s' --start 0.5,0.5 --goal 1.5,1.5", commands[i],
                 tmp_path(path, "sim_bad.map"));
        ck_assert_msg(run_sim(args) == 1, "%s: %s", commands[i], g_sim_err);
        ck_assert_msg(strstr(g_sim_err, "sim_bad.map: line 6 (row 1)") != NULL, "%s: '%s'",
                      commands[i], g_sim_err);
    }
}
END_TEST

START_TEST(test_sim_plans_on_png_and_movingai)
{
    /* the same 8 x 6 m room three ways: a PNG map_server map at 1 m, a
     * MovingAI .map and a "type octile" file without the extension; a
     * wall at x in [3, 4) from y = 0 to 5 */
    char args[PATH_LEN + 128];
    char path[PATH_LEN];
    uint16_t v[48];
    char mai[256] = "type octile\nheight 6\nwidth 8\nmap\n";
    for (int row = 0; row < 6; ++row) {
        for (int x = 0; x < 8; ++x) {
            bool wall = x == 3 && row >= 1; /* image row 0 = y in [5, 6) */
            v[row * 8 + x] = wall ? 0 : 255;
            strncat(mai, wall ? "@" : ".", 2);
        }
        strncat(mai, "\n", 2);
    }
    png_spec_t s = {8, 6, PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, v, NULL, 0, NULL, 0, NULL};
    png_fixture_write("room.png", &s);
    write_text("room.yaml", "image: room.png\nresolution: 1.0\norigin: [0, 0, 0]\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
    write_text("room.map", mai);
    write_text("room_octile", mai);
    static const char *const maps[] = {"room.yaml", "room.map", "room_octile"};
    for (size_t i = 0; i < 3; ++i) {
        snprintf(args, sizeof args,
                 "plan --map '%s' --start 1.5,1.5 --goal 6.5,1.5 --algo visgraph --clearance 0.2",
                 tmp_path(path, maps[i]));
        ck_assert_msg(run_sim(args) == 0, "%s: %s", maps[i], g_sim_err);
        ck_assert_str_eq(g_sim_err, "");
        /* and the robot drives it */
        snprintf(args, sizeof args,
                 "run --map '%s' --start 1.5,1.5 --goal 6.5,1.5 --clearance 0.2 --lcm-url none",
                 tmp_path(path, maps[i]));
        ck_assert_msg(run_sim(args) == 0, "run %s: %s", maps[i], g_sim_err);
    }
    /* the wall blocks up to y = 5: the start and the goal on either side of
     * it at y > 5 are connected; a start inside the wall is a proved "no
     * path" (exit 2, DESIGN.md 3) */
    snprintf(args, sizeof args, "plan --map '%s' --start 3.5,2.5 --goal 6.5,1.5",
             tmp_path(path, "room.map"));
    ck_assert_int_eq(run_sim(args), 2);
    ck_assert_msg(strstr(g_sim_err, "no path: the start") != NULL, "%s", g_sim_err);
}
END_TEST

/* ------------------------------------------------------------------ */

static Suite *loader_suite(void)
{
    Suite *s = suite_create("loader");

    TCase *valid = tcase_create("valid");
    tcase_add_test(valid, test_p5_grid_cell_by_cell);
    tcase_add_test(valid, test_p2_ascii);
    tcase_add_test(valid, test_larger_map_rows);
    tcase_add_test(valid, test_yaml_styles);
    tcase_add_test(valid, test_image_paths);
    suite_add_tcase(s, valid);

    TCase *occupancy = tcase_create("occupancy");
    tcase_add_test(occupancy, test_negate);
    tcase_add_test(occupancy, test_negate_false_spellings);
    tcase_add_test(occupancy, test_threshold_boundaries);
    tcase_add_test(occupancy, test_unknown_cells_are_occupied);
    tcase_add_test(occupancy, test_mode_raw);
    tcase_add_test(occupancy, test_header_comments);
    tcase_add_test(occupancy, test_maxval_15_scaling);
    suite_add_tcase(s, occupancy);

    TCase *messages = tcase_create("messages");
    tcase_add_test(messages, test_msg_handling);
    tcase_add_test(messages, test_exact_messages);
    tcase_add_test(messages, test_msg_masks_high_bytes);
    suite_add_tcase(s, messages);

    TCase *bad_yaml = tcase_create("malformed_yaml");
    tcase_set_timeout(bad_yaml, 60);
    tcase_add_loop_test(bad_yaml, test_yaml_malformed, 0,
                        (int)(sizeof YAML_CASES / sizeof YAML_CASES[0]));
    tcase_add_test(bad_yaml, test_yaml_io_and_size);
    suite_add_tcase(s, bad_yaml);

    TCase *bad_pgm = tcase_create("malformed_pgm");
    tcase_add_loop_test(bad_pgm, test_pgm_malformed, 0,
                        (int)(sizeof PGM_CASES / sizeof PGM_CASES[0]));
    tcase_add_test(bad_pgm, test_pgm_io);
    suite_add_tcase(s, bad_pgm);

    TCase *pgm16 = tcase_create("pgm16");
    tcase_add_test(pgm16, test_pgm16_full_precision);
    tcase_add_test(pgm16, test_pgm16_other_maxval);
    tcase_add_test(pgm16, test_pgm16_raw);
    suite_add_tcase(s, pgm16);

    TCase *png = tcase_create("png");
    tcase_add_test(png, test_png_gray);
    tcase_add_test(png, test_png_gray16_precision);
    tcase_add_test(png, test_png_alpha_by_hand);
    tcase_add_test(png, test_png_color_types);
    tcase_add_test(png, test_png_palette_and_trns);
    tcase_add_test(png, test_png_geometry);
    tcase_add_test(png, test_png_ancillary_chunks_skipped);
    suite_add_tcase(s, png);

    TCase *bad_png = tcase_create("malformed_png");
    tcase_add_loop_test(bad_png, test_png_malformed, 0, B_COUNT);
    tcase_add_test(bad_png, test_png_exact_messages);
    suite_add_tcase(s, bad_png);

    TCase *any = tcase_create("any_map");
    tcase_add_test(any, test_load_any_movingai);
    suite_add_tcase(s, any);

    TCase *sim = tcase_create("amr_sim");
    tcase_add_test(sim, test_sim_bad_maps);
    tcase_add_test(sim, test_sim_plans_on_png_and_movingai);
    tcase_set_timeout(sim, 120);
    suite_add_tcase(s, sim);

    return s;
}

int main(void)
{
    return run_suite(loader_suite());
}
