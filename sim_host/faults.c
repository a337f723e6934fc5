#include "faults.h"

#include <stdio.h>
#include <string.h>

#include "amr/config.h"
#include "amr/tracker.h"
#include "cli.h"

void sim_faults_init(sim_faults_t *f)
{
    memset(f, 0, sizeof *f);
    f->hal.seed = 1u;
}

/* The kinds of --fault, in the order of the bits of sim_faults_t.given. */
static const char *const k_kind_names[] = {"slip", "noise", "noise_theta", "drop", "delay",
                                           "saturate"};
#define N_KINDS (sizeof k_kind_names / sizeof k_kind_names[0])

/* Is name a kind not given before? Marks it given; false with a message
 * naming it otherwise (an unknown name is left to the caller). */
static bool first_time(sim_faults_t *f, const char *opt, const char *name, char *msg, size_t len)
{
    for (unsigned i = 0; i < N_KINDS; ++i) {
        if (strcmp(name, k_kind_names[i]) == 0) {
            if (f->given & (1u << i)) {
                snprintf(msg, len, "%s: fault '%s' given twice (each kind at most once)", opt, name);
                return false;
            }
            f->given |= 1u << i;
        }
    }
    return true;
}

bool sim_faults_parse(sim_faults_t *f, const char *opt, const char *spec, char *msg, size_t len)
{
    const char *eq = strchr(spec, '=');
    static const char k_kinds[] = "slip, noise, noise_theta, drop, delay, saturate";
    if (eq == NULL || eq == spec) {
        snprintf(msg, len, "%s: '%s' is not NAME=VALUE (%s)", opt, spec, k_kinds);
        return false;
    }
    size_t n = (size_t)(eq - spec);
    const char *val = eq + 1;
    char name[16];
    if (n >= sizeof name) {
        n = sizeof name - 1;
    }
    memcpy(name, spec, n);
    name[n] = '\0';
    char sub[256];
    float x = 0.0f;
    hal_host_faults_t *h = &f->hal;
    if (!first_time(f, opt, name, msg, len)) {
        return false;
    }
    if (strcmp(name, "delay") == 0) {
        uint32_t d = 0;
        if (!cli_uint(opt, val, 0, HAL_HOST_MAX_DELAY, &d, sub, sizeof sub)) {
            snprintf(msg, len, "%s: '%s': delay is not an integer in [0, %u]", opt, spec,
                     (unsigned)HAL_HOST_MAX_DELAY);
            return false;
        }
        h->delay = d;
        f->count++;
        return true;
    }
    bool known = strcmp(name, "slip") == 0 || strcmp(name, "noise") == 0 ||
                 strcmp(name, "noise_theta") == 0 || strcmp(name, "drop") == 0 ||
                 strcmp(name, "saturate") == 0;
    if (!known) {
        snprintf(msg, len, "%s: '%s': unknown fault '%s' (%s)", opt, spec, name, k_kinds);
        return false;
    }
    if (!cli_float(opt, val, &x, sub, sizeof sub)) {
        snprintf(msg, len, "%s: '%s': '%s' is not a finite number", opt, spec, val);
        return false;
    }
    const char *range = NULL;
    if (strcmp(name, "slip") == 0) {
        if (x >= 0.0f && x <= 0.5f) h->slip = x; else range = "[0, 0.5]";
    } else if (strcmp(name, "noise") == 0) {
        if (x >= 0.0f && x <= 1.0f) h->noise_xy = x; else range = "[0, 1] m";
    } else if (strcmp(name, "noise_theta") == 0) {
        if (x >= 0.0f && x <= 3.2f) {
            h->noise_theta = x;
            f->noise_theta_set = true;
        } else {
            range = "[0, 3.2] rad";
        }
    } else if (strcmp(name, "drop") == 0) {
        if (x >= 0.0f && x < 1.0f) h->drop = x; else range = "[0, 1)";
    } else {
        if (x > 0.0f && x <= 100.0f) h->saturate = x; else range = "(0, 100] m/s";
    }
    if (range != NULL) {
        snprintf(msg, len, "%s: '%s': %s must be in %s", opt, spec, name, range);
        return false;
    }
    f->count++;
    return true;
}

