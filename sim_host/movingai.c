/* MovingAI benchmark readers (movingai.h), by hand, one character or one
 * bounded line at a time: no line buffer grows with the file, and the map's
 * storage is allocated only after both sides have been checked against
 * AMR_MAP_MAX_SIDE and their product against AMR_HOST_MAP_MAX_CELLS.
 * Messages are those of map_load.c (host_text.h): one line, the file
 * first, then where (line, row, field) and the value as read (bytes outside
 * printable ASCII shown as '?'). */
#include "movingai.h"

#include <errno.h>
#include <float.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amr/config.h"
#include "file_open.h"
#include "host_text.h"

#define HEADER_LINE_MAX 128 /* a header line is "height 512": far shorter */
#define SCEN_LINE_MAX 4096  /* buffer for one .scen line */
#define SCEN_FIELDS 9

typedef struct {
    FILE *fp;
    const char *path;
    host_msg_t msg;
    unsigned long line; /* 1-based number of the line being read */
} mai_t;

/* ------------------------------------------------------------------ */
/* Files                                                               */

static amr_err_t io_error(const mai_t *r)
{
    return host_fail(&r->msg, AMR_ERR_IO, "%s: read error: %s", r->path,
                     strerror(errno != 0 ? errno : EIO));
}

static amr_err_t open_file(mai_t *r, const char *path)
{
    r->path = path;
    r->line = 0;
    int e = 0;
    r->fp = host_open_read(path, &e);
    if (r->fp == NULL) {
        return host_fail(&r->msg, AMR_ERR_IO, "%s: cannot open: %s", path, host_open_error(e));
    }
    return AMR_OK;
}

/* ------------------------------------------------------------------ */
/* Lines and tokens                                                    */

typedef enum { LINE_OK, LINE_EOF, LINE_LONG, LINE_IO } line_status_t;

/* Reads the next line into buf (at most cap - 1 bytes, NUL-terminated;
 * NUL bytes inside are kept and counted in *len) without its LF or CRLF.
 * LINE_EOF when the file has no more bytes; a last line without a line
 * end is a line. Advances r->line. */
static line_status_t read_line(mai_t *r, char *buf, size_t cap, size_t *len)
{
    size_t n = 0;
    int ch;
    ++r->line;
    errno = 0;
    while ((ch = getc(r->fp)) != EOF && ch != '\n') {
        if (n + 1 >= cap) {
            return LINE_LONG;
        }
        buf[n++] = (char)ch;
    }
    if (ch == EOF && ferror(r->fp)) {
        return LINE_IO;
    }
    if (ch == EOF && n == 0) {
        return LINE_EOF;
    }
    if (n > 0 && buf[n - 1] == '\r') {
        --n;
    }
    buf[n] = '\0';
    *len = n;
    return LINE_OK;
}

typedef struct {
    const char *s;
    size_t len;
} tok_t;

static bool blank(char ch)
{
    return ch == ' ' || ch == '\t';
}

/* Splits s[0..len) at runs of spaces and tabs into at most max tokens;
 * returns how many there are (max + 1 when there are more). */
static size_t split(const char *s, size_t len, tok_t *tok, size_t max)
{
    size_t n = 0;
    size_t i = 0;
    for (;;) {
        while (i < len && blank(s[i])) {
            ++i;
        }
        if (i == len) {
            return n;
        }
        if (n == max) {
            return max + 1;
        }
        size_t start = i;
        while (i < len && !blank(s[i])) {
            ++i;
        }
        tok[n].s = s + start;
        tok[n].len = i - start;
        ++n;
    }
}

static bool tok_is(const tok_t *t, const char *word)
{
    return t->len == strlen(word) && memcmp(t->s, word, t->len) == 0;
}

