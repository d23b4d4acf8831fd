/*
 * The tilt hold (adcs/pointing.h, fsw/ctrl/pointing_num.c): float and fixed point against a
 * double reference of the law written from the header's equations (A(q) of eq. 3.32 built
 * element by element, the error s z_p x k_o, the LVLH integral advanced call by call, the
 * projection (B x N)/|B|^2), over random states and fields, large tilts and both ends of the
 * vertical; the hand cases (no tilt no torque; the torque given is the demanded one less its
 * component along B); the integral's restart after a gap, its limit; a weak field; each bad
 * table field. No files, no clock (runs on the emulated Cortex-M3 too).
 *
 * Tolerances: m float vs double 2e-4 relative + 1e-7 A m^2 (single precision through the
 * integral's 200 additions and 1/|B|^2); fixed vs double 1e-4 relative + 2e-6 A m^2 (the
 * torque's 1e-12 N m LSB divided by |B| >= 2e4 nT is 5e-8 A m^2; the Q24 dipole LSB 6e-8).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/pointing.h"
#include "adcs/qformat.h"

static int32_t q(double x, unsigned frac)
{
    return (int32_t)llround(x * (double)((int64_t)1 << frac));
}

static double dq(int64_t v, unsigned frac)
{
    return (double)v / (double)((int64_t)1 << frac);
}

static uint64_t lcg_state = 20261225u;
static double urand(double lo, double hi)
{
    lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(lcg_state >> 11) / 9007199254740992.0;
}

/* the 3U design of tools/ctrl/tilt_gains.py (the dictionary's defaults) */
static const pointing_tilt_params_t T3U = {1u, 8381614u, 1262158u, 18553u, 730506u, 201945u};

static pointing_float_params_t fp(void)
{
    return (pointing_float_params_t){{0.0415f, 0.0425f, 0.0068f}, 5e-5f, CTRL_SAT_SCALE,
                                     {0.192f, 0.192f, 0.192f}};
}

static pointing_fixed_params_t xp(void)
{
    const int32_t m = q(0.192, FX_DIPOLE_FRAC);
    return (pointing_fixed_params_t){{q(0.0415, FX_INERTIA_FRAC), q(0.0425, FX_INERTIA_FRAC),
                                      q(0.0068, FX_INERTIA_FRAC)},
                                     q(5e-5, FX_PGAIN_FRAC), CTRL_SAT_SCALE, {m, m, m}};
}

/* ---- double reference ------------------------------------------------------------------ */

typedef struct {
    double n_i[2];
    uint64_t t_us;
    int have;
} ref_t;

