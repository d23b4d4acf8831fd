/*
 * Coarse sun sensor board emulator (node 5): up to six photodiodes. On each SYNC it samples at
 * t_sync + sample_delay and sends CSS_MEAS after processing_us. Photodiode k, boresight n_k
 * (body frame, misalignment included), gain G_k [uA at normal incidence, 1 AU]:
 *
 *   I_k = G_k (nu F cos(a_k) [a_k <= fov] + E_alb,k) + dark + noise,   cos(a_k) = n_k . s_b
 *
 * with F = (1 AU / d_sun)^2 and nu the visible fraction of the solar disc (the plant's conical
 * umbra/penumbra, sim/env env_shadow_fraction, handed in by the runner); quantised to the
 * ICD's 4 uA, 255 (1020 uA) is full scale and flags SATURATED.
 *
 * Earth albedo (optional): the Earth a sphere of radius R (ENV_R_EARTH_SHADOW_M) with an
 * albedo a that reflects diffusely (Lambert), either uniform (albedo_coef) or (albedo_map) the
 * CERES all-sky reflectivity of the 10 x 10 deg cell under each element (sim/env_albedo.h,
 * data/albedo/), the element's latitude and longitude through the ECEF axes of the truth: a surface element of outward normal n_E lit
 * by the Sun has the radiance L = a F max(0, n_E . s) / pi (in units of the 1-AU irradiance per
 * steradian), and a photodiode at distance rho sees dE = L cos(t_E) cos(t_s) dA / rho^2
 * (t_E at the element towards the spacecraft, t_s at the photodiode, inside its field of view).
 * The integral runs over the cap visible from the spacecraft (Earth-central half-angle
 * acos(R/r)) with the midpoint rule on ALB_NLAT rings (uniform in the Earth-central angle,
 * which resolves the peak under the spacecraft) x ALB_NLON sectors. This is the
 * reflection model of Bhanderi & Bak, "Modeling Earth albedo for satellites in Earth orbit"
 * (AIAA GNC 2005-6465), with CERES reflectivity in place of their TOMS map; the Sun's
 * parallax between the spacecraft and the Earth (< 0.003 deg) is neglected. Uniform a = 0.30 is
 * the Earth's mean Bond albedo; real scenes range 0.05 (ocean) to 0.8 (cloud, ice).
 */
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "board_internal.h"
#include "sim/env_albedo.h"
#include "sim/env_sun.h"

#define ALB_NLAT 16
#define ALB_NLON 24

