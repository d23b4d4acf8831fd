/*
 * The coarse sun sensor board (sim/boards/css_board.c) through its frames and the flight
 * driver (fsw/drv/drv_css.c), against geometry computed here independently:
 *   - the cosine law and the field-of-view cut on drawn sun directions (ideal photodiodes);
 *   - the eclipse: the plant's conical shadow fraction at known geometries (deep umbra, lit,
 *     the Earth's limb across the middle of the solar disc) scales every channel;
 *   - Earth albedo against an independent Monte Carlo integral over the whole sphere; the
 *     sub-solar nadir plate of a uniform Earth against the closed form; the CERES map against
 *     a brute-force latitude-longitude integral over the whole Earth (with a negative control:
 *     the same integral with the map's latitudes flipped is told apart);
 *   - the protocol: one measurement per SYNC, rolling counter, heartbeat and status of node 5,
 *     configuration, VALID 0 and silence as faults;
 *   - the driver's rejects by reason, and the least-squares sun vector (float and fixed) of the
 *     default board (misaligned, uneven gains, noisy) against the true direction.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv_css.h"
#include "sim/boards.h"
#include "sim/env_albedo.h"
#include "sim/env_sun.h"
#include "sim/rng.h"

typedef struct {
    sim_css_truth_t tr;
    drv_css_t drv;
    uint8_t sync;
    adcs_can_frame_t last[16];
    uint32_t n_frames, n_meas;
    adcs_status_t last_st;
} fx_t;

static void truth(void *ctx, uint64_t t_us, sim_css_truth_t *out)
{
    (void)t_us;
    *out = ((fx_t *)ctx)->tr;
}

static adcs_status_t tx(void *ctx, const adcs_can_frame_t *f)
{
    fx_t *x = ctx;
    x->last[x->n_frames % 16u] = *f;
    x->n_frames++;
    if (f->id == ADCS_ICD_CSS_MEAS_FRAME_ID) {
        x->n_meas++;
    }
    x->last_st = drv_css_rx(&x->drv, f, x->sync);
    return ADCS_OK;
}

static void sync_once(sim_css_board_t *b, fx_t *x, uint64_t t_us)
{
    x->sync = drv_sync_counter_next(x->sync);
    drv_css_new_cycle(&x->drv);
    sim_css_tick(b, t_us);
    adcs_can_frame_t s;
    drv_sync_encode(&s, x->sync);
    s.t_us = t_us + 100u;
    sim_css_rx(b, &s);
}

static void ideal(sim_css_params_t *p)
{
    sim_css_params_default(p);
    static const double nom[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    memcpy(p->normal_b, nom, sizeof(nom));
    for (int k = 0; k < 6; k++) {
        p->gain_uA[k] = 800.0;
    }
    p->noise_uA = 0.0;
    p->dark_uA = 0.0;
}

static void lit_truth(sim_css_truth_t *t, const double s[3])
{
    memcpy(t->s_b, s, sizeof(t->s_b));
    t->flux_au2 = 1.0;
    t->nu = 1.0;
    t->nadir_b[0] = 0.0;
    t->nadir_b[1] = 0.0;
    t->nadir_b[2] = -1.0;
    t->r_m = 6878137.0;
}

static void rand_unit(sim_rng_t *r, double v[3])
{
    double n = 0.0;
    for (int i = 0; i < 3; i++) {
        v[i] = sim_rng_normal(r);
        n += v[i] * v[i];
    }
    for (int i = 0; i < 3; i++) {
        v[i] /= sqrt(n);
    }
}

static void test_cosine_law_and_fov_cut(void **state)
{
    (void)state;
    static sim_css_board_t b;
    static fx_t x;
    memset(&x, 0, sizeof(x));
    drv_css_init(&x.drv);
    sim_css_params_t p;
    ideal(&p);
    assert_int_equal(sim_css_init(&b, &p, 1u, truth, &x, (sim_tx_t){tx, &x}), ADCS_OK);
    sim_rng_t r;
    sim_rng_seed(&r, 5u, 1u);
    const double cos_fov = cos(80.0 * M_PI / 180.0);
    int cut = 0;
    for (int n = 0; n < 2000; n++) {
        double s[3];
        rand_unit(&r, s);
        lit_truth(&x.tr, s);
        sync_once(&b, &x, (uint64_t)n * 100000u);
        assert_true(x.drv.fresh);
        static const double nrm[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (int k = 0; k < 6; k++) {
            const double c = nrm[k][0] * s[0] + nrm[k][1] * s[1] + nrm[k][2] * s[2];
            const double want = (c >= cos_fov) ? 800.0 * c : 0.0;
            cut += c > 0.0 && c < cos_fov;
            assert_true(fabs(x.drv.sample.i_uA[k] - want) <= 2.0); /* half the 4 uA LSB */
        }
    }
    assert_true(cut > 50); /* directions that fell in the 80-90 deg band did read 0 */
    assert_int_equal(x.n_meas, 2000u);
    assert_int_equal(drv_counters_rejected(&x.drv.board.cnt), 0u);
}

