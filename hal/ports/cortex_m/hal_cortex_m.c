/* Cortex-M port: SysTick time, UART telemetry, the simulated drive
 * (hal/plant/plant.h, the host port's). */
#include "hal_cortex_m.h"

#include <string.h>

#include "board.h"
#include "plant.h"

/* Periods elapsed, counted by the SysTick interrupt: the one piece of
 * state an interrupt handler needs outside the context. */
static volatile uint32_t g_systick_periods;

void SysTick_Handler(void)
{
    g_systick_periods = g_systick_periods + 1u;
}

static void uart_init(void)
{
    UART_BAUDDIV = 16u; /* the smallest divider the CMSDK UART accepts */
    UART_CTRL = UART_CTRL_TXEN;
}

void hal_cm_uart_write(const uint8_t *data, uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i) {
        while (UART_STATE & UART_STATE_TXFULL) {
        }
        UART_DATA = data[i];
    }
}

amr_err_t hal_cm_init(hal_ctx_t *ctx, float x, float y, float theta, float L, float ts,
                      uint32_t max_ticks)
{
    if (ctx == NULL || !hal_plant_args_ok(x, y, theta, L, ts)) {
        return AMR_ERR_ARG;
    }
    float cycles = ts * (float)BOARD_CPU_HZ;
    if (!(cycles >= 1000.0f && cycles <= 16777216.0f)) {
        return AMR_ERR_RANGE; /* SysTick's reload is 24 bits */
    }
    uint32_t whole_us = (uint32_t)(cycles + 0.5f) / BOARD_CPU_MHZ;
    if (whole_us * BOARD_CPU_MHZ != (uint32_t)(cycles + 0.5f)) {
        return AMR_ERR_RANGE; /* Ts must be a whole number of microseconds */
    }
    memset(ctx, 0, sizeof *ctx);
    hal_plant_place(&ctx->pose, x, y, theta);
    ctx->L = L;
    ctx->ts = ts;
    ctx->max_ticks = max_ticks;
    ctx->period_cycles = (uint32_t)(cycles + 0.5f);
    uart_init();
    SYST_CSR = 0u;
    SYST_RVR = ctx->period_cycles - 1u;
    SYST_CVR = 0u;
    g_systick_periods = 0u;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    /* the counter reads 0 until it has loaded the reload value: time 0 is
     * when it has (else the first reload would look like a period) */
    while (SYST_CVR == 0u) {
    }
    return AMR_OK;
}

void hal_cm_set_budget(hal_ctx_t *ctx, uint32_t cycles)
{
    ctx->budget_cycles = cycles;
    ctx->budget_overruns = 0u;
    ctx->work_max = 0u;
    ctx->work_start = hal_cm_cycles(ctx);
}

/* The work of the period now ending, against the budget. */
static void period_work(hal_ctx_t *ctx)
{
    uint64_t d = hal_cm_cycles(ctx) - ctx->work_start;
    uint32_t w = d > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)d;
    ctx->work_max = w > ctx->work_max ? w : ctx->work_max;
    if (ctx->budget_cycles > 0u && w > ctx->budget_cycles) {
        ctx->budget_overruns++;
    }
}

void hal_cm_set_pose(hal_ctx_t *ctx, float x, float y, float theta)
{
    hal_plant_place(&ctx->pose, x, y, theta);
}

/* The period count and the cycles into the period, read consistently.
 * SysTick counts RVR .. 1, 0, RVR, ...: its exception becomes pending as the
 * counter reaches 0, which is therefore the first cycle of the next period.
 * Until the handler has run (pending), a count that has reached 0 or
 * reloaded (the upper half) belongs to the next period. A handler that runs
 * between the reads changes the count and the reads are repeated. */
static void systick_read(uint32_t period, uint32_t *periods, uint32_t *into)
{
    uint32_t p, v, pend;
    do {
        p = g_systick_periods;
        v = SYST_CVR;
        pend = SCB_ICSR & SCB_ICSR_PENDSTSET;
    } while (p != g_systick_periods);
    if (pend != 0u && (v == 0u || v > period / 2u)) {
        ++p;
    }
    *periods = p;
    *into = v == 0u ? 0u : period - v;
}

uint64_t hal_cm_cycles(const hal_ctx_t *ctx)
{
    uint32_t p, into;
    systick_read(ctx->period_cycles, &p, &into);
    return (uint64_t)p * ctx->period_cycles + into;
}

uint64_t hal_time_us(hal_ctx_t *ctx)
{
    /* in 32-bit parts: no 64-bit division in the control step */
    uint32_t p, into;
    systick_read(ctx->period_cycles, &p, &into);
    return (uint64_t)p * (ctx->period_cycles / BOARD_CPU_MHZ) + into / BOARD_CPU_MHZ;
}

float hal_period_s(hal_ctx_t *ctx)
{
    return ctx->ts;
}

/* The plant over one period with the command the motors hold: the host
 * port's simulated drive without its faults. */
