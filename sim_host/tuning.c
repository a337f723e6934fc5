#include "tuning.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "ranges.h"

typedef enum {
    T_FLOAT,   /* a float field in [lo, hi] (lo_open: (lo, hi]) */
    T_UNIFORM, /* "uniform" (stored -1) or a float field in [lo, hi] */
    T_SCALE,   /* "range" (stored 0) or a float field in (lo, hi] */
    T_WALLS,   /* stop | clamp | none */
    T_FORM,    /* printed | corrected: a bit of .printed */
    T_K,       /* the waypoints K, 1 .. AMR_MAX_WAYPOINTS */
    T_EQ5      /* printed | corrected: the plant (run only) */
} kind_t;

typedef struct {
    const char *name, *value; /* value: what --help shows after '=' */
    kind_t kind;
    size_t off;               /* the field of amr_tuning_t (T_FLOAT .. T_WALLS) */
    uint8_t bit;              /* T_FORM */
    float lo, hi;
    bool lo_open;
    const char *meaning, *paper, *ours;
} set_def_t;

#define F(m) offsetof(amr_tuning_t, m)

static const set_def_t k_defs[] = {
    {"vmax", "F", T_FLOAT, F(vmax), 0, 0.0f, 1.0f, false,
     "velocity clamp: |v| <= F x bound range per coordinate,\n"
     "                      [0, 1]; 0: none",
     "0 (Eq. 14 has none)", "0.2"},
    {"walls", "W", T_WALLS, F(walls), 0, 0, 0, false,
     "a coordinate leaving the map (shrunk by c): stop = to\n"
     "                      the bound, its velocity zeroed; clamp = to the bound;\n"
     "                      none = free (a waypoint outside is penalised as colliding)",
     "none (silent; Eq. 14 has no bounds)", "stop"},
    {"alpha", "F", T_FLOAT, F(alpha), 0, 0.0f, 1.0f, false,
     "randomisation of Eqs. 18, 21, [0, 1]", "0.5 (Table 2)", "0.5"},
    {"alpha_final", "F", T_FLOAT, F(alpha_final), 0, 0.0f, 1.0f, true,
     "alpha at T_max over alpha (geometric decay), (0, 1];\n"
     "                      1: constant",
     "1 (Table 2: constant)", "1.111e-4 (Yang: 1e-4/0.9)"},
    {"alpha_scale", "S", T_SCALE, F(alpha_scale), 0, 0.0f, 100.0f, true,
     "metres per unit of alpha x eps, (0, 100], or range: the\n"
     "                      coordinate's bound range",
     "0.01 (silent: the paper's centimetres)", "range"},
    {"r1", "R", T_UNIFORM, F(r1), 0, 0.0f, 1.0f, false,
     "r1 of Eq. 13: uniform (per coordinate, each step) or\n"
     "                      fixed in [0, 1]",
     "uniform (Table 1; the text says 0.9)", "uniform"},
    {"r2", "R", T_UNIFORM, F(r2), 0, 0.0f, 1.0f, false, "r2 of Eq. 13, as r1",
     "uniform (Table 1; the text says 0.9)", "uniform"},
    {"penalty_segment", "F", T_FLOAT, F(penalty.segment), 0, 0.0f, (float)HOST_WEIGHT_MAX, false,
     "penalty per colliding segment, in (map width + height),\n"
     "                      [0, " HOST_STR(HOST_WEIGHT_MAX) "]",
     "1 (silent: Eq. 6 alone)", "1"},
    {"penalty_cell", "F", T_FLOAT, F(penalty.cell), 0, 0.0f, (float)HOST_WEIGHT_MAX, false,
     "penalty per occupied cell within c, in resolutions,\n"
     "                      [0, " HOST_STR(HOST_WEIGHT_MAX) "]",
     "1 (silent)", "1"},
    {"K", "N", T_K, 0, 0, 0, 0, false, "intermediate waypoints (as --waypoints)",
     "6 (silent)", "from the seed path"},
    {"eq7", "FORM", T_FORM, 0, AMR_PRINTED_EQ7, 0, 0, false,
     "printed: Z(k+1) = mu Z(k) (1 - Z(0)); corrected: the\n"
     "                      logistic map mu Z(k) (1 - Z(k))",
     "corrected (DESIGN.md 5)", "corrected"},
    {"eq18", "FORM", T_FORM, 0, AMR_PRINTED_EQ18, 0, 0, false,
     "printed: beta (x_i - x_j); corrected: toward the\n"
     "                      brighter j, beta (x_j - x_i)",
     "corrected (DESIGN.md 5)", "corrected"},
    {"eq21", "FORM", T_FORM, 0, AMR_PRINTED_EQ21, 0, 0, false,
     "printed: x(t+1) = W x(t) + ...; corrected: the velocity\n"
     "                      form v = W v + ...; x += v",
     "corrected (DESIGN.md 5)", "corrected"},
    {"eq5", "FORM", T_EQ5, 0, 0, 0, 0, false,
     "run: the plant's heading, printed: (v_l - v_r) Ts / L",
     "corrected (DESIGN.md 5)", "corrected"},
};
#define N_DEFS (sizeof k_defs / sizeof k_defs[0])

