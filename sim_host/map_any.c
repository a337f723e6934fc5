/* amr_host_map_load_any: the one entry point for any map file amr_sim
 * takes (map_load.h): MovingAI grids to movingai.c, everything else to the
 * map_server loader (map_load.c). */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "file_open.h"
#include "map_load.h"
#include "movingai.h"

/* ------------------------------------------------------------------ */
/* Any map file                                                        */

/* True when the file's first line is "type octile" (blanks between and
 * around the words, as the MovingAI reader accepts them, and a CR before
 * the LF). A file that cannot be opened or read is not: the map_server
 * loader then says why. Only regular files are looked into, so that a
 * pipe is read once, by the loader. */
static bool first_line_is_octile(const char *path)
{
    char line[64];
    size_t n = 0;
    int e = 0;
    FILE *fp = host_open_read(path, &e);
    if (fp == NULL) {
        return false;
    }
    int c;
    while ((c = getc(fp)) != EOF && c != '\n' && n < sizeof line - 1) {
        line[n++] = (char)c;
    }
    bool complete = c == '\n' || (c == EOF && !ferror(fp));
    fclose(fp);
    if (!complete) {
        return false;
    }
    if (n > 0 && line[n - 1] == '\r') {
        --n;
    }
    size_t i = 0;
    while (i < n && (line[i] == ' ' || line[i] == '\t')) {
        ++i;
    }
    if (n - i < 4 || memcmp(line + i, "type", 4) != 0) {
        return false;
    }
    i += 4;
    size_t blanks = i;
    while (i < n && (line[i] == ' ' || line[i] == '\t')) {
        ++i;
    }
    if (i == blanks || n - i < 6 || memcmp(line + i, "octile", 6) != 0) {
        return false;
    }
    for (i += 6; i < n; ++i) {
        if (line[i] != ' ' && line[i] != '\t') {
            return false;
        }
    }
    return true;
}

static bool has_map_extension(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot != NULL && strchr(dot, '/') == NULL && strcmp(dot, ".map") == 0;
}

amr_host_map_format_t amr_host_map_format(const char *path)
{
    if (path != NULL && (has_map_extension(path) || first_line_is_octile(path))) {
        return AMR_HOST_MAP_MOVINGAI;
    }
    return AMR_HOST_MAP_ROS;
}

amr_err_t amr_host_map_load_any(const char *path, amr_host_map_t *out, char *msg, size_t msg_len)
{
    if (amr_host_map_format(path) == AMR_HOST_MAP_MOVINGAI) {
        return amr_movingai_map_load(path, AMR_MOVINGAI_DEFAULT_RESOLUTION, out, msg, msg_len);
    }
    return amr_host_map_load(path, out, msg, msg_len);
}