/* Unsigned decimal digits only; saturates at UINT32_MAX. */
static bool tok_uint(const tok_t *t, uint32_t *out)
{
    uint32_t v = 0;
    if (t->len == 0) {
        return false;
    }
    for (size_t i = 0; i < t->len; ++i) {
        if (t->s[i] < '0' || t->s[i] > '9') {
            return false;
        }
        uint32_t d = (uint32_t)(t->s[i] - '0');
        v = v > (UINT32_MAX - d) / 10u ? UINT32_MAX : v * 10u + d;
    }
    *out = v;
    return true;
}

/* A finite, non-negative plain decimal: host_parse_number's grammar
 * without a sign. */
static bool tok_length(const tok_t *t, double *out)
{
    char buf[64]; /* strtod needs a terminated copy; no length is this long */
    if (t->len == 0 || t->len >= sizeof buf || t->s[0] == '+' || t->s[0] == '-') {
        return false;
    }
    memcpy(buf, t->s, t->len);
    buf[t->len] = '\0';
    return host_parse_number(buf, t->len, out) == HOST_NUMBER_OK;
}

/* ------------------------------------------------------------------ */
/* .map                                                                */

/* Reads header line r->line + 1, which must be "key value" (value NULL:
 * just "key"). */
static amr_err_t header_line(mai_t *r, const char *key, const char *expect, tok_t *value,
                             char *buf)
{
    host_shown_t sh;
    tok_t tok[2];
    size_t len = 0;
    switch (read_line(r, buf, HEADER_LINE_MAX, &len)) {
    case LINE_OK:
        break;
    case LINE_EOF:
        return host_fail(&r->msg, AMR_ERR_FORMAT, "%s: line %lu: file ends before '%s'", r->path,
                         r->line, expect);
    case LINE_LONG:
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: expected '%s', got a line longer than %d bytes", r->path,
                         r->line, expect, HEADER_LINE_MAX - 1);
    case LINE_IO:
    default:
        return io_error(r);
    }
    size_t n = split(buf, len, tok, 2);
    size_t want = value != NULL ? 2u : 1u;
    if (n != want || !tok_is(&tok[0], key)) {
        return host_fail(&r->msg, AMR_ERR_FORMAT, "%s: line %lu: expected '%s', got '%s'", r->path,
                         r->line, expect, host_show(&sh, buf, len));
    }
    if (value != NULL) {
        *value = tok[1];
    }
    return AMR_OK;
}

static amr_err_t header_side(mai_t *r, const char *key, char *buf, uint32_t *side)
{
    host_shown_t sh;
    tok_t v;
    char expect[32];
    snprintf(expect, sizeof expect, "%s N", key);
    amr_err_t rc = header_line(r, key, expect, &v, buf);
    if (rc != AMR_OK) {
        return rc;
    }
    host_show(&sh, v.s, v.len);
    if (!tok_uint(&v, side)) {
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: field '%s': value '%s' is not a number", r->path, r->line,
                         key, sh.s);
    }
    if (*side == 0) {
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: field '%s': value '%s' must be at least 1", r->path,
                         r->line, key, sh.s);
    }
    if (*side > AMR_MAP_MAX_SIDE) {
        return host_fail(&r->msg, AMR_ERR_CAPACITY,
                         "%s: line %lu: field '%s': value '%s' is too large (the map model's "
                         "largest side is %u cells)",
                         r->path, r->line, key, sh.s, (unsigned)AMR_MAP_MAX_SIDE);
    }
    return AMR_OK;
}

static bool passable(int ch)
{
    return ch == '.' || ch == 'G' || ch == 'S';
}

/* Reads the H rows (top first) into map, then checks what follows. */
/* One row's cells (row y from the top): at most w + 1 are read; the first
 * character that is no map cell is kept for the message. Returns the last
 * character read (EOF or '\n' at the end of the line). */
typedef struct {
    uint32_t x;      /* cells read, at most w + 1 */
    bool bad;
    int bad_ch;
    uint32_t bad_x;
} row_t;