static void test_eclipse_fraction_at_known_geometries(void **state)
{
    (void)state;
    static sim_css_board_t b;
    static fx_t x;
    memset(&x, 0, sizeof(x));
    drv_css_init(&x.drv);
    sim_css_params_t p;
    ideal(&p);
    assert_int_equal(sim_css_init(&b, &p, 1u, truth, &x, (sim_tx_t){tx, &x}), ADCS_OK);
    const double rr = 6878137.0;
    const double sun[3] = {-ENV_AU_M, 0.0, 0.0};
    /* the Earth's apparent radius b = asin(R / r): at the phase phi = b from the anti-Sun
     * point the Earth's limb runs through the Sun's centre, half the disc is hidden (to the
     * curvature of the limb over the 0.27 deg disc) */
    const double bb = asin(ENV_R_EARTH_SHADOW_M / rr);
    const double phis[3] = {0.0, bb, M_PI / 2.0};
    const double expect_lo[3] = {0.0, 0.45, 1.0}, expect_hi[3] = {0.0, 0.55, 1.0};
    const double s[3] = {0.6, 0.48, 0.64}; /* the Sun in the body frame: three channels lit */
    for (int g = 0; g < 3; g++) {
        const double r[3] = {rr * cos(phis[g]), rr * sin(phis[g]), 0.0};
        double nu;
        assert_int_equal(env_shadow_fraction(&nu, r, sun, ENV_SHADOW_CONICAL), ADCS_OK);
        assert_true(nu >= expect_lo[g] && nu <= expect_hi[g]);
        lit_truth(&x.tr, s);
        x.tr.nu = nu;
        sync_once(&b, &x, (uint64_t)g * 100000u);
        assert_true(fabs(x.drv.sample.i_uA[0] - 800.0 * 0.6 * nu) <= 2.0);
        assert_true(fabs(x.drv.sample.i_uA[2] - 800.0 * 0.48 * nu) <= 2.0);
        assert_true(fabs(x.drv.sample.i_uA[4] - 800.0 * 0.64 * nu) <= 2.0);
        css_sun_fixed_t o;
        assert_int_equal(css_fixed_sun(&o, &x.drv.sample, &css_params_default), ADCS_OK);
        if (g == 0) {
            assert_true(o.dark && !o.valid);
        } else {
            /* penumbra dims every channel alike: the direction stays, the flux follows nu */
            assert_true(o.valid);
            assert_true(fabs(o.flux_q30 / 1073741824.0 - nu) < 0.01);
            assert_true(fabs(o.s_b.x / 1073741824.0 - 0.6) < 0.01);
        }
    }
}

/* What the Earth's element of outward unit normal e (body frame) puts on a photodiode n_b per
 * unit area and unit albedo: Lambertian radiance of the lit element, seen from the spacecraft,
 * inside the field of view (cos_fov), over the distance squared (the integral of css_board.c). */
