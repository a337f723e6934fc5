/* ROS map_server loader: a YAML file (parsed with libyaml's event API) and
 * the PGM image it names (P5 binary or P2 ASCII, read by hand), stored into
 * the firmware's bit-packed map model (amr/map.h).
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
 * Occupancy (DESIGN.md section 2, map_server semantics):
 *  - trinary and scale: p = (255 - v) / 255, or v / 255 with negate: 1.
 *    p > occupied_thresh is occupied, p < free_thresh is free, anything in
 *    between is unknown and stored as occupied. Scale mode differs from
 *    trinary only in what map_server publishes for the in-between cells
 *    (a graded cost rather than -1); the bit model has no grades, so both
 *    modes store the same bits.
 *  - raw: the pixel value v is the occupancy itself, in percent (nav2 raw
 *    mode; negate is ignored, as in nav2). v in [0, 100] is classified like
 *    p = v / 100 above; v > 100 (255 is map_server's "unknown") is unknown
 *    and stored as occupied.
 *  - maxval != 255: samples are first scaled to 0..255, v' = v * 255 / maxval,
 *    so that a maxval-15 image means what its 255 rendering means. For
 *    trinary and scale, p = (255 - v') / 255 = (maxval - v) / maxval is
 *    computed as that single division (one rounding, so a p that equals a
 *    threshold exactly, e.g. 3/15 against 0.2, compares equal). For raw,
 *    v' is rounded to the nearest integer (nav2 does the same).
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
#include "host_text.h"
#include "yaml_ev.h"

/* Largest YAML file accepted. A map_server YAML is a few hundred bytes;
 * the bound keeps libyaml's buffers small whatever the file holds. */
#ifndef AMR_HOST_YAML_MAX_BYTES
#define AMR_HOST_YAML_MAX_BYTES (64u * 1024u)
#endif

/* Largest PGM side the header may state (the map model's indices are
 * 16-bit); AMR_MAP_MAX_SIDE is the tighter bound that amr_map_init applies. */
#define PGM_MAX_SIDE 65535u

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

/* A number from a scalar event, with the field (and element) for messages. */
static amr_err_t scalar_number(const yaml_ev_t *y, const yaml_event_t *ev, const char *label,
                               double *out)
{
    host_shown_t shown;
    const char *s = (const char *)ev->data.scalar.value;
    size_t len = ev->data.scalar.length;
    switch (host_parse_number(s, len, out)) {
    case HOST_NUMBER_OK:
        return AMR_OK;
    case HOST_NUMBER_NONFINITE:
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is not a finite number",
                         y->path, label, host_show(&shown, s, len));
    case HOST_NUMBER_BAD:
    default:
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is not a number", y->path,
                         label, host_show(&shown, s, len));
    }
}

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
        rc = scalar_number(y, &ev, label, &v);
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
        rc = scalar_number(y, &ev, label, &f->resolution);
        if (rc == AMR_OK && !(f->resolution > 0.0)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'resolution': value '%s' must be > 0", y->path, shown.s);
        } else if (rc == AMR_OK &&
                   (!host_fits_float(f->resolution) || (float)f->resolution <= 0.0f)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'resolution': value '%s' is out of range", y->path, shown.s);
        }
        break;
    case F_OCCUPIED:
    case F_FREE: {
        double *t = field == F_OCCUPIED ? &f->occupied_thresh : &f->free_thresh;
        rc = scalar_number(y, &ev, label, t);
        if (rc == AMR_OK && !(*t >= 0.0 && *t <= 1.0)) {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is outside [0, 1]",
                           y->path, label, shown.s);
        }
        break;
    }
    case F_NEGATE:
        if ((len == 1 && s[0] == '0') || strcmp(s, "false") == 0 || strcmp(s, "False") == 0 ||
            strcmp(s, "FALSE") == 0) {
            f->negate = 0;
        } else if ((len == 1 && s[0] == '1') || strcmp(s, "true") == 0 ||
                   strcmp(s, "True") == 0 || strcmp(s, "TRUE") == 0) {
            f->negate = 1;
        } else {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'negate': value '%s' is not 0, 1, true or false", y->path,
                           shown.s);
        }
        break;
    case F_MODE:
        if (strcmp(s, "trinary") == 0) {
            f->mode = AMR_MAP_MODE_TRINARY;
        } else if (strcmp(s, "scale") == 0) {
            f->mode = AMR_MAP_MODE_SCALE;
        } else if (strcmp(s, "raw") == 0) {
            f->mode = AMR_MAP_MODE_RAW;
        } else {
            rc = host_fail(&y->msg, AMR_ERR_FORMAT,
                           "%s: field 'mode': value '%s' is not trinary, scale or raw", y->path,
                           shown.s);
        }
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
    return rc;
}

