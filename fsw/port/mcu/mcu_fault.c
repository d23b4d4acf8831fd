/*
 * The mcu port's watchdog, fault path, start-up record and stack high-water mark.
 *
 * Fault path: HardFault, the watchdog's warning (the NMI on mps2-an385, its interrupt on
 * lm3s6965evb: BOARD_WDOG_EXCEPTION) and every other unexpected exception of a flight image
 * come to adcs_port_mcu_fault with the exception number and the stacked frame (r0-r3, r12, lr, pc,
 * xpsr). It records the fault in RAM that start-up does not clear (.noinit), lets the image's
 * hook build the frame to send (its OBC_EMCY), writes out what the TX ring holds and then that
 * frame by polling the UART (interrupts are masked at this priority), and resets: at once
 * (SYSRESETREQ) after a HardFault, through the watchdog's second expiry after its warning.
 *
 * The watchdog is the board's (board_wdog_*): a warning after the timeout without a kick, a
 * reset after twice that.
 */
#include <string.h>

#include "adcs/port_mcu.h"
#include "adcs/slcan.h"
#include "mcu_internal.h"

void HardFault_Handler(void);
void NMI_Handler(void);


extern uint32_t __StackLimit[];
extern uint32_t __StackTop[];

#define STACK_PAINT 0xDEADBEEFu
#define RECORD_MAGIC 0xADC5F17Eu

/* Survives a reset: start-up neither copies nor clears .noinit. */
typedef struct {
    uint32_t magic, magic_inv; /* RECORD_MAGIC and its complement: a cold start has neither */
    adcs_mcu_fault_record_t pending; /* the fault that caused the coming reset */
    uint32_t starts;
} mcu_persist_t;

static mcu_persist_t g_persist __attribute__((section(".noinit")));
static adcs_mcu_fault_record_t g_last; /* the fault before this start */
static adcs_mcu_fault_hook_t g_hook;
static volatile uint32_t *g_stack_low; /* lowest word seen used */
volatile uint32_t adcs_port_mcu_stack_high_water_B;

void adcs_port_mcu_boot(void)
{
    if (g_persist.magic == RECORD_MAGIC && g_persist.magic_inv == ~RECORD_MAGIC) {
        g_last = g_persist.pending;
        if (g_persist.starts != UINT32_MAX) {
            g_persist.starts++;
        }
    } else {
        memset(&g_persist, 0, sizeof g_persist);
        g_persist.magic = RECORD_MAGIC;
        g_persist.magic_inv = ~RECORD_MAGIC;
        g_persist.starts = 1u;
        memset(&g_last, 0, sizeof g_last);
    }
    const uint32_t faults = g_persist.pending.faults;
    memset(&g_persist.pending, 0, sizeof g_persist.pending);
    g_persist.pending.faults = faults;
    g_last.faults = faults;
    /* Paint the free stack, leaving 64 bytes below the current frame alone. */
    uint32_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    volatile uint32_t *p = __StackLimit;
    const volatile uint32_t *end = (const volatile uint32_t *)(uintptr_t)((sp - 64u) & ~3u);
    for (uint32_t n = 0u; p < end && n < (uint32_t)(__StackTop - __StackLimit); n++) {
        *p++ = STACK_PAINT;
    }
    g_stack_low = (volatile uint32_t *)(uintptr_t)((sp - 64u) & ~3u);
    adcs_port_mcu_stack_high_water_B = (uint32_t)((uintptr_t)__StackTop - (uintptr_t)g_stack_low);
}

uint32_t adcs_port_mcu_stack_size(void)
{
    return (uint32_t)((uintptr_t)__StackTop - (uintptr_t)__StackLimit);
}

uint32_t adcs_port_mcu_stack_scan(void)
{
    if (g_stack_low == 0) {
        return 0u;
    }
    /* From the bottom up to the first word that lost its paint: the deepest the stack has been
     * (a frame that left words of its own untouched cannot hide below it). Bounded by the
     * stack's size; never above the mark already found. */
    volatile uint32_t *p = __StackLimit;
    for (uint32_t n = 0u; p < g_stack_low && *p == STACK_PAINT && n < 65536u; n++) {
        p++;
    }
    g_stack_low = p;
    adcs_port_mcu_stack_high_water_B = (uint32_t)((uintptr_t)__StackTop - (uintptr_t)p);
    return adcs_port_mcu_stack_high_water_B;
}

