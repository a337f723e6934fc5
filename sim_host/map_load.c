/* ROS map_server loader: a YAML file (parsed with libyaml's event API) and
 * the image it names, a PGM (P5 binary or P2 ASCII, 8- or 16-bit, read by
 * hand: map_pgm.c) or a PNG (map_png.c, libpng), stored into the firmware's bit-packed
 * map model (amr/map.h). (map_any.c holds the one entry point for any
 * map file, amr_host_map_load_any.)
 *
 * Everything in both files is untrusted. The loader is strict on purpose:
 * an unknown or duplicate field, a value of the wrong type, a number that
 * does not parse completely or is not finite, a header that does not match
 * its data are all rejected with one line naming the file, the field and
 * the value. Nothing is allocated from a size read from a file before that
 * size has been checked against AMR_HOST_MAP_MAX_CELLS and AMR_MAP_MAX_SIDE,
 * and the YAML file itself is read through a handler that stops at
 * AMR_HOST_YAML_MAX_BYTES, so no input can make the loader use much memory.
 *
 * Occupancy follows nav2's map_server (Humble map_io.cpp over
 * GraphicsMagick); map_load.h states the rules and the reasons, and
 * host_classify (map_image.c) applies them to PGM and PNG pixels alike.
 * The PGM side of it:
 *  - a sample v of maxval M is gray, R = G = B = v, so for trinary and
 *    scale p = (M - v) / M (v / M with negate), one division of exact
 *    integers: a p that equals a threshold exactly (3/15 against 0.2,
 *    804/1000 against 0.196) compares equal, i.e. is unknown.
 *  - 16-bit PGM (maxval 256..65535: two bytes per sample, most significant
 *    first, as netpbm specifies): the same p at full precision. Not
 *    reduced to 8 bits first: Debian's and Ubuntu's GraphicsMagick, which
 *    map_server links, is built with 16-bit quanta and scales a sample to
 *    q = round(65535 v / M), so map_server's p = 1 - q / 65535 differs
 *    from ours by at most 0.5 / 65535 (and is the same fraction for
 *    M = 65535 or any M dividing 65535). Raw mode alone goes to 8 bits, as
 *    map_server's
 *    round(shade * 255) does: v' = round(255 v / M), halves up; that equals
 *    map_server's double rounding through q exactly (255 * 257 = 65535).
 *
 * Numbers are plain decimals as host_parse_number (host_text.h) reads them:
 * no hex floats, no "inf"/"nan", no surrounding spaces. */
#include "map_load.h"

#include <errno.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/config.h"
#include "file_open.h"
#include "host_text.h"
#include "map_image.h"
#include "yaml_ev.h"

/* AMR_HOST_YAML_MAX_BYTES, the largest YAML file accepted: host_config.h
 * (through map_load.h). */

/* ------------------------------------------------------------------ */
/* YAML                                                                */

enum {
    F_IMAGE,
    F_RESOLUTION,
    F_ORIGIN,
    F_OCCUPIED,
    F_FREE,
    F_NEGATE,
    F_MODE,
    F_COUNT
};

static const char *const field_names[F_COUNT] = {
    "image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate", "mode",
};

/* Every field but mode, which map_server defaults to trinary. */
#define REQUIRED_FIELDS (((1u << F_COUNT) - 1u) & ~(1u << F_MODE))

typedef struct {
    char image[sizeof(((amr_host_map_t *)0)->image_path)];
    double resolution;
    double origin[3];
    double occupied_thresh;
    double free_thresh;
    int negate;
    amr_map_mode_t mode;
} yaml_fields_t;

/* origin names its elements x, y, yaw in messages (not origin[0]), and
 * says "got an alias" for an alias origin, so it does not go through
 * yaml_ev_get_start / yaml_ev_as_scalar. */
