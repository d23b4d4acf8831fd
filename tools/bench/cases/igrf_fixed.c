/*
 * Bench set: the fixed-point flight IGRF (fsw/num/fixed/igrf.c), one field evaluation from an
 * Earth-fixed position (LEO, 2027.5) at degrees 4, 8 and 13 with their flight tables. The
 * Cortex-M3 image links the degree-4 and degree-13 tables besides the flight one
 * (fsw/igrf.mk). Printed by tools/bench/40-igrf.sh.
 */
#include <stdint.h>

#include "adcs/igrf.h"
#include "bench.h"

static volatile int32_t pos_m[3] = {4100000, -3300000, 4200000};
static volatile int32_t out;

static void run(const igrf_tab_fixed_t *tab, unsigned nmax)
{
    int32_t p[3] = {pos_m[0], pos_m[1], pos_m[2]};
    igrf_field_fixed_t b;
    (void)igrf_ecef_fixed(&b, tab, nmax, (int32_t)(2027.5 * (1 << IGRF_YEAR_FRAC)), p);
    out = b.e_nT[0] + b.e_nT[1] + b.e_nT[2];
}

static void case_igrf_fixed_n04(void)
{
    run(&igrf_tab_fixed_n04, 4u);
}

static void case_igrf_fixed_n08(void)
{
    run(&igrf_tab_fixed_n08, 8u);
}

static void case_igrf_fixed_n13(void)
{
    run(&igrf_tab_fixed_n13, 13u);
}

const bench_case_t bench_cases[] = {
    {"igrf_fixed_n04", 0, case_igrf_fixed_n04, 500u},
    {"igrf_fixed_n08", 0, case_igrf_fixed_n08, 500u},
    {"igrf_fixed_n13", 0, case_igrf_fixed_n13, 200u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
