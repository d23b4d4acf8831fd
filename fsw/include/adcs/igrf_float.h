/*
 * Truncated IGRF-14, single-precision float flavour: the same model, tables and argument order
 * as the fixed-point API in adcs/igrf.h (read that header first).
 */
#ifndef ADCS_IGRF_FLOAT_H
#define ADCS_IGRF_FLOAT_H

#include "adcs/igrf.h"

typedef struct {
    uint8_t nmax;      /* maximum degree N of the table, 1..IGRF_NMAX */
    uint8_t n_epochs;  /* number of nodes K >= 2 */
    int16_t epoch0_yr; /* first node [yr] */
    int16_t step_yr;   /* node spacing [yr], > 0 */
    const float *coef; /* [K][IGRF_NCOEF(N)] Gauss coefficients [nT] */
    const float *rc;   /* [IGRF_NRC(N)][3] recursion constants k1 k2 k3 */
} igrf_tab_float_t;

typedef struct {
    float ned_nT[3]; /* north, east, down (local geocentric) [nT] */
    float e_nT[3];   /* Earth-fixed components [nT] */
} igrf_field_float_t;

extern const igrf_tab_float_t igrf_tab_float_n01, igrf_tab_float_n02, igrf_tab_float_n03,
    igrf_tab_float_n04, igrf_tab_float_n05, igrf_tab_float_n06, igrf_tab_float_n07,
    igrf_tab_float_n08, igrf_tab_float_n09, igrf_tab_float_n10, igrf_tab_float_n11,
    igrf_tab_float_n12, igrf_tab_float_n13;
extern const igrf_tab_float_t igrf_tab_float_full; /* host only */

#ifdef FSW_IGRF_DEGREE_2D
#define IGRF_TAB_FLOAT_FLIGHT IGRF_CAT(igrf_tab_float_n, FSW_IGRF_DEGREE_2D)
#endif

/* As igrf_tab_check_fixed. */
adcs_status_t igrf_tab_check_float(const igrf_tab_float_t *tab);

/* As igrf_ecef_fixed; year [decimal year], r_e_m [m]. ADCS_E_NAN for a NaN or infinite input. */
adcs_status_t igrf_ecef_float(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                              float year, const float r_e_m[3]);

/* As igrf_sph_fixed; r_m [m], lat_rad, lon_rad [rad]. ADCS_E_NAN for a NaN or infinite input. */
adcs_status_t igrf_sph_float(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                             float year, float r_m, float lat_rad, float lon_rad);

#endif /* ADCS_IGRF_FLOAT_H */
