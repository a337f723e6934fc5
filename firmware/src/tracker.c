#include "amr/tracker.h"

#include <math.h>
#include <stddef.h>

#include "amr/collide.h"
#include "amr/mathf.h"

amr_err_t amr_tracker_init(amr_tracker_t *tk, const amr_robot_params_t *robot, float ts,
                           float wheel_max, float gain)
{
    if (tk == NULL || amr_robot_params_check(robot) != AMR_OK || !(ts > 0.0f) ||
        !amr_isfinitef(ts) || !(wheel_max > 0.0f) || !amr_isfinitef(wheel_max) ||
        !(gain > 0.0f && gain <= 1.0f)) {
        return AMR_ERR_ARG;
    }
    tk->robot = *robot;
    tk->ts = ts;
    tk->wheel_max = wheel_max;
    tk->gain = gain;
    tk->delay = 0u;
    tk->filter = 1.0f;
    tk->lossy = 0u;
    tk->losses = 0u;
    tk->scale = 1.0f;
    amr_tracker_reset(tk);
    return AMR_OK;
}

void amr_tracker_reset(amr_tracker_t *tk)
{
    tk->v_prev = 0.0f;
    tk->w_prev = 0.0f;
    tk->est_valid = false;
    tk->est.x = 0.0f;
    tk->est.y = 0.0f;
    tk->est.theta = 0.0f;
    tk->n_sent = 0u;
    tk->head = 0u;
    for (uint32_t i = 0; i < AMR_TRACKER_MAX_DELAY + 1u; ++i) {
        tk->sent[i].v_r = 0.0f;
        tk->sent[i].v_l = 0.0f;
    }
}

amr_err_t amr_tracker_set_compensation(amr_tracker_t *tk, uint32_t delay, float filter)
{
    if (tk == NULL || delay > (uint32_t)AMR_TRACKER_MAX_DELAY || !(filter > 0.0f && filter <= 1.0f)) {
        return AMR_ERR_ARG;
    }
    tk->delay = delay;
    tk->filter = filter;
    amr_tracker_reset(tk);
    return AMR_OK;
}

amr_err_t amr_tracker_filter_gain(float sigma_meas, float sigma_model, float *gain)
{
    if (gain == NULL || !(sigma_meas >= 0.0f) || !amr_isfinitef(sigma_meas) ||
        !(sigma_model >= 0.0f) || !amr_isfinitef(sigma_model) ||
        (sigma_meas > 0.0f && !(sigma_model > 0.0f))) {
        return AMR_ERR_ARG;
    }
    if (!(sigma_meas > 0.0f)) {
        *gain = 1.0f;
        return AMR_OK;
    }
    float r = sigma_model / sigma_meas;
    float l = r * r;
    /* 2 / (1 + sqrt(1 + 4 / l)): the same root without the cancellation of
     * (-l + sqrt(l^2 + 4 l)) / 2 and without overflow for a large l; kept
     * in [1e-6, 1] (l may overflow to inf or underflow to 0) */
    float k = l > 0.0f ? 2.0f / (1.0f + sqrtf(1.0f + 4.0f / l)) : 0.0f;
    *gain = k > 1.0f ? 1.0f : (k < 1e-6f || !amr_isfinitef(k) ? 1e-6f : k);
    return AMR_OK;
}

/* The command sent `age` periods ago (1 = the last one); stopped before
 * the reset. */
static amr_tracker_sent_t sent_ago(const amr_tracker_t *tk, uint32_t age)
{
    amr_tracker_sent_t none = {0.0f, 0.0f};
    if (age == 0u || age > tk->n_sent) {
        return none;
    }
    const uint32_t n = AMR_TRACKER_MAX_DELAY + 1u;
    return tk->sent[(tk->head + n - (age - 1u)) % n];
}

static void record(amr_tracker_t *tk, const amr_wheel_cmd_t *out)
{
    const uint32_t n = AMR_TRACKER_MAX_DELAY + 1u;
    tk->head = (tk->head + 1u) % n;
    tk->sent[tk->head].v_r = out->v_r;
    tk->sent[tk->head].v_l = out->v_l;
    if (tk->n_sent < n) {
        tk->n_sent++;
    }
}

amr_tracker_sent_t amr_tracker_wheels(const amr_tracker_t *tk, float v, float w)
{
    amr_tracker_sent_t u;
    float half = 0.5f * w * tk->robot.L;
    u.v_r = v + half;
    u.v_l = v - half;
    return u;
}

