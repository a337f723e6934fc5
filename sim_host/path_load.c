/* run --path PLAN.json (path_load.h). */
#include "path_load.h"

#include <math.h>
#include <stdio.h>

#include <jansson.h>

static bool point(const char *file, const json_t *p, uint32_t i, float *xy, char *msg, size_t len)
{
    if (!json_is_array(p) || json_array_size(p) != 2) {
        snprintf(msg, len, "%s: field 'waypoints[%u]': not an [x, y] pair", file, (unsigned)i);
        return false;
    }
    for (unsigned k = 0; k < 2; ++k) {
        const json_t *v = json_array_get(p, k);
        double d = json_is_number(v) ? json_number_value(v) : (double)NAN;
        float f = (float)d;
        if (!isfinite(d) || !isfinite(f)) {
            snprintf(msg, len, "%s: field 'waypoints[%u][%u]': not a finite number (float)", file,
                     (unsigned)i, k);
            return false;
        }
        xy[k] = f;
    }
    return true;
}

bool path_load(const char *file, float *xy, uint32_t cap, uint32_t *n, char *msg, size_t len)
{
    json_error_t e;
    json_t *root = json_load_file(file, JSON_REJECT_DUPLICATES, &e);
    if (root == NULL) {
        if (e.line < 1) {
            snprintf(msg, len, "%s: %s", file, e.text); /* cannot open or read it */
        } else {
            snprintf(msg, len, "%s: not a JSON file of amr_sim plan: line %d: %s", file, e.line, e.text);
        }
        return false;
    }
    bool ok = false;
    const json_t *wp = json_is_object(root) ? json_object_get(root, "waypoints") : NULL;
    const json_t *success = json_is_object(root) ? json_object_get(root, "success") : NULL;
    size_t count = json_array_size(wp);
    if (!json_is_object(root)) {
        snprintf(msg, len, "%s: not a JSON object (the output of amr_sim plan)", file);
    } else if (success != NULL && !json_is_true(success)) {
        snprintf(msg, len, "%s: field 'success': not true (the plan found no path)", file);
    } else if (!json_is_array(wp)) {
        snprintf(msg, len, "%s: field 'waypoints': %s", file,
                 wp == NULL ? "missing" : "not an array of [x, y] pairs");
    } else if (count < 2 || count > cap) {
        snprintf(msg, len, "%s: field 'waypoints': %zu points, a path to drive has 2 .. %u "
                 "(plan --tracking-margin merges the bends)", file, count, (unsigned)cap);
    } else {
        ok = true;
        for (uint32_t i = 0; ok && i < (uint32_t)count; ++i) {
            ok = point(file, json_array_get(wp, i), i, xy + 2 * i, msg, len);
        }
        *n = (uint32_t)count;
    }
    json_decref(root);
    return ok;
}