static float *float_at(amr_tuning_t *t, size_t off)
{
    return (float *)(void *)((char *)t + off);
}

static bool word(const char *v, const char *a, const char *b, bool *is_a)
{
    *is_a = strcmp(v, a) == 0;
    return *is_a || strcmp(v, b) == 0;
}

/* The value v of the name d (opt: "--set NAME") into s. */
static bool read_one(host_set_t *s, const set_def_t *d, const char *opt, const char *v,
                     char *msg, size_t len)
{
    bool a = false;
    uint32_t u = 0;
    switch (d->kind) {
    case T_UNIFORM:
    case T_SCALE:
        if (strcmp(v, d->kind == T_UNIFORM ? "uniform" : "range") == 0) {
            *float_at(&s->given, d->off) = d->kind == T_UNIFORM ? -1.0f : 0.0f;
            return true;
        }
        /* fall through */
    case T_FLOAT: {
        float *f = float_at(&s->given, d->off);
        if (!cli_float(opt, v, f, msg, len)) {
            return false;
        }
        if (d->lo_open ? !(*f > d->lo && *f <= d->hi) : !(*f >= d->lo && *f <= d->hi)) {
            snprintf(msg, len, "%s: '%s' is not %s in %s%g, %g]", opt, v,
                     d->kind == T_FLOAT ? "a number" : d->kind == T_SCALE ? "range or a number" : "uniform or a number",
                     d->lo_open ? "(" : "[", (double)d->lo, (double)d->hi);
            return false;
        }
        return true;
    }
    case T_WALLS:
        if (strcmp(v, "clamp") == 0 || word(v, "stop", "none", &a)) {
            s->given.walls = (uint8_t)(strcmp(v, "clamp") == 0 ? AMR_WALLS_CLAMP
                                       : a                    ? AMR_WALLS_STOP
                                                              : AMR_WALLS_NONE);
            return true;
        }
        snprintf(msg, len, "%s: unknown value '%s' (stop, clamp, none)", opt, v);
        return false;
    case T_FORM:
    case T_EQ5:
        if (!word(v, "printed", "corrected", &a)) {
            snprintf(msg, len, "%s: unknown value '%s' (printed, corrected)", opt, v);
            return false;
        }
        if (d->kind == T_EQ5) {
            s->eq5_printed = a;
        } else {
            s->given.printed = (uint8_t)(a ? s->given.printed | d->bit : s->given.printed & ~d->bit);
        }
        return true;
    case T_K:
        if (!cli_uint(opt, v, 1, AMR_MAX_WAYPOINTS, &u, msg, len)) {
            return false;
        }
        s->waypoints = (uint16_t)u;
        return true;
    }
    return false;
}