adcs_mcu_fault_record_t adcs_port_mcu_last_fault(void)
{
    return g_last;
}

uint32_t adcs_port_mcu_starts(void)
{
    return g_persist.starts;
}

void adcs_port_mcu_set_fault_hook(adcs_mcu_fault_hook_t hook)
{
    g_hook = hook;
}

void adcs_port_mcu_reset(void)
{
    __asm__ volatile("dsb" ::: "memory");
    SCB_AIRCR = SCB_AIRCR_SYSRESETREQ;
    __asm__ volatile("dsb" ::: "memory");
    for (;;) {
        mcu_wfi();
    }
}

adcs_status_t adcs_port_mcu_wdog_start(uint32_t timeout_us)
{
    if (timeout_us < 1000u || timeout_us > 100000000u) {
        return ADCS_E_RANGE;
    }
    board_wdog_start(timeout_us * MCU_TICKS_PER_US);
    return ADCS_OK;
}

void adcs_port_mcu_wdog_kick(void)
{
    board_wdog_kick();
}

/* Used: the handlers below reach it from assembly only, which link-time optimisation cannot see. */
__attribute__((used)) void adcs_port_mcu_fault(uint32_t ipsr, const uint32_t *frame)
{
    (void)mcu_irq_save();
    const uint32_t n = ipsr & 0x1FFu;
    adcs_mcu_fault_record_t *r = &g_persist.pending;
    r->cause = n == 3u   ? (uint32_t)ADCS_MCU_CAUSE_HARDFAULT
               : n == BOARD_WDOG_EXCEPTION ? (uint32_t)ADCS_MCU_CAUSE_WATCHDOG
                         : (uint32_t)ADCS_MCU_CAUSE_EXCEPTION;
    r->exception = n;
    r->pc = frame != 0 ? frame[6] : 0u;
    if (r->faults != UINT32_MAX) {
        r->faults++;
    }
    g_persist.magic = RECORD_MAGIC;
    g_persist.magic_inv = ~RECORD_MAGIC;
    adcs_can_frame_t f;
    char line[SLCAN_FRAME_LINE_MAX];
    size_t len = 0u;
    if (g_hook != 0 && g_hook(r, &f) && adcs_can_frame_check(&f) == ADCS_OK &&
        adcs_port_mcu_channel_open()) {
        slcan_frame_t sf;
        memset(&sf, 0, sizeof sf);
        sf.id = f.id;
        sf.dlc = f.dlc;
        memcpy(sf.data, f.data, f.dlc);
        if (slcan_encode_frame(line, sizeof line, &sf, &len) != ADCS_OK) {
            len = 0u;
        }
    }
    mcu_uart_flush_polled(line, len);
    if (r->cause == (uint32_t)ADCS_MCU_CAUSE_WATCHDOG) {
        /* The watchdog's second expiry resets the machine; a bounded wait in case it is not
         * running (an NMI of another origin), then reset by hand. */
        for (uint32_t k = 0u; k < 1000000u && board_wdog_reset_armed(); k++) {
            mcu_wfi();
        }
    }
    adcs_port_mcu_reset();
}

/* The exception's stacked frame is on the main stack (these images use no process stack). */
__attribute__((naked)) void HardFault_Handler(void)
{
    __asm__ volatile("mrs r0, ipsr\n\t"
                     "mov r1, sp\n\t"
                     "b adcs_port_mcu_fault\n\t");
}

__attribute__((naked)) void NMI_Handler(void)
{
    __asm__ volatile("mrs r0, ipsr\n\t"
                     "mov r1, sp\n\t"
                     "b adcs_port_mcu_fault\n\t");
}

#if BOARD_WDOG_EXCEPTION != 2u
/* The board's watchdog warning is an interrupt of its own: the same path. Defined here, not in
 * the board's file, so that an image links it exactly when it links the fault path. */
void BOARD_WDOG_HANDLER(void);
__attribute__((naked)) void BOARD_WDOG_HANDLER(void)
{
    __asm__ volatile("mrs r0, ipsr\n\t"
                     "mov r1, sp\n\t"
                     "b adcs_port_mcu_fault\n\t");
}
#endif