static void plant_period(hal_ctx_t *ctx)
{
    float vr, vl;
    if (hal_plant_motors(&ctx->cmd, &ctx->cmd_valid, ctx->ticks - ctx->cmd_tick, &vr, &vl)) {
        ctx->watchdog_trips++;
    }
    hal_plant_drive(&ctx->pose, vr, vl, ctx->L, ctx->ts, &ctx->v, &ctx->w);
    ctx->ticks++;
}

amr_err_t hal_wait_tick(hal_ctx_t *ctx)
{
    if (ctx->ticks >= ctx->max_ticks) {
        return AMR_ERR_STATE;
    }
    /* Sleep until the period the firmware is in has ended. The test and
     * the WFI run with interrupts masked: a SysTick that comes between them
     * stays pending and wakes the WFI at once (instead of being taken
     * before the WFI, which would then sleep a whole period more); it is
     * taken when interrupts are unmasked again. The counts are compared
     * by their difference, which stays right when they wrap. */
    period_work(ctx);
    uint32_t primask;
    __asm__ volatile("mrs %0, primask" : "=r"(primask));
    if (primask != 0u) {
        return AMR_ERR_STATE; /* with interrupts masked the period never ends */
    }
    for (;;) {
        __asm__ volatile("cpsid i" ::: "memory");
        if ((int32_t)(g_systick_periods - ctx->ticks) > 0) {
            break;
        }
        __asm__ volatile("dsb\n\twfi" ::: "memory");
        __asm__ volatile("cpsie i\n\tisb" ::: "memory");
    }
    __asm__ volatile("cpsie i\n\tisb" ::: "memory");
    /* the plant runs every period that has passed, so a firmware that
     * overran its period sees the robot where it would be */
    plant_period(ctx);
    while ((int32_t)(g_systick_periods - ctx->ticks) > 0 && ctx->ticks < ctx->max_ticks) {
        ctx->overruns++;
        plant_period(ctx);
    }
    ctx->work_start = hal_cm_cycles(ctx); /* the next period's work begins */
    return AMR_OK;
}

amr_err_t hal_motors_set(hal_ctx_t *ctx, const hal_wheel_cmd_t *cmd)
{
    if (hal_plant_check_cmd(cmd) != AMR_OK) {
        return AMR_ERR_ARG;
    }
    ctx->cmd = *cmd;
    ctx->cmd_tick = ctx->ticks;
    ctx->cmd_valid = true;
    return AMR_OK;
}

void hal_motors_stop(hal_ctx_t *ctx)
{
    hal_plant_stop(&ctx->cmd, &ctx->cmd_valid);
}

amr_err_t hal_pose_get(hal_ctx_t *ctx, hal_pose_t *pose)
{
    pose->x = ctx->pose.x;
    pose->y = ctx->pose.y;
    pose->theta = ctx->pose.theta;
    pose->v = ctx->v;
    pose->w = ctx->w;
    return AMR_OK;
}

amr_err_t hal_telemetry_send(hal_ctx_t *ctx, const char *channel, const uint8_t *data,
                             uint32_t len)
{
    uint64_t c0 = hal_cm_cycles(ctx);
    uint8_t hdr[AMR_FRAME_HEADER];
    int32_t cl = amr_frame_header(hdr, (int64_t)hal_time_us(ctx), channel, len);
    if (cl < 0 || (data == NULL && len > 0u)) {
        ctx->frame_errors++;
        return cl < 0 ? (amr_err_t)cl : AMR_ERR_ARG;
    }
    /* header, channel, payload, CRC: the same bytes as amr_frame_encode */
    uint16_t crc = amr_crc16(0xFFFFu, hdr + 2, AMR_FRAME_HEADER - 2u);
    crc = amr_crc16(crc, (const uint8_t *)channel, (size_t)cl);
    crc = amr_crc16(crc, data, len);
    const uint8_t trailer[AMR_FRAME_TRAILER] = {(uint8_t)(crc & 0xFFu), (uint8_t)(crc >> 8)};
    hal_cm_uart_write(hdr, AMR_FRAME_HEADER);
    hal_cm_uart_write((const uint8_t *)channel, (uint32_t)cl);
    hal_cm_uart_write(data, len);
    hal_cm_uart_write(trailer, AMR_FRAME_TRAILER);
    ctx->frames_sent++;
    ctx->bytes_sent += AMR_FRAME_HEADER + (uint32_t)cl + len + AMR_FRAME_TRAILER;
    ctx->send_cycles += hal_cm_cycles(ctx) - c0;
    return AMR_OK;
}

/* One robot per board: no fleet link on this port yet (a second UART
 * receiving the peers' STATE frames would fill this). */
uint32_t hal_peers_get(hal_ctx_t *ctx, hal_peer_t *peers, uint32_t max)
{
    (void)ctx;
    (void)peers;
    (void)max;
    return 0u;
}

bool hal_peer_traj_get(hal_ctx_t *ctx, int32_t id, hal_peer_traj_t *out)
{
    (void)ctx;
    (void)id;
    (void)out;
    return false;
}

/* The map is in flash: it never changes under the firmware. */
bool hal_map_updated(hal_ctx_t *ctx)
{
    (void)ctx;
    return false;
}
