/* libyaml event helpers of the host's YAML loaders (yaml_ev.h). */
#include "yaml_ev.h"

#include <errno.h>
#include <string.h>

#include "file_open.h"

/* libyaml read handler over a FILE that remembers why it stopped: a read
 * error or the size limit, so that yaml_ev_next can say which. The limit
 * keeps libyaml's buffers small whatever the file holds. */
static int read_bounded(void *data, unsigned char *buffer, size_t size, size_t *size_read)
{
    yaml_ev_src_t *src = data;
    errno = 0;
    size_t n = fread(buffer, 1, size, src->fp);
    if (n < size && ferror(src->fp)) {
        src->read_errno = errno != 0 ? errno : EIO;
        return 0;
    }
    if (n > src->max_bytes - src->total) {
        src->too_big = true;
        return 0;
    }
    src->total += n;
    *size_read = n;
    return 1;
}

amr_err_t yaml_ev_open(yaml_ev_t *y, const char *path, size_t max_bytes, const char *file_kind,
                       const host_msg_t *msg)
{
    memset(y, 0, sizeof *y);
    y->path = path;
    y->file_kind = file_kind;
    y->msg = *msg;
    y->src.max_bytes = max_bytes;
    int e = 0;
    y->src.fp = host_open_read(path, &e);
    if (y->src.fp == NULL) {
        return host_fail(msg, AMR_ERR_IO, "%s: cannot open: %s", path, host_open_error(e));
    }
    if (!yaml_parser_initialize(&y->parser)) {
        fclose(y->src.fp);
        return host_fail(msg, AMR_ERR_CAPACITY, "%s: out of memory while parsing YAML", path);
    }
    yaml_parser_set_input(&y->parser, read_bounded, &y->src);
    return AMR_OK;
}

void yaml_ev_close(yaml_ev_t *y)
{
    yaml_parser_delete(&y->parser);
    fclose(y->src.fp);
}

amr_err_t yaml_ev_next(yaml_ev_t *y, yaml_event_t *ev)
{
    if (yaml_parser_parse(&y->parser, ev)) {
        return AMR_OK;
    }
    const yaml_parser_t *p = &y->parser;
    if (y->src.read_errno != 0) {
        return host_fail(&y->msg, AMR_ERR_IO, "%s: read error: %s", y->path,
                         strerror(y->src.read_errno));
    }
    if (y->src.too_big) {
        return host_fail(&y->msg, AMR_ERR_FORMAT,
                         "%s: file is larger than %lu bytes: not a %s file", y->path,
                         (unsigned long)y->src.max_bytes, y->file_kind);
    }
    if (p->error == YAML_MEMORY_ERROR) {
        return host_fail(&y->msg, AMR_ERR_CAPACITY, "%s: out of memory while parsing YAML",
                         y->path);
    }
    const char *problem = p->problem != NULL ? p->problem : "unknown problem";
    if (p->error == YAML_READER_ERROR) {
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: YAML error at byte %lu: %s", y->path,
                         (unsigned long)p->problem_offset, problem);
    }
    return host_fail(&y->msg, AMR_ERR_FORMAT,
                     "%s: YAML syntax error at line %lu, column %lu: %s%s%s", y->path,
                     (unsigned long)p->problem_mark.line + 1ul,
                     (unsigned long)p->problem_mark.column + 1ul, problem,
                     p->context != NULL ? " " : "", p->context != NULL ? p->context : "");
}

amr_err_t yaml_ev_next_item(yaml_ev_t *y, yaml_event_type_t end_type, yaml_event_t *ev,
                            bool *end)
{
    *end = false;
    amr_err_t rc = yaml_ev_next(y, ev);
    if (rc == AMR_OK && ev->type == end_type) {
        yaml_event_delete(ev);
        *end = true;
    }
    return rc;
}

const char *yaml_ev_kind(const yaml_event_t *ev)
{
    switch (ev->type) {
    case YAML_SCALAR_EVENT: return "a scalar";
    case YAML_SEQUENCE_START_EVENT: return "a sequence";
    case YAML_MAPPING_START_EVENT: return "a mapping";
    case YAML_ALIAS_EVENT: return "an alias";
    default: return "a YAML structure";
    }
}

amr_err_t yaml_ev_unexpected(const yaml_ev_t *y, yaml_event_t *ev, const char *field,
                             const char *want)
{
    host_shown_t shown;
    amr_err_t rc;
    if (ev->type == YAML_ALIAS_EVENT) {
        rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field '%s': aliases are not supported",
                       y->path, field);
    } else if (ev->type == YAML_SCALAR_EVENT) {
        rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is not %s", y->path,
                       field,
                       host_show(&shown, (const char *)ev->data.scalar.value,
                                 ev->data.scalar.length),
                       want);
    } else {
        rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field '%s': expected %s, got %s", y->path,
                       field, want, yaml_ev_kind(ev));
    }
    yaml_event_delete(ev);
    return rc;
}