static int read_row(mai_t *r, amr_map_t *map, uint32_t y, row_t *row)
{
    const uint32_t w = map->width, h = map->height;
    memset(row, 0, sizeof *row);
    for (;;) {
        int ch = getc(r->fp);
        if (ch == EOF || ch == '\n') {
            return ch;
        }
        if (ch == '\r') {
            int next = getc(r->fp);
            if (next == '\n' || next == EOF) {
                return next;
            }
            ungetc(next, r->fp);
        }
        if (ch <= 0x20 || ch >= 0x7f) { /* blank, control or not ASCII */
            if (!row->bad) {
                row->bad = true;
                row->bad_ch = ch;
                row->bad_x = row->x;
            }
        } else if (row->x < w && !passable(ch)) {
            amr_map_set(map, (int32_t)row->x, (int32_t)(h - 1u - y), true);
        }
        if (++row->x > w) {
            return ch; /* too long: stop reading, whatever follows */
        }
    }
}

/* After the rows: only empty lines may follow. */
static amr_err_t read_tail(mai_t *r, uint32_t h)
{
    for (;;) {
        int ch = getc(r->fp);
        if (ch == EOF) {
            return ferror(r->fp) ? io_error(r) : AMR_OK;
        }
        ++r->line;
        if (ch == '\r') {
            ch = getc(r->fp);
            if (ch == EOF) {
                return ferror(r->fp) ? io_error(r) : AMR_OK;
            }
        }
        if (ch != '\n') {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu: extra data after the %lu rows of the map (the height)",
                             r->path, r->line, (unsigned long)h);
        }
    }
}

static amr_err_t read_rows(mai_t *r, amr_map_t *map)
{
    const uint32_t w = map->width;
    const uint32_t h = map->height;
    for (uint32_t y = 0; y < h; ++y) {
        row_t row;
        ++r->line;
        errno = 0;
        int ch = read_row(r, map, y, &row);
        if (ch == EOF && ferror(r->fp)) {
            return io_error(r);
        }
        if (ch == EOF && row.x == 0) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu: file ends after %lu of %lu rows (the height)", r->path,
                             r->line, (unsigned long)y, (unsigned long)h);
        }
        if (row.x != w) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu (row %lu): %s%lu cells, expected %lu (the width)",
                             r->path, r->line, (unsigned long)y, row.x > w ? "more than " : "",
                             (unsigned long)(row.x > w ? w : row.x), (unsigned long)w);
        }
        if (row.bad) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu (row %lu): character 0x%02x at column %lu is not a "
                             "map cell",
                             r->path, r->line, (unsigned long)y, (unsigned)row.bad_ch,
                             (unsigned long)row.bad_x);
        }
        if (ch == EOF) {
            if (y + 1u < h) {
                return host_fail(&r->msg, AMR_ERR_FORMAT,
                                 "%s: line %lu: file ends after %lu of %lu rows (the height)",
                                 r->path, r->line, (unsigned long)y + 1ul, (unsigned long)h);
            }
            return AMR_OK;
        }
    }
    return read_tail(r, h);
}

