/* The default planner's completeness and its stages (issue 14).
 *
 * References: grid A* over the resolution graph (amr_astar_plan with corner
 * cutting, every edge an exact segment check) says whether a path through
 * the map's free cells exists; the default planner must agree, in the
 * firmware's fixed memory (coarse lattice, then the flood) and with host
 * workspaces (full-resolution seeds), and must prove "no path" exactly where
 * A* finds none. Every path it reports is checked by the brute-force
 * double-precision reference of ref_geom.h. The corridor stage is checked
 * against the full visibility graph (L*), the arc merge against the
 * analytic tangent corner. */
#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/baselines.h"
#include "amr/collide.h"
#include "amr/flood.h"
#include "amr/planner.h"
#include "amr/refine.h"
#include "amr_check.h"
#include "plan_request.h"
#include "check_loop.h"
#include "map_load.h"
#include "ref_geom.h"
#include "test_rand.h"

#define SIDE 200
/* The flood's built-in memory (amr/flood.h) holds a square map of side s
 * when its rows, padded to 32-bit words, fit AMR_FLOOD_MAX_CELLS: 200 with
 * the default 256 x 256, less in a small configuration. The random maps of
 * the firmware-memory checks stay within it. */
#define FLOOD_FITS(s) (((unsigned)(s) + 31u) / 32u * 32u * (unsigned)(s) <= AMR_FLOOD_MAX_CELLS)
#define FLOOD_SIDE                                                                                 \
    (FLOOD_FITS(SIDE) ? SIDE : FLOOD_FITS(160) ? 160 : FLOOD_FITS(128) ? 128 : FLOOD_FITS(96) ? 96 \
                                                                                           : 64)
static uint8_t g_buf[AMR_MAP_BYTES(SIDE, SIDE)];
static amr_planner_t g_pl;
static amr_grid_ws_t g_grid, g_ref;
static amr_visgraph_ws_t g_vis, g_corr;
static amr_flood_t g_flood;
#define CAP 65536u
static float *g_path;
static float *g_pa, *g_pb, *g_ps;

/* Host memory for the planner (as amr_sim's planners.c gives it), a
 * separate grid workspace for the reference, a visibility graph for L*. */
static void workspaces_init(void)
{
    const uint32_t cells = SIDE * SIDE, nodes = 1u << 17;
    size_t gb = amr_grid_ws_bytes(cells), vb = amr_visgraph_ws_bytes(nodes);
    void *g1 = malloc(gb), *g2 = malloc(gb), *v1 = malloc(vb), *v2 = malloc(vb);
    g_path = malloc(sizeof(float) * 2u * CAP);
    g_pa = malloc(sizeof(float) * 2u * CAP);
    g_pb = malloc(sizeof(float) * 2u * CAP);
    g_ps = malloc(sizeof(float) * CAP);
    if (g1 == NULL || g2 == NULL || v1 == NULL || v2 == NULL || g_path == NULL || g_pa == NULL ||
        g_pb == NULL || g_ps == NULL || amr_grid_ws_init(&g_grid, g1, gb, cells) != AMR_OK ||
        amr_grid_ws_init(&g_ref, g2, gb, cells) != AMR_OK ||
        amr_visgraph_ws_init(&g_vis, v1, vb, nodes) != AMR_OK ||
        amr_visgraph_ws_init(&g_corr, v2, vb, nodes) != AMR_OK) {
        abort();
    }
}

static void use_host_memory(bool host)
{
    amr_planner_ext_t ext;
    memset(&ext, 0, sizeof ext);
    if (host) {
        ext.grid = &g_grid;
        ext.corridor = &g_corr;
        ext.path_a = g_pa;
        ext.path_b = g_pb;
        ext.steps = g_ps;
        ext.path_cap = CAP;
    }
    ck_assert_int_eq(amr_planner_attach(&g_pl, host ? &ext : NULL), AMR_OK);
}


/* Walls across the map with doors of 1 .. 4 cells, and some blocks: the
 * narrow doors are what a coarse lattice loses. */