static double element(const double e[3], const sim_css_truth_t *t, const double n_b[3], double cos_fov)
{
    const double R = ENV_R_EARTH_SHADOW_M;
    const double lit = e[0] * t->s_b[0] + e[1] * t->s_b[1] + e[2] * t->s_b[2];
    if (lit <= 0.0) {
        return 0.0;
    }
    double d[3];
    for (int k = 0; k < 3; k++) {
        d[k] = R * e[k] + t->nadir_b[k] * t->r_m; /* spacecraft -> element */
    }
    const double rho2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], rho = sqrt(rho2);
    const double ce = -(e[0] * d[0] + e[1] * d[1] + e[2] * d[2]) / rho;
    const double cs = (n_b[0] * d[0] + n_b[1] * d[1] + n_b[2] * d[2]) / rho;
    return (ce <= 0.0 || cs <= 0.0 || cs < cos_fov) ? 0.0 : lit / M_PI * ce * cs / rho2;
}

/* Monte Carlo over the whole sphere: uniform points, visible from the spacecraft and lit,
 * weighted by the same Lambertian radiance; independent of the board's cap quadrature. */
static double albedo_mc(const double n_b[3], const sim_css_truth_t *t, double a, int n)
{
    sim_rng_t r;
    sim_rng_seed(&r, 77u, 2u);
    const double R = ENV_R_EARTH_SHADOW_M;
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        double e[3];
        rand_unit(&r, e);
        sum += a * element(e, t, n_b, 0.0);
    }
    return sum * 4.0 * M_PI * R * R / n;
}

static void test_albedo_against_monte_carlo(void **state)
{
    (void)state;
    sim_css_truth_t t;
    const double zen[3] = {0.0, 0.0, 1.0};   /* Sun at the zenith (nadir is -z) */
    const double low[3] = {0.866, 0.0, 0.5}; /* Sun 60 deg from the zenith */
    const double *suns[2] = {zen, low};
    const double nadir_face[3] = {0.0, 0.0, -1.0}, side[3] = {0.7071, 0.0, -0.7071};
    const double *faces[2] = {nadir_face, side};
    for (int si = 0; si < 2; si++) {
        for (int fi = 0; fi < 2; fi++) {
            lit_truth(&t, suns[si]);
            const double q = sim_css_albedo_irradiance(faces[fi], M_PI / 2.0, &t, 0.3);
            const double mc = albedo_mc(faces[fi], &t, 0.3, 2000000);
            print_message("albedo, Sun %d, face %d: cap quadrature %.5f, Monte Carlo %.5f of the "
                          "full Sun\n", si, fi, q, mc);
            assert_true(q > 0.01);
            /* the board's 16 x 24 midpoint rule is 0.7 % high under the spacecraft (32 x 32:
             * 0.02 %, against 8 million samples); 2 million samples carry 0.5 % noise */
            assert_true(fabs(q - mc) < 0.02 * mc + 0.001);
        }
    }
    /* the sub-solar nadir plate: bounded by the fully-lit Lambertian sphere a (R/r)^2 (the
     * view factor of a sphere to a plate facing it), less than 1 % above it by quadrature */
    lit_truth(&t, zen);
    const double q = sim_css_albedo_irradiance(nadir_face, M_PI / 2.0, &t, 0.3);
    const double rr = ENV_R_EARTH_SHADOW_M / t.r_m;
    assert_true(q < 1.01 * 0.3 * rr * rr && q > 0.5 * 0.3 * rr * rr);
    /* a zenith-facing plate sees no Earth */
    const double up[3] = {0.0, 0.0, 1.0};
    assert_true(sim_css_albedo_irradiance(up, M_PI / 2.0, &t, 0.3) == 0.0);
}

/* The nadir plate (field of view >= 90 deg) under a spacecraft at r over the sub-solar point of
 * a uniform Lambertian Earth of albedo a, in closed form: with u = cos of the Earth-central
 * angle, E / (a F) = 2 int_{R/r}^{1} u (h u - 1)(h - u) / (1 + h^2 - 2 h u)^2 du (h = r/R), whose
 * antiderivative gives E / (a F) = [(h^2 - 1)^2 ln((h - 1)/(h + 1)) + 2 h^3 + 2 h + 4] / (8 h^3). */