static amr_err_t map_body(mai_t *r, double resolution, amr_host_map_t *out)
{
    host_shown_t sh;
    char buf[HEADER_LINE_MAX];
    tok_t type;
    uint32_t h = 0;
    uint32_t w = 0;
    amr_err_t rc = header_line(r, "type", "type octile", &type, buf);
    if (rc == AMR_OK && !tok_is(&type, "octile")) {
        rc = host_fail(&r->msg, AMR_ERR_FORMAT,
                       "%s: line 1: field 'type': value '%s' is not octile", r->path,
                       host_show(&sh, type.s, type.len));
    }
    if (rc == AMR_OK) {
        rc = header_side(r, "height", buf, &h);
    }
    if (rc == AMR_OK) {
        rc = header_side(r, "width", buf, &w);
    }
    if (rc == AMR_OK) {
        rc = header_line(r, "map", "map", NULL, buf);
    }
    if (rc != AMR_OK) {
        return rc;
    }
    unsigned long long cells = (unsigned long long)w * h;
    if (cells > (unsigned long long)AMR_HOST_MAP_MAX_CELLS) {
        return host_fail(&r->msg, AMR_ERR_CAPACITY,
                         "%s: map is %lu x %lu = %llu cells, more than the limit of %llu cells",
                         r->path, (unsigned long)w, (unsigned long)h, cells,
                         (unsigned long long)AMR_HOST_MAP_MAX_CELLS);
    }
    /* Only now, with both sides checked, is the size trusted. */
    size_t bytes = AMR_MAP_BYTES(w, h);
    size_t block_bytes = AMR_MAP_BLOCK_BYTES(w, h);
    size_t field_bytes = AMR_MAP_FIELD_BYTES(w, h);
    /* The cells, then their block summary (amr_map_attach_blocks), which
     * amr_map_set keeps up to date as the rows are read, then their
     * clearance field (amr_map_attach_field, built once the rows are read). */
    out->storage = calloc(bytes + block_bytes + field_bytes, 1);
    if (out->storage == NULL) {
        return host_fail(&r->msg, AMR_ERR_CAPACITY, "%s: out of memory for %lu x %lu cells",
                         r->path, (unsigned long)w, (unsigned long)h);
    }
    amr_err_t init = amr_map_init(&out->map, (uint16_t)w, (uint16_t)h, (float)resolution, 0.0f,
                                  0.0f, out->storage, bytes);
    if (init == AMR_OK) {
        init = amr_map_attach_blocks(&out->map, out->storage + bytes, block_bytes);
    }
    if (init != AMR_OK) {
        return host_fail(&r->msg, init == AMR_ERR_CAPACITY ? AMR_ERR_CAPACITY : AMR_ERR_FORMAT,
                         "%s: cannot build a %lu x %lu map with resolution %.9g (%s)", r->path,
                         (unsigned long)w, (unsigned long)h, resolution, amr_err_str(init));
    }
    rc = read_rows(r, &out->map);
    if (rc == AMR_OK) { /* cannot fail: the buffer is the size asked for */
        rc = amr_map_attach_field(&out->map, out->storage + bytes + block_bytes, field_bytes);
    }
    return rc;
}

