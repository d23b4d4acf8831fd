/*
 * Bare-metal run time of the Cortex-M3 images; see mcu_rt.h. Semihosting operation numbers and
 * exit reasons are those of Arm's "Semihosting for AArch32 and AArch64" specification; on
 * M-profile cores the call is BKPT 0xAB with the operation in r0 and its argument in r1.
 */
#include "mcu_rt.h"

#include <stdlib.h>

int main(void);
void initialise_monitor_handles(void); /* librdimon (newlib) */

enum {
    SEMIHOST_SYS_WRITE0 = 0x04,
    SEMIHOST_SYS_EXIT = 0x18,
    /* SYS_EXIT reason that QEMU turns into exit status 1. */
    SEMIHOST_ADP_STOPPED_RUN_TIME_ERROR = 0x20023,
};

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* -nostartfiles also drops crti.o/crtn.o, which define these for the C library's init and
 * fini arrays (newlib's exit path refers to them); C images have no constructors or destructors. */
void _init(void);
void _fini(void);
void _init(void)
{
}
void _fini(void)
{
}

void mcu_start(void)
{
    initialise_monitor_handles();
    exit(main());
}

void mcu_write(const char *s)
{
    (void)semihost_call(SEMIHOST_SYS_WRITE0, s); /* SYS_WRITE0 has no result: r0 is corrupted */
}

void mcu_write_u32(uint32_t v)
{
    char buf[11];
    unsigned i = sizeof buf - 1u;
    buf[i] = '\0';
    do { /* at most 10 digits */
        buf[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u && i > 0u);
    mcu_write(&buf[i]);
}

void mcu_write_i32(int32_t v)
{
    if (v < 0) {
        mcu_write("-");
        mcu_write_u32(0u - (uint32_t)v);
    } else {
        mcu_write_u32((uint32_t)v);
    }
}

void mcu_write_hex(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    char buf[11] = "0x";
    for (unsigned i = 0u; i < 8u; i++) {
        buf[2u + i] = digits[(v >> (28u - 4u * i)) & 0xfu];
    }
    buf[10] = '\0';
    mcu_write(buf);
}

void mcu_exception(uint32_t ipsr, const uint32_t *frame)
{
    static const char *const names[] = {
        "thread", "reset", "NMI", "HardFault", "MemManage", "BusFault", "UsageFault",
    };
    uint32_t n = ipsr & 0x1ffu;
    mcu_write("\nmcu: unexpected exception ");
    mcu_write_u32(n);
    if (n < sizeof names / sizeof names[0]) {
        mcu_write(" (");
        mcu_write(names[n]);
        mcu_write(")");
    }
    mcu_write(" at pc ");
    mcu_write_hex(frame[6]);
    mcu_write(", lr ");
    mcu_write_hex(frame[5]);
    mcu_write("\n");
    for (;;) { /* SYS_EXIT does not return under QEMU; a debugger may resume: exit again */
        (void)semihost_call(SEMIHOST_SYS_EXIT, (const void *)(uintptr_t)SEMIHOST_ADP_STOPPED_RUN_TIME_ERROR); /* no result */
    }
}
