/* MovingAI grid benchmarks (https://movingai.com/benchmarks/formats.html):
 * .map grids into the firmware's map model, .scen problem lists into a
 * caller's array. Both are read strictly; every failure is one line naming
 * the file, the line and the value.
 *
 * .map:   "type octile" / "height H" / "width W" / "map", then H rows of W
 *         characters, row 0 at the TOP. '.', 'G' and 'S' are passable; any
 *         other printable character ('@', 'O', 'T', 'W', ...) is an
 *         obstacle. Blanks, control characters and non-ASCII bytes inside a
 *         row are errors. LF or CRLF line ends; the last row may lack one;
 *         empty lines after the last row are ignored, anything else there is
 *         an error. Rows are named in messages by their MovingAI y (0 = top)
 *         and their 1-based line number in the file.
 * .scen:  "version 1" (or "version 1.0"), then one problem per line:
 *         bucket map_name map_width map_height start_x start_y goal_x goal_y
 *         optimal_length, separated by tabs or spaces; empty lines are
 *         ignored. Coordinates are cells, (0, 0) at the top-left. */
#ifndef AMR_HOST_MOVINGAI_H
#define AMR_HOST_MOVINGAI_H

#include <stddef.h>
#include <stdint.h>

#include "amr/err.h"
#include "map_load.h"

#define AMR_MOVINGAI_DEFAULT_RESOLUTION 1.0 /* metres per cell */
#define AMR_MOVINGAI_NAME_LEN 256          /* buffer size for map_name */
#define AMR_MOVINGAI_MAX_SIDE 65535u       /* largest map_width / map_height in a .scen */

/* Loads a .map file into out (heap storage, free with amr_host_map_free)
 * with the given resolution (metres per cell, in amr/map.h's range) and origin
 * (0, 0): cell (cx, cy) of the map model is MovingAI (x, y) = (cx, H-1-cy).
 * out->image_path is the .map path, out->resolution the resolution, origin,
 * thresholds and negate are 0, mode trinary. The sizes are checked against
 * AMR_MAP_MAX_SIDE and AMR_HOST_MAP_MAX_CELLS before anything is allocated.
 * Returns AMR_ERR_ARG (NULL path or out, bad resolution), AMR_ERR_IO,
 * AMR_ERR_FORMAT or AMR_ERR_CAPACITY, with one line in msg (may be NULL),
 * e.g. "b/x.map: line 7 (row 2): 5 cells, expected 4 (the width)";
 * out is then left empty. */
amr_err_t amr_movingai_map_load(const char *path, double resolution, amr_host_map_t *out,
                                char *msg, size_t msg_len);

typedef struct {
    uint32_t bucket;
    char map_name[AMR_MOVINGAI_NAME_LEN]; /* as written, e.g. "maps/dao/arena.map" */
    uint32_t map_width;                   /* cells, 1..AMR_MOVINGAI_MAX_SIDE */
    uint32_t map_height;
    uint32_t start_x, start_y; /* cells, < map_width / map_height; y = 0 is the top */
    uint32_t goal_x, goal_y;
    double optimal_length;     /* cells (octile, corner cutting rules of the benchmark) */
    uint32_t line;             /* 1-based line number in the file */
} amr_movingai_scen_t;

/* Reads a .scen file into entries[0..cap). *n is the number of entries
 * read (0 on failure). With entries == NULL and cap == 0 the file is only
 * checked and counted. More entries than cap is AMR_ERR_CAPACITY naming the
 * first line that does not fit. Other failures: AMR_ERR_ARG, AMR_ERR_IO,
 * AMR_ERR_FORMAT (a bad version line, a line with the wrong number of
 * fields, a field that is not a number, a coordinate outside the size the
 * line states, a line longer than 4095 bytes), each naming the line. */
amr_err_t amr_movingai_scen_load(const char *path, amr_movingai_scen_t *entries, size_t cap,
                                 size_t *n, char *msg, size_t msg_len);

/* Map-frame centre of MovingAI cell (x, y) (y = 0 is the top row) on a map
 * loaded by amr_movingai_map_load:
 *   (origin_x + (x + 0.5) res, origin_y + (height - 1 - y + 0.5) res),
 * i.e. ((x + 0.5) res, (H - 1 - y + 0.5) res) for the loader's origin
 * (0, 0). Computed in double, rounded once to float. AMR_ERR_RANGE when the
 * cell is outside the map, AMR_ERR_ARG for NULL arguments. A .scen entry's
 * map_width / map_height should be compared with the loaded map's first. */
amr_err_t amr_movingai_cell_centre(const amr_map_t *map, uint32_t x, uint32_t y, float xy[2]);

#endif