static void ref_mat(const double qq[4], double a[3][3])
{
    const double q0 = qq[0], q1 = qq[1], q2 = qq[2], q3 = qq[3];
    a[0][0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3;
    a[0][1] = 2 * (q1 * q2 + q0 * q3);
    a[0][2] = 2 * (q1 * q3 - q0 * q2);
    a[1][0] = 2 * (q1 * q2 - q0 * q3);
    a[1][1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3;
    a[1][2] = 2 * (q2 * q3 + q0 * q1);
    a[2][0] = 2 * (q1 * q3 + q0 * q2);
    a[2][1] = 2 * (q2 * q3 - q0 * q1);
    a[2][2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
}

/* The demanded torque N [N m] and m = (B x N)/|B|^2 before the limits. */
static void ref_step(ref_t *s, const pointing_tilt_params_t *t, const double w_pi[3], const double qq[4],
                     double w_o, const double b[3], uint64_t t_us, double n[3], double m[3])
{
    double a[3][3];
    ref_mat(qq, a);
    double i[3], j[3], k[3], w[3];
    for (int r = 0; r < 3; r++) {
        i[r] = a[r][0];
        j[r] = a[r][1];
        k[r] = a[r][2];
        w[r] = w_pi[r] + w_o * j[r];
    }
    const double sg = k[2] >= 0 ? 1.0 : -1.0;
    const double e[3] = {-sg * k[1], sg * k[0], 0.0};
    double dt = 0.0;
    if (!s->have || t_us <= s->t_us || t_us - s->t_us > TILT_GAP_MAX_US) {
        s->n_i[0] = s->n_i[1] = 0.0;
    } else {
        dt = (double)(t_us - s->t_us) * 1e-6;
    }
    s->t_us = t_us;
    s->have = 1;
    const double ex = i[0] * e[0] + i[1] * e[1], ey = j[0] * e[0] + j[1] * e[1];
    const double lim = t->n_i_max_pNm * 1e-12;
    s->n_i[0] = fmax(-lim, fmin(lim, s->n_i[0] + t->ki_pNm_rad_s * 1e-12 * ex * dt));
    s->n_i[1] = fmax(-lim, fmin(lim, s->n_i[1] + t->ki_pNm_rad_s * 1e-12 * ey * dt));
    for (int r = 0; r < 3; r++) {
        n[r] = t->kp_pNm_rad * 1e-12 * e[r] - (r == 2 ? t->kdz_nNms_rad : t->kd_nNms_rad) * 1e-9 * w[r] +
               i[r] * s->n_i[0] +
               j[r] * s->n_i[1];
    }
    const double b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    m[0] = 1e9 * (b[1] * n[2] - b[2] * n[1]) / b2;
    m[1] = 1e9 * (b[2] * n[0] - b[0] * n[2]) / b2;
    m[2] = 1e9 * (b[0] * n[1] - b[1] * n[0]) / b2;
}

static adcs_status_t fstep(pointing_float_tilt_t *s, const pointing_tilt_params_t *t, const double w[3],
                           const double qq[4], double w_o, const double b[3], uint64_t t_us, double m[3])
{
    const pointing_float_params_t p = fp();
    const vec3_fl_t wv = {(float)w[0], (float)w[1], (float)w[2]};
    const vec3_fl_t bv = {(float)b[0], (float)b[1], (float)b[2]};
    const quat_fl_t qv = {(float)qq[0], (float)qq[1], (float)qq[2], (float)qq[3]};
    vec3_fl_t mv;
    const adcs_status_t st = pointing_float_tilt_step(s, t, &p, &wv, &qv, (float)w_o, &bv, t_us, &mv);
    m[0] = mv.x;
    m[1] = mv.y;
    m[2] = mv.z;
    return st;
}

/* The fixed step with the pointing table p (its limits and saturation mode). */
static adcs_status_t xstep_p(const pointing_fixed_params_t *pp, pointing_fixed_tilt_t *s,
                             const pointing_tilt_params_t *t, const double w[3], const double qq[4],
                             double w_o, const double b[3], uint64_t t_us, double m[3])
{
    const pointing_fixed_params_t p = *pp;
    const vec3_fx_t wv = {q(w[0], FX_RATE_FRAC), q(w[1], FX_RATE_FRAC), q(w[2], FX_RATE_FRAC)};
    const vec3_fx_t bv = {q(b[0], FX_FIELD_FRAC), q(b[1], FX_FIELD_FRAC), q(b[2], FX_FIELD_FRAC)};
    const quat_fx_t qv = {q(qq[0], FX_QUAT_FRAC), q(qq[1], FX_QUAT_FRAC), q(qq[2], FX_QUAT_FRAC),
                          q(qq[3], FX_QUAT_FRAC)};
    vec3_fx_t mv;
    const adcs_status_t st = pointing_fixed_tilt_step(s, t, &p, &wv, &qv, q(w_o, FX_RATE_FRAC), &bv, t_us, &mv);
    m[0] = dq(mv.x, FX_DIPOLE_FRAC);
    m[1] = dq(mv.y, FX_DIPOLE_FRAC);
    m[2] = dq(mv.z, FX_DIPOLE_FRAC);
    return st;
}

static adcs_status_t xstep(pointing_fixed_tilt_t *s, const pointing_tilt_params_t *t, const double w[3],
                           const double qq[4], double w_o, const double b[3], uint64_t t_us, double m[3])
{
    const pointing_fixed_params_t p = xp();
    return xstep_p(&p, s, t, w, qq, w_o, b, t_us, m);
}

static void rand_quat(double qq[4], double max_angle)
{
    double ax[3] = {urand(-1, 1), urand(-1, 1), urand(-1, 1)};
    const double n = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    const double h = 0.5 * urand(0, max_angle);
    qq[0] = cos(h);
    for (int i = 0; i < 3; i++) {
        qq[i + 1] = sin(h) * ax[i] / n;
    }
}

/* ---- tests ---------------------------------------------------------------------------- */

/* On the vertical at rest in LVLH: no error, no rate (W_pi = -w_o j_o), no command; the same
 * upside down (z_p on -k_o: the nearer end). */
static void test_hand_no_tilt(void **st)
{
    (void)st;
    const double w_o = 1.1e-3, b[3] = {2e4, -1e4, 3e4};
    const double up[4] = {1, 0, 0, 0}, down[4] = {0, 1, 0, 0}; /* 180 deg about x_o */
    const double w_up[3] = {0, -w_o, 0}, w_down[3] = {0, w_o, 0};
    double m[3];
    pointing_float_tilt_t fs = {{0, 0}, 0, false};
    pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
    for (int c = 0; c < 2; c++) {
        const double *qq = c ? down : up, *w = c ? w_down : w_up;
        assert_int_equal(fstep(&fs, &T3U, w, qq, w_o, b, 100000u * (c + 1u), m), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(m[i]) < 1e-7);
        }
        assert_int_equal(xstep(&xs, &T3U, w, qq, w_o, b, 100000u * (c + 1u), m), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(m[i]) < 1e-6);
        }
    }
}

/* Random states: m against the reference, and m x B = N - (N.b) b (the projection). */
static void test_random_against_reference(void **st)
{
    (void)st;
    int checked = 0;
    for (int run = 0; run < 40; run++) {
        ref_t rs = {{0, 0}, 0, 0};
        pointing_float_tilt_t fs = {{0, 0}, 0, false};
        pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
        /* strong gains so that the integral matters within the run; tilts up to 170 deg */
        const pointing_tilt_params_t t = {1u, (uint32_t)urand(1e5, 2e7), (uint32_t)urand(1e4, 2e6),
                                          (uint32_t)urand(1e4, 1e6), (uint32_t)urand(1e5, 5e6),
                                          (uint32_t)urand(0.0, 2e6)};
        double qq[4], w[3], b[3];
        rand_quat(qq, run < 20 ? 0.5 : 3.0);
        for (int i = 0; i < 3; i++) {
            w[i] = urand(-2e-3, 2e-3);
            b[i] = urand(-4e4, 4e4);
        }
        for (int k = 1; k <= 200; k++) {
            const uint64_t t_us = 100000u * (uint64_t)k;
            double n[3], mr[3], mf[3], mx[3];
            ref_step(&rs, &t, w, qq, 1.1e-3, b, t_us, n, mr);
            const adcs_status_t sf = fstep(&fs, &t, w, qq, 1.1e-3, b, t_us, mf);
            const adcs_status_t sx = xstep(&xs, &t, w, qq, 1.1e-3, b, t_us, mx);
            const double mn = sqrt(mr[0] * mr[0] + mr[1] * mr[1] + mr[2] * mr[2]);
            if (mn > 0.19 || fabs(mr[0]) > 0.19 || fabs(mr[1]) > 0.19 || fabs(mr[2]) > 0.19) {
                continue; /* beyond the limits: the saturation's own tests hold it */
            }
            assert_true(sf == ADCS_OK && sx == ADCS_OK);
            for (int i = 0; i < 3; i++) {
                assert_true(fabs(mf[i] - mr[i]) <= 2e-4 * mn + 1e-7);
                assert_true(fabs(mx[i] - mr[i]) <= 1e-4 * mn + 2e-6);
            }
            /* the torque given: m x B [N m] equals N less its component along B */
            const double g[3] = {(mr[1] * b[2] - mr[2] * b[1]) * 1e-9, (mr[2] * b[0] - mr[0] * b[2]) * 1e-9,
                                 (mr[0] * b[1] - mr[1] * b[0]) * 1e-9};
            const double bn = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
            const double nb = (n[0] * b[0] + n[1] * b[1] + n[2] * b[2]) / bn;
            for (int i = 0; i < 3; i++) {
                assert_true(fabs(g[i] - (n[i] - nb * b[i] / bn)) <= 1e-9 * fabs(n[i]) + 1e-15);
            }
            checked++;
        }
    }
    assert_true(checked > 4000);
}

/* A constant small tilt: the integral grows by k_i e dt each call up to its limit, and a gap
 * longer than TILT_GAP_MAX_US restarts it (the command drops back to k_p e). */
static void test_integral_limit_and_gap(void **st)
{
    (void)st;
    const double th = 0.02, w_o = 1.1e-3, b[3] = {0, 0, 3e4}; /* B along z_p: N_x, N_y given whole */
    const double qq[4] = {cos(th / 2), sin(th / 2), 0, 0};    /* tilt th about x_o */
    const double w[3] = {0, -w_o * cos(th), -w_o * sin(th)};  /* at rest in LVLH: W_po = 0 */
    const pointing_tilt_params_t t = {1u, 2000000u, 0u, 100000u, 20000u, 0u};
    pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
    pointing_float_tilt_t fs = {{0, 0}, 0, false};
    double mx[3], mf[3];
    /* N_x = k_p e + N_ix with e_x = -sin(th): the integral runs at k_i e = 2e-9 N m/s, reaching
     * its 2e-8 N m limit after 10 s = 100 calls */
    const double np = -2e-6 * sin(th);
    for (int k = 1; k <= 150; k++) {
        xstep(&xs, &t, w, qq, w_o, b, 100000u * (uint64_t)k, mx);
        fstep(&fs, &t, w, qq, w_o, b, 100000u * (uint64_t)k, mf);
        const double ni = fmax(-2e-8, 1e-7 * -sin(th) * 0.1 * (k - 1));
        /* m_y = (B x N)_y / |B|^2 = B_z N_x / |B|^2 */
        const double want = 1e9 * (np + ni) / 3e4;
        assert_true(fabs(mx[1] - want) < 1e-6);
        assert_true(fabs(mf[1] - want) < 1e-6);
    }
    /* 1.5 s later: restarted */
    xstep(&xs, &t, w, qq, w_o, b, 150u * 100000u + 1500000u, mx);
    fstep(&fs, &t, w, qq, w_o, b, 150u * 100000u + 1500000u, mf);
    assert_true(fabs(mx[1] - 1e9 * np / 3e4) < 1e-6);
    assert_true(fabs(mf[1] - 1e9 * np / 3e4) < 1e-6);
    /* the integral built again for 2 s, then a call at twice the last time (a gap of 18.5 s,
     * the gap measured as a difference of times, not a remainder): restarted again */
    uint64_t t_last = 0u;
    for (int k = 1; k <= 20; k++) {
        t_last = 150u * 100000u + 1500000u + 100000u * (uint64_t)k;
        xstep(&xs, &t, w, qq, w_o, b, t_last, mx);
        fstep(&fs, &t, w, qq, w_o, b, t_last, mf);
    }
    assert_true(fabs(mx[1] - 1e9 * np / 3e4) > 1e-6); /* the integral is in */
    xstep(&xs, &t, w, qq, w_o, b, 2u * t_last, mx);
    fstep(&fs, &t, w, qq, w_o, b, 2u * t_last, mf);
    assert_true(fabs(mx[1] - 1e9 * np / 3e4) < 1e-6);
    assert_true(fabs(mf[1] - 1e9 * np / 3e4) < 1e-6);
}

/* The fixed-point torque is clipped per axis to +-2^24 pN m (1.68e-5 N m, fsw/ctrl/ctrl_fixed.h
 * TILT_N_MAX: the bound that keeps B x N in 64 bits) with its sign, and the step says
 * ADCS_E_SATURATED. A 30 deg tilt at the largest k_p (1e9 pN m/rad) demands some 3e-4 N m on
 * x_p and y_p, of either sign: the dipole must be (B x N_c)/|B|^2 of the
 * clipped N_c (the pointing limit raised to 1 A m^2 so that it does not clip it again). */
#define TILT_N_MAX_NM (16777216.0 * 1e-12)
static void test_fixed_torque_clipped_with_sign(void **st)
{
    (void)st;
    const double w_o = 1.1e-3, b[3] = {1e4, -2e4, 4e4};
    const pointing_tilt_params_t t = {1u, TILT_GAIN_MAX, 1262158u, 0u, 0u, 201945u};
    pointing_fixed_params_t p = xp();
    p.m_max_Am2 = (vec3_fx_t){q(1.0, FX_DIPOLE_FRAC), q(1.0, FX_DIPOLE_FRAC), q(1.0, FX_DIPOLE_FRAC)};
    int cases = 0;
    for (int c = 0; c < 2; c++) {
        /* 30 deg about (1, -1, 0)/sqrt 2 or (1, 1, 0)/sqrt 2 of o */
        const double h = 0.5 * 30.0 * acos(-1.0) / 180.0, r2 = sqrt(0.5);
        const double qq[4] = {cos(h), sin(h) * r2, sin(h) * (c ? r2 : -r2), 0};
        double a[3][3];
        ref_mat(qq, a);
        const double w[3] = {-w_o * a[0][1], -w_o * a[1][1], -w_o * a[2][1]}; /* W_po = 0 */
        ref_t rs = {{0, 0}, 0, 0};
        double n[3], mr[3], mx[3];
        ref_step(&rs, &t, w, qq, w_o, b, 100000u, n, mr);
        /* what is drawn: N beyond the bound on x_p and y_p (case 0 opposite signs, case 1
         * both negative) */
        print_message("tilt clip case %d: N = (%.3e, %.3e, %.3e) N m\n", c, n[0], n[1], n[2]);
        assert_true(c ? (n[0] < 0 && n[1] < 0) : (n[0] < 0 && n[1] > 0));
        assert_true(fabs(n[0]) > 10 * TILT_N_MAX_NM && fabs(n[1]) > 10 * TILT_N_MAX_NM);
        double nc[3];
        for (int i = 0; i < 3; i++) {
            nc[i] = fmax(-TILT_N_MAX_NM, fmin(TILT_N_MAX_NM, n[i]));
        }
        const double b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
        const double me[3] = {1e9 * (b[1] * nc[2] - b[2] * nc[1]) / b2, 1e9 * (b[2] * nc[0] - b[0] * nc[2]) / b2,
                              1e9 * (b[0] * nc[1] - b[1] * nc[0]) / b2};
        const double mn = sqrt(me[0] * me[0] + me[1] * me[1] + me[2] * me[2]);
        assert_true(mn < 1.0 && fabs(me[0]) < 1.0 && fabs(me[1]) < 1.0 && fabs(me[2]) < 1.0);
        pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
        assert_int_equal(xstep_p(&p, &xs, &t, w, qq, w_o, b, 100000u, mx), ADCS_E_SATURATED);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(mx[i] - me[i]) <= 1e-4 * mn + 2e-6);
        }
        cases++;
    }
    assert_int_equal(cases, 2);
}

