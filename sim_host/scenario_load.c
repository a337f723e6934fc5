/* Scenario loader (scenario_load.h): libyaml's event API, one pass, no
 * document tree. Follows the map_server loader (map_load.c) rule for rule:
 * the file is read through a handler that stops at AMR_SCN_YAML_MAX_BYTES,
 * every value is checked where it is read, and every failure is one line
 * naming the file, the field (a path such as 'robots[1].start[0]') and the
 * value. Nothing is allocated from anything the file says: robots and
 * events go into the fixed arrays of amr_scenario_t and are counted against
 * their capacity before they are stored.
 *
 * The `paper` subtree is walked event by event without looking at it,
 * with a nesting bound; it must still parse, and may not contain aliases
 * (an undefined alias is not a libyaml parse error, but the Python tools'
 * loader rejects it; an alias is never needed in these files). */
#include "scenario_load.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "amr/kinematics.h"
#include "amr/mathf.h"
#include "host_text.h"
#include "ranges.h"
#include "yaml_ev.h"

/* Longest field path, e.g. "events[31].rect[3]". */
#define LABEL_MAX 48

/* ------------------------------------------------------------------ */
/* Values and sequences                                                */

/* Reads one element of a sequence, whose first event is ev (deleted here),
 * as element `index`; ctx is the caller's state. */
typedef amr_err_t (*element_parser_t)(yaml_ev_t *c, yaml_event_t *ev, uint32_t index, void *ctx);

/* The sequence `field` (robots, events or a vector of numbers; `want`
 * describes it), element by element; *count is the number of elements
 * read. */
static amr_err_t parse_sequence(yaml_ev_t *c, const char *field, const char *want,
                                element_parser_t parse_element, void *ctx, uint32_t *count)
{
    amr_err_t rc = yaml_ev_get_start(c, field, YAML_SEQUENCE_START_EVENT, want);
    while (rc == AMR_OK) {
        yaml_event_t ev;
        bool end = false;
        rc = yaml_ev_next_item(c, YAML_SEQUENCE_END_EVENT, &ev, &end);
        if (rc != AMR_OK || end) {
            break;
        }
        rc = parse_element(c, &ev, *count, ctx);
        *count += rc == AMR_OK ? 1u : 0u;
    }
    return rc;
}

typedef struct {
    const char *label;   /* the field, e.g. "robots[0].start" */
    size_t max;          /* elements at most */
    const char *shape;   /* the expected form in messages, e.g. "[x, y]" */
    double *v;           /* max elements */
    const double *bound; /* max elements: |v[i]| <= bound[i] (ranges.h) */
} vector_t;

/* Element `index` of a vector: a number. */
static amr_err_t vector_element(yaml_ev_t *c, yaml_event_t *ev, uint32_t index, void *ctx)
{
    const vector_t *vec = ctx;
    char elem[LABEL_MAX + 8];
    host_shown_t sh;
    if (index == vec->max) {
        yaml_event_delete(ev);
        return host_fail(&c->msg, AMR_ERR_FORMAT,
                         "%s: field '%s': more than %lu elements, expected %s", c->path,
                         vec->label, (unsigned long)vec->max, vec->shape);
    }
    snprintf(elem, sizeof elem, "%s[%lu]", vec->label, (unsigned long)index);
    amr_err_t rc = yaml_ev_as_scalar(c, ev, elem, "a number");
    rc = rc != AMR_OK ? rc : yaml_ev_scalar_float(c, ev, elem, &vec->v[index], &sh);
    double b = vec->bound[index];
    if (rc == AMR_OK && !(vec->v[index] >= -b && vec->v[index] <= b)) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is out of range [%g, %g]",
                       c->path, elem, sh.s, -b, b);
    }
    return rc;
}

/* The bounds of vectors (ranges.h): coordinates, and [x, y, theta]. */
static const double k_coords[4] = {HOST_COORD_MAX, HOST_COORD_MAX, HOST_COORD_MAX, HOST_COORD_MAX};
static const double k_pose[3] = {HOST_COORD_MAX, HOST_COORD_MAX, HOST_HEADING_MAX};

