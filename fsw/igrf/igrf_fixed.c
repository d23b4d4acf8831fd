/*
 * Truncated IGRF-14, fixed point (int32, int64 products; no floating point, no libm).
 * Formats in adcs/igrf.h; the recursion and the bounds of every sum in fsw/igrf/README.md.
 * Square root and sine/cosine from adcs/fxmath.h (Q1.30 = FX_UNIT_FRAC = IGRF_RATIO_FRAC).
 */
#include "adcs/fxmath.h"
#include "adcs/igrf.h"

#if FX_UNIT_FRAC != IGRF_RATIO_FRAC
#error "fx_sincos returns Q(FX_UNIT_FRAC); this file takes it as Q(IGRF_RATIO_FRAC)"
#endif

#define ONE_LEG FX_ONE(IGRF_LEG_FRAC)     /* 1.0 in Q4.27 */
#define ONE_RATIO FX_ONE(IGRF_RATIO_FRAC) /* 1.0 in Q1.30 */
/* Shift of (coefficient [Q16] x Legendre [Q27]) to field [Q12]: 16 + 27 - 12 = 31. */
#define SH_CL_FIELD (IGRF_COEF_FRAC + IGRF_LEG_FRAC - FX_FIELD_FRAC)
/* Position below: metres in Q4 (1/16 m) after the square root. */
#define POS_SUB_FRAC 4

/* num / den rounded to nearest, den > 0. */
static int64_t div_round(int64_t num, int64_t den)
{
    return (num >= 0) ? (num + den / 2) / den : -((-num + den / 2) / den);
}

adcs_status_t igrf_tab_check_fixed(const igrf_tab_fixed_t *tab)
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
    /* The last node must stay inside Q11.20. */
    if ((int32_t)tab->epoch0_yr + (int32_t)tab->step_yr * (int32_t)(tab->n_epochs - 1u) >= 2047 ||
        tab->epoch0_yr <= -2048) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

