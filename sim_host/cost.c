#include "cost.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ranges.h"

static const char *const k_terms[4] = {"length", "clearance", "smooth", "energy"};

bool cost_parse(const char *opt, const char *spec, amr_objective_t *o, char *msg, size_t len)
{
    amr_objective_default(o);
    char buf[256];
    if (strlen(spec) >= sizeof buf || spec[0] == '\0') {
        snprintf(msg, len, "%s: '%.60s' is not a list name=value,... (length, clearance, smooth, energy)",
                 opt, spec);
        return false;
    }
    strcpy(buf, spec);
    bool seen[4] = {false, false, false, false};
    float w[4] = {0, 0, 0, 0};
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (eq == NULL) {
            snprintf(msg, len, "%s: '%s' is not name=value (length, clearance, smooth, energy)", opt, tok);
            return false;
        }
        *eq = '\0';
        int k = -1;
        for (int i = 0; i < 4; ++i) {
            if (strcmp(tok, k_terms[i]) == 0) k = i;
        }
        if (k < 0) {
            snprintf(msg, len, "%s: unknown term '%s' (length, clearance, smooth, energy)", opt, tok);
            return false;
        }
        if (seen[k]) {
            snprintf(msg, len, "%s: term '%s' given twice in '%.60s'", opt, k_terms[k], spec);
            return false;
        }
        seen[k] = true;
        char name[40];
        snprintf(name, sizeof name, "%s %s", opt, k_terms[k]);
        if (!cli_float(name, eq + 1, &w[k], msg, len)) {
            return false;
        }
        if (w[k] < 0.0f) {
            snprintf(msg, len, "%s: weight '%s' of %s is negative", opt, eq + 1, k_terms[k]);
            return false;
        }
        if (!(w[k] <= (float)HOST_WEIGHT_MAX)) {
            snprintf(msg, len, "%s: weight '%s' of %s is not in [0, %g]", opt, eq + 1,
                     k_terms[k], (double)HOST_WEIGHT_MAX);
            return false;
        }
    }
    o->w_length = seen[0] ? w[0] : 1.0f;
    o->w_clearance = w[1];
    o->w_smooth = w[2];
    o->w_energy = w[3];
    if (amr_objective_check(o) != AMR_OK) {
        snprintf(msg, len, "%s: '%s' has no positive weight", opt, spec);
        return false;
    }
    return true;
}

static json_t *four(float a, float b, float c, float d)
{
    const float v[4] = {a, b, c, d};
    json_t *o = json_object();
    for (int i = 0; i < 4; ++i) {
        jset(o, k_terms[i], jreal((double)v[i]));
    }
    return o;
}

json_t *cost_weights_json(const amr_objective_t *o)
{
    return four(o->w_length, o->w_clearance, o->w_smooth, o->w_energy);
}

json_t *cost_terms_json(const amr_objective_terms_t *t)
{
    return four(t->length, t->clearance, t->smooth, t->energy);
}

json_t *cost_objective_json(const amr_objective_t *o, const amr_map_t *map, float c,
                            const float *xy, uint32_t n)
{
    amr_objective_terms_t t;
    amr_objective_terms(o, map, c, xy, n, &t);
    json_t *j = json_object();
    jset(j, "weights", cost_weights_json(o));
    jset(j, "terms", cost_terms_json(&t));
    jset(j, "value", jreal((double)amr_objective_value(o, &t)));
    return j;
}
