/* libyaml event-API helpers shared by the host's strict YAML loaders
 * (map_load.c, scenario_load.c): one pass, no document tree, the file read
 * through a handler that stops at a size limit, and every failure one line
 * (host_text.h) naming the file, the field and the value.
 *
 * Conventions: a function that returns an event (yaml_ev_next,
 * yaml_ev_next_item, yaml_ev_get_scalar) hands it to the caller, who
 * deletes it; on failure there is nothing to delete. A function that takes an event the caller has
 * read (yaml_ev_unexpected, yaml_ev_as_scalar) deletes it whenever it
 * fails. Field names in messages are paths such as 'robots[1].start[0]';
 * `want` names what the field should hold, e.g. "a number". */
#ifndef AMR_HOST_YAML_EV_H
#define AMR_HOST_YAML_EV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include <yaml.h>

#include "amr/err.h"
#include "host_text.h"

typedef struct {
    FILE *fp;
    size_t max_bytes; /* largest file accepted */
    size_t total;     /* bytes handed to libyaml so far */
    int read_errno;   /* errno of a failed read, 0 if none */
    bool too_big;     /* stopped at max_bytes */
} yaml_ev_src_t;

/* An open YAML file. The parser reads through &src, so a yaml_ev_t must
 * not be moved or copied between yaml_ev_open and yaml_ev_close. */
typedef struct {
    yaml_parser_t parser;
    yaml_ev_src_t src;
    const char *path;      /* the file, first in every message */
    const char *file_kind; /* "...: not a <file_kind> file" when too large */
    host_msg_t msg;
} yaml_ev_t;

/* Opens path for reading at most max_bytes; file_kind names the format
 * in the message for a larger file, e.g. "map_server YAML". Fails with
 * AMR_ERR_IO ("<path>: cannot open: <why>") or AMR_ERR_CAPACITY; there is
 * then nothing to close. */
amr_err_t yaml_ev_open(yaml_ev_t *y, const char *path, size_t max_bytes, const char *file_kind,
                       const host_msg_t *msg);

void yaml_ev_close(yaml_ev_t *y);

/* The next event, or a message for why there is none: a read error, the
 * size limit, out of memory, a YAML reader or syntax error. */
amr_err_t yaml_ev_next(yaml_ev_t *y, yaml_event_t *ev);

/* The next item of a collection whose start has been read: *end is true
 * when the event is the collection's end (end_type: YAML_SEQUENCE_END_EVENT
 * or YAML_MAPPING_END_EVENT), which is deleted here; otherwise *ev holds
 * the item's first event, for the caller to delete. */
amr_err_t yaml_ev_next_item(yaml_ev_t *y, yaml_event_type_t end_type, yaml_event_t *ev,
                            bool *end);

/* "a scalar", "a sequence", "a mapping", "an alias", for messages. */
const char *yaml_ev_kind(const yaml_event_t *ev);

/* Reports that ev (deleted here) is not the `want` that field needs:
 *   aliases are not supported | value '<v>' is not <want> |
 *   expected <want>, got <kind>
 * Always fails (AMR_ERR_FORMAT). */
amr_err_t yaml_ev_unexpected(const yaml_ev_t *y, yaml_event_t *ev, const char *field,
                             const char *want);

/* Checks that ev (already read) is a scalar without NUL bytes, which the
 * loaders then use as a C string; otherwise deletes it and fails. */
amr_err_t yaml_ev_as_scalar(const yaml_ev_t *y, yaml_event_t *ev, const char *field,
                            const char *want);

/* The next event, which must be a scalar (see yaml_ev_as_scalar). */
amr_err_t yaml_ev_get_scalar(yaml_ev_t *y, const char *field, const char *want, yaml_event_t *ev);

/* The number of the scalar event ev (host_parse_number's rules; ev stays
 * the caller's), shown in *shown for further messages; AMR_ERR_FORMAT with
 * "<path>: <label>: value '...' is not a number" (or "not a finite
 * number") otherwise. Whether it fits a float is the caller's check. */
amr_err_t yaml_ev_number(const yaml_ev_t *y, const yaml_event_t *ev, const char *label,
                         double *out, host_shown_t *shown);

/* The number of the scalar event ev (deleted here), finite and finite as
 * a float; shown receives the text, for the caller's range messages.
 * "<path>: field '<label>': value '...' is out of range" (or
 * yaml_ev_number's message) otherwise. */
amr_err_t yaml_ev_scalar_float(const yaml_ev_t *y, yaml_event_t *ev, const char *label,
                               double *out, host_shown_t *shown);

/* yaml_ev_scalar_float of the next event, which must be a scalar. */
amr_err_t yaml_ev_get_float(yaml_ev_t *y, const char *label, double *out, host_shown_t *shown);

/* The next event, a string of 1..cap-1 bytes without control characters
 * and not YAML's null, into buf (cap 0: any scalar, ignored). */
amr_err_t yaml_ev_get_string(yaml_ev_t *y, const char *label, char *buf, size_t cap);

/* The next event must start a collection of the given type (it is deleted
 * here either way). */
amr_err_t yaml_ev_get_start(yaml_ev_t *y, const char *field, yaml_event_type_t type,
                            const char *want);

/* Reads the stream up to and including the start of the root mapping:
 * exactly one document must follow, whose root is a mapping of `fields`
 * fields (e.g. "map_server": "empty file: expected map_server fields"). */
amr_err_t yaml_ev_begin_document(yaml_ev_t *y, const char *fields);

/* After the root mapping's end: the end of the document, then of the
 * stream ("more than one YAML document" otherwise). */
amr_err_t yaml_ev_end_document(yaml_ev_t *y);

/* A mapping of known fields, each allowed once. */
typedef struct {
    const char *owner;        /* "" at the top, else e.g. "robots[2]": prefixes field paths */
    const char *const *names; /* the fields this mapping may hold */
    int count;                /* at most the bits of `seen` */
    const char *known;        /* in parentheses after an unknown field, e.g. "expected id" */
    unsigned seen;            /* bit per field, 0 to begin with */
} yaml_ev_fields_t;

/* Reads the value of the field m->names[field] (path `label`) of a
 * mapping, all of its events; ctx is the caller's. */
typedef amr_err_t (*yaml_ev_field_parser_t)(yaml_ev_t *y, int field, const char *label,
                                            void *ctx);

/* Reads the rest of a mapping whose start has been read: for each key, a
 * known field not seen before (unknown fields, duplicate fields and keys
 * that are not scalars are errors), parse_field reads the value. The
 * field's path is owner.name. */
amr_err_t yaml_ev_read_fields(yaml_ev_t *y, yaml_ev_fields_t *m, yaml_ev_field_parser_t parse_field,
                              void *ctx);

/* Fails for the first field, in m->names order, that is required (its bit
 * set in `required`) but was not seen: "missing field '<path>'". */
amr_err_t yaml_ev_check_required(const yaml_ev_t *y, const yaml_ev_fields_t *m,
                                 unsigned required);

#endif