/* Did the motors turn at the command that should have acted over the last
 * period (the one sent d + 1 periods ago; stopped before the reset)? A
 * disagreement (a lost command the motors held, or the watchdog's stop)
 * (re-)arms the lossy mode; otherwise it runs down. */
static void watch_losses(amr_tracker_t *tk, const amr_tracker_sent_t *odo)
{
    amr_tracker_sent_t u = sent_ago(tk, tk->delay + 1u);
    if (fabsf(odo->v_r - u.v_r) > AMR_TRACKER_LOSS_TOL ||
        fabsf(odo->v_l - u.v_l) > AMR_TRACKER_LOSS_TOL) {
        tk->lossy = AMR_TRACKER_LOSS_HOLD;
        tk->losses++;
    } else if (tk->lossy > 0u) {
        tk->lossy--;
    }
    /* the reference's time scale: towards the lossy speed while losses
     * are seen under an actuation delay (without one a loss is seen after
     * one period), back to 1 after, by at most one ramp step per period */
    const float step = (1.0f - AMR_TRACKER_LOSS_SPEED) / (float)AMR_TRACKER_LOSS_RAMP;
    if (tk->lossy > 0u && tk->delay > 0u) {
        float s = tk->scale - step;
        tk->scale = s > AMR_TRACKER_LOSS_SPEED ? s : AMR_TRACKER_LOSS_SPEED;
    } else if (tk->scale < 1.0f) {
        float s = tk->scale + step;
        tk->scale = s < 1.0f ? s : 1.0f;
    }
}

float amr_tracker_time_scale(const amr_tracker_t *tk)
{
    return tk->scale;
}

amr_err_t amr_tracker_predict(amr_tracker_t *tk, const amr_pose_t *measured,
                              const amr_tracker_sent_t *odo, amr_pose_t *est, amr_pose_t *pred)
{
    if (tk == NULL || measured == NULL || !amr_isfinitef(measured->x) ||
        !amr_isfinitef(measured->y) || !amr_isfinitef(measured->theta) ||
        (odo != NULL && (!amr_isfinitef(odo->v_r) || !amr_isfinitef(odo->v_l)))) {
        return AMR_ERR_ARG;
    }
    if (odo != NULL) {
        watch_losses(tk, odo);
    }
    const float L = tk->robot.L, ts = tk->ts;
    if (!tk->est_valid || tk->filter >= 1.0f) {
        tk->est = *measured;
        tk->est.theta = amr_wrap_pi(measured->theta);
        tk->est_valid = true;
    } else {
        /* prior: the last period was driven by what the encoders
         * measured, else by the command sent d + 1 periods ago */
        amr_pose_t e = tk->est;
        amr_tracker_sent_t u = odo != NULL ? *odo : sent_ago(tk, tk->delay + 1u);
        amr_plant_step(&e, u.v_r, u.v_l, L, ts);
        const float k = tk->filter;
        e.x += k * (measured->x - e.x);
        e.y += k * (measured->y - e.y);
        e.theta = amr_wrap_pi(e.theta + k * amr_wrap_pi(measured->theta - e.theta));
        tk->est = e;
    }
    if (est != NULL) {
        *est = tk->est;
    }
    if (pred != NULL) {
        amr_pose_t p = tk->est;
        for (uint32_t age = tk->delay; age >= 1u; --age) {
            amr_tracker_sent_t u = sent_ago(tk, age);
            amr_plant_step(&p, u.v_r, u.v_l, L, ts);
        }
        *pred = p;
    }
    return AMR_OK;
}

uint32_t amr_tracker_in_flight(const amr_tracker_t *tk, amr_pose_t *p)
{
    uint32_t n = tk->delay < tk->n_sent ? tk->delay : tk->n_sent;
    amr_pose_t q = tk->est;
    for (uint32_t i = 0; i < n; ++i) {
        amr_tracker_sent_t u = sent_ago(tk, n - i);
        amr_plant_step(&q, u.v_r, u.v_l, tk->robot.L, tk->ts);
        p[i] = q;
    }
    return n;
}

/* The command for platform speeds (v, w): saturated with yaw priority,
 * through the inverse dynamic model (Eqs. 23-30), remembered for the next
 * period's accelerations and the delay prediction. */
