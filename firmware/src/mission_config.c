/* The mission's names and default configuration (amr/mission.h). */
#include "amr/mission.h"

#include <string.h>

const char *amr_mission_state_name(amr_mission_state_t s)
{
    switch (s) {
    case AMR_MISSION_IDLE: return "idle";
    case AMR_MISSION_PLAN: return "plan";
    case AMR_MISSION_TRACK: return "track";
    case AMR_MISSION_ARRIVED: return "arrived";
    case AMR_MISSION_FAULT: return "fault";
    }
    return "unknown";
}

void amr_mission_config_default(amr_mission_config_t *cfg, const amr_map_t *map)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->plan.map = map;
    cfg->plan.clearance = 0.15f;
    cfg->plan.algo = AMR_ALGO_HFAMCPSO;
    cfg->plan.seed = 1;
    amr_traj_limits_default(&cfg->limits);
    amr_robot_params_paper(&cfg->robot);
    cfg->limits.L = cfg->robot.L; /* limits.ts: AMR_CONTROL_PERIOD_S, the HAL's at init */
    cfg->limits.r = cfg->robot.r;
    cfg->limits.M = cfg->robot.M;
    cfg->limits.I = cfg->robot.I;
    cfg->tracking_margin = 0.05f;
    cfg->wheel_hw_max = 1.0f;
    /* 1 = deadbeat: on the noise-free plant the robot lands on every
     * reference sample, so the driven path is the chord-checked reference
     * (docs/equations.md). Under pose noise a lower gain rejects more of it:
     * the error after a step is sigma*sqrt(g/(2-g)), 0.58 sigma at g = 0.5
     * (docs/reports/robustness.md runs at 0.5). An actuation delay is compensated
     * by prediction (actuation_delay), which keeps gain 1 deadbeat. */
    cfg->tracker_gain = 1.0f;
    cfg->actuation_delay = 0u;
    cfg->pose_filter = 1.0f;
    cfg->odometry = true;
    cfg->feedback_reserve = 0.2f;
    cfg->goal_tolerance = 0.02f;
    cfg->align_tolerance = 0.01f;
    cfg->timeout_s = 30.0f;
    cfg->hold_error = 0.04f;
    cfg->replan_drift = 0.08f;
    cfg->max_replans = 10u;
    memcpy(cfg->channel_prefix, "AMR0", 5);
    cfg->robot_id = 0;
    cfg->peer_separation = amr_robot_separation(cfg->plan.clearance, &cfg->robot);
    /* a peer's pose is one period old and it moves one more period before
     * our step ends: 2 v_max Ts, plus float slack */
    cfg->peer_margin = 2.0f * cfg->limits.v_max * cfg->limits.ts + 0.02f;
    cfg->yield_radius = 1.5f;
    amr_peer_guard_config_default(&cfg->peer_guard, cfg->limits.v_max, cfg->limits.ts, 0);
    cfg->move_aside = true;
    cfg->schedule = true;
    cfg->aside_radius = 6.0f;
    cfg->aside_wait_s = 60.0f;
    cfg->plan_units = AMR_MISSION_PLAN_UNITS; /* sliced: the control period is kept */
}