/* Checks the arguments shared by both entry points. */
static adcs_status_t check_common(const igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab,
                                  unsigned nmax, int32_t year_q)
{
    if (b == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = igrf_tab_check_fixed(tab);
    if (st != ADCS_OK) {
        return st;
    }
    if (nmax < 1u || nmax > tab->nmax) {
        return ADCS_E_RANGE;
    }
    int32_t first = (int32_t)tab->epoch0_yr * FX_ONE(IGRF_YEAR_FRAC);
    int32_t last = ((int32_t)tab->epoch0_yr + (int32_t)tab->step_yr * (int32_t)(tab->n_epochs - 1u)) *
                   FX_ONE(IGRF_YEAR_FRAC);
    if (year_q < first || year_q > last) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

/* The time interpolation: node row c0 (c1 = c0 + ncoef) and weight w [Q30] in [0, 1]. */
typedef struct {
    const int32_t *c0;
    const int32_t *c1;
    int32_t w;
} interp_t;

static interp_t interp_setup(const igrf_tab_fixed_t *tab, int32_t year_q)
{
    int32_t step_q = (int32_t)tab->step_yr * FX_ONE(IGRF_YEAR_FRAC);
    int32_t dt = year_q - (int32_t)tab->epoch0_yr * FX_ONE(IGRF_YEAR_FRAC); /* >= 0, checked */
    int32_t k = dt / step_q;
    if (k > (int32_t)tab->n_epochs - 2) {
        k = (int32_t)tab->n_epochs - 2; /* t on the last node: weight 1 of the last interval */
    }
    interp_t it;
    unsigned ncoef = IGRF_NCOEF((unsigned)tab->nmax);
    it.c0 = tab->coef + (unsigned)k * ncoef;
    it.c1 = it.c0 + ncoef;
    /* (t - E_k) / step in Q30: (dt [Q20] << 30) / step [Q20]. */
    it.w = (int32_t)div_round((int64_t)(dt - k * step_q) * ONE_RATIO, step_q);
    return it;
}

/* Coefficient i at the date [Q16]: c0 + w (c1 - c0). */
static int32_t coef_at(const interp_t *it, unsigned i)
{
    int64_t d = (int64_t)it->c1[i] - (int64_t)it->c0[i];
    return fx_sat32((int64_t)it->c0[i] + fx_rshift_round(d * it->w, IGRF_RATIO_FRAC), 0);
}

/*
 * The field from cos/sin of colatitude (c, s), of longitude (cp, sp) and a/r, all Q1.30.
 * Order m outer, degree n inner, so the recursion in n needs only two previous values.
 * Per degree: Z_n = sum_m A P, X_n = sum_m A dP, Y_n = sum_m m B S with A = g cos m phi +
 * h sin m phi, B = g sin m phi - h cos m phi, S = P / sin theta; then
 * B_r = sum (n + 1) (a/r)^(n+2) Z_n, B_theta = -sum (a/r)^(n+2) X_n, B_phi = sum (a/r)^(n+2) Y_n.
 */
static adcs_status_t field_core(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                                int32_t year_q, int32_t c, int32_t s, int32_t cp, int32_t sp,
                                int32_t ratio)
{
    bool sat = false;
    interp_t it = interp_setup(tab, year_q);
    int64_t zn[IGRF_NMAX + 1u] = {0};
    int64_t xn[IGRF_NMAX + 1u] = {0};
    int64_t yn[IGRF_NMAX + 1u] = {0};

    /* m = 0: P_n^0 = k1 c P_{n-1}^0 - k2 P_{n-2}^0 (Legendre polynomials). */
    int32_t p1 = ONE_LEG; /* P_0^0 */
    int32_t p2 = 0;
    for (unsigned n = 1u; n <= nmax; n++) {
        const int32_t *k = tab->rc + 3u * IGRF_IRC(n, 0u);
        int32_t k1c = fx_mul(k[0], c, IGRF_RATIO_FRAC, &sat);
        int32_t p = fx_sat32(fx_rshift_round((int64_t)k1c * p1 - (int64_t)k[1] * p2, IGRF_LEG_FRAC),
                             &sat);
        zn[n] += fx_rshift_round((int64_t)coef_at(&it, IGRF_IG(n, 0u)) * p, SH_CL_FIELD);
        p2 = p1;
        p1 = p;
    }

    int32_t cm = ONE_RATIO; /* cos(m phi), sin(m phi), advanced by the angle-sum formulas */
    int32_t sm = 0;
    int32_t sdiag = ONE_LEG; /* S_m^m; S_1^1 = 1 */
    for (unsigned m = 1u; m <= nmax; m++) {
        int32_t cm_next = fx_sub(fx_mul(cm, cp, IGRF_RATIO_FRAC, &sat),
                                 fx_mul(sm, sp, IGRF_RATIO_FRAC, &sat), &sat);
        sm = fx_add(fx_mul(sm, cp, IGRF_RATIO_FRAC, &sat), fx_mul(cm, sp, IGRF_RATIO_FRAC, &sat),
                    &sat);
        cm = cm_next;
        if (m >= 2u) {
            /* S_m^m = k1 sin(theta) S_{m-1}^{m-1}, k1 = sqrt((2m - 1)/(2m)). */
            int32_t k1s = fx_mul(tab->rc[3u * IGRF_IRC(m, m)], s, IGRF_RATIO_FRAC, &sat);
            sdiag = fx_mul(k1s, sdiag, IGRF_LEG_FRAC, &sat);
        }
        int32_t s_n1 = 0; /* S_{n-1}^m */
        int32_t s_n2 = 0; /* S_{n-2}^m */
        for (unsigned n = m; n <= nmax; n++) {
            const int32_t *k = tab->rc + 3u * IGRF_IRC(n, m);
            int32_t snm;
            if (n == m) {
                snm = sdiag;
            } else {
                int32_t k1c = fx_mul(k[0], c, IGRF_RATIO_FRAC, &sat);
                snm = fx_sat32(fx_rshift_round((int64_t)k1c * s_n1 - (int64_t)k[1] * s_n2,
                                               IGRF_LEG_FRAC),
                               &sat);
            }
            /* P = sin(theta) S; dP/dtheta = n cos(theta) S_n^m - sqrt(n^2 - m^2) S_{n-1}^m. */
            int32_t p = fx_mul(s, snm, IGRF_RATIO_FRAC, &sat);
            int64_t dp64 = (int64_t)n * fx_mul(c, snm, IGRF_RATIO_FRAC, &sat) -
                           fx_rshift_round((int64_t)k[2] * s_n1, IGRF_LEG_FRAC);
            int32_t dp = fx_sat32(dp64, &sat);
            int32_t g = coef_at(&it, IGRF_IG(n, m));
            int32_t h = coef_at(&it, IGRF_IG(n, m) + 1u);
            int32_t a = fx_sat32(fx_rshift_round((int64_t)g * cm + (int64_t)h * sm, IGRF_RATIO_FRAC),
                                 &sat);
            int32_t bb = fx_sat32(fx_rshift_round((int64_t)g * sm - (int64_t)h * cm, IGRF_RATIO_FRAC),
                                  &sat);
            zn[n] += fx_rshift_round((int64_t)a * p, SH_CL_FIELD);
            xn[n] += fx_rshift_round((int64_t)a * dp, SH_CL_FIELD);
            yn[n] += (int64_t)m * fx_rshift_round((int64_t)bb * snm, SH_CL_FIELD);
            if (m == 1u) {
                /* dP_n^0/dtheta = -sqrt(n(n+1)/2) sin(theta) S_n^1. */
                const int32_t *k0 = tab->rc + 3u * IGRF_IRC(n, 0u);
                int32_t dp0 = -fx_mul(fx_mul(k0[2], s, IGRF_RATIO_FRAC, &sat), snm, IGRF_LEG_FRAC,
                                      &sat);
                xn[n] += fx_rshift_round((int64_t)coef_at(&it, IGRF_IG(n, 0u)) * dp0, SH_CL_FIELD);
            }
            s_n2 = s_n1;
            s_n1 = snm;
        }
    }

    /* Radial sums with (a/r)^(n+2), n = 1 first: (a/r)^3. */
    int32_t rho = fx_mul(ratio, ratio, IGRF_RATIO_FRAC, &sat);
    int64_t br = 0;
    int64_t bt = 0;
    int64_t bp = 0;
    for (unsigned n = 1u; n <= nmax; n++) {
        rho = fx_mul(rho, ratio, IGRF_RATIO_FRAC, &sat);
        br += (int64_t)(n + 1u) * fx_mul(fx_sat32(zn[n], &sat), rho, IGRF_RATIO_FRAC, &sat);
        bt -= fx_mul(fx_sat32(xn[n], &sat), rho, IGRF_RATIO_FRAC, &sat);
        bp += fx_mul(fx_sat32(yn[n], &sat), rho, IGRF_RATIO_FRAC, &sat);
    }
    int32_t b_r = fx_sat32(br, &sat);
    int32_t b_t = fx_sat32(bt, &sat);
    int32_t b_p = fx_sat32(bp, &sat);

    b->ned_nT[0] = fx_sat32(-(int64_t)b_t, &sat);
    b->ned_nT[1] = b_p;
    b->ned_nT[2] = fx_sat32(-(int64_t)b_r, &sat);
    /* B_e = B_r r^ + B_theta theta^ + B_phi phi^, r^ = (s cp, s sp, c),
     * theta^ = (c cp, c sp, -s), phi^ = (-sp, cp, 0). */
    int32_t hz = fx_add(fx_mul(b_r, s, IGRF_RATIO_FRAC, &sat), fx_mul(b_t, c, IGRF_RATIO_FRAC, &sat),
                        &sat);
    b->e_nT[0] = fx_sub(fx_mul(hz, cp, IGRF_RATIO_FRAC, &sat), fx_mul(b_p, sp, IGRF_RATIO_FRAC, &sat),
                        &sat);
    b->e_nT[1] = fx_add(fx_mul(hz, sp, IGRF_RATIO_FRAC, &sat), fx_mul(b_p, cp, IGRF_RATIO_FRAC, &sat),
                        &sat);
    b->e_nT[2] = fx_sub(fx_mul(b_r, c, IGRF_RATIO_FRAC, &sat), fx_mul(b_t, s, IGRF_RATIO_FRAC, &sat),
                        &sat);
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}

adcs_status_t igrf_ecef_fixed(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                              int32_t year_q, const int32_t r_e_m[3])
{
    if (r_e_m == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = check_common(b, tab, nmax, year_q);
    if (st != ADCS_OK) {
        return st;
    }
    for (unsigned i = 0u; i < 3u; i++) {
        if (r_e_m[i] > IGRF_R_MAX_M || r_e_m[i] < -IGRF_R_MAX_M) {
            return ADCS_E_RANGE;
        }
    }
    /* |x|, |y|, |z| <= 1e8 m: r^2 <= 3e16, times 2^8 < 2^63. */
    uint64_t rho2 = (uint64_t)((int64_t)r_e_m[0] * r_e_m[0]) + (uint64_t)((int64_t)r_e_m[1] * r_e_m[1]);
    uint64_t r2 = rho2 + (uint64_t)((int64_t)r_e_m[2] * r_e_m[2]);
    int64_t r_q = fx_isqrt64(r2 << (2u * POS_SUB_FRAC)); /* [m, Q4] */
    if (r_q < (int64_t)IGRF_R_MIN_M << POS_SUB_FRAC || r_q > (int64_t)IGRF_R_MAX_M << POS_SUB_FRAC) {
        return ADCS_E_RANGE;
    }
    int64_t rho_q = fx_isqrt64(rho2 << (2u * POS_SUB_FRAC));
    const unsigned sh = IGRF_RATIO_FRAC + POS_SUB_FRAC; /* [m] -> Q4, then the Q30 of the ratio */
    int32_t c = (int32_t)div_round((int64_t)r_e_m[2] * ((int64_t)1 << sh), r_q);
    int32_t s = (int32_t)div_round(rho_q * ONE_RATIO, r_q);
    int32_t cp = ONE_RATIO; /* on the axis: longitude 0 (north/east then follow the x axis) */
    int32_t sp = 0;
    if (rho_q > 0) {
        cp = (int32_t)div_round((int64_t)r_e_m[0] * ((int64_t)1 << sh), rho_q);
        sp = (int32_t)div_round((int64_t)r_e_m[1] * ((int64_t)1 << sh), rho_q);
    }
    int32_t ratio = (int32_t)div_round((int64_t)IGRF_A_M * ((int64_t)1 << sh), r_q);
    return field_core(b, tab, nmax, year_q, c, s, cp, sp, ratio);
}

adcs_status_t igrf_sph_fixed(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                             int32_t year_q, int32_t r_m, int32_t lat_rad, int32_t lon_rad)
{
    adcs_status_t st = check_common(b, tab, nmax, year_q);
    if (st != ADCS_OK) {
        return st;
    }
    /* pi/2 in Q3.28, rounded up so that the rounded +-pi/2 is accepted. */
    const int32_t half_pi = 421657429;
    if (lat_rad > half_pi || lat_rad < -half_pi || r_m < IGRF_R_MIN_M || r_m > IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    int32_t clat;
    int32_t slat;
    int32_t cp;
    int32_t sp;
    st = adcs_status_keep(fx_sincos(&slat, &clat, lat_rad), fx_sincos(&sp, &cp, lon_rad));
    if (st != ADCS_OK) {
        return st;
    }
    if (clat < 0) {
        clat = 0; /* cos(lat) >= 0 for |lat| <= pi/2; rounding at the pole */
    }
    /* Colatitude theta = pi/2 - lat: cos(theta) = sin(lat), sin(theta) = cos(lat). */
    int32_t ratio = (int32_t)div_round((int64_t)IGRF_A_M * ONE_RATIO, r_m);
    return field_core(b, tab, nmax, year_q, slat, clat, cp, sp, ratio);
}
