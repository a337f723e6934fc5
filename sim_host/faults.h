/* amr_sim run --fault SPEC / --fault-seed N: parsing the fault options into
 * the host port's fault model (hal_host.h; docs/reports/robustness.md). The faults
 * act in the host port, between the firmware and the plant, never in the
 * firmware core. */
#ifndef AMR_HOST_FAULTS_H
#define AMR_HOST_FAULTS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal_host.h"
#include "json_out.h"

typedef struct {
    hal_host_faults_t hal;
    bool noise_theta_set; /* else noise_theta = noise_xy / L */
    unsigned count;       /* --fault options given */
    unsigned given;       /* bit i: kind i of faults.c's list given (once at most) */
    /* The firmware's side (mission config): the actuation delay it
     * compensates (--actuation-delay; by default the injected delay, as a
     * drive chain's latency is measured when the robot is commissioned) and
     * the pose filter weight (--pose-filter; 0: sim_faults_pose_filter). */
    bool actuation_delay_set;
    uint32_t actuation_delay;
    float pose_filter;
    /* The motors' limit the firmware is told (--motor-limit; 0: the
     * injected saturation, else the mission's default) and whether it uses
     * the wheel encoders (--odometry on|off, default on). */
    float motor_limit;
    bool odometry_off;
} sim_faults_t;

/* Help text of the two options (for run --help). */
#define SIM_FAULTS_HELP                                                              \
    "  --fault SPEC      inject a fault into the plant (repeatable, each kind once):\n"               \
    "                      slip=F        wheels deliver (1 - F) of the speed, F in [0, 0.5]\n" \
    "                      noise=S       pose noise: std S m on x, y and S/L rad on theta\n" \
    "                      noise_theta=T heading noise std T rad (instead of S/L)\n"  \
    "                      drop=P        a wheel command is lost with probability P in [0, 1)\n" \
    "                      delay=N       commands reach the motors N ticks late, N in 0..5\n" \
    "                      saturate=V    the motors cannot exceed V m/s, V > 0\n"     \
    "  --fault-seed N    seed of the fault model's random streams (default 1)\n"   \
    "  --actuation-delay N  the delay, in periods, the firmware's tracker\n"          \
    "                    compensates by predicting its pose through the commands\n"  \
    "                    in flight (default: that of --fault delay=N, else 0)\n"    \
    "  --pose-filter K   weight (0, 1] of a pose measurement against the pose\n"      \
    "                    predicted from the commands sent (default: the Kalman\n"   \
    "                    weight of --fault noise=S against 0.005 m per period\n"    \
    "                    of model error; 1, off, without noise)\n"              \
    "  --motor-limit V   the motors' limit, m/s, the firmware is told: its\n"       \
    "                    commands and (at 0.8 V) its reference stay within it\n"  \
    "                    (default: that of --fault saturate=V, else 1)\n"         \
    "  --odometry on|off the pose filter's prior from the wheel encoders' speeds\n" \
    "                    (default on) or from the commands as sent (off)\n"

void sim_faults_init(sim_faults_t *f);

/* Parses one --fault SPEC ("name=value") into f; false with a one-line
 * message naming the option and the value otherwise. */
bool sim_faults_parse(sim_faults_t *f, const char *opt, const char *spec, char *msg, size_t len);

/* Parses the value of one of the firmware-side options above
 * (--actuation-delay, --pose-filter, --motor-limit, --odometry); false with
 * a one-line message. */
bool sim_faults_option(sim_faults_t *f, const char *opt, const char *val, char *msg, size_t len);

/* The motors' limit the firmware is told about (m/s), 0 for the mission's
 * default. */
float sim_faults_motor_limit(const sim_faults_t *f);

/* The actuation delay the firmware is told about. */
uint32_t sim_faults_actuation_delay(const sim_faults_t *f);

/* Growth of the tracker's prediction error per period (std, m) assumed when
 * weighing a pose measurement (unmodelled slip, drops, rounding). */
#define SIM_MODEL_NOISE 0.005f

/* The pose filter weight the firmware is given: --pose-filter, else the
 * steady-state Kalman weight of the pose sensor's noise (--fault noise=S,
 * as given in a sensor's data sheet) against SIM_MODEL_NOISE; 1 without
 * noise. */
float sim_faults_pose_filter(const sim_faults_t *f);

/* Fills in what depends on the robot (noise_theta = noise_xy / L). */
void sim_faults_resolve(sim_faults_t *f, float L);

/* The faults as a JSON object ({"slip": 0, ...}). */
json_t *sim_faults_json(const sim_faults_t *f);

/* --peer-drop: peer STATEs dropped on receipt with probability p, from
 * one xorshift64* stream (seeded with --fault-seed), counted. */
typedef struct {
    float p;
    uint64_t state;
    uint64_t received, dropped;
} sim_drop_t;

void sim_drop_init(sim_drop_t *d, float p, uint32_t seed);

/* True when the STATE now being received is dropped. */
bool sim_drop_next(sim_drop_t *d);

#endif