amr_err_t amr_movingai_map_load(const char *path, double resolution, amr_host_map_t *out,
                                char *msg, size_t msg_len)
{
    mai_t r;
    memset(&r, 0, sizeof r);
    amr_err_t rc = host_load_args(&r.msg, msg, msg_len, "amr_movingai_map_load", out,
                                  sizeof *out, path, "path");
    if (rc != AMR_OK) {
        return rc;
    }
    /* amr/map.h's range, compared as the float amr_map_init gets */
    float fres = resolution >= -(double)FLT_MAX && resolution <= (double)FLT_MAX
                     ? (float)resolution
                     : 0.0f;
    if (!(fres >= AMR_MAP_MIN_RESOLUTION && fres <= AMR_MAP_MAX_RESOLUTION)) {
        return host_fail(&r.msg, AMR_ERR_ARG,
                         "%s: resolution %.9g is not a number in [%g, %g] m per cell", path,
                         resolution, (double)AMR_MAP_MIN_RESOLUTION, (double)AMR_MAP_MAX_RESOLUTION);
    }
    size_t path_len = strlen(path);
    if (path_len >= sizeof out->image_path) {
        return host_fail(&r.msg, AMR_ERR_ARG,
                         "amr_movingai_map_load: path is longer than %lu bytes",
                         (unsigned long)sizeof out->image_path - 1ul);
    }
    rc = open_file(&r, path);
    if (rc != AMR_OK) {
        return rc;
    }
    memcpy(out->image_path, path, path_len + 1);
    out->resolution = resolution;
    out->mode = AMR_MAP_MODE_TRINARY;
    rc = map_body(&r, resolution, out);
    fclose(r.fp);
    if (rc != AMR_OK) {
        amr_host_map_free(out);
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* .scen                                                               */

static const char *const scen_field[SCEN_FIELDS] = {
    "bucket", "map_name", "map_width", "map_height", "start_x",
    "start_y", "goal_x", "goal_y", "optimal_length",
};

/* One problem line (len bytes of buf) into e. */
static amr_err_t scen_entry(const mai_t *r, const char *buf, size_t len, amr_movingai_scen_t *e)
{
    host_shown_t sh;
    tok_t tok[SCEN_FIELDS];
    size_t n = split(buf, len, tok, SCEN_FIELDS);
    if (n != SCEN_FIELDS) {
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: %s%lu field%s, expected 9 (bucket map_name map_width "
                         "map_height start_x start_y goal_x goal_y optimal_length)",
                         r->path, r->line, n > SCEN_FIELDS ? "more than " : "",
                         (unsigned long)(n > SCEN_FIELDS ? SCEN_FIELDS : n), n == 1 ? "" : "s");
    }
    uint32_t v[SCEN_FIELDS] = {0};
    for (size_t i = 0; i < SCEN_FIELDS; ++i) {
        host_show(&sh, tok[i].s, tok[i].len);
        if (i == 1 || i == 8) {
            continue;
        }
        if (!tok_uint(&tok[i], &v[i])) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu: field '%s': value '%s' is not a non-negative integer",
                             r->path, r->line, scen_field[i], sh.s);
        }
        if ((i == 2 || i == 3) && (v[i] == 0 || v[i] > AMR_MOVINGAI_MAX_SIDE)) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu: field '%s': value '%s' is outside 1..%u", r->path,
                             r->line, scen_field[i], sh.s, (unsigned)AMR_MOVINGAI_MAX_SIDE);
        }
        if (i >= 4 && v[i] >= v[(i % 2 == 0) ? 2 : 3]) {
            return host_fail(&r->msg, AMR_ERR_FORMAT,
                             "%s: line %lu: field '%s': value '%s' is outside the map (%s %lu)",
                             r->path, r->line, scen_field[i], sh.s, i % 2 == 0 ? "width" : "height",
                             (unsigned long)v[(i % 2 == 0) ? 2 : 3]);
        }
    }
    if (host_has_control(tok[1].s, tok[1].len) || tok[1].len >= sizeof e->map_name) {
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: field 'map_name': value '%s' is %s", r->path, r->line,
                         host_show(&sh, tok[1].s, tok[1].len),
                         tok[1].len >= sizeof e->map_name ? "too long" : "not a file name");
    }
    double len_cells = 0.0;
    if (!tok_length(&tok[8], &len_cells)) {
        return host_fail(&r->msg, AMR_ERR_FORMAT,
                         "%s: line %lu: field 'optimal_length': value '%s' is not a finite "
                         "number >= 0",
                         r->path, r->line, host_show(&sh, tok[8].s, tok[8].len));
    }
    e->bucket = v[0];
    memcpy(e->map_name, tok[1].s, tok[1].len);
    e->map_name[tok[1].len] = '\0';
    e->map_width = v[2];
    e->map_height = v[3];
    e->start_x = v[4];
    e->start_y = v[5];
    e->goal_x = v[6];
    e->goal_y = v[7];
    e->optimal_length = len_cells;
    e->line = (uint32_t)(r->line < UINT32_MAX ? r->line : UINT32_MAX);
    return AMR_OK;
}

static bool all_blank(const char *s, size_t len)
{
    for (size_t i = 0; i < len; ++i) {
        if (!blank(s[i])) {
            return false;
        }
    }
    return true;
}