static void wall_map(amr_map_t *m, int w, int h, float res)
{
    ck_assert_int_eq(amr_map_init(m, (uint16_t)w, (uint16_t)h, res, 0.0f, 0.0f, g_buf, sizeof g_buf),
                     AMR_OK);
    int walls = 3 + irand(4);
    for (int k = 0; k < walls; ++k) {
        bool vertical = irand(2) == 0;
        int at = 5 + irand((vertical ? w : h) - 10), thick = 1 + irand(2);
        int len = vertical ? h : w;
        int doors = 1 + irand(3);
        int door_at[3], door_w[3];
        for (int d = 0; d < doors; ++d) {
            door_at[d] = irand(len - 4);
            door_w[d] = 1 + irand(4);
        }
        for (int i = 0; i < len; ++i) {
            bool open = false;
            for (int d = 0; d < doors; ++d) open = open || (i >= door_at[d] && i < door_at[d] + door_w[d]);
            if (irand(20) == 0) open = false; /* a door sometimes half shut */
            for (int t = 0; t < thick && !open; ++t) {
                if (vertical) amr_map_set(m, at + t, i, true);
                else amr_map_set(m, i, at + t, true);
            }
        }
    }
    for (int k = 0; k < 12; ++k) {
        int x = irand(w), y = irand(h), bw = 1 + irand(6), bh = 1 + irand(6);
        for (int cy = y; cy < y + bh && cy < h; ++cy)
            for (int cx = x; cx < x + bw && cx < w; ++cx) amr_map_set(m, cx, cy, true);
    }
}

static bool random_free(const amr_map_t *m, float c, float *x, float *y)
{
    for (int t = 0; t < 200; ++t) {
        *x = (float)(urand() * amr_map_width_m(m));
        *y = (float)(urand() * amr_map_height_m(m));
        if (amr_point_free(m, *x, *y, c)) return true;
    }
    return false;
}

/* The reference checks of a reported path (clearance by the brute-force
 * reference; at c = 0 no crossing of the obstacle union). */
static void check_path(loop_check_t *lc, const amr_map_t *m, float c, const float *xy, uint32_t n,
                       const char *who)
{
    double clr = ref_polyline_clearance(m, xy, n);
    if (c > 0.0f) {
        LOOP_CHECK(lc, clr >= c - 1e-5, "%s: clearance %.8f < %.8f", who, clr, (double)c);
    } else {
        for (uint32_t i = 0; i + 1 < n; ++i) {
            double d = ref_union_depth(m, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]);
            LOOP_CHECK(lc, d <= 1e-5, "%s: segment %u crosses an obstacle by %.8f", who, i, d);
        }
    }
}

static amr_problem_t problem(const amr_map_t *m, float sx, float sy, float gx, float gy, float c)
{
    amr_problem_t p;
    memset(&p, 0, sizeof p);
    p.map = m;
    p.start[0] = sx;
    p.start[1] = sy;
    p.goal[0] = gx;
    p.goal[1] = gy;
    p.clearance = c;
    return p;
}

/* The default planner finds a path exactly where grid A* does (both
 * memories), proves "not connected" exactly where A* finds none, never
 * reports a colliding path, never a longer one than its seed, and with host
 * memory never a longer one than A*'s. In the firmware's memory the flood
 * must have rescued some queries the lattice lost: without the fallback
 * this test fails. */
