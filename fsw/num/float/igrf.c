/*
 * Truncated IGRF-14, single-precision float. Same recursion, loop order and argument checks as
 * fsw/num/fixed/igrf.c (see fsw/igrf/README.md); libm's sqrtf, sinf, cosf. The float tables hold the
 * recursion constants k1, k2, k3 as they are (the fixed ones with the fixed kernel's signs).
 */
#include <math.h>

#include "adcs/igrf.h"

adcs_status_t igrf_tab_check_float(const igrf_tab_float_t *tab)
{
    if (tab == 0) {
        return ADCS_E_NULL;
    }
    return igrf_tab_check_shape(tab->coef != 0 && tab->rc != 0, tab->nmax, tab->n_epochs,
                                tab->step_yr);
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
    const float first = (float)tab->epoch0_yr;
    const float last = (float)igrf_tab_last_yr(tab->epoch0_yr, tab->step_yr, tab->n_epochs);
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

/* Per order m, as in fsw/num/fixed/igrf.c: S_{n-1}^m, S_{n-2}^m (after the step of degree n: S_n^m,
 * S_{n-1}^m; m = 0: P), dP_n^m, m, cos(m phi), sin(m phi). */
typedef struct {
    float s1, s2, dp;
    float m;
    float cm, sm;
} ord_float_t;

/* As field_core of fsw/num/fixed/igrf.c: degree n outer, order m inner, one pass over the orders for
 * the Legendre recursion and one for the sums. */
static adcs_status_t field_core(igrf_field_float_t *b, const igrf_tab_float_t *tab, unsigned nmax,
                                float year, float c, float s, float cp, float sp, float ratio)
{
    const interp_t it = interp_setup(tab, year);
    ord_float_t ow[IGRF_NMAX + 1u];
    ow[0] = (ord_float_t){.s1 = 1.0f, .cm = 1.0f};
    {
        float cm = 1.0f;
        float sm = 0.0f;
        for (unsigned m = 1u; m <= nmax; m++) {
            const float cn = cm * cp - sm * sp;
            sm = sm * cp + cm * sp;
            cm = cn;
            ow[m] = (ord_float_t){.m = (float)m, .cm = cm, .sm = sm};
        }
    }
    float sdiag = 1.0f;
    const float *p0 = it.c0;
    const float *p1 = it.c1;
    const float *k = tab->rc;
    float rho = ratio * ratio;
    float br = 0.0f;
    float bt = 0.0f;
    float bp = 0.0f;
    for (unsigned n = 1u; n <= nmax; n++) {
        const float nc = (float)n * c;
        ord_float_t *const o_end = &ow[n];
        const float k3_0 = k[2];
        for (ord_float_t *o = &ow[0]; o != o_end; o++) {
            const float s1 = o->s1;
            const float snm = k[0] * c * s1 - k[1] * o->s2;
            o->s2 = s1;
            o->s1 = snm;
            o->dp = nc * snm - k[2] * s1;
            k += 3;
        }
        if (n >= 2u) {
            sdiag = k[0] * s * sdiag;
        }
        o_end->s1 = sdiag;
        o_end->dp = nc * sdiag;
        k += 3;
        ow[0].dp = -k3_0 * s * ow[1].s1;

        const float a0 = p0[0] + it.w * (p1[0] - p0[0]);
        const float z0 = a0 * ow[0].s1;
        float zs = 0.0f;
        float x = a0 * ow[0].dp;
        float y = 0.0f;
        const float *q0 = p0 + 1;
        const float *q1 = p1 + 1;
        for (const ord_float_t *o = &ow[1]; o != o_end + 1; o++) {
            const float g = q0[0] + it.w * (q1[0] - q0[0]);
            const float h = q0[1] + it.w * (q1[1] - q0[1]);
            const float a = g * o->cm + h * o->sm;
            const float bb = g * o->sm - h * o->cm;
            zs += a * o->s1;
            x += a * o->dp;
            y += o->m * bb * o->s1;
            q0 += 2;
            q1 += 2;
        }
        p0 += 1u + 2u * n;
        p1 += 1u + 2u * n;
        rho *= ratio;
        br += (float)(n + 1u) * rho * (z0 + s * zs);
        bt -= rho * x;
        bp += rho * y;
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