/* ------------------------------------------------------------------ */
/* PGM                                                                 */

typedef struct {
    FILE *fp;
    const char *path;
    const host_msg_t *msg;
} pgm_t;

typedef enum { TOK_OK, TOK_EOF, TOK_BAD, TOK_IO } tok_status_t;

#define TOKEN_SHOW 24

typedef struct {
    uint32_t value;            /* saturates at UINT32_MAX */
    char text[TOKEN_SHOW + 4]; /* what was read, for messages */
} token_t;

/* Why the last stdio read failed (errno may be 0 after some failures). */
static const char *read_error_text(void)
{
    return strerror(errno != 0 ? errno : EIO);
}

static bool pgm_digit(int c)
{
    return c >= '0' && c <= '9';
}

static bool pgm_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

/* netpbm's pm_getc: a comment, from '#' to the end of its line, reads as
 * the line end that closes it. So a comment may sit anywhere whitespace may
 * in a header, it ends a token ("4# c\n3" is 4 then 3), and a comment right
 * after maxval ("255# c\n") ends in the single whitespace that precedes the
 * raster. P5 raster bytes are read with fread, never as comments; P2 raster
 * values may have comments between them (netpbm reads them the same way). */
static int pgm_getc(FILE *fp)
{
    int c = getc(fp);
    if (c == '#') {
        do {
            c = getc(fp);
        } while (c != EOF && c != '\n' && c != '\r');
    }
    return c;
}

static void token_add(token_t *t, size_t *n, int c)
{
    if (*n < TOKEN_SHOW) {
        t->text[*n] = (c < 0x20 || c >= 0x7f) ? '?' : (char)c;
        t->text[*n + 1] = '\0';
    } else if (*n == TOKEN_SHOW) {
        memcpy(t->text + TOKEN_SHOW, "...", 4);
    }
    ++*n;
}

/* Reads an unsigned decimal after optional whitespace, and the one
 * whitespace (or end of file) that ends it. */
static tok_status_t read_uint(FILE *fp, token_t *t)
{
    size_t n = 0;
    int c;
    t->value = 0;
    t->text[0] = '\0';
    do {
        c = pgm_getc(fp);
    } while (pgm_space(c));
    if (c == EOF) {
        return ferror(fp) ? TOK_IO : TOK_EOF;
    }
    if (!pgm_digit(c)) {
        token_add(t, &n, c);
        return TOK_BAD;
    }
    while (c != EOF && pgm_digit(c)) {
        uint32_t d = (uint32_t)(c - '0');
        t->value = t->value > (UINT32_MAX - d) / 10u ? UINT32_MAX : t->value * 10u + d;
        token_add(t, &n, c);
        c = pgm_getc(fp);
    }
    if (c == EOF) {
        return ferror(fp) ? TOK_IO : TOK_OK;
    }
    if (!pgm_space(c)) {
        token_add(t, &n, c);
        return TOK_BAD;
    }
    return TOK_OK;
}

/* One header number: width, height or maxval. */
static amr_err_t header_uint(const pgm_t *g, const char *name, token_t *t)
{
    switch (read_uint(g->fp, t)) {
    case TOK_OK:
        return AMR_OK;
    case TOK_EOF:
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: truncated header (missing %s)", g->path,
                         name);
    case TOK_IO:
        return host_fail(g->msg, AMR_ERR_IO, "%s: read error: %s", g->path, read_error_text());
    case TOK_BAD:
    default:
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad header: %s '%s' is not a number", g->path,
                         name, t->text);
    }
}

