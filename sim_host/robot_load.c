/* Robot description loader (robot_load.h): libyaml's event API, one pass,
 * the scenario loader's helpers (yaml_ev.h) and rules: every value checked
 * where it is read against its range (ranges.h), every failure one line
 * naming the file, the field and the value; then the limits against each
 * other (amr_robot_model_check's rules, each with its own message). */
#include "robot_load.h"

#include <stdio.h>
#include <string.h>

#include "host_config.h"
#include "host_text.h"
#include "ranges.h"
#include "yaml_ev.h"

#define ROBOT_YAML_MAX_BYTES AMR_HOST_YAML_MAX_BYTES /* as a map_server YAML */

/* A number of the file: field, its range (0, max] and unit; where it goes. */
typedef struct {
    const char *name;
    double max;
    const char *unit;
} robot_value_t;

enum { L_SPEED, L_ACCEL, L_ANG_SPEED, L_ANG_ACCEL, L_WHEEL_SPEED, L_TORQUE, L_JERK, L_COUNT };
static const char *const limit_fields[L_COUNT] = {
    "speed", "acceleration", "angular_speed", "angular_acceleration", "wheel_speed",
    "wheel_torque", "jerk",
};
static const robot_value_t k_limits[L_COUNT] = {
    {"speed", HOST_SPEED_MAX, "m/s"},
    {"acceleration", HOST_ACCEL_MAX, "m/s^2"},
    {"angular_speed", HOST_ANG_SPEED_MAX, "rad/s"},
    {"angular_acceleration", HOST_ANG_ACCEL_MAX, "rad/s^2"},
    {"wheel_speed", HOST_SPEED_MAX, "m/s"},
    {"wheel_torque", HOST_TORQUE_MAX, "N m"},
    {"jerk", HOST_JERK_MAX, "m/s^3"},
};

enum { B_NAME, B_DESCRIPTION, B_RADIUS, B_AXLE, B_MASS, B_INERTIA, B_LIMITS, B_COUNT };
static const char *const top_fields[B_COUNT] = {
    "name", "description", "wheel_radius", "axle_length", "mass", "inertia", "limits",
};
static const robot_value_t k_body[B_COUNT] = {
    {"name", 0, ""},          {"description", 0, ""},
    {"wheel_radius", HOST_WHEEL_RADIUS_MAX, "m"}, {"axle_length", HOST_AXLE_MAX, "m"},
    {"mass", HOST_MASS_MAX, "kg"}, {"inertia", HOST_INERTIA_MAX, "kg m^2"},
    {"limits", 0, ""},
};

/* A number in (0, v->max] (unit v->unit) at field label, as a float. */
static amr_err_t get_positive(yaml_ev_t *c, const char *label, const robot_value_t *v,
                              float *out, host_shown_t *sh)
{
    double d = 0.0;
    amr_err_t rc = yaml_ev_get_float(c, label, &d, sh);
    if (rc == AMR_OK && !(d > 0.0 && d <= v->max)) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is out of range (0, %g] %s",
                       c->path, label, sh->s, v->max, v->unit);
    } else if (rc == AMR_OK && d < HOST_ROBOT_MIN) {
        /* a float of it may be 0 or subnormal, and what follows from it (2 v / L) infinite */
        rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is below %g %s: too small for a robot",
                       c->path, label, sh->s, HOST_ROBOT_MIN, v->unit);
    }
    *out = rc == AMR_OK ? (float)d : 0.0f; /* d fits a float: yaml_ev_get_float */
    return rc;
}

typedef struct {
    host_robot_t *out;
    host_shown_t shown[L_COUNT]; /* the limits as written, for the consistency messages */
} robot_ctx_t;

static float *limit_slot(amr_robot_model_t *m, int field)
{
    float *const slots[L_COUNT] = {&m->v_max, &m->a_max, &m->w_max, &m->alpha_max,
                                   &m->wheel_max, &m->torque_max, &m->jerk_max};
    return slots[field];
}

static amr_err_t limit_field(yaml_ev_t *c, int field, const char *label, void *ctx)
{
    robot_ctx_t *r = ctx;
    return get_positive(c, label, &k_limits[field], limit_slot(&r->out->model, field),
                        &r->shown[field]);
}

/* The limits against each other and the body (amr_robot_model_check). */
static amr_err_t check_limits(const yaml_ev_t *c, const robot_ctx_t *r)
{
    const amr_robot_model_t *m = &r->out->model;
    if (m->v_max > m->wheel_max) {
        return host_fail(&c->msg, AMR_ERR_FORMAT,
                         "%s: field 'limits.speed': value '%s' exceeds limits.wheel_speed '%s' "
                         "(on a straight line both wheels run at the platform's speed)",
                         c->path, r->shown[L_SPEED].s, r->shown[L_WHEEL_SPEED].s);
    }
    float w_wheels = 2.0f * m->wheel_max / m->body.L;
    if (m->w_max > w_wheels * (1.0f + 1e-6f)) {
        return host_fail(&c->msg, AMR_ERR_FORMAT,
                         "%s: field 'limits.angular_speed': value '%s' exceeds 2 "
                         "limits.wheel_speed / axle_length = %.9g rad/s (a faster turn needs "
                         "a faster wheel)",
                         c->path, r->shown[L_ANG_SPEED].s, (double)w_wheels);
    }
    if (amr_robot_model_check(m) != AMR_OK) { /* every rule above: not reached */
        return host_fail(&c->msg, AMR_ERR_FORMAT, "%s: not a valid robot description", c->path);
    }
    return AMR_OK;
}