/* On the horizon, k_o,z = 0 exactly, both ends of the vertical are as near; the law takes
 * s = +1 (k_o,z >= 0, as the reference), and e = s (-k_o,y, k_o,x, 0) must be one s for both
 * components (a mix is no rotation onto either end): q_po = (1, 1, 1, 1)/2 gives k_o = (0, 1, 0),
 * j_o = (1, 0, 0), e = (-1, 0, 0); q_po = (1, 1, 1, -1)/2 gives k_o = (-1, 0, 0), j_o = (0, 0, -1),
 * e = (0, -1, 0). Both number systems against the reference. */
static void test_horizon_tie(void **st)
{
    (void)st;
    const double w_o = 1.1e-3, b[3] = {1e4, -2e4, 3e4};
    const double qs[2][4] = {{0.5, 0.5, 0.5, 0.5}, {0.5, 0.5, 0.5, -0.5}};
    const double ws[2][3] = {{-w_o, 0, 0}, {0, 0, w_o}}; /* W_po = W_pi + w_o j_o = 0 */
    const double ns[2][3] = {{-2e-6, 0, 0}, {0, -2e-6, 0}};  /* k_p e */
    const pointing_tilt_params_t t = {1u, 2000000u, 1262158u, 0u, 0u, 201945u};
    for (int c = 0; c < 2; c++) {
        ref_t rs = {{0, 0}, 0, 0};
        double n[3], mr[3], mf[3], mx[3];
        ref_step(&rs, &t, ws[c], qs[c], w_o, b, 100000u, n, mr);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(n[i] - ns[c][i]) < 1e-12);
        }
        pointing_float_tilt_t fs = {{0, 0}, 0, false};
        pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
        assert_int_equal(fstep(&fs, &t, ws[c], qs[c], w_o, b, 100000u, mf), ADCS_OK);
        assert_int_equal(xstep(&xs, &t, ws[c], qs[c], w_o, b, 100000u, mx), ADCS_OK);
        const double mn = sqrt(mr[0] * mr[0] + mr[1] * mr[1] + mr[2] * mr[2]);
        assert_true(mn > 0.01);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(mf[i] - mr[i]) <= 2e-4 * mn + 1e-7);
            assert_true(fabs(mx[i] - mr[i]) <= 1e-4 * mn + 2e-6);
        }
    }
}