/* A sequence of min..max numbers, element i labelled label[i] and within
 * +-bound[i]; shape names the expected form in messages, e.g. "[x, y]". */
static amr_err_t get_vector(yaml_ev_t *c, const char *label, size_t min, size_t max,
                            const char *shape, const double *bound, double *v, size_t *n)
{
    char want[64];
    snprintf(want, sizeof want, "a sequence %s", shape);
    vector_t vec = {label, max, shape, v, bound};
    uint32_t count = 0;
    amr_err_t rc = parse_sequence(c, label, want, vector_element, &vec, &count);
    *n = count;
    if (rc == AMR_OK && *n < min) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': has %lu element%s, expected %s",
                       c->path, label, (unsigned long)*n, *n == 1 ? "" : "s", shape);
    }
    return rc;
}

/* An integer in [lo, hi]: optional '-', digits, no leading zeros (YAML 1.1
 * reads "010" as octal, YAML 1.2 as decimal: refuse to guess). */
static amr_err_t get_int(yaml_ev_t *c, const char *label, long lo, long hi, long *out)
{
    yaml_event_t ev;
    host_shown_t sh;
    amr_err_t rc = yaml_ev_get_scalar(c, label, "an integer", &ev);
    if (rc != AMR_OK) {
        return rc;
    }
    const char *s = (const char *)ev.data.scalar.value;
    size_t len = ev.data.scalar.length;
    host_show(&sh, s, len);
    size_t i = (len > 0 && s[0] == '-') ? 1u : 0u;
    size_t nd = host_digit_run(s + i, len - i);
    bool ok = nd > 0 && i + nd == len && !(nd > 1 && s[i] == '0');
    long v = 0;
    for (size_t k = 0; ok && k < nd; ++k) {
        if (v <= 1000000000L) { /* saturate: far outside any range used here */
            v = v * 10 + (s[i + k] - '0');
        }
    }
    v = i == 1 ? -v : v;
    yaml_event_delete(&ev);
    if (!ok) {
        return host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is not an integer%s",
                         c->path, label, sh.s,
                         (nd > 1 && i + nd == len) ? " (no leading zeros)" : "");
    }
    if (v < lo || v > hi) {
        return host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is outside %ld..%ld",
                         c->path, label, sh.s, lo, hi);
    }
    *out = v;
    return AMR_OK;
}

static float to_float(double v) /* v already checked by yaml_ev_get_float */
{
    return (float)v;
}

/* The first event ev (deleted here) of element `index` of robots or events
 * (`field`): the start of a mapping (`want` describes it), one of at most
 * cap. */
static amr_err_t mapping_element(const yaml_ev_t *c, yaml_event_t *ev, const char *field,
                                 uint32_t index, uint32_t cap, const char *want)
{
    if (index == cap) {
        yaml_event_delete(ev);
        return host_fail(&c->msg, AMR_ERR_CAPACITY, "%s: field '%s': more than %lu %s", c->path,
                         field, (unsigned long)cap, field);
    }
    if (ev->type != YAML_MAPPING_START_EVENT) {
        char element[LABEL_MAX];
        snprintf(element, sizeof element, "%s[%lu]", field, (unsigned long)index);
        return yaml_ev_unexpected(c, ev, element, want);
    }
    yaml_event_delete(ev);
    return AMR_OK;
}

/* ------------------------------------------------------------------ */
/* Robots                                                              */

enum { R_ID, R_START, R_GOAL, R_PLANNER, R_COUNT };
static const char *const robot_fields[R_COUNT] = {"id", "start", "goal", "planner"};

