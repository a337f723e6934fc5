/* Host port: lock-step simulation (STYLE.md 6-7). The motor driver and
 * the plant step are the shared simulated drive (hal/plant/plant.h, also
 * under the cortex_m port); the faults of hal_host.h sit between
 * hal_motors_set / hal_pose_get and it. */
#include "hal_host.h"

#include <math.h>
#include <string.h>

#include "amr/mathf.h"

/* Standard normal from two uniforms (Box-Muller, one value per call). */
static float gauss(amr_rng_t *r)
{
    float u1 = amr_rng_uniform(r), u2 = amr_rng_uniform(r);
    if (u1 < 1e-7f) {
        u1 = 1e-7f;
    }
    return sqrtf(-2.0f * logf(u1)) * cosf(6.28318530718f * u2);
}

static void measure(hal_ctx_t *ctx)
{
    ctx->meas = ctx->pose;
    const hal_host_faults_t *f = &ctx->faults;
    if (f->noise_xy > 0.0f) {
        ctx->meas.x += f->noise_xy * gauss(&ctx->rng_pose);
        ctx->meas.y += f->noise_xy * gauss(&ctx->rng_pose);
    }
    if (f->noise_theta > 0.0f) {
        ctx->meas.theta = amr_wrap_pi(ctx->meas.theta + f->noise_theta * gauss(&ctx->rng_pose));
    }
}

amr_err_t hal_host_init(hal_ctx_t *ctx, float x, float y, float theta, float L, float ts,
                        uint64_t max_ticks)
{
    if (ctx == NULL || !hal_plant_args_ok(x, y, theta, L, ts)) {
        return AMR_ERR_ARG;
    }
    memset(ctx, 0, sizeof *ctx);
    hal_plant_place(&ctx->pose, x, y, theta);
    ctx->L = L;
    ctx->ts = ts;
    ctx->max_ticks = max_ticks;
    amr_rng_seed(&ctx->rng_cmd, 0u);
    amr_rng_seed(&ctx->rng_pose, 0x9E3779B9u);
    measure(ctx);
    return AMR_OK;
}

void hal_host_set_telemetry(hal_ctx_t *ctx, hal_host_telemetry_fn fn, void *user)
{
    ctx->telemetry = fn;
    ctx->user = user;
}

amr_err_t hal_host_set_faults(hal_ctx_t *ctx, const hal_host_faults_t *f)
{
    if (ctx == NULL || f == NULL || !(f->slip >= 0.0f && f->slip <= 0.5f) ||
        !(f->noise_xy >= 0.0f && amr_isfinitef(f->noise_xy)) ||
        !(f->noise_theta >= 0.0f && amr_isfinitef(f->noise_theta)) ||
        !(f->drop >= 0.0f && f->drop < 1.0f) || f->delay > HAL_HOST_MAX_DELAY ||
        !(f->saturate >= 0.0f && amr_isfinitef(f->saturate))) {
        return AMR_ERR_ARG;
    }
    ctx->faults = *f;
    /* two independent streams: the noise a run sees does not depend on how
     * many commands were sent, and the reverse */
    amr_rng_seed(&ctx->rng_cmd, f->seed * 2u + 1u);
    amr_rng_seed(&ctx->rng_pose, f->seed * 2u + 2u);
    measure(ctx);
    return AMR_OK;
}

void hal_host_set_pose(hal_ctx_t *ctx, float x, float y, float theta)
{
    hal_plant_place(&ctx->pose, x, y, theta);
    measure(ctx);
}

uint64_t hal_time_us(hal_ctx_t *ctx)
{
    return ctx->ticks * (uint64_t)(ctx->ts * 1e6f + 0.5f);
}

float hal_period_s(hal_ctx_t *ctx) { return ctx->ts; }

/* Commands whose delay has run out reach the motors (in order; the newest
 * wins). */
static void deliver(hal_ctx_t *ctx)
{
    uint32_t k = 0;
    for (uint32_t i = 0; i < ctx->queue_n; ++i) {
        if (ctx->queue_tick[i] + ctx->faults.delay <= ctx->ticks) {
            ctx->cmd = ctx->queue[i];
            ctx->cmd_tick = ctx->ticks;
            ctx->cmd_valid = true;
        } else {
            ctx->queue[k] = ctx->queue[i];
            ctx->queue_tick[k] = ctx->queue_tick[i];
            ++k;
        }
    }
    ctx->queue_n = k;
}

static float clampf(float v, float lim)
{
    return v > lim ? lim : (v < -lim ? -lim : v);
}