/* A fixed-point torque of exactly +-2^24 pN m is within the bound: given whole and not
 * reported saturated (ADCS_OK). On the horizon with k_p = 2^24 pN m/rad, e = -+1 on x_p exactly
 * in Q30 (q_po = (1, 1, 1, 1)/2, (1, -1, -1, 1)/2: k_o = (0, +-1, 0), j_o = (1, 0, 0)), no rate in
 * LVLH and no integral yet: N = (-+2^24 pN m, 0, 0); one pN m/rad more clips it. */
static void test_fixed_torque_at_its_bound(void **st)
{
    (void)st;
    const double w_o = 1.1e-3, b[3] = {1e4, -2e4, 4e4};
    const double qs[2][4] = {{0.5, 0.5, 0.5, 0.5}, {0.5, -0.5, -0.5, 0.5}};
    const double w[3] = {-w_o, 0, 0};
    pointing_fixed_params_t p = xp();
    p.m_max_Am2 = (vec3_fx_t){q(1.0, FX_DIPOLE_FRAC), q(1.0, FX_DIPOLE_FRAC), q(1.0, FX_DIPOLE_FRAC)};
    const double b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    for (int c = 0; c < 2; c++) {
        for (uint32_t extra = 0u; extra < 2u; extra++) {
            const pointing_tilt_params_t t = {1u, 16777216u + extra, 0u, 0u, 0u, 0u};
            const double nx = (c ? 1.0 : -1.0) * TILT_N_MAX_NM; /* clipped back to it with 1 more */
            const double me[3] = {0, 1e9 * b[2] * nx / b2, -1e9 * b[1] * nx / b2};
            pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
            double mx[3];
            assert_int_equal(xstep_p(&p, &xs, &t, w, qs[c], w_o, b, 100000u, mx),
                             extra ? ADCS_E_SATURATED : ADCS_OK);
            const double mn = sqrt(me[0] * me[0] + me[1] * me[1] + me[2] * me[2]);
            for (int i = 0; i < 3; i++) {
                assert_true(fabs(mx[i] - me[i]) <= 1e-4 * mn + 2e-6);
            }
        }
    }
}