static amr_err_t command(amr_tracker_t *tk, float v, float w, amr_wheel_cmd_t *out)
{
    float vs, wsat;
    amr_err_t err = amr_saturate_yaw_priority(v, w, tk->robot.L, tk->wheel_max, &vs, &wsat);
    if (err != AMR_OK) {
        return err;
    }
    err = amr_inverse_dynamics(&tk->robot, vs, wsat, tk->v_prev, tk->w_prev, tk->ts, out);
    if (err != AMR_OK) {
        return err;
    }
    tk->v_prev = vs;
    tk->w_prev = wsat;
    record(tk, out);
    return AMR_OK;
}

/* The deadbeat (turn, distance) from a pose to a target (Eq. 5 then Eqs.
 * 3-4: turn to the chord, then drive along it), backing up to a target
 * less than 0.05 m behind; in place (target closer than 0.1 mm) the turn
 * to its heading ttheta. Below AMR_TRACKER_SHORT_CHORD the chord's
 * direction is ill-conditioned (a lateral offset e turns it by e / d: the
 * float rounding of a pose, 1e-5 m, would turn the robot by 0.1 rad where
 * it creeps 0.1 mm at the end of a leg): there the robot turns to the
 * heading half-way through the period, hmid, and drives the chord's
 * projection on it. */
static void chord_move(const amr_pose_t *p, float tx, float ty, float ttheta, float hmid,
                       float *turn, float *dist)
{
    float dx = tx - p->x, dy = ty - p->y;
    float d = amr_normf(dx, dy);
    if (d > AMR_TRACKER_SHORT_CHORD) {
        float t = amr_wrap_pi(amr_atan2f(dy, dx) - p->theta);
        if (fabsf(t) > 0.5f * AMR_PI_F && d <= 0.05f) {
            /* a small overshoot: back up rather than spin round (further
             * away, turn round: a robot with a delayed or noisy loop must
             * not end up driving its whole path backwards) */
            t = amr_wrap_pi(t + AMR_PI_F);
            d = -d;
        }
        *turn = t;
        *dist = d;
    } else if (d > 1e-4f) {
        *turn = amr_wrap_pi(hmid - p->theta);
        *dist = dx * amr_cosf(hmid) + dy * amr_sinf(hmid);
    } else {
        *turn = amr_wrap_pi(ttheta - p->theta);
        *dist = 0.0f;
    }
}

/* Eqs. 23-24 on a reference sample: its derivatives x' = v cos th,
 * y' = v sin th, x'' = a cos th - v^2 kappa sin th, y'' = a sin th +
 * v^2 kappa cos th into (V, w); at rest (Eq. 24 undefined) the sample's
 * own turn rate. */
static void twist_of(const amr_traj_ref_t *r, float *v, float *w)
{
    float c = amr_cosf(r->theta), sn = amr_sinf(r->theta), vv = r->v * r->v * r->kappa;
    float xd = r->v * c, yd = r->v * sn, xdd = r->a * c - vv * sn, ydd = r->a * sn + vv * c;
    if (amr_twist_from_derivatives(xd, yd, xdd, ydd, v, w) != AMR_OK || !(r->v > 1e-6f)) {
        *v = r->v > 0.0f ? r->v : 0.0f;
        *w = r->w;
    }
}

/* The lossy mode's move: the deadbeat (turn, dist) with the heading it
 * turns to kept within AMR_TRACKER_LOSS_HEADING of the reference's
 * direction of motion over the period (its chord; its heading when it
 * waits), and then the distance the chord's projection on that heading.
 * A command the motors hold for a second period then turns at most that
 * far off the path, and a target beside or behind the robot (a waiting
 * reference) is approached along the path, not turned to. In place (a
 * zero distance: turning on the spot) nothing changes. */
static void lossy_move(const amr_pose_t *p, const amr_traj_ref_t *now, const amr_traj_ref_t *next,
                       float ff_dist, float *turn, float *dist)
{
    if (*dist == 0.0f) {
        return;
    }
    float href = ff_dist > 1e-4f ? amr_atan2f(next->y - now->y, next->x - now->x) : next->theta;
    float e = amr_wrap_pi(p->theta + *turn - href);
    if (fabsf(e) <= AMR_TRACKER_LOSS_HEADING) {
        return;
    }
    float h = amr_wrap_pi(href + (e > 0.0f ? AMR_TRACKER_LOSS_HEADING : -AMR_TRACKER_LOSS_HEADING));
    *turn = amr_wrap_pi(h - p->theta);
    *dist = (next->x - p->x) * amr_cosf(h) + (next->y - p->y) * amr_sinf(h);
}