/* One field of a robot (ctx: the amr_scn_robot_t). */
static amr_err_t robot_field(yaml_ev_t *c, int field, const char *label, void *ctx)
{
    amr_scn_robot_t *r = ctx;
    double v[3];
    size_t n;
    long id = 0;
    amr_err_t rc;
    switch (field) {
    case R_ID:
        rc = get_int(c, label, 0, AMR_SCN_MAX_ROBOTS - 1, &id);
        r->id = rc == AMR_OK ? (int32_t)id : 0;
        break;
    case R_START:
        rc = get_vector(c, label, 2, 3, "[x, y] or [x, y, theta]", k_pose, v, &n);
        if (rc == AMR_OK) {
            r->start[0] = to_float(v[0]);
            r->start[1] = to_float(v[1]);
            r->has_theta = n == 3;
            r->start_theta = n == 3 ? to_float(v[2]) : 0.0f;
        }
        break;
    case R_GOAL:
        rc = get_vector(c, label, 2, 2, "[x, y]", k_coords, v, &n);
        if (rc == AMR_OK) {
            r->goal[0] = to_float(v[0]);
            r->goal[1] = to_float(v[1]);
        }
        break;
    case R_PLANNER:
    default:
        rc = yaml_ev_get_string(c, label, r->planner, sizeof r->planner);
        break;
    }
    return rc;
}

static amr_err_t parse_robot(yaml_ev_t *c, uint32_t index, amr_scn_robot_t *r)
{
    char owner[LABEL_MAX];
    snprintf(owner, sizeof owner, "robots[%lu]", (unsigned long)index);
    yaml_ev_fields_t m = {owner, robot_fields, R_COUNT, "expected id, start, goal, planner", 0u};
    amr_err_t rc = yaml_ev_read_fields(c, &m, robot_field, r);
    if (rc == AMR_OK) {
        rc = yaml_ev_check_required(c, &m, (1u << R_ID) | (1u << R_START) | (1u << R_GOAL));
    }
    return rc;
}

/* Robot `index` of out, whose id must differ from those before it. */
static amr_err_t robot_element(yaml_ev_t *c, yaml_event_t *ev, uint32_t index, void *ctx)
{
    amr_scenario_t *out = ctx;
    amr_err_t rc = mapping_element(c, ev, "robots", index, AMR_SCN_MAX_ROBOTS,
                                   "a robot mapping (id, start, goal)");
    if (rc == AMR_OK) {
        rc = parse_robot(c, index, &out->robot[index]);
    }
    for (uint32_t j = 0; rc == AMR_OK && j < index; ++j) {
        if (out->robot[j].id == out->robot[index].id) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field 'robots[%lu].id': value '%ld' is already the id of "
                           "robots[%lu]",
                           c->path, (unsigned long)index, (long)out->robot[index].id,
                           (unsigned long)j);
        }
    }
    return rc;
}

static amr_err_t parse_robots(yaml_ev_t *c, amr_scenario_t *out)
{
    amr_err_t rc =
        parse_sequence(c, "robots", "a sequence of robots", robot_element, out, &out->n_robots);
    if (rc == AMR_OK && out->n_robots == 0) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                       "%s: field 'robots': value is empty (expected 1..%d robots)", c->path,
                       AMR_SCN_MAX_ROBOTS);
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* Events                                                              */

enum { E_T, E_ACTION, E_RECT, E_COUNT };
static const char *const event_fields[E_COUNT] = {"t", "action", "rect"};

typedef struct {
    amr_scn_event_t *event;
    double *t;            /* the time as read, for the order check */
    host_shown_t *t_text; /* and as written */
} event_fields_t;