static void test_weak_field_and_validation(void **st)
{
    (void)st;
    const double qq[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0}, weak[3] = {500, 0, 0};
    double m[3];
    pointing_float_tilt_t fs = {{0, 0}, 0, false};
    pointing_fixed_tilt_t xs = {{0, 0}, 0, false};
    assert_int_equal(fstep(&fs, &T3U, w, qq, 1.1e-3, weak, 100000u, m), ADCS_E_RANGE);
    assert_int_equal(xstep(&xs, &T3U, w, qq, 1.1e-3, weak, 100000u, m), ADCS_E_RANGE);
    assert_true(m[0] == 0 && m[1] == 0 && m[2] == 0);
    assert_int_equal(pointing_float_tilt_validate(&T3U), ADCS_OK);
    assert_int_equal(pointing_fixed_tilt_validate(&T3U), ADCS_OK);
    assert_int_equal(pointing_fixed_tilt_validate(NULL), ADCS_E_NULL);
    for (int f = 0; f < 6; f++) {
        pointing_tilt_params_t t = T3U;
        switch (f) {
        case 0: t.on = 2u; break;
        case 1: t.kp_pNm_rad = TILT_GAIN_MAX + 1u; break;
        case 2: t.kd_nNms_rad = TILT_GAIN_MAX + 1u; break;
        case 3: t.ki_pNm_rad_s = TILT_GAIN_MAX + 1u; break;
        case 4: t.kdz_nNms_rad = TILT_GAIN_MAX + 1u; break;
        default: t.n_i_max_pNm = TILT_GAIN_MAX + 1u; break;
        }
        assert_int_equal(pointing_float_tilt_validate(&t), ADCS_E_PARAM);
        assert_int_equal(pointing_fixed_tilt_validate(&t), ADCS_E_PARAM);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_no_tilt),
        cmocka_unit_test(test_random_against_reference),
        cmocka_unit_test(test_integral_limit_and_gap),
        cmocka_unit_test(test_weak_field_and_validation),
        cmocka_unit_test(test_fixed_torque_clipped_with_sign),
        cmocka_unit_test(test_horizon_tie),
        cmocka_unit_test(test_fixed_torque_at_its_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
