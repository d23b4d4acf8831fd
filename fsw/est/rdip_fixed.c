/*
 * Residual dipole estimator, fixed point (adcs/rdip.h): the algorithm of rdip_float.c.
 * Formats (qformat.h conventions) and bounds:
 *   w [Q3.28 rad/s], |w| <= w_max <= 0.2 rad/s; J [Q11.20], |J_ij| <= 4 kg m^2
 *   J w        Q20 x Q28 = Q48 >> 14 -> Q34 [N m s]      (<= 4 x 0.35 x 2^34)
 *   w x J w    Q28 x Q34 = Q62 >> 6  -> Q56 [N m]        (< 2^62 by the bounds)
 *   J k, k x Jk  Q50 >> 20 -> Q30, Q60 >> 30 -> Q30    (k unit [Q1.30])
 *   w_o^2      Q56 >> 10 -> Q46; 3 w_o^2 (k x J k): Q46 x Q30 = Q76 >> 20 -> Q56 [N m]
 *   m x B      m [Q7.24 A m^2] x B [nT] -> Q24 A m^2 nT (<= 2^44); x 1e-9 x 2^32 to Q56:
 *              (mB >> 8) x 18014399 (= 4.294967296 x 2^22) >> 14
 *   torque     Q56 [N m], clipped at 2^-6 N m (counted); x dt: (t >> 10) dt_us / 10^6 ->
 *              Q46 [N m s] (< 2^60)
 *   h          sum B dt [nT us], int64; per interval / 10^6 -> nT s (~5e5 for 10 s)
 *   y          Q46 >> 14 -> Q32 [N m s] (the gyro noise of an interval, 8.4e-7 N m s, is
 *              3,600 LSB); the model y [Q32] = (m x h) 4.294967296
 *   L, g       int64 sums: |h|^2 ~ 10^12 per interval, 10^5 intervals < 2^63; h y alike
 *   solve      L and g block-shifted below 2^30; cofactors (< 2^61) >> 30; det and the
 *              numerators < 2^63; m [Q24] = num / det 2^(s_g - s_L + 24) / 4.294967296
 */
#include <string.h>

#include "adcs/fxmath.h"
#include "adcs/qformat.h"
#include "adcs/rdip.h"

void rdip_fixed_init(rdip_fixed_t *e)
{
    memset(e, 0, sizeof(*e));
}

static void drop_window(rdip_fixed_t *e)
{
    e->n = 0u;
    e->have_prev = false;
    memset(e->wsum, 0, sizeof(e->wsum));
    memset(e->t1, 0, sizeof(e->t1));
    memset(e->t2, 0, sizeof(e->t2));
    memset(e->h1, 0, sizeof(e->h1));
    memset(e->h2, 0, sizeof(e->h2));
    e->cnt.dropped_windows++;
}

static void cross64(int64_t r[3], const int64_t a[3], const int64_t b[3], unsigned sh)
{
    const int64_t t[3] = {fx_rshift_round(a[1] * b[2] - a[2] * b[1], sh),
                          fx_rshift_round(a[2] * b[0] - a[0] * b[2], sh),
                          fx_rshift_round(a[0] * b[1] - a[1] * b[0], sh)};
    memcpy(r, t, sizeof(t));
}

/* J v: J [Q20] x v [Qf] >> sh */
static void jmul(int64_t r[3], const rdip_params_t *p, const int64_t v[3], unsigned sh)
{
    for (int i = 0; i < 3; i++) {
        int64_t a = 0;
        for (int j = 0; j < 3; j++) {
            a += (int64_t)p->j_b_q20[i][j] * v[j];
        }
        r[i] = fx_rshift_round(a, sh);
    }
}

