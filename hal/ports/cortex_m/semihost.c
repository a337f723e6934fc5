#include "semihost.h"

#include <string.h>

#define SYS_WRITE0 0x04u
#define SYS_GET_CMDLINE 0x15u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void sh_puts(const char *s)
{
    sh_call(SYS_WRITE0, s);
}

int sh_cmdline(char *buf, size_t cap)
{
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)cap};
    if (cap == 0u || sh_call(SYS_GET_CMDLINE, block) != 0u) {
        return -1;
    }
    return (int)block[1];
}

void sh_exit(int code)
{
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    for (;;) {
        sh_call(SYS_EXIT_EXTENDED, block);
    }
}

void sh_line_init(sh_line_t *l)
{
    l->n = 0;
    l->buf[0] = '\0';
}

void sh_line_str(sh_line_t *l, const char *s)
{
    while (*s != '\0' && l->n + 2u < sizeof l->buf) {
        l->buf[l->n++] = *s++;
    }
    l->buf[l->n] = '\0';
}

void sh_line_u64(sh_line_t *l, uint64_t v)
{
    char t[21];
    int i = 20;
    t[i] = '\0';
    do {
        t[--i] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    sh_line_str(l, &t[i]);
}

void sh_line_u32(sh_line_t *l, uint32_t v)
{
    sh_line_u64(l, v);
}

void sh_line_i32(sh_line_t *l, int32_t v)
{
    if (v < 0) {
        sh_line_str(l, "-");
        sh_line_u64(l, (uint64_t)(-(int64_t)v));
    } else {
        sh_line_u64(l, (uint64_t)v);
    }
}

void sh_line_hex32(sh_line_t *l, uint32_t v)
{
    static const char k_hex[] = "0123456789abcdef";
    char t[11];
    t[0] = '0';
    t[1] = 'x';
    for (int i = 0; i < 8; ++i) {
        t[2 + i] = k_hex[(v >> (28 - 4 * i)) & 0xFu];
    }
    t[10] = '\0';
    sh_line_str(l, t);
}

void sh_line_f32(sh_line_t *l, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    sh_line_hex32(l, bits);
}

void sh_line_flush(sh_line_t *l)
{
    l->buf[l->n] = '\n';
    l->buf[l->n + 1u] = '\0';
    sh_puts(l->buf);
    sh_line_init(l);
}