amr_err_t amr_tracker_command(amr_tracker_t *tk, float v, float w, amr_wheel_cmd_t *out)
{
    if (tk == NULL || out == NULL || !amr_isfinitef(v) || !amr_isfinitef(w)) {
        return AMR_ERR_ARG;
    }
    return command(tk, v, w, out);
}

amr_err_t amr_tracker_track(amr_tracker_t *tk, const amr_pose_t *pose, const amr_traj_ref_t *now,
                            const amr_traj_ref_t *next, amr_wheel_cmd_t *out)
{
    if (tk == NULL || pose == NULL || now == NULL || next == NULL || out == NULL) {
        return AMR_ERR_ARG;
    }
    const float ts = tk->ts;
    float g = tk->gain;
    /* feed-forward, Eqs. 23-24 on the reference (twist_of), as the
     * discrete plant needs it: the speed over the period (below); the turn
     * rate at its start, which on the deadbeat path is the turn from one
     * chord's direction to the next (they are the headings half a period
     * either side of it), and in place the mean of the two ends' rates */
    float v0, w0, v1, w1;
    twist_of(now, &v0, &w0);
    twist_of(next, &v1, &w1);
    /* V of Eq. 23 is ds/dt: over the period its mean is the arc length
     * the reference advances (exact where the profile's acceleration
     * changes inside the period, which the two ends' mean is not); and the
     * plant drives chords, one of arc length l at curvature k being
     * l (1 - (k l)^2 / 24) long, to fourth order */
    float ds = next->s - now->s;
    float v_ff = ds >= 0.0f ? ds / ts : 0.5f * (v0 + v1);
    float kl = 0.5f * (now->kappa + next->kappa) * v_ff * ts;
    v_ff *= 1.0f - kl * kl / 24.0f;
    float w_ff = now->v > 1e-6f ? w0 : 0.5f * (w0 + w1);
    if (tk->lossy > 0u) {
        /* commands are being lost or act late: lead by the reference's
         * heading change over the period (the mean of Eq. 24's rate over
         * it, which the lossy mode's gain and heading bound were made
         * with), not its rate at the period's start */
        w_ff = amr_wrap_pi(next->theta - now->theta) / ts;
    }
    float ff_dist = amr_distf(now->x, now->y, next->x, next->y);
    /* the heading to drive a short chord on: half-way through the period
     * while the reference moves all through it, else where it ends (a
     * period in which a leg ends at a sharp corner and the turn in place
     * begins, or the turn ends and the next leg begins) */
    float hmid = now->v > 1e-6f && next->v > 1e-6f
                     ? amr_wrap_pi(now->theta + 0.5f * amr_wrap_pi(next->theta - now->theta))
                     : next->theta;
    float turn, dist;
    /* feedback: gain of the difference to the deadbeat move from where the
     * robot is (1: the deadbeat move itself) */
    chord_move(pose, next->x, next->y, next->theta, hmid, &turn, &dist);
    if (tk->lossy > 0u) {
        lossy_move(pose, now, next, ff_dist, &turn, &dist);
        g = g < AMR_TRACKER_LOSS_GAIN ? g : AMR_TRACKER_LOSS_GAIN;
    }
    float v = v_ff + g * (dist / ts - v_ff);
    float w = w_ff + g * amr_wrap_pi(turn - w_ff * ts) / ts;
    return command(tk, v, w, out);
}

bool amr_tracker_in_flight_free(const amr_tracker_t *tk, const amr_map_t *map, float c,
                                const amr_pose_t *here)
{
    if (!amr_segment_free(map, here->x, here->y, here->x, here->y, c)) {
        return true; /* already inside: braking would not get it out */
    }
    amr_pose_t p[AMR_TRACKER_MAX_DELAY + 1]; /* + 1: never empty */
    uint32_t n = amr_tracker_in_flight(tk, p);
    float x = here->x, y = here->y;
    for (uint32_t i = 0; i < n; ++i) {
        if (!amr_segment_free(map, x, y, p[i].x, p[i].y, c)) {
            return false;
        }
        x = p[i].x;
        y = p[i].y;
    }
    return true;
}
