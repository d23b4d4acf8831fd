/*
 * Bench set: the single-precision flight IGRF (fsw/num/float/igrf.c, in software floating point on the Cortex-M3), one field evaluation from an
 * Earth-fixed position (LEO, 2027.5) at degrees 4, 8 and 13 with their flight tables. The
 * Cortex-M3 image links the degree-4 and degree-13 tables besides the flight one
 * (fsw/igrf.mk). Printed by tools/bench/40-igrf.sh.
 */
#include <stdint.h>

#include "adcs/igrf.h"
#include "bench.h"

static volatile float pos_m[3] = {4100000.0f, -3300000.0f, 4200000.0f};
static volatile float out;

static void run(const igrf_tab_float_t *tab, unsigned nmax)
{
    float p[3] = {pos_m[0], pos_m[1], pos_m[2]};
    igrf_field_float_t b;
    (void)igrf_ecef_float(&b, tab, nmax, 2027.5f, p);
    out = b.e_nT[0] + b.e_nT[1] + b.e_nT[2];
}

static void case_igrf_float_n04(void)
{
    run(&igrf_tab_float_n04, 4u);
}

static void case_igrf_float_n08(void)
{
    run(&igrf_tab_float_n08, 8u);
}

static void case_igrf_float_n13(void)
{
    run(&igrf_tab_float_n13, 13u);
}

const bench_case_t bench_cases[] = {
    {"igrf_float_n04", 0, case_igrf_float_n04, 100u},
    {"igrf_float_n08", 0, case_igrf_float_n08, 100u},
    {"igrf_float_n13", 0, case_igrf_float_n13, 50u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