static amr_err_t header_side(const pgm_t *g, const char *name, const token_t *t)
{
    if (t->value == 0) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad header: %s is 0 (must be 1..%u)", g->path,
                         name, (unsigned)PGM_MAX_SIDE);
    }
    if (t->value > PGM_MAX_SIDE) {
        return host_fail(g->msg, AMR_ERR_CAPACITY, "%s: %s %s is too large (at most %u)", g->path,
                         name, t->text, (unsigned)PGM_MAX_SIDE);
    }
    if (t->value > AMR_MAP_MAX_SIDE) {
        return host_fail(g->msg, AMR_ERR_CAPACITY,
                         "%s: %s %s is too large (the map model's largest side is %u cells)",
                         g->path, name, t->text, (unsigned)AMR_MAP_MAX_SIDE);
    }
    return AMR_OK;
}

typedef struct {
    uint32_t width;
    uint32_t height;
    uint32_t maxval;
    bool ascii; /* P2 */
} pgm_header_t;

static amr_err_t read_header(const pgm_t *g, pgm_header_t *h)
{
    host_shown_t shown;
    char magic[2];
    int c0 = getc(g->fp);
    int c1 = c0 == EOF ? EOF : getc(g->fp);
    if (c1 == EOF) {
        if (ferror(g->fp)) {
            return host_fail(g->msg, AMR_ERR_IO, "%s: read error: %s", g->path, read_error_text());
        }
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad magic: file is %s (expected P5 or P2)",
                         g->path, c0 == EOF ? "empty" : "1 byte long");
    }
    magic[0] = (char)c0;
    magic[1] = (char)c1;
    if (magic[0] != 'P' || (magic[1] != '5' && magic[1] != '2')) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad magic '%s' (expected P5 or P2)", g->path,
                         host_show(&shown, magic, 2));
    }
    h->ascii = magic[1] == '2';
    int c = pgm_getc(g->fp);
    if (c == EOF) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: truncated header (missing width)", g->path);
    }
    if (!pgm_space(c)) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad magic: no whitespace after '%s'", g->path,
                         host_show(&shown, magic, 2));
    }
    token_t t;
    amr_err_t rc = header_uint(g, "width", &t);
    if (rc == AMR_OK) {
        rc = header_side(g, "width", &t);
    }
    if (rc != AMR_OK) {
        return rc;
    }
    h->width = t.value;
    rc = header_uint(g, "height", &t);
    if (rc == AMR_OK) {
        rc = header_side(g, "height", &t);
    }
    if (rc != AMR_OK) {
        return rc;
    }
    h->height = t.value;
    unsigned long long cells = (unsigned long long)h->width * h->height;
    if (cells > (unsigned long long)AMR_HOST_MAP_MAX_CELLS) {
        return host_fail(g->msg, AMR_ERR_CAPACITY,
                         "%s: image is %lu x %lu = %llu cells, more than the limit of %llu cells",
                         g->path, (unsigned long)h->width, (unsigned long)h->height, cells,
                         (unsigned long long)AMR_HOST_MAP_MAX_CELLS);
    }
    rc = header_uint(g, "maxval", &t);
    if (rc != AMR_OK) {
        return rc;
    }
    if (t.value == 0) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad header: maxval 0 (must be 1..255)",
                         g->path);
    }
    if (t.value > 255u && t.value <= 65535u) {
        return host_fail(g->msg, AMR_ERR_FORMAT,
                         "%s: bad header: maxval %s means 16-bit samples, which are unsupported "
                         "(maxval must be 1..255)",
                         g->path, t.text);
    }
    if (t.value > 65535u) {
        return host_fail(g->msg, AMR_ERR_FORMAT, "%s: bad header: maxval %s (must be 1..255)",
                         g->path, t.text);
    }
    h->maxval = t.value;
    return AMR_OK;
}

