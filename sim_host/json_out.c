#include "json_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"

/* The key of a mark: nothing else amr_sim prints has a control character
 * in a key. */
static const char k_mark[] = "\x01refused";

static json_t *mark(const char *what, const char *shown)
{
    json_t *m = json_object();
    json_object_set_new(m, k_mark, json_string(what));
    if (shown != NULL) {
        json_object_set_new(m, "value", json_string(shown));
    }
    return m;
}

json_t *jreal(double v) { return isfinite(v) ? json_real(v) : mark("non-finite", NULL); }

/* s for a message: printable ASCII as is, every other byte \xNN; at most
 * about len - 5 characters. */
static void show_bytes(const char *s, char *out, size_t len)
{
    size_t at = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0' && at + 5 < len; ++p) {
        if (*p >= 0x20 && *p < 0x7f) {
            out[at++] = (char)*p;
        } else {
            at += (size_t)snprintf(out + at, len - at, "\\x%02x", *p);
        }
    }
    out[at] = '\0';
}

json_t *jstr(const char *s)
{
    if (s == NULL) {
        return mark("missing", NULL);
    }
    json_t *j = json_string(s);
    if (j != NULL) {
        return j;
    }
    char shown[160];
    show_bytes(s, shown, sizeof shown);
    return mark("not UTF-8", shown);
}

json_t *jpair(double a, double b)
{
    json_t *p = json_array();
    json_array_append_new(p, jreal(a));
    json_array_append_new(p, jreal(b));
    return p;
}

json_t *jpoints(const float *xy, uint32_t n)
{
    json_t *a = json_array();
    for (uint32_t i = 0; i < n; ++i) {
        json_array_append_new(a, jpair((double)xy[2 * i], (double)xy[2 * i + 1]));
    }
    return a;
}

void jset(json_t *o, const char *key, json_t *v) { json_object_set_new(o, key, v); }

/* The first mark at or under v, with its path appended to path[0..at). */
static const json_t *find_mark(const json_t *v, char *path, size_t at, size_t cap)
{
    const json_t *found = NULL;
    if (json_is_object(v) && json_object_get(v, k_mark) != NULL) {
        return v;
    }
    if (json_is_object(v)) {
        const char *key;
        json_t *x;
        json_object_foreach((json_t *)v, key, x) {
            int n = snprintf(path + at, cap - at, "%s%s", at > 0 ? "." : "", key);
            size_t next = n < 0 ? at : at + (size_t)n < cap ? at + (size_t)n : cap - 1;
            if ((found = find_mark(x, path, next, cap)) != NULL) {
                return found;
            }
        }
    } else if (json_is_array(v)) {
        size_t i;
        json_t *x;
        json_array_foreach(v, i, x) {
            int n = snprintf(path + at, cap - at, "[%zu]", i);
            size_t next = n < 0 ? at : at + (size_t)n < cap ? at + (size_t)n : cap - 1;
            if ((found = find_mark(x, path, next, cap)) != NULL) {
                return found;
            }
        }
    }
    path[at] = '\0';
    return NULL;
}

bool json_refused(const json_t *o, char *msg, size_t len)
{
    char path[256] = "";
    const json_t *m = find_mark(o, path, 0, sizeof path);
    if (m == NULL) {
        return false;
    }
    const char *what = json_string_value(json_object_get(m, k_mark));
    const char *value = json_string_value(json_object_get(m, "value"));
    if (value != NULL) {
        snprintf(msg, len, "%s: '%s' is %s (JSON strings are Unicode)", path, value, what);
    } else {
        snprintf(msg, len, "internal: %s %s", what != NULL ? what : "invalid", path);
    }
    return true;
}

int json_print(FILE *f, int *err, json_t *o)
{
    char msg[512];
    if (json_refused(o, msg, sizeof msg)) {
        json_decref(o);
        fprintf(stderr, "amr_sim: %s\n", msg);
        return EXIT_FAILURE;
    }
    char *s = json_dumps(o, JSON_REAL_PRECISION(9) | JSON_PRESERVE_ORDER);
    json_decref(o);
    if (s == NULL) {
        fprintf(stderr, "amr_sim: internal: out of memory for the JSON output\n");
        return EXIT_FAILURE;
    }
    out_printf(f, err, "%s\n", s);
    free(s);
    return EXIT_SUCCESS;
}

int json_print_stdout(json_t *o)
{
    int err = 0;
    int rc = json_print(stdout, &err, o);
    return rc == EXIT_SUCCESS ? out_close(stdout, NULL, NULL, err, rc) : rc;
}