static double nadir_closed_form(double a, double r_m)
{
    const double h = r_m / ENV_R_EARTH_SHADOW_M, h2 = h * h;
    return a * ((h2 - 1.0) * (h2 - 1.0) * log((h - 1.0) / (h + 1.0)) + 2.0 * h2 * h + 2.0 * h + 4.0) /
           (8.0 * h2 * h);
}

static void test_albedo_nadir_closed_form(void **state)
{
    (void)state;
    const double zen[3] = {0.0, 0.0, 1.0}, nadir_face[3] = {0.0, 0.0, -1.0};
    const double radii[3] = {6678137.0, 6878137.0, 7378137.0}; /* 300, 500, 1000 km */
    for (int i = 0; i < 3; i++) {
        sim_css_truth_t t;
        lit_truth(&t, zen);
        t.r_m = radii[i];
        const double q = sim_css_albedo_irradiance(nadir_face, M_PI / 2.0, &t, 0.3);
        const double c = nadir_closed_form(0.3, t.r_m);
        print_message("albedo, sub-solar nadir plate at %.0f km: cap quadrature %.6f, closed form "
                      "%.6f (%+.3f %%)\n", (t.r_m - ENV_R_EARTH_SHADOW_M) * 1e-3, q, c,
                      100.0 * (q - c) / c);
        /* measured: the board's 16-ring midpoint rule is high by 1.57 % at 300 km, 0.71 % at
         * 500 km, 0.23 % at 1000 km (the integrand's peak under the spacecraft sharpens as the
         * spacecraft comes down) */
        const double bound[3] = {0.017, 0.010, 0.010};
        assert_true(q > c && q - c < bound[i] * c);
    }
    /* the closed form's own limit: far away it tends to the full-phase Lambert sphere,
     * (2/3) a (R/r)^2 */
    const double far = 1e4 * ENV_R_EARTH_SHADOW_M; /* the next term is 0.75 R/r of it */
    const double rr = ENV_R_EARTH_SHADOW_M / far;
    assert_true(fabs(nadir_closed_form(0.3, far) / (0.2 * rr * rr) - 1.0) < 1e-3);
}

/* Brute force over the whole Earth: a 0.25 x 0.25 deg latitude-longitude grid (every point
 * with its exact spherical area), each point's reflectivity the map cell its indices fall in
 * (flip: the rows read upside down, the negative control), visible, lit and inside the
 * photodiode's field of view as css_board.c states the integral. */
static double albedo_brute(const double n_b[3], double fov, const sim_css_truth_t *t, bool flip)
{
    const int nlat = 720, nlon = 1440;
    const double R = ENV_R_EARTH_SHADOW_M, dlat = M_PI / nlat, dlon = 2.0 * M_PI / nlon;
    const double cos_fov = cos(fov);
    double sum = 0.0;
    for (int i = 0; i < nlat; i++) {
        const double lat = -M_PI / 2.0 + (i + 0.5) * dlat;
        const double da = R * R * (sin(lat + 0.5 * dlat) - sin(lat - 0.5 * dlat)) * dlon;
        const int row = i / (nlat / ENV_ALBEDO_NLAT);
        for (int j = 0; j < nlon; j++) {
            const double lon = -M_PI + (j + 0.5) * dlon;
            const double ue[3] = {cos(lat) * cos(lon), cos(lat) * sin(lon), sin(lat)};
            double e[3]; /* ECEF -> body: rows of ecef_b are the ECEF axes in the body frame */
            for (int k = 0; k < 3; k++) {
                e[k] = t->ecef_b[0][k] * ue[0] + t->ecef_b[1][k] * ue[1] + t->ecef_b[2][k] * ue[2];
            }
            const double a = env_albedo_map[flip ? ENV_ALBEDO_NLAT - 1 - row : row]
                                           [j / (nlon / ENV_ALBEDO_NLON)];
            sum += a * element(e, t, n_b, cos_fov) * da;
        }
    }
    return sum;
}

