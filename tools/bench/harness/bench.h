/*
 * Bench harness: a measured function set is one file tools/bench/cases/<set>.c that defines the
 * table below; the build makes of it a Cortex-M3 image (build/cm3/bin/bench/<set>.elf, counted in
 * instructions under QEMU -icount by tools/bench/cm3-count.sh) and a host program
 * (build/host/bin/bench/<set>, timed in nanoseconds). See tools/bench/README.md.
 *
 * Each case is a function without arguments that does one call of the routine being measured on
 * state of its own (file-scope statics; volatile where the compiler could otherwise drop the
 * work). The harness calls it `calls` times through a function pointer and subtracts the same
 * loop around an empty function, so a figure is what one call costs its caller: argument set-up,
 * the call and the routine, but not the harness's loop.
 */
#ifndef ADCS_BENCH_H
#define ADCS_BENCH_H

#include <stdint.h>

typedef struct {
    const char *name;      /* printed as is: no spaces */
    void (*setup)(void);   /* run once before the measured calls (may be NULL), not counted */
    void (*run)(void);     /* one call of the routine under measurement */
    uint32_t calls;        /* calls per measurement; 0 takes BENCH_DEFAULT_CALLS */
} bench_case_t;

#define BENCH_DEFAULT_CALLS 2000u

/* Defined by the set's file. */
extern const bench_case_t bench_cases[];
extern const uint32_t bench_case_count;

#define BENCH_COUNT(table) ((uint32_t)(sizeof(table) / sizeof((table)[0])))

#endif /* ADCS_BENCH_H */
