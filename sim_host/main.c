/* amr_sim: the host simulator's command line (DESIGN.md section 3).
 *   amr_sim plan|run|bench|demo [options]   (amr_sim <command> --help)
 * Exit status: 0 done, 2 no path (or a robot did not arrive), 1 bad input
 * or usage, or output lost (a failed write to stdout or an output file). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "errors.h"
#include "output.h"
#include "plan.h"
#include "run.h"

typedef struct {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *what;
} command_t;

static const command_t k_commands[] = {
    {"plan", cmd_plan, "plan one path and print it as JSON"},
    {"run", cmd_run, "plan, then drive the mission on the simulated robot(s); JSON summary"},
    {"bench", cmd_bench, "algorithms x problems x seeds: CSV rows and a Markdown summary"},
    {"demo", cmd_demo, "the paper's five optimizers and the default planner on one map,\n"
                       "         over several seeds, as a Table-3-style comparison"},
};
#define N_COMMANDS (sizeof k_commands / sizeof k_commands[0])

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        return usage_error("missing command: usage: amr_sim plan|run|bench|demo [options] (see --help)");
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0) {
        printf("usage: amr_sim <command> [options]\n\ncommands:\n");
        for (unsigned i = 0; i < N_COMMANDS; ++i) {
            printf("  %-6s %s\n", k_commands[i].name, k_commands[i].what);
        }
        printf("\nRun 'amr_sim <command> --help' for a command's options.\n");
        return EXIT_SUCCESS;
    }
    for (unsigned i = 0; i < N_COMMANDS; ++i) {
        if (strcmp(cmd, k_commands[i].name) == 0) {
            return k_commands[i].fn(argc, argv);
        }
    }
    char msg[MSG_LEN];
    snprintf(msg, sizeof msg, "unknown command '%s' (plan, run, bench, demo; see --help)", cmd);
    return usage_error(msg);
}

/* Every command's output is checked at the end: stdout flushed and closed,
 * exit 1 with one line when anything written to it was lost (DESIGN.md 3). */
int main(int argc, char **argv)
{
    /* a reader that went away is a failed write (EPIPE, exit 1 with its
     * line), not a death by SIGPIPE */
    signal(SIGPIPE, SIG_IGN);
    return out_finish_stdout(dispatch(argc, argv));
}