static amr_err_t parse_origin(yaml_ev_t *y, yaml_fields_t *f)
{
    static const char *const element[3] = {"x", "y", "yaw"};
    char label[64];
    host_shown_t shown;
    yaml_event_t ev;
    amr_err_t rc = yaml_ev_next(y, &ev);
    if (rc != AMR_OK) {
        return rc;
    }
    if (ev.type != YAML_SEQUENCE_START_EVENT) {
        if (ev.type == YAML_SCALAR_EVENT) {
            host_show(&shown, (const char *)ev.data.scalar.value, ev.data.scalar.length);
            yaml_event_delete(&ev);
            return host_fail(&y->msg, AMR_ERR_FORMAT,
                             "%s: field 'origin': value '%s' is not a sequence [x, y, yaw]",
                             y->path, shown.s);
        }
        const char *kind = yaml_ev_kind(&ev);
        yaml_event_delete(&ev);
        return host_fail(&y->msg, AMR_ERR_FORMAT,
                         "%s: field 'origin': expected a sequence [x, y, yaw], got %s", y->path,
                         kind);
    }
    yaml_event_delete(&ev);
    for (int i = 0;; ++i) {
        bool end = false;
        rc = yaml_ev_next_item(y, YAML_SEQUENCE_END_EVENT, &ev, &end);
        if (rc != AMR_OK) {
            return rc;
        }
        if (end) {
            if (i != 3) {
                return host_fail(&y->msg, AMR_ERR_FORMAT,
                                 "%s: field 'origin': has %d element%s, expected 3 [x, y, yaw]",
                                 y->path, i, i == 1 ? "" : "s");
            }
            return AMR_OK;
        }
        if (i >= 3) {
            yaml_event_delete(&ev);
            return host_fail(&y->msg, AMR_ERR_FORMAT,
                             "%s: field 'origin': has more than 3 elements, expected 3 [x, y, yaw]",
                             y->path);
        }
        if (ev.type != YAML_SCALAR_EVENT) {
            const char *kind = yaml_ev_kind(&ev);
            yaml_event_delete(&ev);
            return host_fail(&y->msg, AMR_ERR_FORMAT,
                             "%s: field 'origin': element %s is %s, expected a number", y->path,
                             element[i], kind);
        }
        const char *s = (const char *)ev.data.scalar.value;
        size_t len = ev.data.scalar.length;
        if (memchr(s, '\0', len) != NULL) {
            yaml_event_delete(&ev);
            return host_fail(&y->msg, AMR_ERR_FORMAT,
                             "%s: field 'origin': element %s contains a NUL character", y->path,
                             element[i]);
        }
        snprintf(label, sizeof label, "field 'origin': element %s", element[i]);
        double v = 0.0;
        host_shown_t shown_v;
        rc = yaml_ev_number(y, &ev, label, &v, &shown_v);
        if (rc == AMR_OK && i == 2 && v != 0.0) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'origin': yaw '%s' is not 0: rotated maps are unsupported",
                           y->path, host_show(&shown, s, len));
        } else if (rc == AMR_OK && !host_fits_float(v)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is out of range", y->path,
                           label, host_show(&shown, s, len));
        }
        yaml_event_delete(&ev);
        if (rc != AMR_OK) {
            return rc;
        }
        f->origin[i] = v;
    }
}

/* negate (0, 1, true or false) and mode (trinary, scale or raw): the
 * scalar s of len bytes (shown as shown in messages). */
static amr_err_t parse_choice(yaml_ev_t *y, int field, const char *s, size_t len,
                              const char *shown, yaml_fields_t *f)
{
    if (field == F_NEGATE) {
        if ((len == 1 && s[0] == '0') || strcmp(s, "false") == 0 || strcmp(s, "False") == 0 ||
            strcmp(s, "FALSE") == 0) {
            f->negate = 0;
        } else if ((len == 1 && s[0] == '1') || strcmp(s, "true") == 0 ||
                   strcmp(s, "True") == 0 || strcmp(s, "TRUE") == 0) {
            f->negate = 1;
        } else {
            return host_fail(&y->msg, AMR_ERR_FORMAT,
                             "%s: field 'negate': value '%s' is not 0, 1, true or false", y->path,
                             shown);
        }
        return AMR_OK;
    }
    if (strcmp(s, "trinary") == 0) {
        f->mode = AMR_MAP_MODE_TRINARY;
    } else if (strcmp(s, "scale") == 0) {
        f->mode = AMR_MAP_MODE_SCALE;
    } else if (strcmp(s, "raw") == 0) {
        f->mode = AMR_MAP_MODE_RAW;
    } else {
        return host_fail(&y->msg, AMR_ERR_FORMAT,
                         "%s: field 'mode': value '%s' is not trinary, scale or raw", y->path, shown);
    }
    return AMR_OK;
}

/* The resolution's range (amr/map.h, which says why), compared as the
 * float amr_map_init gets. */
static bool resolution_in_range(double r)
{
    float f = host_fits_float(r) ? (float)r : 0.0f;
    return f >= AMR_MAP_MIN_RESOLUTION && f <= AMR_MAP_MAX_RESOLUTION;
}

