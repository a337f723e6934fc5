/* Cortex-M port of the HAL (hal.h) for the mps2-an386 board under QEMU:
 *   time       SysTick interrupts every Ts on the processor clock;
 *              hal_wait_tick sleeps (WFI) until the next one
 *   telemetry  each message framed (amr/frame.h) and written to UART0
 *   plant      the motors and odometry are simulated by the host port's
 *              simulated drive (hal/plant/plant.h: the kinematic plant of
 *              Eqs. 3-5 and the motor driver's watchdog, a command drives
 *              at most 2 Ts), so the whole mission runs on the emulated
 *              board
 * One context per robot, caller-owned; the SysTick interrupt is the only
 * state outside it (a counter of periods). */
#ifndef AMR_HAL_CORTEX_M_H
#define AMR_HAL_CORTEX_M_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/frame.h"
#include "amr/kinematics.h"
#include "hal.h"

struct hal_ctx {
    /* plant port */
    amr_pose_t pose;          /* simulated robot (truth = odometry here) */
    float v, w;               /* platform speed and turn rate of the last period */
    hal_wheel_cmd_t cmd;      /* the command the motors hold */
    uint32_t cmd_tick;        /* period at which it arrived */
    bool cmd_valid;
    float L;                  /* wheel base, m */
    /* time */
    float ts;                 /* s */
    uint32_t period_cycles;   /* SysTick reload + 1 */
    uint32_t ticks;           /* periods the plant has run */
    uint32_t max_ticks;       /* hal_wait_tick refuses beyond this */
    uint32_t overruns;        /* periods the firmware missed (plant caught up) */
    /* each period's work against a budget (hal_cm_set_budget): the cycles
     * from the end of one hal_wait_tick to the start of the next */
    uint32_t budget_cycles;   /* 0: no budget */
    uint32_t budget_overruns; /* periods whose work took more than budget_cycles */
    uint32_t work_max;        /* cycles of the longest period's work */
    uint64_t work_start;      /* when the period's work began */
    /* telemetry (each frame streamed to the UART as it is made: no buffer) */
    uint32_t frames_sent;
    uint32_t bytes_sent;
    uint32_t frame_errors;    /* messages that did not fit a frame */
    uint64_t send_cycles;     /* cycles spent framing and writing telemetry */
    uint32_t watchdog_trips;
};

/* Starts SysTick at Ts and the UART; places the simulated robot. */
amr_err_t hal_cm_init(hal_ctx_t *ctx, float x, float y, float theta, float L, float ts,
                      uint32_t max_ticks);

/* From now on, counts the periods whose work (from the end of one
 * hal_wait_tick to the start of the next: the firmware's step and the
 * application's own) takes more than cycles (budget_overruns) and keeps
 * the longest (work_max). A real part at 168 MHz has 168 MHz x Ts per
 * period, fewer than the emulated board's SysTick period: this budget is
 * that part's, counted on the emulated clock. */
void hal_cm_set_budget(hal_ctx_t *ctx, uint32_t cycles);

/* Moves the simulated robot (to start aligned with a path). */
void hal_cm_set_pose(hal_ctx_t *ctx, float x, float y, float theta);

/* Processor cycles since hal_cm_init (SysTick periods and the counter);
 * under QEMU -icount shift=0 one cycle of the 25 MHz clock is 40
 * instructions. */
uint64_t hal_cm_cycles(const hal_ctx_t *ctx);

/* Writes raw bytes to the UART (blocking). */
void hal_cm_uart_write(const uint8_t *data, uint32_t n);

#endif
