/*
 * Test images of the flight image's fault paths (tests/py/test_pil.py): the flight image's
 * application (image_fixed.c) behind the same loop, with its law wrapped so that the control
 * cycle PIL_FAULT_CYCLE faults, as flight code could:
 *   PIL_FAULT_HARDFAULT  an undefined instruction (UDF): a UsageFault, escalated to HardFault
 *                        (the configurable faults are not enabled) -> EMCY, reset;
 *   PIL_FAULT_WATCHDOG   a dead lock: interrupts masked, polling a flag nobody sets; the loop
 *                        stops kicking -> the watchdog's NMI (EMCY) and its reset. (A WFI with
 *                        interrupts masked would be the same dead lock on silicon, but under
 *                        QEMU -icount a WFI that returns at once, a masked interrupt pending,
 *                        costs microseconds of host time for 1 ns of virtual time.)
 * build/cm3/bin/tests/pil/pil-hardfault.elf and pil-watchdog.elf (fsw/fsw.mk).
 */
#include "adcs/fsw_core.h"
#include "image_app.h"

#define PIL_FAULT_HARDFAULT 1
#define PIL_FAULT_WATCHDOG 2
#ifndef PIL_FAULT
#error "PIL_FAULT must be PIL_FAULT_HARDFAULT or PIL_FAULT_WATCHDOG"
#endif
#define PIL_FAULT_CYCLE 3u

void pil_fault_here(void);

static fsw_law_fn g_law;
static void *g_ctx;

/* Its own function, so that the test can find the PC the EMCY reports in the symbol table. */
__attribute__((noinline)) void pil_fault_here(void)
{
#if PIL_FAULT == PIL_FAULT_HARDFAULT
    __builtin_trap();
#else
    static volatile uint32_t flag;
    __asm__ volatile("cpsid i" ::: "memory");
    while (flag == 0u) {
    }
#endif
}

static adcs_status_t faulting_law(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    (void)ctx;
    if (in->cycle == PIL_FAULT_CYCLE) {
        pil_fault_here();
    }
    return g_law(g_ctx, in, out);
}

adcs_status_t image_app_init_fixed(fsw_core_t *core);

adcs_status_t image_app_init(fsw_core_t *core)
{
    const adcs_status_t st = image_app_init_fixed(core);
    if (st == ADCS_OK) {
        g_law = core->cfg.law;
        g_ctx = core->cfg.law_ctx;
        core->cfg.law = faulting_law;
    }
    return st;
}