void sim_css_params_default(sim_css_params_t *p)
{
    memset(p, 0, sizeof(*p));
    p->n_sensors = 6u;
    /* +x -x +y -y +z -z, each tipped by a small fixed rotation (0.5 - 1 deg) */
    static const double nom[SIM_CSS_MAX][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                               {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    static const double tilt[SIM_CSS_MAX][3] = {{0, 0.012, -0.008}, {0, -0.010, 0.009},
                                                {0.011, 0, 0.007},  {-0.009, 0, -0.012},
                                                {0.008, -0.013, 0}, {-0.012, 0.010, 0}};
    static const double gain_err[SIM_CSS_MAX] = {0.012, -0.018, 0.006, 0.015, -0.009, -0.004};
    for (int k = 0; k < SIM_CSS_MAX; k++) {
        double n = 0.0;
        for (int i = 0; i < 3; i++) {
            p->normal_b[k][i] = nom[k][i] + tilt[k][i];
            n += p->normal_b[k][i] * p->normal_b[k][i];
        }
        for (int i = 0; i < 3; i++) {
            p->normal_b[k][i] /= sqrt(n);
        }
        p->gain_uA[k] = 800.0 * (1.0 + gain_err[k]);
    }
    p->fov_half_rad = 80.0 * M_PI / 180.0;
    p->noise_uA = 3.0;
    p->dark_uA = 1.0;
    p->albedo = false;
    p->albedo_coef = 0.30;
    p->albedo_map = false;
    p->sample_delay_us = 300.0;
    p->processing_us = 200.0;
}

adcs_status_t sim_css_params_check(const sim_css_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->n_sensors < 1u || p->n_sensors > SIM_CSS_MAX || !(p->fov_half_rad > 0.0) ||
        !(p->fov_half_rad <= M_PI / 2.0 + 1e-12) || !(p->noise_uA >= 0.0 && p->noise_uA < 1000.0) ||
        !(p->dark_uA >= 0.0 && p->dark_uA < 1000.0) ||
        !(p->albedo_coef >= 0.0 && p->albedo_coef <= 1.0) ||
        !(p->sample_delay_us >= 0.0 && p->sample_delay_us <= 50000.0) ||
        !(p->processing_us >= 0.0 && p->processing_us <= 50000.0)) {
        return ADCS_E_PARAM;
    }
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        const double *n = p->normal_b[k];
        if (!sim_finite3(n) || fabs(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0) > 1e-6 ||
            !(p->gain_uA[k] > 0.0 && p->gain_uA[k] <= 1020.0)) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

adcs_status_t sim_css_init(sim_css_board_t *c, const sim_css_params_t *p, uint64_t seed,
                           sim_css_truth_fn truth, void *truth_ctx, sim_tx_t tx)
{
    if (c == 0 || p == 0 || truth == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = sim_css_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    memset(c, 0, sizeof(*c));
    sim_board_init(&c->base, 5u, tx);
    c->p = *p;
    c->truth = truth;
    c->truth_ctx = truth_ctx;
    sim_rng_seed(&c->rng_noise, seed, 0x4353530001ull);
    c->cfg_sample_delay_us = (int32_t)p->sample_delay_us;
    c->cfg_albedo = p->albedo ? 1 : 0;
    sim_board_add_param(&c->base, 0x2001u, 0, 50000, &c->cfg_sample_delay_us);
    sim_board_add_param(&c->base, 0x2002u, 0, 1, &c->cfg_albedo);
    return ADCS_OK;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The integral of the file comment for the n_dio boresights n_b at once (the elements' geometry
 * and reflectivity are shared): reflectivity coef everywhere, or (map) the cell of
 * env_albedo_map under each element, found through tr->ecef_b. */
static void albedo_integral(const double (*n_b)[3], uint32_t n_dio, double fov_half_rad,
                            const sim_css_truth_t *tr, double coef, bool map, double *e)
{
    const double R = ENV_R_EARTH_SHADOW_M, r = tr->r_m;
    for (uint32_t k = 0u; k < n_dio; k++) {
        e[k] = 0.0;
    }
    if (!(r > R) || (!map && coef <= 0.0)) {
        return;
    }
    /* Local frame: z from the Earth's centre to the spacecraft, x and y across. */
    const double z[3] = {-tr->nadir_b[0], -tr->nadir_b[1], -tr->nadir_b[2]};
    const double helper[3] = {fabs(z[0]) < 0.9 ? 1.0 : 0.0, fabs(z[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    double x[3] = {helper[1] * z[2] - helper[2] * z[1], helper[2] * z[0] - helper[0] * z[2],
                   helper[0] * z[1] - helper[1] * z[0]};
    const double nx = sqrt(dot3(x, x));
    for (int i = 0; i < 3; i++) {
        x[i] /= nx;
    }
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                         z[0] * x[1] - z[1] * x[0]};
    const double lam0 = acos(R / r);
    const double dlam = lam0 / ALB_NLAT, dphi = 2.0 * M_PI / ALB_NLON;
    const double cos_fov = cos(fov_half_rad);
    for (int i = 0; i < ALB_NLAT; i++) {
        const double lam = (i + 0.5) * dlam;
        const double sl = sin(lam), cl = cos(lam);
        /* the exact area of the ring, so that the sphere's own area is not a source of error */
        const double da = R * R * (cos(lam - 0.5 * dlam) - cos(lam + 0.5 * dlam)) * dphi;
        for (int j = 0; j < ALB_NLON; j++) {
            const double phi = (j + 0.5) * dphi;
            const double cp = cos(phi), sp = sin(phi);
            double ne[3], d[3];
            for (int k = 0; k < 3; k++) {
                ne[k] = cl * z[k] + sl * (cp * x[k] + sp * y[k]);
                d[k] = R * ne[k] - r * z[k];    /* spacecraft -> element */
            }
            const double lit = dot3(ne, tr->s_b);
            if (lit <= 0.0) {
                continue;
            }
            const double rho2 = dot3(d, d), rho = sqrt(rho2);
            const double cos_e = -dot3(ne, d) / rho;
            if (cos_e <= 0.0) {
                continue;
            }
            double a = coef;
            if (map) {
                const double u_e[3] = {dot3(tr->ecef_b[0], ne), dot3(tr->ecef_b[1], ne),
                                       dot3(tr->ecef_b[2], ne)};
                a = env_albedo_at(u_e);
            }
            const double w = a * tr->flux_au2 * lit / M_PI * cos_e * da / (rho2 * rho);
            for (uint32_t k = 0u; k < n_dio; k++) {
                const double cos_s = dot3(n_b[k], d) / rho;
                if (cos_s > 0.0 && cos_s >= cos_fov) {
                    e[k] += w * dot3(n_b[k], d);
                }
            }
        }
    }
}

double sim_css_albedo_irradiance(const double n_b[3], double fov_half_rad,
                                 const sim_css_truth_t *tr, double albedo_coef)
{
    double e = 0.0;
    const double (*n)[3] = (const double (*)[3])n_b;
    albedo_integral(n, 1u, fov_half_rad, tr, albedo_coef, false, &e);
    return e;
}

void sim_css_albedo_all(const sim_css_params_t *p, const sim_css_truth_t *tr,
                        double e[SIM_CSS_MAX])
{
    for (uint32_t k = 0u; k < SIM_CSS_MAX; k++) {
        e[k] = 0.0;
    }
    albedo_integral((const double (*)[3])p->normal_b, p->n_sensors, p->fov_half_rad, tr,
                    p->albedo_coef, p->albedo_map, e);
}

static void sample(sim_css_board_t *c, uint8_t sync_counter, uint64_t t_sync_us)
{
    const uint64_t t_s = t_sync_us + (uint64_t)c->cfg_sample_delay_us;
    sim_css_truth_t tr;
    c->truth(c->truth_ctx, t_s, &tr);
    const double cos_fov = cos(c->p.fov_half_rad);
    uint8_t raw[SIM_CSS_MAX] = {0};
    bool sat = false;
    double alb_all[SIM_CSS_MAX] = {0};
    if (c->cfg_albedo != 0) {
        sim_css_albedo_all(&c->p, &tr, alb_all);
    }
    for (uint32_t k = 0u; k < c->p.n_sensors; k++) {
        const double *n = c->p.normal_b[k];
        const double ci = dot3(n, tr.s_b);
        double irr = (ci > 0.0 && ci >= cos_fov) ? tr.nu * tr.flux_au2 * ci : 0.0;
        const double alb = alb_all[k];
        const double i_uA = c->p.gain_uA[k] * (irr + alb) + c->p.dark_uA;
        c->last_analog_uA[k] = i_uA;
        c->last_albedo_uA[k] = c->p.gain_uA[k] * alb;
        const double v = i_uA + c->p.noise_uA * sim_rng_normal(&c->rng_noise);
        long q = lround(v / SIM_CSS_UA_PER_LSB);
        if (q >= SIM_CSS_RAW_MAX) {
            q = SIM_CSS_RAW_MAX;
            sat = true;
        } else if (q < 0) {
            q = 0;
        }
        raw[k] = (uint8_t)q;
    }
    for (uint32_t k = c->p.n_sensors; k < SIM_CSS_MAX; k++) {
        c->last_analog_uA[k] = 0.0;
        c->last_albedo_uA[k] = 0.0;
    }
    c->last_sample_us = t_s;
    struct adcs_icd_css_meas_t s = {
        .css_meas_c0 = raw[0], .css_meas_c1 = raw[1], .css_meas_c2 = raw[2],
        .css_meas_c3 = raw[3], .css_meas_c4 = raw[4], .css_meas_c5 = raw[5],
        .css_meas_sync_counter = sync_counter,
        .css_meas_counter = (uint8_t)(c->counter & 0x0Fu),
        .css_meas_valid = c->p.fail_invalid ? 0u : 1u,
        .css_meas_saturated = sat ? 1u : 0u,
    };
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_CSS_MEAS_FRAME_ID;
    f.dlc = ADCS_ICD_CSS_MEAS_LENGTH;
    (void)adcs_icd_css_meas_pack(f.data, &s, sizeof(f.data));
    c->counter = (uint8_t)((c->counter + 1u) & 0x0Fu);
    c->samples++;
    sim_board_send(&c->base, &f, t_s + (uint64_t)c->p.processing_us);
}

void sim_css_rx(sim_css_board_t *c, const adcs_can_frame_t *f)
{
    if (f->id == ADCS_ICD_SYNC_FRAME_ID) {
        if (f->dlc != ADCS_ICD_SYNC_LENGTH || f->data[0] == 0u || f->data[0] > 240u) {
            sim_board_reject(&c->base);
            return;
        }
        if (!c->p.fail_silent && c->base.booted) {
            sample(c, f->data[0], f->t_us);
        }
        return;
    }
    (void)sim_board_cfg_rx(&c->base, f, c->p.processing_us);
}

void sim_css_tick(sim_css_board_t *c, uint64_t now_us)
{
    if (!c->p.fail_silent) {
        sim_board_tick(&c->base, now_us);
    }
}
