/* Robot descriptions (robots/README.md): a robot's body and the limits of
 * its motion, for amr_sim run and bench (--robot-model FILE, a scenario's
 * robot_model). A YAML file read with libyaml's event API as strictly as
 * the scenario loader (scenario_load.h):
 *
 *   name: paper                  # optional string, 1..63 bytes
 *   description: ...             # optional string (ignored)
 *   wheel_radius: 0.035          # required, m, (0, 1]
 *   axle_length: 0.25            # required, m, (0, 5]: between the wheels
 *   mass: 1.130                  # required, kg, (0, 1000]
 *   inertia: 0.36                # required, kg m^2, (0, 1000], about the centre
 *   limits:                      # required mapping
 *     speed: 0.4                 #   required, m/s, (0, 10], <= wheel_speed
 *     acceleration: 0.5          #   required, m/s^2, (0, 100]
 *     angular_speed: 4.8         #   required, rad/s, (0, 100], <= 2 wheel_speed / axle_length
 *     angular_acceleration: 2.0  #   required, rad/s^2, (0, 1000]
 *     wheel_speed: 0.6           #   required, m/s at the rim, (0, 10]
 *     wheel_torque: 1.0          #   required, N m, (0, 1000]
 *     jerk: 5.0                  #   optional, m/s^3, (0, 1e4]; none when left out
 *
 * Unknown, duplicate and missing fields are errors, as are aliases; every
 * failure is one line naming the file, the field and the value. The ranges
 * are sim_host/ranges.h's; numbers follow the map loader's rules. */
#ifndef AMR_HOST_ROBOT_LOAD_H
#define AMR_HOST_ROBOT_LOAD_H

#include <stddef.h>

#include "amr/err.h"
#include "amr/robot_model.h"
#include "json_out.h"
#include "scenario_load.h" /* AMR_SCN_NAME_LEN, AMR_SCN_PATH_LEN */

typedef struct {
    amr_robot_model_t model;
    char name[AMR_SCN_NAME_LEN]; /* "" when not given */
    char path[AMR_SCN_PATH_LEN]; /* the file; "" for the built-in model */
} host_robot_t;

/* The built-in model (amr_robot_model_paper), name "paper", no file. */
void host_robot_builtin(host_robot_t *out);

/* Loads a robot description. On failure returns AMR_ERR_ARG (NULL path or
 * out), AMR_ERR_IO, AMR_ERR_FORMAT or AMR_ERR_CAPACITY, writes one line
 * into msg (may be NULL) naming the file, the field and the value, e.g.
 *   "r.yaml: field 'limits.speed': value '-1' is out of range (0, 10] m/s"
 * and leaves *out zeroed. */
amr_err_t host_robot_load(const char *path, host_robot_t *out, char *msg, size_t msg_len);

/* What a run echoes: the file ("built-in" without one), the name, every
 * value and the limits not yet enforced. */
json_t *host_robot_json(const host_robot_t *r);

#endif