/* The origin's range, once the resolution is known: |x|, |y| at most
 * AMR_MAP_MAX_ORIGIN_CELLS cells (amr/map.h), compared as floats as
 * amr_map_init compares them. */
static amr_err_t check_origin(const char *path, const yaml_fields_t *f, const host_msg_t *msg)
{
    const float lim = AMR_MAP_MAX_ORIGIN_CELLS * (float)f->resolution;
    for (int i = 0; i < 2; ++i) {
        float o = (float)f->origin[i];
        if (!(o >= -lim && o <= lim)) {
            return host_fail(msg, AMR_ERR_FORMAT,
                             "%s: field 'origin': element %s %.9g is out of range: more than %g "
                             "cells (%g m at resolution %.9g) from 0",
                             path, i == 0 ? "x" : "y", f->origin[i],
                             (double)AMR_MAP_MAX_ORIGIN_CELLS, (double)lim, f->resolution);
        }
    }
    return AMR_OK;
}

/* Reads and checks the value of one field (all of its events) into the
 * yaml_fields_t ctx; name is field_names[field]. */
static amr_err_t parse_field(yaml_ev_t *y, int field, const char *name, void *ctx)
{
    yaml_fields_t *f = ctx;
    char label[64];
    host_shown_t shown;
    yaml_event_t ev;
    amr_err_t rc;

    if (field == F_ORIGIN) {
        return parse_origin(y, f);
    }
    const char *what = (field == F_IMAGE || field == F_MODE) ? "a string"
                       : field == F_NEGATE                  ? "0, 1, true or false"
                                                             : "a number";
    rc = yaml_ev_get_scalar(y, name, what, &ev);
    if (rc != AMR_OK) {
        return rc;
    }
    const char *s = (const char *)ev.data.scalar.value;
    size_t len = ev.data.scalar.length;
    snprintf(label, sizeof label, "field '%s'", name);
    host_show(&shown, s, len);

    switch (field) {
    case F_IMAGE:
        if (len == 0) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field 'image': value is empty", y->path);
        } else if (len >= sizeof f->image) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field 'image': value '%s' is too long",
                           y->path, shown.s);
        } else {
            memcpy(f->image, s, len + 1);
        }
        break;
    case F_RESOLUTION:
        rc = yaml_ev_number(y, &ev, label, &f->resolution, &shown);
        if (rc == AMR_OK && !(f->resolution > 0.0)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'resolution': value '%s' must be > 0", y->path, shown.s);
        } else if (rc == AMR_OK && !resolution_in_range(f->resolution)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'resolution': value '%s' is out of range [%g, %g] m per cell",
                           y->path, shown.s, (double)AMR_MAP_MIN_RESOLUTION,
                           (double)AMR_MAP_MAX_RESOLUTION);
        }
        break;
    case F_OCCUPIED:
    case F_FREE: {
        double *t = field == F_OCCUPIED ? &f->occupied_thresh : &f->free_thresh;
        rc = yaml_ev_number(y, &ev, label, t, &shown);
        if (rc == AMR_OK && !(*t >= 0.0 && *t <= 1.0)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is outside [0, 1]",
                           y->path, label, shown.s);
        }
        break;
    }
    case F_NEGATE:
    case F_MODE:
        rc = parse_choice(y, field, s, len, shown.s, f);
        break;
    default:
        break;
    }
    yaml_event_delete(&ev);
    return rc;
}