/* One field of an event (ctx: an event_fields_t). */
static amr_err_t event_field(yaml_ev_t *c, int field, const char *label, void *ctx)
{
    const event_fields_t *dst = ctx;
    host_shown_t sh;
    double v[4];
    size_t n;
    yaml_event_t scalar;
    amr_err_t rc;
    switch (field) {
    case E_T:
        rc = yaml_ev_get_float(c, label, dst->t, dst->t_text);
        if (rc == AMR_OK && !(*dst->t >= 0.0)) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' must be >= 0",
                           c->path, label, dst->t_text->s);
        } else if (rc == AMR_OK && !(*dst->t <= HOST_TIME_MAX)) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field '%s': value '%s' is out of range [0, %g] s", c->path, label,
                           dst->t_text->s, (double)HOST_TIME_MAX);
        }
        dst->event->t = rc == AMR_OK ? to_float(*dst->t) : 0.0f;
        break;
    case E_ACTION:
        rc = yaml_ev_get_scalar(c, label, "appear or vanish", &scalar);
        if (rc != AMR_OK) {
            break;
        }
        if (strcmp((const char *)scalar.data.scalar.value, "appear") == 0) {
            dst->event->appear = true;
        } else if (strcmp((const char *)scalar.data.scalar.value, "vanish") == 0) {
            dst->event->appear = false;
        } else {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field '%s': value '%s' is not appear or vanish", c->path, label,
                           host_show(&sh, (const char *)scalar.data.scalar.value,
                                     scalar.data.scalar.length));
        }
        yaml_event_delete(&scalar);
        break;
    case E_RECT:
    default:
        rc = get_vector(c, label, 4, 4, "[x0, y0, x1, y1]", k_coords, v, &n);
        for (int k = 0; rc == AMR_OK && k < 4; ++k) {
            dst->event->rect[k] = to_float(v[k]);
        }
        /* Compared as stored: 1 and 1.00000001 are one float. */
        if (rc == AMR_OK && !(dst->event->rect[0] < dst->event->rect[2])) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field '%s': x0 %.9g is not less than x1 %.9g (empty rectangle)",
                           c->path, label, v[0], v[2]);
        } else if (rc == AMR_OK && !(dst->event->rect[1] < dst->event->rect[3])) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field '%s': y0 %.9g is not less than y1 %.9g (empty rectangle)",
                           c->path, label, v[1], v[3]);
        }
        break;
    }
    return rc;
}

/* *t and t_text receive the time as read, for the order check. */
static amr_err_t parse_event(yaml_ev_t *c, uint32_t index, amr_scn_event_t *e, double *t,
                             host_shown_t *t_text)
{
    char owner[LABEL_MAX];
    snprintf(owner, sizeof owner, "events[%lu]", (unsigned long)index);
    yaml_ev_fields_t m = {owner, event_fields, E_COUNT, "expected t, action, rect", 0u};
    event_fields_t fields = {e, t, t_text};
    amr_err_t rc = yaml_ev_read_fields(c, &m, event_field, &fields);
    if (rc == AMR_OK) {
        rc = yaml_ev_check_required(c, &m, (1u << E_T) | (1u << E_ACTION) | (1u << E_RECT));
    }
    return rc;
}

typedef struct {
    amr_scenario_t *out;
    double prev_t;          /* the previous event's time as read */
    host_shown_t prev_text; /* and as written, for the message */
} events_ctx_t;

/* Event `index`, no earlier than the one before it. */
static amr_err_t event_element(yaml_ev_t *c, yaml_event_t *ev, uint32_t index, void *ctx)
{
    events_ctx_t *events = ctx;
    double t = 0.0;
    host_shown_t t_text;
    amr_err_t rc = mapping_element(c, ev, "events", index, AMR_SCN_MAX_EVENTS,
                                   "an event mapping (t, action, rect)");
    if (rc == AMR_OK) {
        rc = parse_event(c, index, &events->out->event[index], &t, &t_text);
    }
    /* compared as read: 2.999999999 < 3 even where the floats are equal */
    if (rc == AMR_OK && index > 0 && t < events->prev_t) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                       "%s: field 'events[%lu].t': value '%s' is earlier than events[%lu].t "
                       "'%s' (times must be non-decreasing)",
                       c->path, (unsigned long)index, t_text.s, (unsigned long)(index - 1),
                       events->prev_text.s);
    }
    if (rc == AMR_OK) {
        events->prev_t = t;
        events->prev_text = t_text;
    }
    return rc;
}

static amr_err_t parse_events(yaml_ev_t *c, amr_scenario_t *out)
{
    events_ctx_t ctx = {out, 0.0, {""}};
    return parse_sequence(c, "events", "a sequence of events", event_element, &ctx,
                          &out->n_events);
}

/* ------------------------------------------------------------------ */
/* paper: skipped                                                      */

