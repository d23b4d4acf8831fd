/*
 * Residual dipole estimator (adcs/rdip.h), one source for both number systems: the window
 * bookkeeping, the normal equations and their solution; the formats and the arithmetic of each
 * system are in the private pair rdip_fixed.h / rdip_float.h, the parameters in rdip.c.
 */
#include <stdbool.h>
#include <string.h>

#include "adcs/rdip.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "rdip_fixed.h"
#define rdip_num_init rdip_fixed_init /* adcs/rdip.h */
#define rdip_num_step rdip_fixed_step
#define rdip_num_estimate rdip_fixed_estimate
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "rdip_float.h"
#define rdip_num_init rdip_float_init
#define rdip_num_step rdip_float_step
#define rdip_num_estimate rdip_float_estimate
#else
#error "rdip_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

void rdip_num_init(rdip_state_t *e)
{
    memset(e, 0, sizeof(*e));
}

static void clear_halves(rdip_state_t *e)
{
    memset(e->wsum, 0, sizeof(e->wsum));
    memset(e->t1, 0, sizeof(e->t1));
    memset(e->t2, 0, sizeof(e->t2));
    memset(e->h1, 0, sizeof(e->h1));
    memset(e->h2, 0, sizeof(e->h2));
}

static void drop_window(rdip_state_t *e)
{
    e->n = 0u;
    e->have_prev = false;
    clear_halves(e);
    e->cnt.dropped_windows++;
}

adcs_status_t rdip_num_step(rdip_state_t *e, const rdip_params_t *p, const num_vec3_t *w_b,
                            const rdip_field_in_t *b_b_nT, const num_vec3_t *m_cmd_b,
                            const num_vec3_t *nadir_b, rdip_rate_t w_o, uint32_t dt_us,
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
    const num_wide_t w[3] = {w_b->x, w_b->y, w_b->z};
    const rdip_wsize_t wsize = rdip_k_wsize(w);
    if (!valid || !rdip_k_finite(wsize, w_o)) {
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    if (rdip_k_fast(wsize, w_o, p)) {
        e->cnt.skipped_fast++;
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    e->cnt.steps++;
    const num_wide_t k[3] = {nadir_b->x, nadir_b->y, nadir_b->z};
    const num_wide_t m[3] = {m_cmd_b->x, m_cmd_b->y, m_cmd_b->z};
    num_wide_t b[3];
    rdip_k_field(b, b_b_nT);
    /* the torques of the interval: w x J w - 3 w_o^2 (k x J k) - m x B */
    num_wide_t jw[3], wjw[3], jk[3], kjk[3], mb[3];
    rdip_k_jmul(jw, p, w, RDIP_SH_JW);
    rdip_k_cross(wjw, w, jw, RDIP_SH_WJW);
    rdip_k_jmul(jk, p, k, RDIP_SH_JK);
    rdip_k_cross(kjk, k, jk, RDIP_SH_KJK);
    rdip_k_cross(mb, m, b, 0u);
    const num_wide_t gg = rdip_k_gg(w_o);
    const rdip_dt_t dt = rdip_k_dt(dt_us);
    const bool first = e->n < p->window_steps / 2u;
    for (int i = 0; i < 3; i++) {
        const num_wide_t tq = rdip_k_torque(e, wjw[i], gg, kjk[i], mb[i]);
        const num_wide_t dmom = rdip_k_dmom(tq, dt);
        const num_wide_t dh = rdip_k_dh(b[i], dt);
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
    /* a window closed: the interval from the previous window's middle to this one's */
    num_wide_t wbar[3];
    for (int i = 0; i < 3; i++) {
        wbar[i] = e->wsum[i] / (num_wide_t)p->window_steps;
    }
    if (e->have_prev) {
        num_wide_t dw[3], jdw[3], y[3], h[3], hy[3];
        for (int i = 0; i < 3; i++) {
            dw[i] = wbar[i] - e->wbar_prev[i];
        }
        rdip_k_jmul(jdw, p, dw, RDIP_SH_JDW);
        for (int i = 0; i < 3; i++) {
            y[i] = rdip_k_y(jdw[i] + e->t_prev[i] + e->t1[i]);
            h[i] = rdip_k_h(e->h_prev[i] + e->h1[i]);
        }
        /* y = m x h: L += |h|^2 E - h h^T, g += h x y */
        const num_wide_t hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
        rdip_k_cross(hy, h, y, 0u);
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
    clear_halves(e);
    e->have_prev = true;
    e->n = 0u;
    return ADCS_OK;
}

adcs_status_t rdip_num_estimate(rdip_out_t *out, const rdip_state_t *e, const rdip_params_t *p)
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
    /* m = L^-1 g through the adjugate of the scaled L */
    num_wide_t a[3][3], g[3];
    rdip_scale_t sc;
    if (!rdip_k_normalise(a, g, &sc, e, p)) {
        return ADCS_E_STATE;
    }
    num_wide_t c[3][3];
    c[0][0] = rdip_k_cof(a[1][1], a[2][2], a[1][2], a[2][1]);
    c[0][1] = rdip_k_cof(a[0][2], a[2][1], a[0][1], a[2][2]);
    c[0][2] = rdip_k_cof(a[0][1], a[1][2], a[0][2], a[1][1]);
    c[1][1] = rdip_k_cof(a[0][0], a[2][2], a[0][2], a[2][0]);
    c[1][2] = rdip_k_cof(a[0][2], a[1][0], a[0][0], a[1][2]);
    c[2][2] = rdip_k_cof(a[0][0], a[1][1], a[0][1], a[1][0]);
    c[1][0] = c[0][1];
    c[2][0] = c[0][2];
    c[2][1] = c[1][2];
    const num_wide_t det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
    if (!rdip_k_det_ok(det)) {
        return ADCS_E_STATE;
    }
    bool ok = e->cnt.intervals >= p->min_intervals;
    num_t m[3];
    for (int i = 0; i < 3; i++) {
        const num_wide_t num = c[i][0] * g[0] + c[i][1] * g[1] + c[i][2] * g[2];
        bool small;
        m[i] = rdip_k_solution(out, i, num, c[i][i], det, &sc, p, &small);
        ok = ok && small;
    }
    out->m_res_Am2 = (num_vec3_t){m[0], m[1], m[2]};
    out->valid = ok;
    return ADCS_OK;
}
