/* libFuzzer harness: amr_host_map_load (ROS map_server YAML + the PGM it
 * names). The input is a YAML part and a PGM part separated by the first
 * FUZZ_SEP ("\n%%PGM%%\n"); without a separator the whole input is the
 * YAML and the PGM is empty. The YAML is written to <tmp>/map.yaml and the
 * PGM to <tmp>/map.pgm; when the YAML part does not contain the word
 * "image", the line "image: map.pgm" is appended, so the YAML names the
 * PGM by that fixed relative name unless the input gives one.
 *
 * Sandbox: the loader opens the image the YAML names. An input whose YAML
 * holds a scalar containing '/' (after YAML unescaping, found with the
 * same libyaml) is skipped, so every image path the loader can open is
 * <tmp>/<name without '/'>: nothing outside the directory is read (no
 * /dev/stdin, no FIFOs). "..", "." name directories, which fail to read.
 *
 * Contract (fuzz_common.h): a failure message starts with the YAML path or
 * with <tmp>/<v> for a scalar v of the YAML (the resolved image path). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "fuzz_common.h"
#include "fuzz_map_check.h"
#include "map_load.h"

#define FUZZ_SEP "\n%%PGM%%\n"
#define FUZZ_DEFAULT_IMAGE "\nimage: map.pgm\n"
/* Above the loader's 64 KiB YAML limit, so the limit itself is reached. */
#define FUZZ_YAML_MAX (80u * 1024u)

typedef struct {
    char **v;
    size_t n;
    size_t cap;
    bool has_slash;
} scalars_t;

static void scalars_free(scalars_t *s)
{
    for (size_t i = 0; i < s->n; ++i) {
        free(s->v[i]);
    }
    free(s->v);
    memset(s, 0, sizeof *s);
}

/* Every scalar libyaml reads from text[0..len) before its first error:
 * has_slash always, the copies only when `keep` (the sandbox test runs on
 * every input; the copies are needed only to check a failure message that
 * does not name the YAML itself). */
static void scan_scalars(const unsigned char *text, size_t len, scalars_t *s, bool keep)
{
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        abort();
    }
    yaml_parser_set_input_string(&p, text, len);
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            break;
        }
        yaml_event_type_t type = ev.type;
        if (type == YAML_SCALAR_EVENT) {
            const char *v = (const char *)ev.data.scalar.value;
            size_t vlen = ev.data.scalar.length;
            if (memchr(v, '/', vlen) != NULL) {
                s->has_slash = true;
            }
            if (!keep) {
                yaml_event_delete(&ev);
                continue;
            }
            if (s->n == s->cap) {
                s->cap = s->cap ? s->cap * 2 : 16;
                s->v = realloc(s->v, s->cap * sizeof *s->v);
                if (s->v == NULL) {
                    abort();
                }
            }
            char *copy = malloc(vlen + 1);
            if (copy == NULL) {
                abort();
            }
            memcpy(copy, v, vlen);
            copy[vlen] = '\0';
            s->v[s->n++] = copy;
        }
        yaml_event_delete(&ev);
        if (type == YAML_STREAM_END_EVENT) {
            break;
        }
    }
    yaml_parser_delete(&p);
}

/* The first occurrence of needle[0..n) in hay[0..len), with libc's memchr
 * and memcmp (the harness's own byte loops would be coverage-instrumented
 * and cost more than the loader on large inputs). */
static const uint8_t *find(const uint8_t *hay, size_t len, const char *needle, size_t n)
{
    const uint8_t *p = hay, *end = hay + len;
    while (n > 0 && (size_t)(end - p) >= n) {
        p = memchr(p, (unsigned char)needle[0], (size_t)(end - p) - n + 1u);
        if (p == NULL) {
            return NULL;
        }
        if (memcmp(p, needle, n) == 0) {
            return p;
        }
        ++p;
    }
    return NULL;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t sep_len = sizeof FUZZ_SEP - 1;
    const uint8_t *sep = find(data, size, FUZZ_SEP, sep_len);
    size_t yaml_len = sep != NULL ? (size_t)(sep - data) : size;
    const uint8_t *pgm = sep != NULL ? sep + sep_len : data + size;
    size_t pgm_len = (size_t)(data + size - pgm);
    if (yaml_len > FUZZ_YAML_MAX) {
        return -1;
    }

    bool named = find(data, yaml_len, "image", 5) != NULL;
    size_t extra = named ? 0 : sizeof FUZZ_DEFAULT_IMAGE - 1;
    unsigned char *yaml = malloc(yaml_len + extra + 1);
    if (yaml == NULL) {
        abort();
    }
    memcpy(yaml, data, yaml_len);
    memcpy(yaml + yaml_len, FUZZ_DEFAULT_IMAGE, extra);
    yaml_len += extra;
    yaml[yaml_len] = '\0';

    scalars_t scalars = {NULL, 0, 0, false};
    scan_scalars(yaml, yaml_len, &scalars, false);
    if (scalars.has_slash) { /* could name a file outside the directory */
        free(yaml);
        return -1;
    }

    const char *yaml_path = fuzz_path("map.yaml");
    const char *pgm_path = fuzz_path("map.pgm");
    fuzz_write(yaml_path, yaml, yaml_len);
    fuzz_write(pgm_path, pgm, pgm_len);

    static amr_host_map_t m; /* 4 KiB path inside: keep it off the stack */
    static char msg[FUZZ_MSG_LEN];
    memset(&m, 0x5a, sizeof m); /* the loader must zero it */
    memset(msg, 'x', sizeof msg);
    msg[sizeof msg - 1] = '\0';
    amr_err_t rc = amr_host_map_load(yaml_path, &m, msg, sizeof msg);
    fuzz_report("amr_host_map_load", rc, msg);
    if (rc == AMR_OK) {
        fuzz_check_success_msg("amr_host_map_load", msg);
        fuzz_check_map("amr_host_map_load", &m);
        const char *slash = strrchr(yaml_path, '/');
        size_t dir_len = (size_t)(slash - yaml_path) + 1u;
        if (strncmp(m.image_path, yaml_path, dir_len) != 0 ||
            strchr(m.image_path + dir_len, '/') != NULL) {
            fuzz_die("amr_host_map_load succeeded with image_path '%s', not in %.*s", m.image_path,
                     (int)dir_len, yaml_path);
        }
        amr_host_map_free(&m);
        fuzz_check_zero("amr_host_map_free", &m, sizeof m);
    } else {
        bool ok = fuzz_msg_names(msg, yaml_path, strlen(yaml_path));
        /* Or the resolved image path: <dir>/<some scalar of the YAML>. */
        static char image[2 * 4096 + 2];
        if (!ok) {
            scan_scalars(yaml, yaml_len, &scalars, true);
        }
        for (size_t i = 0; !ok && i < scalars.n; ++i) {
            int n = snprintf(image, sizeof image, "%s/%s", fuzz_tmpdir(), scalars.v[i]);
            if (n > 0 && (size_t)n < sizeof image) {
                ok = fuzz_msg_names(msg, image, (size_t)n);
            }
        }
        fuzz_check_failure("amr_host_map_load", rc, msg);
        if (!ok) {
            fuzz_die("amr_host_map_load failed with %s; message starts neither with '%s:' nor "
                     "with '%s/<a scalar of the YAML>:': '%s'",
                     fuzz_err_name(rc), yaml_path, fuzz_tmpdir(), msg);
        }
        fuzz_check_zero("amr_host_map_load", &m, sizeof m);
    }
    scalars_free(&scalars);
    free(yaml);
    return 0;
}
