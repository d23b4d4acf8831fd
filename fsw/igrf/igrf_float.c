/*
 * Truncated IGRF-14, single-precision float. Same recursion, loop order and argument checks as
 * igrf_fixed.c (see fsw/igrf/README.md); libm's sqrtf, sinf, cosf.
 */
#include <math.h>

#include "adcs/igrf_float.h"

adcs_status_t igrf_tab_check_float(const igrf_tab_float_t *tab)
{
    if (tab == 0) {
        return ADCS_E_NULL;
    }
    if (tab->coef == 0 || tab->rc == 0) {
        return ADCS_E_PARAM;
    }
    if (tab->nmax < 1u || tab->nmax > IGRF_NMAX || tab->n_epochs < 2u || tab->step_yr <= 0) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

static adcs_status_t check_common(const igrf_field_float_t *b, const igrf_tab_float_t *tab,
                                  unsigned nmax, float year)
{
    if (b == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = igrf_tab_check_float(tab);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(year)) {
        return ADCS_E_NAN;
    }
    if (nmax < 1u || nmax > tab->nmax) {
        return ADCS_E_RANGE;
    }
    float first = (float)tab->epoch0_yr;
    float last = (float)((int32_t)tab->epoch0_yr + (int32_t)tab->step_yr * (int32_t)(tab->n_epochs - 1u));
    if (year < first || year > last) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

typedef struct {
    const float *c0;
    const float *c1;
    float w;
} interp_t;

static interp_t interp_setup(const igrf_tab_float_t *tab, float year)
{
    float dt = year - (float)tab->epoch0_yr; /* >= 0, checked */
    float step = (float)tab->step_yr;
    int32_t k = (int32_t)(dt / step);
    if (k > (int32_t)tab->n_epochs - 2) {
        k = (int32_t)tab->n_epochs - 2;
    }
    if (k < 0) {
        k = 0;
    }
    interp_t it;
    unsigned ncoef = IGRF_NCOEF((unsigned)tab->nmax);
    it.c0 = tab->coef + (unsigned)k * ncoef;
    it.c1 = it.c0 + ncoef;
    it.w = (dt - (float)k * step) / step;
    return it;
}

static float coef_at(const interp_t *it, unsigned i)
{
    return it->c0[i] + it->w * (it->c1[i] - it->c0[i]);
}

/* As field_core of igrf_fixed.c. */
static adcs_status_t field_core(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                                float year, float c, float s, float cp, float sp, float ratio)
{
    interp_t it = interp_setup(tab, year);
    float zn[IGRF_NMAX + 1u] = {0.0f};
    float xn[IGRF_NMAX + 1u] = {0.0f};
    float yn[IGRF_NMAX + 1u] = {0.0f};

    float p1 = 1.0f;
    float p2 = 0.0f;
    for (unsigned n = 1u; n <= nmax; n++) {
        const float *k = tab->rc + 3u * IGRF_IRC(n, 0u);
        float p = k[0] * c * p1 - k[1] * p2;
        zn[n] += coef_at(&it, IGRF_IG(n, 0u)) * p;
        p2 = p1;
        p1 = p;
    }

    float cm = 1.0f;
    float sm = 0.0f;
    float sdiag = 1.0f;
    for (unsigned m = 1u; m <= nmax; m++) {
        float cm_next = cm * cp - sm * sp;
        sm = sm * cp + cm * sp;
        cm = cm_next;
        if (m >= 2u) {
            sdiag = tab->rc[3u * IGRF_IRC(m, m)] * s * sdiag;
        }
        float s_n1 = 0.0f;
        float s_n2 = 0.0f;
        for (unsigned n = m; n <= nmax; n++) {
            const float *k = tab->rc + 3u * IGRF_IRC(n, m);
            float snm = (n == m) ? sdiag : k[0] * c * s_n1 - k[1] * s_n2;
            float p = s * snm;
            float dp = (float)n * c * snm - k[2] * s_n1;
            float g = coef_at(&it, IGRF_IG(n, m));
            float h = coef_at(&it, IGRF_IG(n, m) + 1u);
            float a = g * cm + h * sm;
            float bb = g * sm - h * cm;
            zn[n] += a * p;
            xn[n] += a * dp;
            yn[n] += (float)m * bb * snm;
            if (m == 1u) {
                const float *k0 = tab->rc + 3u * IGRF_IRC(n, 0u);
                xn[n] -= coef_at(&it, IGRF_IG(n, 0u)) * k0[2] * s * snm;
            }
            s_n2 = s_n1;
            s_n1 = snm;
        }
    }

    float rho = ratio * ratio;
    float br = 0.0f;
    float bt = 0.0f;
    float bp = 0.0f;
    for (unsigned n = 1u; n <= nmax; n++) {
        rho *= ratio;
        br += (float)(n + 1u) * rho * zn[n];
        bt -= rho * xn[n];
        bp += rho * yn[n];
    }
    b->ned_nT[0] = -bt;
    b->ned_nT[1] = bp;
    b->ned_nT[2] = -br;
    float hz = br * s + bt * c;
    b->e_nT[0] = hz * cp - bp * sp;
    b->e_nT[1] = hz * sp + bp * cp;
    b->e_nT[2] = br * c - bt * s;
    return ADCS_OK;
}

adcs_status_t igrf_ecef_float(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                              float year, const float r_e_m[3])
{
    if (r_e_m == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = check_common(b, tab, nmax, year);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(r_e_m[0]) || !isfinite(r_e_m[1]) || !isfinite(r_e_m[2])) {
        return ADCS_E_NAN;
    }
    for (unsigned i = 0u; i < 3u; i++) {
        if (fabsf(r_e_m[i]) > (float)IGRF_R_MAX_M) {
            return ADCS_E_RANGE;
        }
    }
    float rho = sqrtf(r_e_m[0] * r_e_m[0] + r_e_m[1] * r_e_m[1]);
    float r = sqrtf(rho * rho + r_e_m[2] * r_e_m[2]);
    if (r < (float)IGRF_R_MIN_M || r > (float)IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    float cp = 1.0f; /* on the axis: longitude 0 */
    float sp = 0.0f;
    if (rho > 0.0f) {
        cp = r_e_m[0] / rho;
        sp = r_e_m[1] / rho;
    }
    return field_core(b, tab, nmax, year, r_e_m[2] / r, rho / r, cp, sp, (float)IGRF_A_M / r);
}

adcs_status_t igrf_sph_float(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                             float year, float r_m, float lat_rad, float lon_rad)
{
    adcs_status_t st = check_common(b, tab, nmax, year);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(r_m) || !isfinite(lat_rad) || !isfinite(lon_rad)) {
        return ADCS_E_NAN;
    }
    const float half_pi = 1.57079637f; /* float(pi/2), rounds up */
    if (fabsf(lat_rad) > half_pi || r_m < (float)IGRF_R_MIN_M || r_m > (float)IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    float clat = cosf(lat_rad);
    if (clat < 0.0f) {
        clat = 0.0f;
    }
    return field_core(b, tab, nmax, year, sinf(lat_rad), clat, cosf(lon_rad), sinf(lon_rad),
                      (float)IGRF_A_M / r_m);
}