typedef enum { CELL_FREE, CELL_OCCUPIED, CELL_UNKNOWN } cell_class_t;

typedef struct {
    amr_map_mode_t mode;
    int negate;
    double occupied_thresh;
    double free_thresh;
    uint32_t maxval;
} classify_t;

static cell_class_t classify_p(double p, const classify_t *k)
{
    if (p > k->occupied_thresh) {
        return CELL_OCCUPIED;
    }
    if (p < k->free_thresh) {
        return CELL_FREE;
    }
    return CELL_UNKNOWN;
}

/* See the top of the file for the rules. v <= maxval. */
static cell_class_t classify(uint32_t v, const classify_t *k)
{
    if (k->mode == AMR_MAP_MODE_RAW) {
        uint32_t v255 = (v * 255u + k->maxval / 2u) / k->maxval;
        if (v255 > 100u) {
            return CELL_UNKNOWN;
        }
        return classify_p((double)v255 / 100.0, k);
    }
    double p = k->negate ? (double)v / (double)k->maxval
                         : (double)(k->maxval - v) / (double)k->maxval;
    return classify_p(p, k);
}

static amr_err_t store_pixel(const pgm_t *g, amr_map_t *map, const classify_t *k, uint32_t x,
                             uint32_t row, uint32_t v)
{
    if (v > k->maxval) {
        return host_fail(g->msg, AMR_ERR_FORMAT,
                         "%s: pixel value %lu at column %lu, row %lu exceeds maxval %lu", g->path,
                         (unsigned long)v, (unsigned long)x, (unsigned long)row,
                         (unsigned long)k->maxval);
    }
    if (classify(v, k) != CELL_FREE) { /* unknown counts as occupied */
        /* image row 0 is the top, map row 0 the bottom */
        amr_map_set(map, (int32_t)x, (int32_t)(map->height - 1u - row), true);
    }
    return AMR_OK;
}

static amr_err_t read_raster_binary(const pgm_t *g, amr_map_t *map, const classify_t *k)
{
    unsigned long total = (unsigned long)map->width * map->height;
    unsigned char *row_buf = malloc(map->width);
    if (row_buf == NULL) {
        return host_fail(g->msg, AMR_ERR_CAPACITY, "%s: out of memory", g->path);
    }
    amr_err_t rc = AMR_OK;
    for (uint32_t r = 0; r < map->height && rc == AMR_OK; ++r) {
        errno = 0;
        size_t n = fread(row_buf, 1, map->width, g->fp);
        if (n < map->width) {
            if (ferror(g->fp)) {
                rc = host_fail(g->msg, AMR_ERR_IO, "%s: read error: %s", g->path,
                               strerror(errno != 0 ? errno : EIO));
            } else {
                rc = host_fail(g->msg, AMR_ERR_FORMAT,
                               "%s: truncated pixel data (got %lu of %lu bytes)", g->path,
                               (unsigned long)r * map->width + (unsigned long)n, total);
            }
            break;
        }
        for (uint32_t x = 0; x < map->width && rc == AMR_OK; ++x) {
            rc = store_pixel(g, map, k, x, r, row_buf[x]);
        }
    }
    free(row_buf);
    return rc;
}