amr_err_t yaml_ev_as_scalar(const yaml_ev_t *y, yaml_event_t *ev, const char *field,
                            const char *want)
{
    if (ev->type != YAML_SCALAR_EVENT) {
        return yaml_ev_unexpected(y, ev, field, want);
    }
    if (memchr(ev->data.scalar.value, '\0', ev->data.scalar.length) != NULL) {
        yaml_event_delete(ev);
        return host_fail(&y->msg, AMR_ERR_FORMAT,
                         "%s: field '%s': value contains a NUL character", y->path, field);
    }
    return AMR_OK;
}

amr_err_t yaml_ev_get_scalar(yaml_ev_t *y, const char *field, const char *want, yaml_event_t *ev)
{
    amr_err_t rc = yaml_ev_next(y, ev);
    return rc != AMR_OK ? rc : yaml_ev_as_scalar(y, ev, field, want);
}

amr_err_t yaml_ev_get_start(yaml_ev_t *y, const char *field, yaml_event_type_t type,
                            const char *want)
{
    yaml_event_t ev;
    amr_err_t rc = yaml_ev_next(y, &ev);
    if (rc != AMR_OK) {
        return rc;
    }
    if (ev.type != type) {
        return yaml_ev_unexpected(y, &ev, field, want);
    }
    yaml_event_delete(&ev);
    return AMR_OK;
}

/* Reads one event for its type only (stream and document markers). */
static amr_err_t next_type(yaml_ev_t *y, yaml_event_type_t *type)
{
    yaml_event_t ev;
    amr_err_t rc = yaml_ev_next(y, &ev);
    if (rc == AMR_OK) {
        *type = ev.type;
        yaml_event_delete(&ev);
    }
    return rc;
}

amr_err_t yaml_ev_begin_document(yaml_ev_t *y, const char *fields)
{
    yaml_event_type_t type;
    amr_err_t rc = next_type(y, &type); /* STREAM-START */
    if (rc == AMR_OK) {
        rc = next_type(y, &type); /* DOCUMENT-START, unless the stream is empty */
    }
    if (rc != AMR_OK) {
        return rc;
    }
    if (type == YAML_STREAM_END_EVENT) {
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: empty file: expected %s fields", y->path,
                         fields);
    }
    yaml_event_t ev;
    rc = yaml_ev_next(y, &ev); /* the document's root */
    if (rc != AMR_OK) {
        return rc;
    }
    if (ev.type != YAML_MAPPING_START_EVENT) {
        bool empty = ev.type == YAML_SCALAR_EVENT && ev.data.scalar.length == 0;
        const char *kind = yaml_ev_kind(&ev);
        yaml_event_delete(&ev);
        if (empty) {
            return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: empty document: expected %s fields",
                             y->path, fields);
        }
        return host_fail(&y->msg, AMR_ERR_FORMAT,
                         "%s: top level is %s, expected a mapping of %s fields", y->path, kind,
                         fields);
    }
    yaml_event_delete(&ev);
    return AMR_OK;
}

amr_err_t yaml_ev_end_document(yaml_ev_t *y)
{
    yaml_event_type_t type;
    amr_err_t rc = next_type(y, &type); /* DOCUMENT-END */
    if (rc == AMR_OK) {
        rc = next_type(y, &type);
    }
    if (rc == AMR_OK && type != YAML_STREAM_END_EVENT) {
        rc = host_fail(&y->msg, AMR_ERR_FORMAT, "%s: more than one YAML document", y->path);
    }
    return rc;
}

/* Reads the next key of the mapping: *field is its index in m->names, or
 * -1 at the end of the mapping; label (label_len bytes) receives the
 * field's path. */
static amr_err_t next_field(yaml_ev_t *y, yaml_ev_fields_t *m, int *field, char *label,
                            size_t label_len)
{
    yaml_event_t ev;
    host_shown_t shown;
    bool end = false;
    *field = -1;
    amr_err_t rc = yaml_ev_next_item(y, YAML_MAPPING_END_EVENT, &ev, &end);
    if (rc != AMR_OK || end) {
        return rc;
    }
    const char *sep = m->owner[0] != '\0' ? "." : "";
    if (ev.type != YAML_SCALAR_EVENT) {
        const char *kind = yaml_ev_kind(&ev);
        yaml_event_delete(&ev);
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s%sa field name must be a string, got %s",
                         y->path, m->owner, m->owner[0] != '\0' ? ": " : "", kind);
    }
    const char *key = (const char *)ev.data.scalar.value;
    size_t len = ev.data.scalar.length;
    for (int i = 0; i < m->count && *field < 0; ++i) {
        if (strlen(m->names[i]) == len && memcmp(m->names[i], key, len) == 0) {
            *field = i;
        }
    }
    host_show(&shown, key, len);
    yaml_event_delete(&ev);
    if (*field < 0) {
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: unknown field '%s%s%s' (%s)", y->path,
                         m->owner, sep, shown.s, m->known);
    }
    snprintf(label, label_len, "%s%s%s", m->owner, sep, m->names[*field]);
    if (m->seen & (1u << *field)) {
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: duplicate field '%s'", y->path, label);
    }
    m->seen |= 1u << *field;
    return AMR_OK;
}