static amr_err_t load_yaml(const char *path, yaml_fields_t *f, const host_msg_t *msg)
{
    yaml_ev_t y;
    yaml_ev_fields_t m = {"", field_names, F_COUNT,
                          "map_server fields: image, resolution, origin, occupied_thresh, "
                          "free_thresh, negate, mode",
                          0u};
    amr_err_t rc = yaml_ev_open(&y, path, AMR_HOST_YAML_MAX_BYTES, "map_server YAML", msg);
    if (rc != AMR_OK) {
        return rc;
    }
    rc = yaml_ev_begin_document(&y, "map_server");
    if (rc == AMR_OK) {
        rc = yaml_ev_read_fields(&y, &m, parse_field, f); /* each field once, only known ones */
    }
    if (rc == AMR_OK) {
        rc = yaml_ev_end_document(&y);
    }
    /* Missing fields only once the whole file has parsed: a syntax error
     * further down is the more useful message. */
    if (rc == AMR_OK) {
        rc = yaml_ev_check_required(&y, &m, REQUIRED_FIELDS);
    }
    yaml_ev_close(&y);
    if (rc == AMR_OK && f->free_thresh > f->occupied_thresh) {
        rc = host_fail(msg, AMR_ERR_FORMAT,
                       "%s: field 'free_thresh': value %.9g is greater than occupied_thresh %.9g",
                       path, f->free_thresh, f->occupied_thresh);
    }
    if (rc == AMR_OK) {
        rc = check_origin(path, f, msg);
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* The image: PGM or PNG, told apart by content, as GraphicsMagick (which
 * map_server reads images with) does.                                 */

#define IMAGE_KINDS "P5, P2 or PNG"

/* Reads the image named by out->image_path into out->map (allocating
 * out->storage). */
static amr_err_t load_image(amr_host_map_t *out, const char *yaml_path, const host_msg_t *msg)
{
    host_shown_t shown;
    host_occ_rule_t rule;
    rule.mode = out->mode;
    rule.negate = out->negate;
    rule.occupied_thresh = out->occupied_thresh;
    rule.free_thresh = out->free_thresh;

    FILE *fp;
    const char *path = out->image_path;
    int e = 0;
    fp = host_open_read(path, &e);
    if (fp == NULL) {
        return host_fail(msg, AMR_ERR_IO, "%s: cannot open image (field 'image' of %s): %s",
                         out->image_path, yaml_path, host_open_error(e));
    }
    amr_err_t rc;
    errno = 0;
    int c0 = getc(fp);
    int c1 = c0 == EOF ? EOF : getc(fp);
    if (c1 == EOF) {
        if (ferror(fp)) {
            rc = host_fail(msg, AMR_ERR_IO, "%s: read error: %s", path,
                           strerror(errno != 0 ? errno : EIO));
        } else {
            rc = host_fail(msg, AMR_ERR_FORMAT, "%s: bad magic: file is %s (expected " IMAGE_KINDS
                           ")", path, c0 == EOF ? "empty" : "1 byte long");
        }
    } else if (c0 == 'P' && (c1 == '5' || c1 == '2')) {
        const char magic[2] = {(char)c0, (char)c1};
        rc = host_pgm_read(fp, magic, path, &rule, out, yaml_path, msg);
    } else if (c0 == 0x89 && c1 == 'P') {
        const unsigned char head[2] = {(unsigned char)c0, (unsigned char)c1};
        rc = host_png_read(fp, head, sizeof head, path, &rule, out, yaml_path, msg);
    } else {
        const char magic[2] = {(char)c0, (char)c1};
        rc = host_fail(msg, AMR_ERR_FORMAT, "%s: bad magic '%s' (expected " IMAGE_KINDS ")",
                       path, host_show(&shown, magic, 2));
    }
    fclose(fp);
    return rc;
}

/* ------------------------------------------------------------------ */

amr_err_t amr_host_map_load(const char *yaml_path, amr_host_map_t *out, char *msg,
                            size_t msg_len)
{
    host_msg_t m;
    amr_err_t rc = host_load_args(&m, msg, msg_len, "amr_host_map_load", out, sizeof *out,
                                  yaml_path, "yaml_path");
    if (rc != AMR_OK) {
        return rc;
    }
    yaml_fields_t *f = calloc(1, sizeof *f); /* ~4 KiB: keep it off the stack */
    if (f == NULL) {
        return host_fail(&m, AMR_ERR_CAPACITY, "%s: out of memory", yaml_path);
    }
    f->mode = AMR_MAP_MODE_TRINARY;
    rc = load_yaml(yaml_path, f, &m);
    if (rc == AMR_OK) {
        /* relative to the YAML file's directory (map_server's rule) */
        rc = host_resolve_path(&m, yaml_path, "image", f->image, out->image_path,
                               sizeof out->image_path);
    }
    if (rc == AMR_OK) {
        out->resolution = f->resolution;
        memcpy(out->origin, f->origin, sizeof out->origin);
        out->occupied_thresh = f->occupied_thresh;
        out->free_thresh = f->free_thresh;
        out->negate = f->negate;
        out->mode = f->mode;
        rc = load_image(out, yaml_path, &m);
    }
    free(f);
    if (rc != AMR_OK) {
        amr_host_map_free(out);
    }
    return rc;
}

void amr_host_map_free(amr_host_map_t *m)
{
    if (m == NULL) {
        return;
    }
    free(m->storage);
    memset(m, 0, sizeof *m);
}