START_TEST(planner_complete_against_grid_astar)
{
    const float cs[] = {0.0f, 0.02f, 0.05f, 0.07f};
    int found = 0, none = 0, flood_rescues = 0, runs = 0;
    loop_check_t lc = LOOP_CHECK_INIT;
    useed(14);
    for (int map_i = 0; map_i < 24; ++map_i) {
        amr_map_t m;
        int side = map_i % 2 ? FLOOD_SIDE : 100;
        wall_map(&m, side, side, 0.05f);
        for (int pair = 0; pair < 5; ++pair) {
            float c = cs[(map_i + pair) % 4], sx, sy, gx, gy;
            if (!random_free(&m, c, &sx, &sy) || !random_free(&m, c, &gx, &gy)) continue;
            amr_problem_t p = problem(&m, sx, sy, gx, gy, c);
            uint32_t n = 0, work = 0;
            amr_err_t ref = amr_astar_plan(&g_ref, &p, false, true, g_path, CAP, &n, &work);
            float astar_len = ref == AMR_OK ? g_ref.length : INFINITY;
            LOOP_CHECK(&lc, ref == AMR_OK || ref == AMR_ERR_NO_PATH, "map %d pair %d: A* %d", map_i,
                       pair, (int)ref);
            for (int host = 0; host < 2; ++host) {
                use_host_memory(host);
                amr_plan_request_t r = plan_request(&m, sx, sy, gx, gy, c);
                amr_plan_result_t out;
                amr_err_t err = amr_plan(&g_pl, &r, NULL, 0, &out);
                ++runs;
                char who[64];
                snprintf(who, sizeof who, "map %d pair %d c %.2f %s", map_i, pair, (double)c,
                         host ? "host" : "firmware");
                if (ref == AMR_OK) {
                    LOOP_CHECK(&lc, err == AMR_OK && out.success, "%s: A* found a path, the planner %d",
                               who, (int)err);
                    if (err != AMR_OK) continue;
                    ++found;
                    check_path(&lc, &m, c, out.path, out.n_points, who);
                    LOOP_CHECK(&lc, out.length <= out.seed_length * (1.0f + 1e-6f) + 1e-6f,
                               "%s: %.6f longer than its seed %.6f", who, (double)out.length,
                               (double)out.seed_length);
                    if (host) {
                        LOOP_CHECK(&lc, out.length <= astar_len * (1.0f + 1e-6f) + 1e-6f,
                                   "%s: %.6f longer than A* %.6f", who, (double)out.length,
                                   (double)astar_len);
                        LOOP_CHECK(&lc, out.seed_kind == AMR_SEED_GRID || out.seed_kind == AMR_SEED_LINE,
                                   "%s: seed %d", who, (int)out.seed_kind);
                    } else if (out.seed_kind == AMR_SEED_FLOOD) {
                        ++flood_rescues;
                    }
                } else {
                    ++none;
                    LOOP_CHECK(&lc, err == AMR_ERR_NO_PATH && out.proof == AMR_PROOF_NOT_CONNECTED,
                               "%s: A* found none, the planner %d proof %d", who, (int)err,
                               (int)out.proof);
                }
            }
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_int_gt(found, 100);
    ck_assert_int_gt(none, 4);
    ck_assert_int_gt(flood_rescues, 0);
    ck_assert_int_gt(runs, 200);
}
END_TEST

/* The flood's reachability is grid A*'s, and its paths are free: the same
 * random maps, the flood alone. */
START_TEST(flood_matches_grid_astar)
{
    const float cs[] = {0.0f, 0.03f, 0.05f, 0.1f};
    loop_check_t lc = LOOP_CHECK_INIT;
    int both = 0;
    useed(33);
    for (int map_i = 0; map_i < 16; ++map_i) {
        amr_map_t m;
        /* odd sizes too: rows padded to words, the transposed layout */
        int w = 40 + irand(FLOOD_SIDE - 40), h = 40 + irand(FLOOD_SIDE - 40);
        wall_map(&m, w, h, 0.05f);
        for (int pair = 0; pair < 6; ++pair) {
            float c = cs[(map_i + pair) % 4], sx, sy, gx, gy;
            if (!random_free(&m, c, &sx, &sy) || !random_free(&m, c, &gx, &gy)) continue;
            amr_problem_t p = problem(&m, sx, sy, gx, gy, c);
            uint32_t n = 0, work = 0;
            amr_err_t ref = amr_astar_plan(&g_ref, &p, false, true, g_path, CAP, &n, &work);
            amr_err_t err = amr_flood_plan(&g_flood, &p, g_path, CAP, &n);
            LOOP_INT(&lc, err, ==, ref, "map %d (%dx%d) pair %d c %.2f", map_i, w, h, pair, (double)c);
            if (err == AMR_OK) {
                ++both;
                char who[48];
                snprintf(who, sizeof who, "flood map %d pair %d", map_i, pair);
                check_path(&lc, &m, c, g_path, n, who);
                LOOP_CHECK(&lc, g_path[0] == sx && g_path[1] == sy && g_path[2 * n - 2] == gx &&
                                    g_path[2 * n - 1] == gy, "%s: ends moved", who);
            }
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_int_gt(both, 40);
}
END_TEST

/* Grid A* and Lazy Theta* with their node and edge tests from the bit
 * planes (use_planes) search the same graph as with a point or segment
 * check each: the same answer and the same path, bit for bit, whether the
 * planes are built before the first test (planes_after 1) or in the middle
 * of the search, once its exact tests are due to pay for them (the
 * default). */
START_TEST(planes_give_the_same_searches)
{
    const float cs[] = {0.02f, 0.05f, 0.07f, 0.1f};
    loop_check_t lc = LOOP_CHECK_INIT;
    int compared = 0, built_first = 0, built_midway = 0;
    static float other[2 * 8192];
    useed(71);
    for (int map_i = 0; map_i < 12; ++map_i) {
        amr_map_t m;
        int w = 40 + irand(160), h = 40 + irand(160);
        wall_map(&m, w, h, 0.05f);
        for (int pair = 0; pair < 5; ++pair) {
            float c = cs[(map_i + pair) % 4], sx, sy, gx, gy;
            if (!random_free(&m, c, &sx, &sy) || !random_free(&m, c, &gx, &gy)) continue;
            amr_problem_t p = problem(&m, sx, sy, gx, gy, c);
            for (int lazy = 0; lazy < 2; ++lazy) {
                uint32_t n0 = 0, n1 = 0, work = 0;
                g_ref.use_planes = false;
                amr_err_t e0 = lazy ? amr_lazy_theta_plan(&g_ref, &p, other, 8192, &n0, &work)
                                    : amr_astar_plan(&g_ref, &p, false, true, other, 8192, &n0, &work);
                for (int when = 0; when < 2; ++when) {
                    g_ref.use_planes = true;
                    g_ref.planes_after = when == 0 ? 1u : 0u;
                    amr_err_t e1 = lazy ? amr_lazy_theta_plan(&g_ref, &p, g_path, 8192, &n1, &work)
                                        : amr_astar_plan(&g_ref, &p, false, true, g_path, 8192, &n1, &work);
                    built_first += when == 0 && g_ref.planes_built;
                    built_midway += when == 1 && g_ref.planes_built;
                    g_ref.use_planes = false;
                    g_ref.planes_after = 0;
                    LOOP_INT(&lc, e1, ==, e0, "map %d pair %d c %.2f lazy %d when %d", map_i, pair,
                             (double)c, lazy, when);
                    LOOP_UINT(&lc, n1, ==, n0, "map %d pair %d c %.2f lazy %d when %d", map_i, pair,
                              (double)c, lazy, when);
                    if (e0 == AMR_OK && n0 == n1) {
                        LOOP_CHECK(&lc, memcmp(other, g_path, sizeof(float) * 2u * n0) == 0,
                                   "map %d pair %d c %.2f lazy %d when %d: paths differ", map_i, pair,
                                   (double)c, lazy, when);
                        ++compared;
                    }
                }
            }
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_int_gt(compared, 80);
    ck_assert_int_gt(built_first, 40); /* every search with planes from the start */
    ck_assert_int_gt(built_midway, 5);  /* and some that built them on the way */
}
END_TEST

/* The fixture the target tests plan on (maps/fallback_maze.yaml, one-cell
 * corridors): in the firmware's memory the lattice loses the corridor and
 * the flood finds the path; the walled-off part is proved not connected; a
 * long path exceeds the built-in path memory, an error naming the numbers. */
START_TEST(fallback_maze_fixture)
{
    amr_host_map_t hm;
    char msg[256];
    ck_assert_int_eq(amr_host_map_load(AMR_SOURCE_DIR "/maps/fallback_maze.yaml", &hm, msg, sizeof msg),
                     AMR_OK);
    use_host_memory(false);
    amr_plan_request_t r = plan_request(&hm.map, 0.15f, 6.15f, 1.15f, 4.15f, 0.0f);
    amr_plan_result_t out;
    loop_check_t lc = LOOP_CHECK_INIT;
    /* the flood's path through the maze takes 126 points: a built-in path
     * memory of fewer (a small configuration) says so instead */
    if (AMR_PLAN_MAX_POINTS >= 126u) {
        ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_OK);
        ck_assert_int_eq(out.seed_kind, AMR_SEED_FLOOD);
        check_path(&lc, &hm.map, 0.0f, out.path, out.n_points, "maze");
        LOOP_ASSERT(&lc);
    } else {
        ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_CAPACITY);
        ck_assert_int_eq(out.cap_kind, AMR_CAP_PATH_POINTS);
        ck_assert_uint_eq(out.cap_limit, AMR_PLAN_MAX_POINTS);
    }
    r.goal[0] = 2.15f;
    r.goal[1] = 3.15f;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_NO_PATH);
    ck_assert_int_eq(out.proof, AMR_PROOF_NOT_CONNECTED);
    r.goal[0] = 6.15f;
    r.goal[1] = 0.15f;
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_CAPACITY);
    ck_assert_int_eq(out.cap_kind, AMR_CAP_PATH_POINTS);
    ck_assert_uint_eq(out.cap_limit, AMR_PLAN_MAX_POINTS);
    ck_assert_uint_gt(out.cap_need, AMR_PLAN_MAX_POINTS);
    /* the same with host memory: full resolution, room for the long path */
    use_host_memory(true);
    ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_OK);
    check_path(&lc, &hm.map, 0.0f, out.path, out.n_points, "maze, host memory");
    LOOP_ASSERT(&lc);
    amr_host_map_free(&hm);
}
END_TEST

/* Blocked endpoints are proofs too, saying which. */
START_TEST(blocked_endpoints_are_proofs)
{
    amr_map_t m;
    ck_assert_int_eq(amr_map_init(&m, 40, 40, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
    for (int cy = 10; cy < 30; ++cy) amr_map_set(&m, 20, cy, true);
    for (int host = 0; host < 2; ++host) {
        use_host_memory(host);
        amr_plan_request_t r = plan_request(&m, 2.0f, 2.0f, 2.05f, 2.0f, 0.1f); /* goal 0.05 from the wall */
        r.goal[0] = 1.95f;
        r.goal[1] = 1.5f;
        r.start[0] = 2.03f; /* 0.03 m from the wall at x = 2.0 .. 2.1 */
        amr_plan_result_t out;
        ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_BLOCKED);
        ck_assert_int_eq(out.proof, AMR_PROOF_START_BLOCKED);
        r.start[0] = 0.5f;
        r.start[1] = 0.5f;
        r.goal[0] = 2.15f;
        r.goal[1] = 2.0f;
        ck_assert_int_eq(amr_plan(&g_pl, &r, NULL, 0, &out), AMR_ERR_BLOCKED);
        ck_assert_int_eq(out.proof, AMR_PROOF_GOAL_BLOCKED);
    }
}
END_TEST

/* The corridor stage: with a band over the whole map it is the full
 * visibility graph (L*, c = 0 and c > 0); with any band, never shorter
 * than L* and every path free. */
START_TEST(corridor_against_full_visgraph)
{
    loop_check_t lc = LOOP_CHECK_INIT;
    int compared = 0;
    useed(5);
    for (int map_i = 0; map_i < 10; ++map_i) {
        amr_map_t m;
        wall_map(&m, 80, 80, 0.05f);
        for (int pair = 0; pair < 4; ++pair) {
            float c = pair % 2 ? 0.04f : 0.0f, sx, sy, gx, gy;
            if (!random_free(&m, c, &sx, &sy) || !random_free(&m, c, &gx, &gy)) continue;
            amr_problem_t p = problem(&m, sx, sy, gx, gy, c);
            uint32_t n = 0, work = 0;
            if (amr_visgraph_plan(&g_vis, &p, g_path, CAP, &n, &work) != AMR_OK) continue;
            double lstar = g_vis.length;
            /* a seed: the grid A* path */
            static float seed[2 * 8192];
            uint32_t ns = 0;
            if (amr_astar_plan(&g_ref, &p, false, true, seed, 8192, &ns, &work) != AMR_OK) continue;
            amr_polyline_t sp = {seed, ns};
            uint32_t nc = 0;
            amr_err_t e = amr_visgraph_plan_corridor(&g_corr, &p, AMR_VISGRAPH_ARC_PIECES, &sp, 1, 10.0f,
                                                     g_path, CAP, &nc, &work);
            LOOP_INT(&lc, e, ==, AMR_OK, "map %d pair %d: whole-map corridor", map_i, pair);
            LOOP_CHECK(&lc, fabs(g_corr.length - lstar) <= 1e-5 * (1.0 + lstar),
                       "map %d pair %d c %.2f: whole-map corridor %.7f, L* %.7f", map_i, pair,
                       (double)c, (double)g_corr.length, lstar);
            e = amr_visgraph_plan_corridor(&g_corr, &p, AMR_VISGRAPH_ARC_PIECES, &sp, 1, 0.15f, g_path,
                                           CAP, &nc, &work);
            if (e == AMR_OK) {
                LOOP_CHECK(&lc, g_corr.length >= lstar - 1e-5 * (1.0 + lstar),
                           "map %d pair %d: corridor %.7f below L* %.7f", map_i, pair,
                           (double)g_corr.length, lstar);
                check_path(&lc, &m, c, g_path, nc, "corridor");
            }
            ++compared;
        }
    }
    LOOP_ASSERT(&lc);
    ck_assert_int_gt(compared, 15);
}
END_TEST

/* amr_path_merge_bends: the polygon round a corner's clearance arc
 * becomes the one vertex where its outer segments' lines meet (the
 * analytic tangent corner), free by the reference; an S-bend (turns of
 * both signs) and long segments stay. */
START_TEST(merge_bends_makes_the_tangent_corner)
{
    amr_map_t m;
    ck_assert_int_eq(amr_map_init(&m, 60, 60, 0.1f, 0.0f, 0.0f, g_buf, sizeof g_buf), AMR_OK);
    for (int cy = 0; cy < 30; ++cy)
        for (int cx = 25; cx < 35; ++cx) amr_map_set(&m, cx, cy, true);
    amr_problem_t p;
    memset(&p, 0, sizeof p);
    p.map = &m;
    p.clearance = 0.15f;
    /* the path over the block's top corners at (2.5, 3.0) and (3.5, 3.0):
     * up to a polygon of 8 pieces round (2.5, 3.0), across, down */
    float xy[64];
    uint32_t n = 0;
    xy[n * 2] = 1.0f; xy[n * 2 + 1] = 1.0f; ++n;
    const double R = 0.15 / cos(M_PI / 32.0) + 1e-4, th0 = M_PI; /* quarter from 180 to 90 deg */
    for (int k = 0; k < 8; ++k) {
        double psi = th0 - (k + 0.5) * (M_PI / 2.0) / 8.0;
        xy[n * 2] = (float)(2.5 + R * cos(psi));
        xy[n * 2 + 1] = (float)(3.0 + R * sin(psi));
        ++n;
    }
    xy[n * 2] = 5.0f; xy[n * 2 + 1] = (float)(3.0 + R); ++n;
    ck_assert(amr_polyline_free(&m, xy, n, p.clearance));
    p.start[0] = xy[0];
    p.start[1] = xy[1];
    p.goal[0] = xy[2 * n - 2];
    p.goal[1] = xy[2 * n - 1];
    float before = amr_polyline_length(xy, n);
    uint32_t k = amr_path_merge_bends(&p, xy, n, 0.25f);
    ck_assert_uint_lt(k, n);
    ck_assert(amr_polyline_free(&m, xy, k, p.clearance));
    loop_check_t lc = LOOP_CHECK_INIT;
    check_path(&lc, &m, p.clearance, xy, k, "merged");
    LOOP_ASSERT(&lc);
    ck_assert_float_ge(amr_polyline_length(xy, k), before - 1e-5f);
    ck_assert_float_eq(xy[0], 1.0f);
    ck_assert_float_eq(xy[2 * k - 2], 5.0f);
    /* an S-bend of long segments stays as it is */
    float s[] = {0.5f, 5.0f, 1.0f, 5.5f, 1.5f, 5.0f, 2.0f, 5.5f};
    ck_assert_uint_eq(amr_path_merge_bends(&p, s, 4, 0.25f), 4);
}
END_TEST

static Suite *complete_suite(void)
{
    workspaces_init();
    Suite *s = suite_create("complete");
    TCase *t = tcase_create("complete");
    tcase_set_timeout(t, 240);
    tcase_add_test(t, planner_complete_against_grid_astar);
    tcase_add_test(t, flood_matches_grid_astar);
    tcase_add_test(t, planes_give_the_same_searches);
    tcase_add_test(t, fallback_maze_fixture);
    tcase_add_test(t, blocked_endpoints_are_proofs);
    tcase_add_test(t, corridor_against_full_visgraph);
    tcase_add_test(t, merge_bends_makes_the_tangent_corner);
    suite_add_tcase(s, t);
    return s;
}

AMR_CHECK_MAIN(complete_suite)