static amr_err_t skip_paper(yaml_ev_t *c)
{
    amr_err_t rc = yaml_ev_get_start(c, "paper", YAML_MAPPING_START_EVENT, "a mapping");
    unsigned depth = 1;
    while (rc == AMR_OK && depth > 0) {
        yaml_event_t ev;
        rc = yaml_ev_next(c, &ev);
        if (rc != AMR_OK) {
            break;
        }
        unsigned long line = (unsigned long)ev.start_mark.line + 1ul;
        switch (ev.type) {
        case YAML_MAPPING_START_EVENT:
        case YAML_SEQUENCE_START_EVENT:
            if (++depth > AMR_SCN_PAPER_MAX_DEPTH) {
                rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                               "%s: field 'paper': nested deeper than %d levels at line %lu",
                               c->path, AMR_SCN_PAPER_MAX_DEPTH, line);
            }
            break;
        case YAML_MAPPING_END_EVENT:
        case YAML_SEQUENCE_END_EVENT:
            --depth;
            break;
        case YAML_ALIAS_EVENT:
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field 'paper': alias at line %lu: aliases are not supported",
                           c->path, line);
            break;
        default:
            break;
        }
        yaml_event_delete(&ev);
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* Top level                                                           */

enum { T_NAME, T_DESCRIPTION, T_MAP, T_ROBOT_MODEL, T_CLEARANCE, T_ROBOTS, T_EVENTS, T_PAPER, T_COUNT };
static const char *const top_fields[T_COUNT] = {
    "name", "description", "map", "robot_model", "clearance", "robots", "events", "paper",
};

/* map relative to the scenario's directory; the kind from the extension. */
static amr_err_t set_map(const yaml_ev_t *c, const char *value, amr_scenario_t *out)
{
    amr_err_t rc = host_resolve_path(&c->msg, c->path, "map", value, out->map_path,
                                     sizeof out->map_path);
    if (rc != AMR_OK) {
        return rc;
    }
    const char *dot = strrchr(value, '.');
    const char *ext = (dot != NULL && strchr(dot, '/') == NULL) ? dot : "";
    if (strcmp(ext, ".yaml") == 0 || strcmp(ext, ".yml") == 0) {
        out->map_kind = AMR_SCN_MAP_ROS;
    } else if (strcmp(ext, ".map") == 0) {
        out->map_kind = AMR_SCN_MAP_MOVINGAI;
    } else {
        host_shown_t sh;
        return host_fail(&c->msg, AMR_ERR_FORMAT,
                         "%s: field 'map': value '%s' is neither a map_server YAML file (.yaml, "
                         ".yml) nor a MovingAI map (.map)",
                         c->path, host_show(&sh, value, strlen(value)));
    }
    return AMR_OK;
}

typedef struct {
    amr_scenario_t *out;
    char *map; /* AMR_SCN_PATH_LEN bytes for the map field as written */
} top_fields_t;

/* One top-level field (ctx: a top_fields_t). */
static amr_err_t top_field(yaml_ev_t *c, int field, const char *label, void *ctx)
{
    const top_fields_t *top = ctx;
    host_shown_t sh;
    double v;
    amr_err_t rc;
    switch (field) {
    case T_NAME:
        rc = yaml_ev_get_string(c, label, top->out->name, sizeof top->out->name);
        break;
    case T_DESCRIPTION:
        rc = yaml_ev_get_string(c, label, NULL, 0);
        break;
    case T_MAP:
        rc = yaml_ev_get_string(c, label, top->map, AMR_SCN_PATH_LEN);
        if (rc == AMR_OK) {
            rc = set_map(c, top->map, top->out);
        }
        break;
    case T_ROBOT_MODEL: /* relative to this file, as map; loaded by run and bench */
        rc = yaml_ev_get_string(c, label, top->map, AMR_SCN_PATH_LEN);
        if (rc == AMR_OK) {
            rc = host_resolve_path(&c->msg, c->path, "robot_model", top->map,
                                   top->out->robot_model, sizeof top->out->robot_model);
        }
        break;
    case T_CLEARANCE:
        rc = yaml_ev_get_float(c, label, &v, &sh);
        if (rc == AMR_OK && !(v >= 0.0)) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field 'clearance': value '%s' must be >= 0", c->path, sh.s);
        } else if (rc == AMR_OK && !(v <= HOST_CLEARANCE_MAX)) {
            rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                           "%s: field 'clearance': value '%s' is out of range [0, %g] m", c->path,
                           sh.s, (double)HOST_CLEARANCE_MAX);
        }
        if (rc == AMR_OK) {
            top->out->clearance = to_float(v);
        }
        break;
    case T_ROBOTS:
        rc = parse_robots(c, top->out);
        break;
    case T_EVENTS:
        rc = parse_events(c, top->out);
        break;
    case T_PAPER:
    default:
        rc = skip_paper(c);
        break;
    }
    return rc;
}

