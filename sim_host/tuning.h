/* --set NAME=VALUE[,NAME=VALUE...]: the named parameters of plan, run and
 * bench (amr_tuning_t, docs/equations.md "Named parameters"). Each name is
 * an addition to the paper's algorithm or one of its errata; a name not
 * given takes the mode's value (the paper's with --paper, else ours), so a
 * run without --set is the one it always was. */
#ifndef AMR_HOST_TUNING_H
#define AMR_HOST_TUNING_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "amr/swarm.h"

/* What the --set options of one command line gave. */
typedef struct {
    amr_tuning_t given;  /* the given values (the others unused) */
    uint32_t mask;       /* bit i: the i-th name was given */
    uint16_t waypoints;  /* K; 0 when not given */
    bool eq5_printed;    /* run: the plant turns by (v_l - v_r) Ts / L */
    char text[256];      /* every --set value as given, joined by ',' (the JSON's "set") */
} host_set_t;

/* Parses one --set value (opt is the option as typed) into s: false with
 * one line in msg naming the option, the name and the value for an
 * unknown name, a bad or out-of-range value, a name given twice, or a
 * name this command does not take (run_cmd: the command is run). */
bool host_set_parse(host_set_t *s, const char *opt, const char *v, bool run_cmd, char *msg,
                    size_t len);

/* The tuning of a command line into out: the mode's defaults with the
 * given names over them. false when no tuning name was given (the
 * request's tuning stays NULL: the core's own defaults, bit for bit). */
bool host_set_resolve(const host_set_t *s, bool paper, amr_tuning_t *out);

/* The --set part of a command's --help: every name, its meaning, the
 * paper's value and the default mode's (run_cmd: with eq5). */
void host_set_help(FILE *f, bool run_cmd);

#endif