static amr_err_t scen_body(mai_t *r, amr_movingai_scen_t *entries, size_t cap, size_t *n)
{
    host_shown_t sh;
    tok_t tok[2];
    size_t len = 0;
    char *buf = malloc(SCEN_LINE_MAX);
    if (buf == NULL) {
        return host_fail(&r->msg, AMR_ERR_CAPACITY, "%s: out of memory", r->path);
    }
    amr_err_t rc = AMR_OK;
    switch (read_line(r, buf, SCEN_LINE_MAX, &len)) {
    case LINE_OK: {
        size_t k = split(buf, len, tok, 2);
        if (k != 2 || !tok_is(&tok[0], "version") ||
            !(tok_is(&tok[1], "1") || tok_is(&tok[1], "1.0"))) {
            rc = host_fail(&r->msg, AMR_ERR_FORMAT, "%s: line 1: expected 'version 1', got '%s'",
                           r->path, host_show(&sh, buf, len));
        }
        break;
    }
    case LINE_EOF:
        rc = host_fail(&r->msg, AMR_ERR_FORMAT, "%s: line 1: file is empty, expected 'version 1'",
                       r->path);
        break;
    case LINE_LONG:
        rc = host_fail(&r->msg, AMR_ERR_FORMAT,
                       "%s: line 1: expected 'version 1', got a line longer than %d bytes", r->path,
                       SCEN_LINE_MAX - 1);
        break;
    case LINE_IO:
    default:
        rc = io_error(r);
        break;
    }
    while (rc == AMR_OK) {
        amr_movingai_scen_t e;
        line_status_t st = read_line(r, buf, SCEN_LINE_MAX, &len);
        if (st == LINE_EOF) {
            break;
        }
        if (st == LINE_IO) {
            rc = io_error(r);
        } else if (st == LINE_LONG) {
            rc = host_fail(&r->msg, AMR_ERR_FORMAT, "%s: line %lu is longer than %d bytes", r->path,
                           r->line, SCEN_LINE_MAX - 1);
        } else if (all_blank(buf, len)) {
            continue;
        } else if ((rc = scen_entry(r, buf, len, &e)) != AMR_OK) {
            /* message written */
        } else if (entries == NULL) {
            ++*n; /* counting only */
        } else if (*n == cap) {
            rc = host_fail(&r->msg, AMR_ERR_CAPACITY,
                           "%s: line %lu: more than %lu entries (the caller's capacity)", r->path,
                           r->line, (unsigned long)cap);
        } else {
            entries[(*n)++] = e;
        }
    }
    free(buf);
    return rc;
}

amr_err_t amr_movingai_scen_load(const char *path, amr_movingai_scen_t *entries, size_t cap,
                                 size_t *n, char *msg, size_t msg_len)
{
    mai_t r;
    memset(&r, 0, sizeof r);
    host_msg_start(&r.msg, msg, msg_len);
    if (n == NULL) {
        return host_fail(&r.msg, AMR_ERR_ARG, "amr_movingai_scen_load: n is NULL");
    }
    *n = 0;
    if (path == NULL || (entries == NULL && cap != 0)) {
        return host_fail(&r.msg, AMR_ERR_ARG, "amr_movingai_scen_load: %s is NULL",
                         path == NULL ? "path" : "entries");
    }
    amr_err_t rc = open_file(&r, path);
    if (rc != AMR_OK) {
        return rc;
    }
    rc = scen_body(&r, entries, cap, n);
    fclose(r.fp);
    if (rc != AMR_OK) {
        *n = 0;
    }
    return rc;
}

amr_err_t amr_movingai_cell_centre(const amr_map_t *map, uint32_t x, uint32_t y, float xy[2])
{
    if (map == NULL || xy == NULL) {
        return AMR_ERR_ARG;
    }
    if (x >= map->width || y >= map->height) {
        return AMR_ERR_RANGE;
    }
    double res = (double)map->resolution;
    xy[0] = (float)((double)map->origin_x + ((double)x + 0.5) * res);
    xy[1] = (float)((double)map->origin_y + ((double)(map->height - 1u - y) + 0.5) * res);
    return AMR_OK;
}