bool sim_faults_option(sim_faults_t *f, const char *opt, const char *val, char *msg, size_t len)
{
    char sub[256];
    if (strcmp(opt, "--actuation-delay") == 0) {
        if (!cli_uint(opt, val, 0, AMR_TRACKER_MAX_DELAY, &f->actuation_delay, sub, sizeof sub)) {
            snprintf(msg, len, "%s: '%s' is not an integer in [0, %u]", opt, val,
                     (unsigned)AMR_TRACKER_MAX_DELAY);
            return false;
        }
        f->actuation_delay_set = true;
        return true;
    }
    if (strcmp(opt, "--odometry") == 0) {
        if (strcmp(val, "on") == 0 || strcmp(val, "off") == 0) {
            f->odometry_off = strcmp(val, "off") == 0;
            return true;
        }
        snprintf(msg, len, "%s: '%s' is not on or off", opt, val);
        return false;
    }
    float k = 0.0f;
    if (strcmp(opt, "--motor-limit") == 0) {
        if (!cli_float(opt, val, &k, sub, sizeof sub) || !(k > 0.0f && k <= 100.0f)) {
            snprintf(msg, len, "%s: '%s' is not a number in (0, 100] m/s", opt, val);
            return false;
        }
        f->motor_limit = k;
        return true;
    }
    if (!cli_float(opt, val, &k, sub, sizeof sub) || !(k > 0.0f && k <= 1.0f)) {
        snprintf(msg, len, "%s: '%s' is not a number in (0, 1]", opt, val);
        return false;
    }
    f->pose_filter = k;
    return true;
}

float sim_faults_motor_limit(const sim_faults_t *f)
{
    return f->motor_limit > 0.0f ? f->motor_limit : f->hal.saturate;
}

uint32_t sim_faults_actuation_delay(const sim_faults_t *f)
{
    if (f->actuation_delay_set) {
        return f->actuation_delay;
    }
    return f->hal.delay <= AMR_TRACKER_MAX_DELAY ? f->hal.delay : AMR_TRACKER_MAX_DELAY;
}

float sim_faults_pose_filter(const sim_faults_t *f)
{
    if (f->pose_filter > 0.0f) {
        return f->pose_filter;
    }
    float k = 1.0f;
    if (amr_tracker_filter_gain(f->hal.noise_xy, SIM_MODEL_NOISE, &k) != AMR_OK) {
        k = 1.0f;
    }
    return k;
}

void sim_faults_resolve(sim_faults_t *f, float L)
{
    if (!f->noise_theta_set) {
        f->hal.noise_theta = L > 0.0f ? f->hal.noise_xy / L : 0.0f;
    }
}

json_t *sim_faults_json(const sim_faults_t *f)
{
    const hal_host_faults_t *h = &f->hal;
    json_t *o = json_object();
    jset(o, "slip", jreal((double)h->slip));
    jset(o, "noise", jreal((double)h->noise_xy));
    jset(o, "noise_theta", jreal((double)h->noise_theta));
    jset(o, "drop", jreal((double)h->drop));
    jset(o, "delay", json_integer(h->delay));
    jset(o, "saturate", jreal((double)h->saturate));
    jset(o, "seed", json_integer(h->seed));
    jset(o, "actuation_delay", json_integer(sim_faults_actuation_delay(f)));
    jset(o, "pose_filter", jreal((double)sim_faults_pose_filter(f)));
    jset(o, "motor_limit", jreal((double)sim_faults_motor_limit(f)));
    jset(o, "odometry", json_boolean(!f->odometry_off));
    return o;
}

void sim_drop_init(sim_drop_t *d, float p, uint32_t seed)
{
    d->p = p;
    d->state = 0x9E3779B97F4A7C15ull ^ ((uint64_t)seed << 1 | 1u);
    d->received = d->dropped = 0;
}

bool sim_drop_next(sim_drop_t *d)
{
    bool drop = false;
    if (d->p > 0.0f) {
        /* xorshift64*: the top 24 bits as a uniform in [0, 1) */
        d->state ^= d->state >> 12;
        d->state ^= d->state << 25;
        d->state ^= d->state >> 27;
        uint64_t r = d->state * 2685821657736338717ull;
        drop = (float)(r >> 40) * (1.0f / 16777216.0f) < d->p;
    }
    if (drop) {
        d->dropped++;
    } else {
        d->received++;
    }
    return drop;
}
