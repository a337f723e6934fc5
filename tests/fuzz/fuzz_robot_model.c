/* libFuzzer harness: host_robot_load (robots/README.md). The input is the
 * robot description YAML itself, written to <tmp>/robot.yaml. On success
 * every value must lie in its documented range (sim_host/ranges.h, the
 * header of robot_load.h) and pass the firmware's own check
 * (amr_robot_model_check); on failure the loaders' contract holds
 * (fuzz_common.h). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_common.h"
#include "ranges.h"
#include "robot_load.h"

static host_robot_t r;
static char msg[FUZZ_MSG_LEN];

static void in_range(const char *field, float v, double max)
{
    if (!isfinite(v) || !(v > 0.0f) || (double)v > max) {
        fuzz_die("host_robot_load succeeded with %s %g, outside (0, %g]", field, (double)v, max);
    }
}

static void check_robot(void)
{
    const amr_robot_model_t *m = &r.model;
    in_range("wheel_radius", m->body.r, HOST_WHEEL_RADIUS_MAX);
    in_range("axle_length", m->body.L, HOST_AXLE_MAX);
    in_range("mass", m->body.M, HOST_MASS_MAX);
    in_range("inertia", m->body.I, HOST_INERTIA_MAX);
    in_range("limits.speed", m->v_max, HOST_SPEED_MAX);
    in_range("limits.acceleration", m->a_max, HOST_ACCEL_MAX);
    in_range("limits.angular_speed", m->w_max, HOST_ANG_SPEED_MAX);
    in_range("limits.angular_acceleration", m->alpha_max, HOST_ANG_ACCEL_MAX);
    in_range("limits.wheel_speed", m->wheel_max, HOST_SPEED_MAX);
    in_range("limits.wheel_torque", m->torque_max, HOST_TORQUE_MAX);
    if (m->jerk_max != 0.0f) {
        in_range("limits.jerk", m->jerk_max, HOST_JERK_MAX);
    }
    if (m->v_max > m->wheel_max) {
        fuzz_die("host_robot_load succeeded with speed %g above wheel_speed %g", (double)m->v_max,
                 (double)m->wheel_max);
    }
    if (amr_robot_model_check(m) != AMR_OK) {
        fuzz_die("host_robot_load succeeded with a model amr_robot_model_check refuses");
    }
    if (memchr(r.name, '\0', sizeof r.name) == NULL || memchr(r.path, '\0', sizeof r.path) == NULL) {
        fuzz_die("host_robot_load succeeded with an unterminated name or path");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_path("robot.yaml");
    fuzz_write(path, data, size);

    memset(&r, 0x5a, sizeof r);
    memset(msg, 'x', sizeof msg);
    msg[sizeof msg - 1] = '\0';
    amr_err_t rc = host_robot_load(path, &r, msg, sizeof msg);
    fuzz_report("host_robot_load", rc, msg);
    if (rc == AMR_OK) {
        fuzz_check_success_msg("host_robot_load", msg);
        check_robot();
    } else {
        fuzz_check_failure("host_robot_load", rc, msg);
        fuzz_check_names("host_robot_load", rc, msg, path);
        fuzz_check_zero("host_robot_load", &r, sizeof r);
    }
    return 0;
}