/* One NAME=VALUE item (n characters at item) of the option opt. */
static bool parse_item(host_set_t *s, const char *opt, const char *item, size_t n, bool run_cmd,
                       char *msg, size_t len)
{
    char buf[128];
    if (n >= sizeof buf || memchr(item, '=', n) == NULL || item[0] == '=') {
        snprintf(msg, len, "%s: '%.*s' is not NAME=VALUE (see --help)", opt, (int)(n < 64 ? n : 64), item);
        return false;
    }
    memcpy(buf, item, n);
    buf[n] = '\0';
    char *eq = strchr(buf, '=');
    *eq = '\0';
    unsigned i = 0;
    while (i < N_DEFS && strcmp(buf, k_defs[i].name) != 0) {
        ++i;
    }
    if (i == N_DEFS) {
        char names[256] = "";
        for (unsigned j = 0; j < N_DEFS; ++j) {
            strcat(strcat(names, j ? ", " : ""), k_defs[j].name);
        }
        snprintf(msg, len, "%s: unknown name '%s' in '%s=%s' (%s)", opt, buf, buf, eq + 1, names);
        return false;
    }
    char what[160];
    snprintf(what, sizeof what, "%s %s", opt, buf);
    if (k_defs[i].kind == T_EQ5 && !run_cmd) {
        snprintf(msg, len, "%s: '%s': Eq. 5 is the plant's, a name of run only", what, eq + 1);
        return false;
    }
    if (s->mask & (1u << i)) {
        snprintf(msg, len, "%s: given twice (again as '%s')", what, eq + 1);
        return false;
    }
    s->mask |= 1u << i;
    return read_one(s, &k_defs[i], what, eq + 1, msg, len);
}

bool host_set_parse(host_set_t *s, const char *opt, const char *v, bool run_cmd, char *msg,
                    size_t len)
{
    if (*v == '\0') {
        snprintf(msg, len, "%s: empty (NAME=VALUE[,NAME=VALUE...], see --help)", opt);
        return false;
    }
    for (const char *p = v;;) {
        size_t n = strcspn(p, ",");
        if (!parse_item(s, opt, p, n, run_cmd, msg, len)) {
            return false;
        }
        if (p[n] == '\0') {
            break;
        }
        p += n + 1;
    }
    size_t used = strlen(s->text);
    if (used + (used > 0) + strlen(v) >= sizeof s->text) {
        snprintf(msg, len, "%s: longer than %u characters in all", opt, (unsigned)sizeof s->text - 1u);
        return false;
    }
    if (used > 0) {
        s->text[used++] = ',';
    }
    memcpy(s->text + used, v, strlen(v) + 1u); /* fits: checked above */
    return true;
}

bool host_set_resolve(const host_set_t *s, bool paper, amr_tuning_t *out)
{
    amr_tuning_default(out, paper);
    bool any = false;
    for (unsigned i = 0; i < N_DEFS; ++i) {
        const set_def_t *d = &k_defs[i];
        if (!(s->mask & (1u << i)) || d->kind == T_K || d->kind == T_EQ5) {
            continue;
        }
        any = true;
        if (d->kind == T_FORM) {
            out->printed = (uint8_t)((out->printed & ~d->bit) | (s->given.printed & d->bit));
        } else if (d->kind == T_WALLS) {
            out->walls = s->given.walls;
        } else {
            *float_at(out, d->off) = *float_at((amr_tuning_t *)(void *)&s->given, d->off);
        }
    }
    return any;
}

void host_set_help(FILE *f, bool run_cmd)
{
    fputs("\n--set NAME=VALUE[,NAME=VALUE...] (repeatable; each name at most once):\n"
          "the named parameters (docs/equations.md, \"Named parameters\"). A name\n"
          "not given takes the mode's value: the paper's with --paper, else ours.\n",
          f);
    for (unsigned i = 0; i < N_DEFS; ++i) {
        const set_def_t *d = &k_defs[i];
        if (d->kind == T_EQ5 && !run_cmd) {
            continue;
        }
        char head[32];
        snprintf(head, sizeof head, "%s=%s", d->name, d->value);
        fprintf(f, "  %-19s %s\n%22s--paper: %s\n%22sdefault: %s\n", head, d->meaning, "",
                d->paper, "", d->ours);
    }
    fputs("  (W: stop, clamp, none; R: uniform or a number; S: range or a number;\n"
          "  FORM: printed, corrected)\n",
          f);
}