/* A rotation matrix (rows orthonormal) from a unit quaternion drawn by r. */
static void rand_rotation(sim_rng_t *r, double m[3][3])
{
    double q[4], n = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = sim_rng_normal(r);
        n += q[i] * q[i];
    }
    for (int i = 0; i < 4; i++) {
        q[i] /= sqrt(n);
    }
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double a[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    memcpy(m, a, sizeof a);
}

static void test_albedo_map_against_brute_force(void **state)
{
    (void)state;
    sim_css_params_t p;
    sim_css_params_default(&p);
    p.albedo = true;
    p.albedo_map = true;
    sim_rng_t r;
    sim_rng_seed(&r, 2512u, 5u);
    double worst = 0.0, flip_worst = 0.0;
    const int n_geo = 6;
    for (int g = 0; g < n_geo; g++) {
        sim_css_truth_t t;
        memset(&t, 0, sizeof t);
        rand_rotation(&r, t.ecef_b);
        rand_unit(&r, t.nadir_b);
        /* the Sun drawn within 100 deg of the zenith (a lit cap, terminators included) */
        do {
            rand_unit(&r, t.s_b);
        } while (-(t.s_b[0] * t.nadir_b[0] + t.s_b[1] * t.nadir_b[1] + t.s_b[2] * t.nadir_b[2]) <
                 cos(100.0 * M_PI / 180.0));
        t.flux_au2 = 1.0;
        t.nu = 1.0;
        t.r_m = 6878137.0;
        double e[SIM_CSS_MAX];
        sim_css_albedo_all(&p, &t, e);
        for (uint32_t k = 0u; k < p.n_sensors; k++) {
            const double b = albedo_brute(p.normal_b[k], p.fov_half_rad, &t, false);
            const double bf = albedo_brute(p.normal_b[k], p.fov_half_rad, &t, true);
            const double err = fabs(e[k] - b), ferr = fabs(bf - b);
            print_message("albedo map, geometry %d, photodiode %u: board %.5f, brute force %.5f, "
                          "flipped map %.5f\n", g, (unsigned)k, e[k], b, bf);
            worst = err > worst ? err : worst;
            flip_worst = ferr > flip_worst ? ferr : flip_worst;
        }
    }
    print_message("albedo map: worst |board - brute force| %.5f, the flipped map's %.5f (of the "
                  "full Sun)\n", worst, flip_worst);
    /* measured 0.0043 (the board's 16 x 24 cap grid against 10 deg map cells and the field of
     * view's edge); the flipped map lies 0.02 and more away */
    assert_true(worst < 0.006);
    assert_true(flip_worst > 2.0 * 0.006);
}

