/* ARM semihosting (bkpt 0xAB): the test harness's console, command line and
 * exit status under QEMU (-semihosting-config enable=on,target=native).
 * No newlib stdio: nothing here allocates. On a chip without a debugger
 * attached a semihosting call stops the core: the port's images that run
 * on real hardware must not call these. */
#ifndef AMR_SEMIHOST_H
#define AMR_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

/* Writes a NUL-terminated string to the host console. */
void sh_puts(const char *s);

/* Copies the command line (QEMU: the -append string) into buf; returns its
 * length, or -1 when the host has none or it does not fit. */
int sh_cmdline(char *buf, size_t cap);

/* Ends the program; QEMU exits with status code. */
void sh_exit(int code) __attribute__((noreturn));

/* A small line builder for sh_puts (no printf). */
typedef struct {
    char buf[512];
    size_t n;
} sh_line_t;

void sh_line_init(sh_line_t *l);
void sh_line_str(sh_line_t *l, const char *s);
void sh_line_u32(sh_line_t *l, uint32_t v);
void sh_line_i32(sh_line_t *l, int32_t v);
void sh_line_u64(sh_line_t *l, uint64_t v);
void sh_line_hex32(sh_line_t *l, uint32_t v);      /* 8 hex digits */
void sh_line_f32(sh_line_t *l, float v);            /* its bits, 0x%08x */
/* Prints the line with a newline; if it overflowed, prints what fitted. */
void sh_line_flush(sh_line_t *l);

#endif
