/* Scenario files: which map, which robots go from where to where, and which
 * obstacles appear or vanish when. A YAML file read with libyaml's event API
 * as strictly as the map_server loader (map_load.h):
 *
 *   name: case_b                 # optional string, 1..63 bytes
 *   description: ...             # optional string (ignored)
 *   map: ../case_b.yaml          # required; relative to this file's directory;
 *                                #   .yaml / .yml (map_server) or .map (MovingAI)
 *   robot_model: ../../robots/paper.yaml  # optional; relative to this file's
 *                                #   directory: the robot description (robots/README.md)
 *                                #   of every robot; --robot-model overrides it
 *   clearance: 0.15              # optional number in [0, 10] (default 0.15 m)
 *   robots:                      # required sequence of 1..AMR_SCN_MAX_ROBOTS
 *     - id: 0                    # required integer 0..7, unique
 *       start: [1.35, 3.70]      # required [x, y] or [x, y, theta] (m, rad; |x|, |y|
 *                                #   <= 1e7, |theta| <= 6.2832); starts at least
 *                                #   2 max(clearance, 0.125) apart
 *       goal: [4.50, 6.50]       # required [x, y] (m, |x|, |y| <= 1e7)
 *       planner: hfamcpso        # optional string, 1..15 bytes (not checked
 *                                #   against the algorithm names here)
 *   events:                      # optional sequence of <= AMR_SCN_MAX_EVENTS,
 *     - t: 5.0                   #   required in [0, 36000] (s), non-decreasing
 *       action: appear           #   required: appear | vanish
 *       rect: [2.0, 3.0, 2.5, 4.0]  # required [x0, y0, x1, y1], x0 < x1, y0 < y1,
 *                                #   each within +-1e7 m
 *   paper: {...}                 # optional mapping of anything (read by the
 *                                #   Python tools); skipped, but it must be
 *                                #   well-formed YAML without aliases
 *
 * Unknown and duplicate fields are errors (outside `paper`), as are aliases
 * anywhere. The ranges are sim_host/ranges.h's. Numbers follow the map loader's rules: plain decimals, finite,
 * representable as float (quoted numbers are accepted, as there). The
 * loader resolves the map's path; it does not load the map. */
#ifndef AMR_HOST_SCENARIO_LOAD_H
#define AMR_HOST_SCENARIO_LOAD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/err.h"
#include "amr/kinematics.h"
#include "host_config.h" /* AMR_SCN_YAML_MAX_BYTES, AMR_SCN_PAPER_MAX_DEPTH */

#define AMR_SCN_MAX_ROBOTS AMR_MAX_ROBOTS /* amr/config.h */
#define AMR_SCN_MAX_EVENTS 32
#define AMR_SCN_NAME_LEN 64    /* buffer size: at most 63 bytes of name */
#define AMR_SCN_PLANNER_LEN 16 /* buffer size: at most 15 bytes of planner */
#define AMR_SCN_PATH_LEN 4096
#define AMR_SCN_DEFAULT_CLEARANCE 0.15f

typedef enum {
    AMR_SCN_MAP_ROS = 0,     /* map_server YAML (+ PGM): amr_host_map_load */
    AMR_SCN_MAP_MOVINGAI = 1 /* MovingAI .map: amr_movingai_map_load */
} amr_scn_map_kind_t;

typedef struct {
    int32_t id;                       /* 0..AMR_SCN_MAX_ROBOTS-1, unique */
    float start[2];                   /* m, map frame */
    float start_theta;                /* rad; 0 when has_theta is false */
    bool has_theta;
    float goal[2];                    /* m */
    char planner[AMR_SCN_PLANNER_LEN]; /* "" when not given: use the default */
} amr_scn_robot_t;

typedef struct {
    float t;       /* s, >= 0, non-decreasing over the list */
    bool appear;   /* true: the rectangle becomes occupied; false: free */
    float rect[4]; /* x0, y0, x1, y1 (m), x0 < x1 and y0 < y1 */
} amr_scn_event_t;

typedef struct {
    char name[AMR_SCN_NAME_LEN];     /* "" when not given */
    char map_path[AMR_SCN_PATH_LEN]; /* resolved against the scenario's directory */
    amr_scn_map_kind_t map_kind;     /* from the extension of map_path */
    char robot_model[AMR_SCN_PATH_LEN]; /* resolved likewise; "" when not given */
    float clearance;                 /* m, AMR_SCN_DEFAULT_CLEARANCE when not given */
    uint32_t n_robots;               /* 1..AMR_SCN_MAX_ROBOTS, in file order */
    amr_scn_robot_t robot[AMR_SCN_MAX_ROBOTS];
    uint32_t n_events;               /* 0..AMR_SCN_MAX_EVENTS, in file order */
    amr_scn_event_t event[AMR_SCN_MAX_EVENTS];
} amr_scenario_t;

/* Loads a scenario file. On failure returns AMR_ERR_ARG (NULL path or out),
 * AMR_ERR_IO (cannot open or read), AMR_ERR_FORMAT (malformed) or
 * AMR_ERR_CAPACITY (too many robots or events, out of memory), writes one
 * line into msg naming the file, the field and the value, e.g.
 *   "scn/b.yaml: field 'robots[1].start[0]': value 'abc' is not a number"
 * and leaves *out zeroed. msg may be NULL. */
amr_err_t amr_scenario_load(const char *path, amr_scenario_t *out, char *msg, size_t msg_len);

/* Are the robots' starts apart? Two robots whose starts are closer than
 * 2 max(clearance, L / 2) (L / 2 the paper robot's radius, 0.125 m) would
 * overlap from the first period and never untangle: AMR_ERR_FORMAT and one
 * line in msg (may be NULL) naming path, the two robots and their distance.
 * Goals may coincide with other robots' starts (a robot parked on
 * another's goal). amr_scenario_load checks its file's clearance; run
 * checks again when --clearance overrides it. */
amr_err_t amr_scenario_check_starts(const amr_scenario_t *s, const char *path, float clearance,
                                    char *msg, size_t msg_len);

/* The same for the body of robot (a robot description's, robot_load.h):
 * 2 max(clearance, L / 2) apart. */
amr_err_t amr_scenario_check_body(const amr_scenario_t *s, const char *path, float clearance,
                                  const amr_robot_params_t *robot, char *msg, size_t msg_len);

#endif