static void test_protocol_and_faults(void **state)
{
    (void)state;
    static sim_css_board_t b;
    static fx_t x;
    memset(&x, 0, sizeof(x));
    drv_css_init(&x.drv);
    sim_css_params_t p;
    sim_css_params_default(&p);
    assert_int_equal(sim_css_init(&b, &p, 1u, truth, &x, (sim_tx_t){tx, &x}), ADCS_OK);
    const double s[3] = {0.6, 0.48, 0.64};
    lit_truth(&x.tr, s);
    for (uint32_t k = 0u; k < 30u; k++) {
        sync_once(&b, &x, (uint64_t)k * 100000u);
        assert_true(x.drv.fresh);
    }
    assert_int_equal(x.n_meas, 30u);
    /* boot-up + 3 heartbeats at 0, 1, 2 s; status frames */
    assert_true(x.drv.board.have_heartbeat && x.drv.board.nmt_state == 5u);
    assert_int_equal(x.drv.board.cnt.heartbeats, 4u);
    assert_int_equal(x.drv.board.status_state, 1u);
    assert_int_equal(drv_counters_rejected(&x.drv.board.cnt), 0u);
    assert_int_equal(x.drv.board.cnt.missed, 0u);
    /* configuration: read and write 0x2002 (albedo) */
    adcs_can_frame_t f;
    assert_int_equal(drv_cfg_req_encode(&f, DRV_NODE_CSS, DRV_CFG_WRITE, 0x2002u, 0u, 1), ADCS_OK);
    f.t_us = 3000000u;
    sim_css_rx(&b, &f);
    assert_int_equal(x.drv.board.cfg_cmd, DRV_CFG_WRITE_ACK);
    assert_int_equal(b.cfg_albedo, 1);
    assert_int_equal(drv_cfg_req_encode(&f, DRV_NODE_CSS, DRV_CFG_WRITE, 0x2002u, 0u, 7), ADCS_OK);
    sim_css_rx(&b, &f);
    assert_int_equal(x.drv.board.cfg_cmd, DRV_CFG_ABORT);
    /* VALID 0: rejected for FLAG, counter consumed; silent: no frame at all (the board's
     * counter does not move, so the driver sees no gap: a cycle closed without a measurement
     * is the flight core's count, as for the magnetometer) */
    b.p.fail_invalid = true;
    sync_once(&b, &x, 3100000u);
    assert_int_equal(x.last_st, ADCS_E_FLAG);
    assert_int_equal(x.drv.board.cnt.rejected[DRV_REJ_FLAG], 1u);
    b.p.fail_invalid = false;
    b.p.fail_silent = true;
    const uint32_t before = x.n_meas;
    sync_once(&b, &x, 3200000u);
    sync_once(&b, &x, 3300000u);
    assert_int_equal(x.n_meas, before);
    b.p.fail_silent = false;
    sync_once(&b, &x, 3400000u);
    assert_true(x.drv.fresh);
    assert_int_equal(x.drv.board.cnt.missed, 0u);
}

static void test_driver_rejects_by_reason(void **state)
{
    (void)state;
    drv_css_t d;
    drv_css_init(&d);
    struct adcs_icd_css_meas_t m = {.css_meas_c0 = 100, .css_meas_c2 = 50, .css_meas_c4 = 70,
                                    .css_meas_sync_counter = 7, .css_meas_counter = 3,
                                    .css_meas_valid = 1};
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_CSS_MEAS_FRAME_ID;
    f.dlc = 8u;
    (void)adcs_icd_css_meas_pack(f.data, &m, 8u);
    adcs_can_frame_t g = f;
    g.dlc = 7u;
    assert_int_equal(drv_css_rx(&d, &g, 7u), ADCS_E_DLC);
    g = f;
    g.data[7] |= 0x80u; /* bit 63: outside every signal */
    assert_int_equal(drv_css_rx(&d, &g, 7u), ADCS_E_RANGE);
    assert_int_equal(drv_css_rx(&d, &f, 8u), ADCS_E_STALE);
    assert_int_equal(drv_css_rx(&d, &f, 0u), ADCS_E_STALE);
    assert_int_equal(drv_css_rx(&d, &f, 7u), ADCS_OK);
    assert_int_equal(d.sample.i_uA[0], 400);
    assert_int_equal(d.sample.i_uA[2], 200);
    assert_int_equal(drv_css_rx(&d, &f, 7u), ADCS_E_COUNTER); /* one per SYNC */
    drv_css_new_cycle(&d);
    assert_int_equal(drv_css_rx(&d, &f, 7u), ADCS_E_COUNTER); /* a repeated counter */
    m.css_meas_counter = 6;                                    /* 4 and 5 missed */
    m.css_meas_saturated = 1;
    m.css_meas_c1 = 255;
    (void)adcs_icd_css_meas_pack(f.data, &m, 8u);
    assert_int_equal(drv_css_rx(&d, &f, 7u), ADCS_OK);
    assert_int_equal(d.board.cnt.missed, 2u);
    assert_int_equal(d.board.cnt.flagged, 1u);
    g.id = 0x186u;
    assert_int_equal(drv_css_rx(&d, &g, 7u), ADCS_E_ID);
    const drv_counters_t *c = &d.board.cnt;
    assert_int_equal(c->rejected[DRV_REJ_DLC], 1u);
    assert_int_equal(c->rejected[DRV_REJ_RANGE], 1u);
    assert_int_equal(c->rejected[DRV_REJ_STALE], 2u);
    assert_int_equal(c->rejected[DRV_REJ_COUNTER], 2u);
    assert_int_equal(c->rejected[DRV_REJ_ID], 1u);
    assert_int_equal(c->accepted, 2u);
    /* a saturated channel is left out of the least squares */
    css_sun_float_t o;
    assert_int_equal(css_float_sun(&o, &d.sample, &css_params_default), ADCS_OK);
    assert_int_equal(o.n_lit, 3u);
}