static amr_err_t parse_top(yaml_ev_t *c, amr_scenario_t *out)
{
    top_fields_t top = {out, malloc(AMR_SCN_PATH_LEN)}; /* off the stack; freed below */
    if (top.map == NULL) {
        return host_fail(&c->msg, AMR_ERR_CAPACITY, "%s: out of memory", c->path);
    }
    yaml_ev_fields_t m = {"", top_fields, T_COUNT,
                          "expected name, description, map, robot_model, clearance, robots, events, paper", 0u};
    amr_err_t rc = yaml_ev_read_fields(c, &m, top_field, &top);
    free(top.map);
    if (rc == AMR_OK) {
        rc = yaml_ev_check_required(c, &m, (1u << T_MAP) | (1u << T_ROBOTS));
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* Starts apart                                                        */

amr_err_t amr_scenario_check_starts(const amr_scenario_t *s, const char *path, float clearance,
                                    char *msg, size_t msg_len)
{
    amr_robot_params_t body;
    amr_robot_params_paper(&body);
    return amr_scenario_check_body(s, path, clearance, &body, msg, msg_len);
}

amr_err_t amr_scenario_check_body(const amr_scenario_t *s, const char *path, float clearance,
                                  const amr_robot_params_t *robot, char *msg, size_t msg_len)
{
    const amr_robot_params_t body = *robot;
    const float sep = amr_robot_separation(clearance, &body); /* what the fleet keeps */
    for (uint32_t i = 1; i < s->n_robots; ++i) {
        for (uint32_t j = 0; j < i; ++j) {
            const amr_scn_robot_t *a = &s->robot[j], *b = &s->robot[i];
            float d = amr_normf(b->start[0] - a->start[0], b->start[1] - a->start[1]);
            if (!(d >= sep)) {
                if (msg != NULL && msg_len > 0) {
                    snprintf(msg, msg_len,
                             "%s: field 'robots[%lu].start': robots[%lu] (id %ld) starts %.9g m "
                             "from robots[%lu] (id %ld), closer than %.9g m = 2 max(clearance "
                             "%.9g, body radius %.9g): their discs overlap",
                             path, (unsigned long)i, (unsigned long)i, (long)b->id, (double)d,
                             (unsigned long)j, (long)a->id, (double)sep,
                             (double)clearance, (double)(0.5f * body.L));
                }
                return AMR_ERR_FORMAT;
            }
        }
    }
    return AMR_OK;
}

amr_err_t amr_scenario_load(const char *path, amr_scenario_t *out, char *msg, size_t msg_len)
{
    host_msg_t m;
    amr_err_t rc =
        host_load_args(&m, msg, msg_len, "amr_scenario_load", out, sizeof *out, path, "path");
    if (rc != AMR_OK) {
        return rc;
    }
    out->clearance = AMR_SCN_DEFAULT_CLEARANCE;
    yaml_ev_t c;
    rc = yaml_ev_open(&c, path, AMR_SCN_YAML_MAX_BYTES, "scenario", &m);
    if (rc == AMR_OK) {
        rc = yaml_ev_begin_document(&c, "scenario");
        if (rc == AMR_OK) {
            rc = parse_top(&c, out);
        }
        if (rc == AMR_OK) {
            rc = yaml_ev_end_document(&c);
        }
        yaml_ev_close(&c);
    }
    if (rc == AMR_OK) {
        rc = amr_scenario_check_starts(out, path, out->clearance, msg, msg_len);
    }
    if (rc != AMR_OK) {
        memset(out, 0, sizeof *out);
    }
    return rc;
}