amr_err_t yaml_ev_read_fields(yaml_ev_t *y, yaml_ev_fields_t *m, yaml_ev_field_parser_t parse_field,
                              void *ctx)
{
    char label[64]; /* owner.name: "robots[7].planner" at the longest */
    for (;;) {
        int field;
        amr_err_t rc = next_field(y, m, &field, label, sizeof label);
        if (rc == AMR_OK && field >= 0) {
            rc = parse_field(y, field, label, ctx);
        }
        if (rc != AMR_OK || field < 0) {
            return rc;
        }
    }
}

amr_err_t yaml_ev_check_required(const yaml_ev_t *y, const yaml_ev_fields_t *m,
                                 unsigned required)
{
    for (int i = 0; i < m->count; ++i) {
        if ((required & (1u << i)) && !(m->seen & (1u << i))) {
            return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: missing field '%s%s%s'", y->path,
                             m->owner, m->owner[0] != '\0' ? "." : "", m->names[i]);
        }
    }
    return AMR_OK;
}

amr_err_t yaml_ev_number(const yaml_ev_t *y, const yaml_event_t *ev, const char *label,
                         double *out, host_shown_t *shown)
{
    const char *s = (const char *)ev->data.scalar.value;
    size_t len = ev->data.scalar.length;
    host_number_t st = host_parse_number(s, len, out);
    host_show(shown, s, len);
    if (st == HOST_NUMBER_OK) {
        return AMR_OK;
    }
    return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: %s: value '%s' is %s", y->path, label, shown->s,
                     st == HOST_NUMBER_NONFINITE ? "not a finite number" : "not a number");
}

amr_err_t yaml_ev_scalar_float(const yaml_ev_t *y, yaml_event_t *ev, const char *label,
                               double *out, host_shown_t *shown)
{
    double v = 0.0;
    char field[160];
    snprintf(field, sizeof field, "field '%s'", label);
    amr_err_t rc = yaml_ev_number(y, ev, field, &v, shown);
    yaml_event_delete(ev);
    if (rc != AMR_OK) {
        return rc;
    }
    if (!host_fits_float(v)) {
        return host_fail(&y->msg, AMR_ERR_FORMAT, "%s: field '%s': value '%s' is out of range",
                         y->path, label, shown->s);
    }
    *out = v;
    return AMR_OK;
}

amr_err_t yaml_ev_get_float(yaml_ev_t *y, const char *label, double *out, host_shown_t *shown)
{
    yaml_event_t ev;
    amr_err_t rc = yaml_ev_get_scalar(y, label, "a number", &ev);
    return rc != AMR_OK ? rc : yaml_ev_scalar_float(y, &ev, label, out, shown);
}

amr_err_t yaml_ev_get_string(yaml_ev_t *c, const char *label, char *buf, size_t cap)
{
    yaml_event_t ev;
    host_shown_t sh;
    amr_err_t rc = yaml_ev_get_scalar(c, label, "a string", &ev);
    if (rc != AMR_OK || cap == 0) {
        if (rc == AMR_OK) {
            yaml_event_delete(&ev);
        }
        return rc;
    }
    const char *s = (const char *)ev.data.scalar.value;
    size_t len = ev.data.scalar.length;
    host_show(&sh, s, len);
    bool null = ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
                (strcmp(s, "~") == 0 || strcmp(s, "null") == 0 || strcmp(s, "Null") == 0 ||
                 strcmp(s, "NULL") == 0);
    if (len == 0) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT, "%s: field '%s': value is empty", c->path, label);
    } else if (null) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                       "%s: field '%s': value '%s' is null, expected a string", c->path, label,
                       sh.s);
    } else if (len >= cap) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                       "%s: field '%s': value '%s' is longer than %lu bytes", c->path, label, sh.s,
                       (unsigned long)(cap - 1));
    } else if (host_has_control(s, len)) {
        rc = host_fail(&c->msg, AMR_ERR_FORMAT,
                       "%s: field '%s': value '%s' contains a control character", c->path, label,
                       sh.s);
    } else {
        memcpy(buf, s, len);
        buf[len] = '\0';
    }
    yaml_event_delete(&ev);
    return rc;
}