adcs_status_t rdip_fixed_step(rdip_fixed_t *e, const rdip_params_t *p, const vec3_fx_t *w_b,
                              const int32_t b_b_nT[3], const vec3_fx_t *m_cmd_b,
                              const vec3_fx_t *nadir_b, int32_t w_o_q28, uint32_t dt_us,
                              bool valid)
{
    if (e == 0 || p == 0 || w_b == 0 || b_b_nT == 0 || m_cmd_b == 0 || nadir_b == 0) {
        return ADCS_E_NULL;
    }
    if (rdip_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (dt_us == 0u || dt_us > 1000000u) {
        return ADCS_E_RANGE;
    }
    const int64_t w[3] = {w_b->x, w_b->y, w_b->z};
    const uint64_t w2 = (uint64_t)(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    /* w_max [urad/s] in Q28: * 2^28 / 10^6 */
    const uint64_t wmax = ((uint64_t)p->w_max_urad_s << 28) / 1000000u;
    if (!valid) {
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    if (w2 > wmax * wmax || w_o_q28 < 0 || w_o_q28 > (1 << 20)) {
        e->cnt.skipped_fast++;
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    e->cnt.steps++;
    int64_t jw[3], wjw[3], jk[3], kjk[3];
    const int64_t k[3] = {nadir_b->x, nadir_b->y, nadir_b->z};
    jmul(jw, p, w, 14u);            /* Q34 */
    cross64(wjw, w, jw, 6u);        /* Q56 */
    jmul(jk, p, k, 20u);            /* Q30 */
    cross64(kjk, k, jk, 30u);       /* Q30 */
    const int64_t wo2 = fx_rshift_round((int64_t)w_o_q28 * w_o_q28, 10u); /* Q46 */
    const int64_t m[3] = {m_cmd_b->x, m_cmd_b->y, m_cmd_b->z};
    const int64_t b[3] = {b_b_nT[0], b_b_nT[1], b_b_nT[2]};
    int64_t mb[3];
    cross64(mb, m, b, 0u);          /* Q24 A m^2 nT */
    const bool first = e->n < p->window_steps / 2u;
    const int64_t tmax = (int64_t)1 << 50; /* 2^-6 N m in Q56 */
    for (int i = 0; i < 3; i++) {
        const int64_t ngg = 3 * fx_rshift_round(wo2 * kjk[i], 20u);
        const int64_t mbq = fx_rshift_round(fx_rshift_round(mb[i], 8u) * 18014399, 14u);
        int64_t tq = wjw[i] - ngg - mbq;
        if (tq > tmax || tq < -tmax) {
            tq = tq > 0 ? tmax : -tmax;
            e->cnt.saturations++;
        }
        const int64_t dmom = fx_rshift_round(tq, 10u) * (int64_t)dt_us / 1000000; /* Q46 */
        const int64_t dh = b[i] * (int64_t)dt_us;
        e->wsum[i] += w[i];
        if (first) {
            e->t1[i] += dmom;
            e->h1[i] += dh;
        } else {
            e->t2[i] += dmom;
            e->h2[i] += dh;
        }
    }
    e->n++;
    if (e->n < p->window_steps) {
        return ADCS_OK;
    }
    int64_t wbar[3];
    for (int i = 0; i < 3; i++) {
        wbar[i] = e->wsum[i] / (int64_t)p->window_steps;
    }
    if (e->have_prev) {
        int64_t dw[3], jdw[3], y[3], h[3], hy[3];
        for (int i = 0; i < 3; i++) {
            dw[i] = wbar[i] - e->wbar_prev[i];
        }
        jmul(jdw, p, dw, 2u);       /* Q48 >> 2 = Q46 */
        for (int i = 0; i < 3; i++) {
            y[i] = fx_rshift_round(jdw[i] + e->t_prev[i] + e->t1[i], 14u);    /* Q32 */
            h[i] = (e->h_prev[i] + e->h1[i]) / 1000000;                       /* nT s */
        }
        const int64_t hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
        cross64(hy, h, y, 0u);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                e->l[i][j] += (i == j ? hh : 0) - h[i] * h[j];
            }
            e->g[i] += hy[i];
        }
        e->cnt.intervals++;
    }
    memcpy(e->wbar_prev, wbar, sizeof(wbar));
    memcpy(e->t_prev, e->t2, sizeof(e->t2));
    memcpy(e->h_prev, e->h2, sizeof(e->h2));
    memset(e->wsum, 0, sizeof(e->wsum));
    memset(e->t1, 0, sizeof(e->t1));
    memset(e->t2, 0, sizeof(e->t2));
    memset(e->h1, 0, sizeof(e->h1));
    memset(e->h2, 0, sizeof(e->h2));
    e->have_prev = true;
    e->n = 0u;
    return ADCS_OK;
}

static int64_t abs64(int64_t v)
{
    return v < 0 ? -v : v;
}

/* round(num / den * 2^ex) for den > 0, saturated to +-(2^62): both normalised below 2^31
 * first (the exponent keeps the scale). */
static int64_t ratio_pow2(int64_t num, int64_t den, int ex)
{
    while (abs64(num) >= ((int64_t)1 << 31)) {
        num >>= 1;
        ex++;
    }
    while (den >= ((int64_t)1 << 31)) {
        den >>= 1;
        ex--;
    }
    if (den <= 0) {
        return 0;
    }
    /* q = num 2^31 / den, |q| < 2^62 / den * ... num < 2^31 so num << 31 < 2^62 */
    int64_t q = (num * ((int64_t)1 << 31)) / den;
    ex -= 31;
    if (ex < 0) {
        return ex < -62 ? 0 : fx_rshift_round(q, (unsigned)(-ex));
    }
    for (; ex > 0; ex--) {
        if (abs64(q) >= ((int64_t)1 << 61)) {
            return q > 0 ? ((int64_t)1 << 62) : -((int64_t)1 << 62);
        }
        q *= 2;
    }
    return q;
}

adcs_status_t rdip_fixed_estimate(rdip_fixed_out_t *out, const rdip_fixed_t *e,
                                  const rdip_params_t *p)
{
    if (out == 0 || e == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (rdip_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    memset(out, 0, sizeof(*out));
    out->intervals = e->cnt.intervals;
    if (e->cnt.intervals < 3u) {
        return ADCS_E_STATE;
    }
    int64_t big = 0, gbig = 0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            big = abs64(e->l[i][j]) > big ? abs64(e->l[i][j]) : big;
        }
        gbig = abs64(e->g[i]) > gbig ? abs64(e->g[i]) : gbig;
    }
    int sl = 0, sg = 0;
    while ((big >> sl) >= ((int64_t)1 << 30)) {
        sl++;
    }
    while ((gbig >> sg) >= ((int64_t)1 << 30)) {
        sg++;
    }
    int64_t a[3][3], g[3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = e->l[i][j] >> sl;
        }
        g[i] = e->g[i] >> sg;
    }
    int64_t c[3][3];
    c[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) >> 30;
    c[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) >> 30;
    c[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) >> 30;
    c[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) >> 30;
    c[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) >> 30;
    c[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) >> 30;
    c[1][0] = c[0][1];
    c[2][0] = c[0][2];
    c[2][1] = c[1][2];
    const int64_t det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
    if (det <= 0) {
        return ADCS_E_STATE;
    }
    /* sigma_y [Q32 N m s] */
    const int64_t sy = ((int64_t)p->sigma_y_fnms << 32) / 1000000000000000;
    bool ok = e->cnt.intervals >= p->min_intervals;
    int32_t mq[3];
    for (int i = 0; i < 3; i++) {
        const int64_t num = c[i][0] * g[0] + c[i][1] * g[1] + c[i][2] * g[2];
        /* mu [Q24] = num / det 2^(sg - sl + 24); m = mu / 4.294967296 = mu 10^9 / 2^32 */
        int64_t mu = ratio_pow2(num, det, sg - sl + 24);
        mu = mu > ((int64_t)1 << 40) ? ((int64_t)1 << 40) : (mu < -((int64_t)1 << 40) ? -((int64_t)1 << 40) : mu);
        mq[i] = fx_sat32(fx_rshift_round(mu * 1000000000, 32u), 0);
        /* (L^-1)_ii [Q70] = c_ii / det 2^(70 - sl); sigma_mu [Q35] = sy sqrt(.);
         * sigma [uA m^2] = sigma_mu / (4.294967296 2^35 / 10^6) = sigma_mu / 147573.95 */
        const int64_t v = ratio_pow2(c[i][i], det, 70 - sl);
        const int64_t sq = v > 0 ? (int64_t)fx_isqrt64((uint64_t)v) : 0;
        const int64_t sig = sy * sq / 147574;
        out->sigma_uAm2[i] = sig > (int64_t)UINT32_MAX ? UINT32_MAX : (uint32_t)sig;
        ok = ok && out->sigma_uAm2[i] < p->sigma_valid_uAm2;
    }
    out->m_res_Am2 = (vec3_fx_t){mq[0], mq[1], mq[2]};
    out->valid = ok;
    return ADCS_OK;
}