static amr_err_t read_raster_ascii(const pgm_t *g, amr_map_t *map, const classify_t *k)
{
    unsigned long total = (unsigned long)map->width * map->height;
    unsigned long got = 0;
    for (uint32_t r = 0; r < map->height; ++r) {
        for (uint32_t x = 0; x < map->width; ++x, ++got) {
            token_t t;
            amr_err_t rc = AMR_OK;
            switch (read_uint(g->fp, &t)) {
            case TOK_OK:
                if (t.value > k->maxval) { /* t.value may have saturated: quote the text */
                    rc = host_fail(g->msg, AMR_ERR_FORMAT,
                                   "%s: pixel value %s at column %lu, row %lu exceeds maxval %lu",
                                   g->path, t.text, (unsigned long)x, (unsigned long)r,
                                   (unsigned long)k->maxval);
                } else {
                    rc = store_pixel(g, map, k, x, r, t.value);
                }
                break;
            case TOK_EOF:
                rc = host_fail(g->msg, AMR_ERR_FORMAT,
                               "%s: truncated pixel data (got %lu of %lu values)", g->path, got,
                               total);
                break;
            case TOK_IO:
                rc = host_fail(g->msg, AMR_ERR_IO, "%s: read error: %s", g->path,
                               read_error_text());
                break;
            case TOK_BAD:
            default:
                rc = host_fail(g->msg, AMR_ERR_FORMAT,
                               "%s: bad pixel value '%s' at column %lu, row %lu", g->path, t.text,
                               (unsigned long)x, (unsigned long)r);
                break;
            }
            if (rc != AMR_OK) {
                return rc;
            }
        }
    }
    return AMR_OK;
}

/* Reads the image into out->map (allocating out->storage). */
static amr_err_t load_pgm(amr_host_map_t *out, const char *yaml_path, const host_msg_t *msg)
{
    pgm_t g;
    g.path = out->image_path;
    g.msg = msg;
    errno = 0;
    g.fp = fopen(out->image_path, "rb");
    if (g.fp == NULL) {
        int e = errno != 0 ? errno : EIO;
        return host_fail(msg, AMR_ERR_IO, "%s: cannot open image (field 'image' of %s): %s",
                         out->image_path, yaml_path, strerror(e));
    }
    pgm_header_t h = {0, 0, 0, false};
    amr_err_t rc = read_header(&g, &h);
    if (rc == AMR_OK) {
        /* Only now, with the sides checked, is the size trusted. */
        size_t bytes = AMR_MAP_BYTES(h.width, h.height);
        size_t block_bytes = AMR_MAP_BLOCK_BYTES(h.width, h.height);
        /* The cells, their block summary (amr_map_attach_blocks), then
         * their clearance field (amr_map_attach_field, once the cells are
         * read). */
        out->storage = calloc(bytes + block_bytes + AMR_MAP_FIELD_BYTES(h.width, h.height), 1);
        if (out->storage == NULL) {
            rc = host_fail(msg, AMR_ERR_CAPACITY, "%s: out of memory for %lu x %lu cells", g.path,
                           (unsigned long)h.width, (unsigned long)h.height);
        } else {
            amr_err_t init = amr_map_init(&out->map, (uint16_t)h.width, (uint16_t)h.height,
                                          (float)out->resolution, (float)out->origin[0],
                                          (float)out->origin[1], out->storage, bytes);
            if (init == AMR_OK) {
                init = amr_map_attach_blocks(&out->map, out->storage + bytes, block_bytes);
            }
            if (init != AMR_OK) {
                rc = host_fail(msg, init == AMR_ERR_CAPACITY ? AMR_ERR_CAPACITY : AMR_ERR_FORMAT,
                               "%s: cannot build a %lu x %lu map with resolution %.9g and origin "
                               "[%.9g, %.9g] (%s)",
                               yaml_path, (unsigned long)h.width, (unsigned long)h.height,
                               out->resolution, out->origin[0], out->origin[1], amr_err_str(init));
            }
        }
    }
    if (rc == AMR_OK) {
        classify_t k;
        k.mode = out->mode;
        k.negate = out->negate;
        k.occupied_thresh = out->occupied_thresh;
        k.free_thresh = out->free_thresh;
        k.maxval = h.maxval;
        rc = h.ascii ? read_raster_ascii(&g, &out->map, &k) : read_raster_binary(&g, &out->map, &k);
    }
    if (rc == AMR_OK) { /* cannot fail: the buffer is the size asked for */
        size_t at = AMR_MAP_BYTES(h.width, h.height) + AMR_MAP_BLOCK_BYTES(h.width, h.height);
        rc = amr_map_attach_field(&out->map, out->storage + at,
                                  AMR_MAP_FIELD_BYTES(h.width, h.height));
    }
    fclose(g.fp);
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
        rc = load_pgm(out, yaml_path, &m);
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