static void test_sun_vector_of_the_default_board(void **state)
{
    (void)state;
    static sim_css_board_t b;
    static fx_t x;
    memset(&x, 0, sizeof(x));
    drv_css_init(&x.drv);
    sim_css_params_t p;
    sim_css_params_default(&p);
    assert_int_equal(sim_css_init(&b, &p, 9u, truth, &x, (sim_tx_t){tx, &x}), ADCS_OK);
    sim_rng_t r;
    sim_rng_seed(&r, 11u, 1u);
    double sum2 = 0.0, worst = 0.0, worst_fx_fl = 0.0;
    int valid = 0, n = 2000, two = 0;
    for (int k = 0; k < n; k++) {
        double s[3];
        rand_unit(&r, s);
        lit_truth(&x.tr, s);
        sync_once(&b, &x, (uint64_t)k * 100000u);
        css_sun_float_t of;
        css_sun_fixed_t ox;
        assert_int_equal(css_float_sun(&of, &x.drv.sample, &css_params_default), ADCS_OK);
        assert_int_equal(css_fixed_sun(&ox, &x.drv.sample, &css_params_default), ADCS_OK);
        assert_int_equal(of.valid, ox.valid);
        assert_int_equal(of.n_lit, ox.n_lit);
        two += of.n_lit < 3u;
        if (!of.valid) {
            assert_true(of.n_lit < 3u);
            continue;
        }
        valid++;
        const double e = acos(fmin(1.0, of.s_b.x * s[0] + of.s_b.y * s[1] + of.s_b.z * s[2])) * 180.0 / M_PI;
        const double ef = acos(fmin(1.0, (of.s_b.x * ox.s_b.x + of.s_b.y * ox.s_b.y + of.s_b.z * ox.s_b.z) /
                                             1073741824.0)) * 180.0 / M_PI;
        sum2 += e * e;
        worst = fmax(worst, e);
        worst_fx_fl = fmax(worst_fx_fl, ef);
        assert_true(fabs(of.flux - 1.0f) < 0.1f);
    }
    const double rms = sqrt(sum2 / valid);
    print_message("CSS least squares, default board (0.5-1 deg misalignment, +-2 %% gains, 3 uA "
                  "noise), %d directions: valid %d (the rest with fewer than 3 lit: %d), error RMS "
                  "%.3f deg, max %.3f deg; |fixed - float| max %.5f deg\n",
                  n, valid, two, rms, worst, worst_fx_fl);
    /* six face photodiodes with an 80 deg field of view see the Sun three at a time only when
     * every component of s_b exceeds cos 80 deg: about half of all directions (measured 53 %) */
    assert_true(valid > 0.45 * n);
    /* at the claimed size (fsw/est/README.md: RMS 0.96, max 1.93 deg, fixed against float
     * 0.028 deg): 1.5x worse fails */
    assert_true(rms < 1.44 && worst < 2.89);
    assert_true(worst_fx_fl < 0.042);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cosine_law_and_fov_cut),
        cmocka_unit_test(test_eclipse_fraction_at_known_geometries),
        cmocka_unit_test(test_albedo_against_monte_carlo),
        cmocka_unit_test(test_albedo_nadir_closed_form),
        cmocka_unit_test(test_albedo_map_against_brute_force),
        cmocka_unit_test(test_protocol_and_faults),
        cmocka_unit_test(test_driver_rejects_by_reason),
        cmocka_unit_test(test_sun_vector_of_the_default_board),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