amr_err_t hal_wait_tick(hal_ctx_t *ctx)
{
    if (ctx->ticks >= ctx->max_ticks) {
        return AMR_ERR_STATE;
    }
    deliver(ctx); /* delay: the commands whose time has come reach the motors */
    float vr, vl;
    if (hal_plant_motors(&ctx->cmd, &ctx->cmd_valid, ctx->ticks - ctx->cmd_tick, &vr, &vl)) {
        ctx->watchdog_trips++;
    }
    const hal_host_faults_t *f = &ctx->faults;
    if (f->saturate > 0.0f) {
        vr = clampf(vr, f->saturate);
        vl = clampf(vl, f->saturate);
    }
    /* the wheel encoders: the speeds the motors turned at (after drop,
     * delay, watchdog and saturation, before the slip on the ground), as
     * the platform speed and turn rate of the step they would drive */
    amr_pose_t enc = ctx->pose;
    hal_plant_drive(&enc, vr, vl, ctx->L, ctx->ts, &ctx->odo_v, &ctx->odo_w);
    vr *= 1.0f - f->slip;
    vl *= 1.0f - f->slip;
    if (f->eq5_printed) {
        /* Eq. 5 as printed: the wheels' roles in the heading swapped (the
         * position terms, Eqs. 3-4, are symmetric in them) */
        float t = vr;
        vr = vl;
        vl = t;
    }
    hal_plant_drive(&ctx->pose, vr, vl, ctx->L, ctx->ts, &ctx->v, &ctx->w);
    ctx->ticks++;
    measure(ctx);
    return AMR_OK;
}

amr_err_t hal_motors_set(hal_ctx_t *ctx, const hal_wheel_cmd_t *cmd)
{
    ctx->motor_calls++;
    if (hal_plant_check_cmd(cmd) != AMR_OK) {
        return AMR_ERR_ARG;
    }
    if (ctx->faults.drop > 0.0f && amr_rng_uniform(&ctx->rng_cmd) < ctx->faults.drop) {
        ctx->cmds_dropped++; /* lost on the way: the motors never see it */
        return AMR_OK;
    }
    if (ctx->queue_n == HAL_HOST_MAX_DELAY + 1u) {
        /* cannot happen with one command per tick; keep the newest */
        memmove(&ctx->queue[0], &ctx->queue[1], (ctx->queue_n - 1u) * sizeof ctx->queue[0]);
        memmove(&ctx->queue_tick[0], &ctx->queue_tick[1],
                (ctx->queue_n - 1u) * sizeof ctx->queue_tick[0]);
        ctx->queue_n--;
    }
    ctx->queue[ctx->queue_n] = *cmd;
    ctx->queue_tick[ctx->queue_n] = ctx->ticks;
    ctx->queue_n++;
    if (ctx->faults.delay == 0u) {
        deliver(ctx); /* reaches the motors now */
    }
    return AMR_OK;
}

/* A local brake: not subject to drop or delay; commands still in flight
 * are discarded. */
void hal_motors_stop(hal_ctx_t *ctx)
{
    ctx->motor_calls++;
    hal_plant_stop(&ctx->cmd, &ctx->cmd_valid);
    ctx->queue_n = 0;
}

amr_err_t hal_pose_get(hal_ctx_t *ctx, hal_pose_t *pose)
{
    /* without noise the truth itself (also after a direct write to pose) */
    const amr_pose_t *p = ctx->faults.noise_xy > 0.0f || ctx->faults.noise_theta > 0.0f
                              ? &ctx->meas : &ctx->pose;
    pose->x = p->x;
    pose->y = p->y;
    pose->theta = p->theta;
    pose->v = ctx->odo_v; /* odometry (= ctx->v, w without slip) */
    pose->w = ctx->odo_w;
    return AMR_OK;
}

amr_err_t hal_telemetry_send(hal_ctx_t *ctx, const char *channel, const uint8_t *data,
                             uint32_t len)
{
    if (ctx->telemetry != NULL) {
        ctx->telemetry(ctx->user, channel, data, len);
    }
    return AMR_OK;
}

amr_err_t hal_host_set_peer(hal_ctx_t *ctx, const hal_peer_t *peer)
{
    uint32_t i = 0;
    while (i < ctx->n_peers && ctx->peers[i].id != peer->id) {
        ++i;
    }
    if (i == ctx->n_peers) {
        if (ctx->n_peers == HAL_MAX_PEERS) {
            return AMR_ERR_CAPACITY;
        }
        ctx->n_peers++;
    }
    ctx->peers[i] = *peer;
    return AMR_OK;
}

amr_err_t hal_host_set_peer_traj(hal_ctx_t *ctx, const hal_peer_traj_t *traj)
{
    uint32_t i = 0;
    while (i < ctx->n_trajs && ctx->trajs[i].id != traj->id) {
        ++i;
    }
    if (i == ctx->n_trajs) {
        if (ctx->n_trajs == HAL_MAX_PEERS) {
            return AMR_ERR_CAPACITY;
        }
        ctx->n_trajs++;
    }
    ctx->trajs[i] = *traj;
    return AMR_OK;
}

bool hal_peer_traj_get(hal_ctx_t *ctx, int32_t id, hal_peer_traj_t *out)
{
    for (uint32_t i = 0; i < ctx->n_trajs; ++i) {
        if (ctx->trajs[i].id == id) {
            *out = ctx->trajs[i];
            return true;
        }
    }
    return false;
}

uint32_t hal_peers_get(hal_ctx_t *ctx, hal_peer_t *peers, uint32_t max)
{
    uint32_t n = ctx->n_peers < max ? ctx->n_peers : max;
    for (uint32_t i = 0; i < n; ++i) {
        peers[i] = ctx->peers[i];
    }
    return n;
}

void hal_host_map_changed(hal_ctx_t *ctx) { ctx->map_updated = true; }

bool hal_map_updated(hal_ctx_t *ctx)
{
    bool u = ctx->map_updated;
    ctx->map_updated = false;
    return u;
}