static amr_err_t parse_limits(yaml_ev_t *c, robot_ctx_t *r)
{
    amr_err_t rc = yaml_ev_get_start(c, "limits", YAML_MAPPING_START_EVENT, "a mapping");
    yaml_ev_fields_t m = {"limits", limit_fields, L_COUNT,
                          "expected speed, acceleration, angular_speed, angular_acceleration, "
                          "wheel_speed, wheel_torque, jerk",
                          0u};
    rc = rc != AMR_OK ? rc : yaml_ev_read_fields(c, &m, limit_field, r);
    return rc != AMR_OK ? rc : yaml_ev_check_required(c, &m, (1u << L_COUNT) - 1u - (1u << L_JERK));
}

static amr_err_t top_field(yaml_ev_t *c, int field, const char *label, void *ctx)
{
    robot_ctx_t *r = ctx;
    amr_robot_params_t *b = &r->out->model.body;
    float *const body[B_COUNT] = {NULL, NULL, &b->r, &b->L, &b->M, &b->I, NULL};
    host_shown_t sh;
    switch (field) {
    case B_NAME: return yaml_ev_get_string(c, label, r->out->name, sizeof r->out->name);
    case B_DESCRIPTION: return yaml_ev_get_string(c, label, NULL, 0);
    case B_LIMITS: return parse_limits(c, r);
    default: return get_positive(c, label, &k_body[field], body[field], &sh);
    }
}

static amr_err_t parse_top(yaml_ev_t *c, robot_ctx_t *r)
{
    yaml_ev_fields_t m = {"", top_fields, B_COUNT,
                          "expected name, description, wheel_radius, axle_length, mass, inertia, "
                          "limits",
                          0u};
    amr_err_t rc = yaml_ev_read_fields(c, &m, top_field, r);
    unsigned required = (1u << B_RADIUS) | (1u << B_AXLE) | (1u << B_MASS) | (1u << B_INERTIA) |
                        (1u << B_LIMITS);
    rc = rc != AMR_OK ? rc : yaml_ev_check_required(c, &m, required);
    return rc != AMR_OK ? rc : check_limits(c, r);
}

void host_robot_builtin(host_robot_t *out)
{
    memset(out, 0, sizeof *out);
    amr_robot_model_paper(&out->model);
    snprintf(out->name, sizeof out->name, "paper");
}

amr_err_t host_robot_load(const char *path, host_robot_t *out, char *msg, size_t msg_len)
{
    host_msg_t m;
    amr_err_t rc = host_load_args(&m, msg, msg_len, "host_robot_load", out, sizeof *out, path, "path");
    if (rc != AMR_OK) {
        return rc;
    }
    robot_ctx_t r;
    memset(&r, 0, sizeof r);
    r.out = out;
    yaml_ev_t c;
    rc = yaml_ev_open(&c, path, ROBOT_YAML_MAX_BYTES, "robot description", &m);
    if (rc == AMR_OK) {
        rc = yaml_ev_begin_document(&c, "robot description");
        rc = rc != AMR_OK ? rc : parse_top(&c, &r);
        rc = rc != AMR_OK ? rc : yaml_ev_end_document(&c);
        yaml_ev_close(&c);
    }
    if (rc == AMR_OK && strlen(path) >= sizeof out->path) {
        rc = host_fail(&m, AMR_ERR_FORMAT, "%s: path is too long", path);
    }
    if (rc != AMR_OK) {
        memset(out, 0, sizeof *out);
        return rc;
    }
    snprintf(out->path, sizeof out->path, "%s", path);
    return AMR_OK;
}

json_t *host_robot_json(const host_robot_t *r)
{
    const amr_robot_model_t *m = &r->model;
    json_t *j = json_object();
    jset(j, "file", jstr(r->path[0] != '\0' ? r->path : "built-in"));
    jset(j, "name", jstr(r->name));
    jset(j, "wheel_radius", jreal((double)m->body.r));
    jset(j, "axle_length", jreal((double)m->body.L));
    jset(j, "mass", jreal((double)m->body.M));
    jset(j, "inertia", jreal((double)m->body.I));
    json_t *l = json_object();
    const float *v[L_COUNT] = {&m->v_max, &m->a_max, &m->w_max, &m->alpha_max,
                               &m->wheel_max, &m->torque_max, &m->jerk_max};
    for (int i = 0; i < L_COUNT; ++i) {
        if (i != L_JERK || m->jerk_max > 0.0f) {
            jset(l, limit_fields[i], jreal((double)*v[i]));
        }
    }
    jset(j, "limits", l);
    json_t *ne = json_array();
    json_array_append_new(ne, jstr("jerk")); /* the others shape the reference (trajectory.h) */
    jset(j, "not_enforced", ne);
    return j;
}
