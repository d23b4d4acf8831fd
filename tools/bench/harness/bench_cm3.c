/*
 * Cortex-M3 side of the bench harness (see bench.h): counts with the SysTick timer clocked from
 * the core clock. Under qemu-system-arm -icount shift=0 every instruction advances the virtual
 * clock by exactly 1 ns and SysTick counts that clock at mps2-an385's 25 MHz, so a tick is 40
 * instructions and the count is the same on every run and every host. tools/bench/cm3-count.sh
 * converts ticks to instructions and checks the conversion on two loops of known length
 * (bench_calib_cm3.S) that every image measures first.
 *
 * One line per case on the semihosting console, parsed by cm3-count.sh:
 *   bench <name> calls <N> ticks <T> base <B> hz <CLOCK> stack <S>
 * T is N calls of the case, B N calls of an empty function; a measurement longer than the 24-bit
 * SysTick range (0.67 s, 671 million instructions) is reported as "overflow". S is the stack one
 * call of the case used [bytes], measured by painting the free stack below the harness's frame
 * with a pattern, making one call and finding the deepest word that changed (a high-water mark
 * of the case function and everything it calls; deterministic, as the code path is).
 * Integer only and no stdio, so a fixed-point set's image is checked for floating point too.
 */
#include <stdbool.h>
#include <stdint.h>

#include "bench.h"
#include "mcu_rt.h"

int main(void);
void bench_calib_loop2(void); /* 1 + 2 x 1000 + 1 instructions */
void bench_calib_loop3(void); /* 1 + 3 x 1000 + 1 instructions */

/* mps2-an385 SYSCLK (QEMU's model and the FPGA image's documentation). */
#define BENCH_CPU_HZ 25000000u

#define SYST_CSR (*(volatile uint32_t *)0xe000e010u)
#define SYST_RVR (*(volatile uint32_t *)0xe000e014u)
#define SYST_CVR (*(volatile uint32_t *)0xe000e018u)
#define SYST_CSR_ENABLE    (1u << 0)
#define SYST_CSR_CLKSOURCE (1u << 2)  /* core clock */
#define SYST_CSR_COUNTFLAG (1u << 16) /* counted down to 0 since the last read */
#define SYST_MAX 0x00ffffffu

static void bench_nop(void)
{
}

/* Stack painting: STACK_PAINT_BYTES below the painter's own stack pointer. */
#define STACK_PAINT_BYTES 16384u
#define STACK_PAINT_WORD 0xa5c35a3cu

static uint32_t sp_now(void)
{
    uint32_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paints the stack below this function's frame; returns the lowest painted address. */
static __attribute__((noinline)) uint32_t stack_paint(void)
{
    uint32_t top = sp_now() & ~3u;
    volatile uint32_t *p = (volatile uint32_t *)(top - STACK_PAINT_BYTES);
    for (uint32_t i = 0u; i < STACK_PAINT_BYTES / 4u; i++) {
        p[i] = STACK_PAINT_WORD;
    }
    return top - STACK_PAINT_BYTES;
}

/* Bytes of stack below sp0 that one call of fn used (0: none beyond the painter's frame). *all
 * is set when every painted word changed: the call used at least the returned amount. */
static uint32_t stack_used(void (*fn)(void), bool *all)
{
    void (*volatile call)(void) = fn;
    uint32_t sp0 = sp_now();
    uint32_t lo = stack_paint();
    call();
    const volatile uint32_t *p = (const volatile uint32_t *)lo;
    uint32_t i = 0u;
    while (i < STACK_PAINT_BYTES / 4u && p[i] == STACK_PAINT_WORD) {
        i++;
    }
    *all = (i == 0u);
    uint32_t deepest = lo + 4u * i;
    return deepest < sp0 ? sp0 - deepest : 0u;
}

/* Ticks for `calls` calls of fn, or UINT32_MAX if SysTick wrapped. */
static uint32_t measure(void (*fn)(void), uint32_t calls)
{
    void (*volatile call)(void) = fn;
    SYST_CSR = 0u;
    SYST_RVR = SYST_MAX;
    SYST_CVR = 0u; /* clears the counter and COUNTFLAG */
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_ENABLE;
    for (uint32_t spin = 0u; spin < 1000u && SYST_CVR == 0u; spin++) {
        /* the first tick loads SYST_MAX */
    }
    (void)SYST_CSR;
    uint32_t t0 = SYST_CVR;
    for (uint32_t i = 0u; i < calls; i++) {
        call();
    }
    uint32_t t1 = SYST_CVR;
    uint32_t wrapped = SYST_CSR & SYST_CSR_COUNTFLAG;
    SYST_CSR = 0u;
    return wrapped != 0u ? UINT32_MAX : t0 - t1;
}

static void report(const char *name, void (*setup)(void), void (*run)(void), uint32_t calls)
{
    if (calls == 0u) {
        calls = BENCH_DEFAULT_CALLS;
    }
#ifdef BENCH_PROFILE_CALLS
    /* the profiling image (tools/bench/cm3-profile.sh): a few calls per case, the same code */
    calls = BENCH_PROFILE_CALLS;
#endif
    uint32_t base = measure(bench_nop, calls);
    if (setup != 0) {
        setup();
    }
    uint32_t ticks = measure(run, calls);
    bool stack_all = false;
    uint32_t stack = stack_used(run, &stack_all);
    mcu_write("bench ");
    mcu_write(name);
    mcu_write(" calls ");
    mcu_write_u32(calls);
    if (ticks == UINT32_MAX || base == UINT32_MAX) {
        mcu_write(" overflow\n");
        return;
    }
    mcu_write(" ticks ");
    mcu_write_u32(ticks);
    mcu_write(" base ");
    mcu_write_u32(base);
    mcu_write(" hz ");
    mcu_write_u32(BENCH_CPU_HZ);
    mcu_write(stack_all ? " stack_min " : " stack ");
    mcu_write_u32(stack);
    mcu_write("\n");
}

int main(void)
{
    report("calib_loop2", 0, bench_calib_loop2, 10000u);
    report("calib_loop3", 0, bench_calib_loop3, 10000u);
    for (uint32_t i = 0u; i < bench_case_count; i++) {
        report(bench_cases[i].name, bench_cases[i].setup, bench_cases[i].run, bench_cases[i].calls);
    }
    return 0;
}
