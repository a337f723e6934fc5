#include "lcm_out.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "file_open.h"

/* lcm_create(url) with liblcm's own stderr lines (1 to 3 for a bad URL,
 * before ours) caught in a temporary file: on failure why gets the last
 * of them (tcpq's first is "connecting..."), for our one line; on success
 * they go to stderr as they were (a warning about an option, say). */
static lcm_t *create_quietly(const char *url, char *why, size_t why_len)
{
    why[0] = '\0';
    FILE *tmp = tmpfile();
    int saved = tmp != NULL ? dup(STDERR_FILENO) : -1;
    fflush(stderr);
    if (saved < 0 || dup2(fileno(tmp), STDERR_FILENO) < 0) {
        if (saved >= 0) {
            close(saved);
        }
        if (tmp != NULL) {
            fclose(tmp);
        }
        return lcm_create(url); /* cannot catch them: let them through */
    }
    lcm_t *lcm = lcm_create(url);
    fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    rewind(tmp);
    char line[256];
    while (fgets(line, sizeof line, tmp) != NULL) {
        if (lcm != NULL) {
            fputs(line, stderr);
            continue;
        }
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] != '\0') {
            snprintf(why, why_len, "%.150s", strncmp(line, "Error: ", 7) == 0 ? line + 7 : line);
        }
    }
    fclose(tmp);
    return lcm;
}

bool lcm_out_open(lcm_out_t *out, hal_ctx_t *hal, const char *url, const char *log_path,
                  char *msg, size_t msg_len)
{
    memset(out, 0, sizeof *out);
    out->hal = hal;
    if (url != NULL && url[0] != '\0') {
        /* Check the provider first: liblcm prints its own complaint for an
         * unknown one, and the user should get one line from us. */
        static const char *const providers[] = {"udpm://", "memq://", "file://", "tcpq://"};
        bool known = false;
        for (unsigned i = 0; i < sizeof providers / sizeof providers[0]; ++i) {
            known = known || strncmp(url, providers[i], strlen(providers[i])) == 0;
        }
        if (!known) {
            snprintf(msg, msg_len, "--lcm-url: '%s' has no known LCM provider (udpm://, memq://, "
                                   "file://, tcpq://)", url);
            return false;
        }
        char why[200];
        out->lcm = create_quietly(url, why, sizeof why);
        if (out->lcm == NULL) {
            snprintf(msg, msg_len, "--lcm-url: cannot open LCM URL '%s'%s%s%s", url,
                     why[0] != '\0' ? " (" : "", why, why[0] != '\0' ? ")" : "");
            return false;
        }
    }
    if (log_path != NULL) {
        /* liblcm opens the log itself (fopen, which blocks on a FIFO):
         * check the path first */
        int e = 0;
        bool writable = host_check_write(log_path, &e);
        errno = 0;
        out->log = writable ? lcm_eventlog_create(log_path, "w") : NULL;
        if (out->log == NULL) {
            const char *why = !writable ? host_open_error(e)
                              : errno   ? strerror(errno)
                                        : "lcm_eventlog_create failed";
            snprintf(msg, msg_len, "--log: cannot write '%s': %s", log_path, why);
            if (out->lcm != NULL) {
                lcm_destroy(out->lcm);
                out->lcm = NULL;
            }
            return false;
        }
    }
    return true;
}

void lcm_out_send(void *user, const char *channel, const uint8_t *data, uint32_t len)
{
    lcm_out_t *out = user;
    if (out->lcm != NULL) {
        if (lcm_publish(out->lcm, channel, data, len) != 0) {
            out->errors++;
        }
        /* The simulation runs far faster than real time; a burst of a few
         * hundred datagrams overflows small receive queues (lcm-logger keeps
         * 30). A short pause per message keeps live receivers whole. */
        struct timespec pause = {0, AMR_LCM_PACE_NS};
        nanosleep(&pause, NULL);
    }
    if (out->log != NULL) {
        lcm_eventlog_event_t ev;
        memset(&ev, 0, sizeof ev);
        ev.timestamp = (int64_t)hal_time_us(out->hal);
        ev.channellen = (int32_t)strlen(channel);
        ev.channel = (char *)channel;
        ev.datalen = (int32_t)len;
        ev.data = (void *)data;
        /* after the first lost event the log stops: what it holds stays a
         * readable prefix, and the run ends with exit 1 (lcm_out_close) */
        errno = 0;
        if (out->log_err != 0 || lcm_eventlog_write_event(out->log, &ev) != 0) {
            out->errors++;
            out->log_err = out->log_err != 0 ? out->log_err : errno != 0 ? errno : EIO;
        }
    }
    out->events++;
}

bool lcm_out_close(lcm_out_t *out)
{
    if (out->log != NULL) {
        /* lcm_eventlog_destroy flushes and closes but returns nothing: the
         * last buffered events are flushed and checked here (a failed flush
         * drops the buffer, so ferror is the only trace of an earlier one) */
        FILE *f = ((lcm_eventlog_t *)out->log)->f;
        errno = 0;
        if ((fflush(f) != 0 || ferror(f)) && out->log_err == 0) {
            out->log_err = errno != 0 ? errno : EIO;
        }
        lcm_eventlog_destroy(out->log);
        out->log = NULL;
    }
    if (out->lcm != NULL) {
        lcm_destroy(out->lcm);
        out->lcm = NULL;
    }
    return out->log_err == 0;
}
