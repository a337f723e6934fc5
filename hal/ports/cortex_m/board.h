/* The board under the cortex_m port: QEMU's mps2-an386 (ARM MPS2 with the
 * AN386 Cortex-M4 image; DESIGN.md 7). Only what the port touches. */
#ifndef AMR_BOARD_H
#define AMR_BOARD_H

#include <stdint.h>

#define BOARD_NAME "mps2-an386"
/* The processor clock, which also drives SysTick (CLKSOURCE = 1). */
#define BOARD_CPU_HZ 25000000u
#define BOARD_CPU_MHZ (BOARD_CPU_HZ / 1000000u)

#define REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* System control space */
#define SCB_CPACR REG32(0xE000ED88u)  /* coprocessor access: CP10/CP11 = FPU */
#define SYST_CSR REG32(0xE000E010u)   /* SysTick control and status */
#define SYST_RVR REG32(0xE000E014u)   /* reload value (24 bits) */
#define SYST_CVR REG32(0xE000E018u)   /* current value, counts down */
#define SCB_ICSR REG32(0xE000ED04u)   /* interrupt control and state */
#define SCB_ICSR_PENDSTSET (1u << 26) /* SysTick exception pending */
#define SYST_CSR_ENABLE 0x1u
#define SYST_CSR_TICKINT 0x2u
#define SYST_CSR_CLKSOURCE 0x4u

/* CMSDK APB UART0 */
#define UART0_BASE 0x40004000u
#define UART_DATA REG32(UART0_BASE + 0x00u)
#define UART_STATE REG32(UART0_BASE + 0x04u)  /* bit 0: TX buffer full */
#define UART_CTRL REG32(UART0_BASE + 0x08u)   /* bit 0: TX enable */
#define UART_BAUDDIV REG32(UART0_BASE + 0x10u)
#define UART_STATE_TXFULL 0x1u
#define UART_CTRL_TXEN 0x1u

#endif
