/*
 * Host side of the bench harness (see bench.h): wall-clock nanoseconds per call from
 * CLOCK_MONOTONIC. Each case is measured BENCH_HOST_RUNS times (and its empty-function baseline
 * as often) and the fastest run kept, the usual way to read a busy shared machine; the figure
 * is indicative, never a pass/fail criterion. One line per case:
 *   <name>: <ns> ns per call (host, best of <R> runs of <N> calls)
 */
#include <stdint.h>
#include <stdio.h>
#include <time.h>

#include "bench.h"

#define BENCH_HOST_RUNS 7
/* The host is ~100 times faster than the emulated count needs: more calls per run. */
#define BENCH_HOST_CALL_FACTOR 50u

static void bench_nop(void)
{
}

static double now_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* The fastest of BENCH_HOST_RUNS runs of `calls` calls of fn, each after setup (if any). */
static double best_ns(void (*setup)(void), void (*fn)(void), uint32_t calls)
{
    void (*volatile call)(void) = fn;
    double best = 1e300;
    for (int r = 0; r < BENCH_HOST_RUNS; r++) {
        if (setup != NULL) {
            setup();
        }
        double t0 = now_ns();
        for (uint32_t i = 0u; i < calls; i++) {
            call();
        }
        double t = now_ns() - t0;
        if (t < best) {
            best = t;
        }
    }
    return best;
}

int main(void)
{
    for (uint32_t i = 0u; i < bench_case_count; i++) {
        const bench_case_t *c = &bench_cases[i];
        /* A case with a set-up is a sequence of `calls` steps on the state it prepares (a
         * control step over synthetic frames it made for exactly that many): each run starts
         * from a fresh set-up and takes no more calls than the Cortex-M3 harness does. */
        uint32_t calls = c->calls != 0u ? c->calls : BENCH_DEFAULT_CALLS;
        if (c->setup == NULL) {
            calls *= BENCH_HOST_CALL_FACTOR;
        }
        double base = best_ns(NULL, bench_nop, calls);
        double t = best_ns(c->setup, c->run, calls) - base;
        if (t < 0.0) { /* below the resolution of the baseline subtraction */
            t = 0.0;
        }
        printf("%s: %.1f ns per call (host, best of %d runs of %u calls)\n", c->name,
               t / calls, BENCH_HOST_RUNS, (unsigned)calls);
    }
    return 0;
}
