/*
 * Energy-based pointing (fsw/ctrl/pointing_num.c): hand-computed energies and dipoles, the sign
 * of dH/dt = W_po . (m x B) over random states including saturation, float vs fixed, and the
 * Hamiltonian held against an independent double-precision integration of Euler's equation
 * (5.4) with the gravity-gradient torque (5.12) and the kinematics of fsw/README.md: conserved
 * with the coils off, non-increasing under the law. No files, no clock (runs on the emulated
 * Cortex-M3 too).
 *
 * Tolerances: float vs double m 3e-5 relative + 1e-9 A m^2, H 1e-5 relative + 1e-13 J; fixed
 * vs double (same quantised inertia and gain) H 1e-5 relative + 2e-12 J (energy LSB 9e-13 J),
 * and against the unquantised inputs H 2e-4 relative + 2e-12 J (I_z = 0.008 kg m^2 is held to
 * 6e-5 in Q20), m 1e-4 relative + 1e-6 A m^2 plus the gain's Q28 rounding; the rounding of
 * W_po x B where its terms cancel adds 1e-6 (float) and 1e-5 (fixed) of k |W_po| |B|.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/pointing.h"
#include "adcs/qformat.h"

#define assert_near(a, b, tol) assert_near_at((double)(a), (double)(b), (double)(tol), __FILE__, __LINE__)
static void assert_near_at(double a, double b, double tol, const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s:%d: %.9g vs %.9g, |diff| %.3g > %.3g\n", file, line, a, b, fabs(a - b), tol);
        fail();
    }
}

/* Component i of a vec3 (tests index axes in loops). */
#define AX(v, i) (*((i) == 0 ? &(v).x : (i) == 1 ? &(v).y : &(v).z))

/* The flight functions on arrays, through the vec3/quat API; NULL passes through. */
static adcs_status_t fps(const pointing_float_params_t *p, const float w[3], const float q4[4],
                         float w_o, const float b[3], float m[3])
{
    vec3_fl_t wv, bv, mv = {9, 9, 9};
    quat_fl_t qv;
    if (w != NULL) wv = (vec3_fl_t){w[0], w[1], w[2]};
    if (b != NULL) bv = (vec3_fl_t){b[0], b[1], b[2]};
    if (q4 != NULL) qv = (quat_fl_t){q4[0], q4[1], q4[2], q4[3]};
    adcs_status_t st = pointing_float_step(p, w ? &wv : NULL, q4 ? &qv : NULL, w_o, b ? &bv : NULL,
                                           m ? &mv : NULL);
    if (m != NULL) {
        m[0] = mv.x;
        m[1] = mv.y;
        m[2] = mv.z;
    }
    return st;
}

static adcs_status_t xps(const pointing_fixed_params_t *p, const int32_t w[3], const int32_t q4[4],
                         int32_t w_o, const int32_t b[3], int32_t m[3])
{
    vec3_fx_t wv, bv, mv = {9, 9, 9};
    quat_fx_t qv;
    if (w != NULL) wv = (vec3_fx_t){w[0], w[1], w[2]};
    if (b != NULL) bv = (vec3_fx_t){b[0], b[1], b[2]};
    if (q4 != NULL) qv = (quat_fx_t){q4[0], q4[1], q4[2], q4[3]};
    adcs_status_t st = pointing_fixed_step(p, w ? &wv : NULL, q4 ? &qv : NULL, w_o, b ? &bv : NULL,
                                           m ? &mv : NULL);
    if (m != NULL) {
        m[0] = mv.x;
        m[1] = mv.y;
        m[2] = mv.z;
    }
    return st;
}

static adcs_status_t fen(const pointing_float_params_t *p, const float w[3], const float q4[4],
                         float w_o, float *h)
{
    vec3_fl_t wv = {w[0], w[1], w[2]};
    quat_fl_t qv = {q4[0], q4[1], q4[2], q4[3]};
    return pointing_float_energy(p, &wv, &qv, w_o, h);
}

static adcs_status_t xen(const pointing_fixed_params_t *p, const int32_t w[3], const int32_t q4[4],
                         int32_t w_o, int64_t *h)
{
    vec3_fx_t wv = {w[0], w[1], w[2]};
    quat_fx_t qv = {q4[0], q4[1], q4[2], q4[3]};
    return pointing_fixed_energy(p, &wv, &qv, w_o, h);
}

static int32_t q(double x, unsigned frac)
{
    return (int32_t)llround(x * (double)((int64_t)1 << frac));
}

static double dq(int64_t v, unsigned frac)
{
    return (double)v / (double)((int64_t)1 << frac);
}

static uint64_t lcg_state = 987654321u;
static double urand(double lo, double hi)
{
    lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(lcg_state >> 11) / 9007199254740992.0;
}

static const double I3U[3] = {0.030, 0.032, 0.008};
static const double W_O = 1.1e-3;

static pointing_float_params_t fparams(double k)
{
    pointing_float_params_t p = {
        .inertia_kgm2 = {(float)I3U[0], (float)I3U[1], (float)I3U[2]},
        .k_Am2_per_radsnT = (float)k,
        .sat = CTRL_SAT_PER_AXIS,
        .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    };
    return p;
}

static pointing_fixed_params_t xparams(const pointing_float_params_t *f)
{
    pointing_fixed_params_t p;
    for (int i = 0; i < 3; i++) {
        AX(p.inertia_kgm2, i) = q(AX(f->inertia_kgm2, i), FX_INERTIA_FRAC);
        AX(p.m_max_Am2, i) = q(AX(f->m_max_Am2, i), FX_DIPOLE_FRAC);
    }
    p.k_Am2_per_radsnT = q(f->k_Am2_per_radsnT, FX_PGAIN_FRAC);
    p.sat = f->sat;
    return p;
}

/* ---- double reference: A(q) of eq. (3.32) built as a matrix, columns j_o, k_o ---------- */

static void ref_axes(const double qq[4], double j[3], double k[3])
{
    double q0 = qq[0];
    const double *v = &qq[1];
    double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    /* S(v) of eq. (4.9). */
    double s[3][3] = {{0, v[2], -v[1]}, {-v[2], 0, v[0]}, {v[1], -v[0], 0}};
    double a[3][3];
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            a[r][c] = (r == c ? q0 * q0 - vv : 0.0) + 2.0 * v[r] * v[c] + 2.0 * q0 * s[r][c];
        }
    }
    for (int r = 0; r < 3; r++) {
        j[r] = a[r][1];
        k[r] = a[r][2];
    }
}

static double ref_energy(const double in[3], const double w_pi[3], const double qq[4], double w_o)
{
    double j[3], k[3], w[3];
    ref_axes(qq, j, k);
    double ekin = 0, kik = 0, jij = 0;
    for (int i = 0; i < 3; i++) {
        w[i] = w_pi[i] + w_o * j[i];
        ekin += 0.5 * in[i] * w[i] * w[i];
        kik += in[i] * k[i] * k[i];
        jij += in[i] * j[i] * j[i];
    }
    return ekin + 1.5 * w_o * w_o * (kik - in[2]) + 0.5 * w_o * w_o * (in[1] - jij);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void rand_quat(double qq[4])
{
    double n = 0;
    for (int i = 0; i < 4; i++) {
        qq[i] = urand(-1, 1);
        n += qq[i] * qq[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 4; i++) {
        qq[i] /= n;
    }
}

/* ---- tests ------------------------------------------------------------------------------- */

static void test_energy_hand(void **st)
{
    (void)st;
    pointing_float_params_t p = fparams(1e-3);
    pointing_fixed_params_t px = xparams(&p);
    /* Rotation by theta about x: q = (cos th/2, sin th/2, 0, 0) gives k_o = (0, sin, cos),
     * j_o = (0, cos, -sin); at rest in LVLH (W_pi = -w_o j_o) E_kin = 0 and
     * H = 3/2 w^2 (I_y - I_z) sin^2 + 1/2 w^2 (I_y - I_z) sin^2 = 2 w^2 (I_y - I_z) sin^2. */
    for (int n = 0; n < 4; n++) {
        double th = 0.3 + 0.7 * n;
        double qq[4] = {cos(th / 2), sin(th / 2), 0, 0};
        double j[3] = {0, cos(th), -sin(th)};
        double w[3] = {-W_O * j[0], -W_O * j[1], -W_O * j[2]};
        double want = 2.0 * W_O * W_O * (I3U[1] - I3U[2]) * sin(th) * sin(th);
        float qf[4] = {(float)qq[0], (float)qq[1], 0, 0}, wf[3] = {0, (float)w[1], (float)w[2]};
        int32_t qx[4] = {q(qq[0], 30), q(qq[1], 30), 0, 0}, wx[3] = {0, q(w[1], 28), q(w[2], 28)};
        float h;
        int64_t hx;
        assert_int_equal(fen(&p, wf, qf, (float)W_O, &h), ADCS_OK);
        assert_int_equal(xen(&px, wx, qx, q(W_O, 28), &hx), ADCS_OK);
        assert_near(h, want, 1e-4 * want + 1e-13);
        /* The fixed build holds I in Q20: I_z = 0.008 kg m^2 is 8388.6 LSB (6e-5 relative). */
        double iy = dq(AX(px.inertia_kgm2, 1), 20), iz = dq(AX(px.inertia_kgm2, 2), 20);
        double want_x = 2.0 * W_O * W_O * (iy - iz) * sin(th) * sin(th);
        assert_near(dq(hx, FX_ENERGY_FRAC), want_x, 1e-5 * want_x + 2e-12);
        assert_near(ref_energy(I3U, w, qq, W_O), want, 1e-12 * want);
    }
    /* E_kin alone: q = identity, W_pi = (0.1, -w_o, 0.2): W_po = (0.1, 0, 0.2),
     * H = 1/2 (0.030 * 0.01 + 0.008 * 0.04) = 3.1e-4 J. */
    float qf[4] = {1, 0, 0, 0}, wf[3] = {0.1f, (float)-W_O, 0.2f};
    int32_t qx[4] = {1 << 30, 0, 0, 0}, wx[3] = {q(0.1, 28), q(-W_O, 28), q(0.2, 28)};
    float h;
    int64_t hx;
    assert_int_equal(fen(&p, wf, qf, (float)W_O, &h), ADCS_OK);
    assert_int_equal(xen(&px, wx, qx, q(W_O, 28), &hx), ADCS_OK);
    assert_near(h, 3.1e-4, 1e-9);
    double want_x = 0.5 * (dq(AX(px.inertia_kgm2, 0), 20) * 0.01 + dq(AX(px.inertia_kgm2, 2), 20) * 0.04);
    assert_near(dq(hx, FX_ENERGY_FRAC), want_x, 1e-11);
    /* The inverted attitude (z_p on the zenith: 180 deg about x) is a minimum too: H = 0. */
    float qi[4] = {0, 1, 0, 0}, wi[3] = {0, (float)W_O, 0};
    int32_t qix[4] = {0, 1 << 30, 0, 0}, wix[3] = {0, q(W_O, 28), 0};
    assert_int_equal(fen(&p, wi, qi, (float)W_O, &h), ADCS_OK);
    assert_int_equal(xen(&px, wix, qix, q(W_O, 28), &hx), ADCS_OK);
    assert_near(h, 0.0, 1e-15);
    assert_near(dq(hx, FX_ENERGY_FRAC), 0.0, 2e-12);
}

static void test_dipole_hand(void **st)
{
    (void)st;
    /* q = identity, W_pi = (0.1, -w_o, 0) -> W_po = (0.1, 0, 0); B = (0, 20000, 0) nT:
     * W_po x B = (0, 0, 2000); k = 5e-5 -> m = (0, 0, 0.1) A m^2. */
    pointing_float_params_t p = fparams(5e-5);
    pointing_fixed_params_t px = xparams(&p);
    float qf[4] = {1, 0, 0, 0}, wf[3] = {0.1f, (float)-W_O, 0}, bf[3] = {0, 20000, 0}, m[3];
    int32_t qx[4] = {1 << 30, 0, 0, 0}, wx[3] = {q(0.1, 28), q(-W_O, 28), 0};
    int32_t bx[3] = {0, q(20000, 12), 0}, mx[3];
    assert_int_equal(fps(&p, wf, qf, (float)W_O, bf, m), ADCS_OK);
    assert_int_equal(xps(&px, wx, qx, q(W_O, 28), bx, mx), ADCS_OK);
    assert_near(m[0], 0, 1e-9);
    assert_near(m[1], 0, 1e-9);
    assert_near(m[2], 0.1, 1e-7);
    /* The gain 5e-5 is 13421.8 LSB of Q28: m_z = 13422 LSB * 2000. */
    assert_near(dq(mx[2], 24), dq(px.k_Am2_per_radsnT, 28) * 2000.0, 1e-7);
    assert_near(dq(mx[0], 24), 0, 1e-7);
    /* Bad quaternion, NULL, NaN. */
    float qb[4] = {0.5f, 0, 0, 0};
    int32_t qbx[4] = {1 << 29, 0, 0, 0};
    assert_int_equal(fps(&p, wf, qb, (float)W_O, bf, m), ADCS_E_ZERO_NORM);
    assert_int_equal(xps(&px, wx, qbx, q(W_O, 28), bx, mx), ADCS_E_ZERO_NORM);
    assert_int_equal(fps(&p, NULL, qf, (float)W_O, bf, m), ADCS_E_NULL);
    assert_int_equal(xps(&px, wx, qx, q(W_O, 28), NULL, mx), ADCS_E_NULL);
    float wn[3] = {NAN, 0, 0};
    assert_int_equal(fps(&p, wn, qf, (float)W_O, bf, m), ADCS_E_NAN);
}

/* dH/dt = W_po . (m x B) <= 0 for random states, gains from far below to far above saturation,
 * both saturation modes, both builds; and fixed vs float vs double agreement of m and H. */
static void test_random_dhdt_sign_and_agreement(void **st)
{
    (void)st;
    int saturated = 0;
    double worst_m = 0, worst_h = 0;
    for (int n = 0; n < 2000; n++) {
        double k = pow(10.0, urand(-6.0, -1.0));
        pointing_float_params_t p = fparams(k);
        p.sat = (n % 2) ? CTRL_SAT_SCALE : CTRL_SAT_PER_AXIS;
        pointing_fixed_params_t px = xparams(&p);
        double qq[4], w[3], b[3];
        rand_quat(qq);
        double wmax = (n % 4 == 0) ? 0.3 : 0.005;
        for (int i = 0; i < 3; i++) {
            w[i] = urand(-wmax, wmax);
            b[i] = urand(-45000.0, 45000.0);
        }
        float qf[4], wf[3], bf[3], m[3];
        int32_t qx[4], wx[3], bx[3], mx[3];
        for (int i = 0; i < 4; i++) {
            qf[i] = (float)qq[i];
            qx[i] = q(qq[i], 30);
        }
        for (int i = 0; i < 3; i++) {
            wf[i] = (float)w[i];
            bf[i] = (float)b[i];
            wx[i] = q(w[i], 28);
            bx[i] = q(b[i], 12);
        }
        adcs_status_t a = fps(&p, wf, qf, (float)W_O, bf, m);
        adcs_status_t ax = xps(&px, wx, qx, q(W_O, 28), bx, mx);
        assert_true(a == ADCS_OK || a == ADCS_E_SATURATED);
        assert_true(ax == ADCS_OK || ax == ADCS_E_SATURATED);
        saturated += (a == ADCS_E_SATURATED);
        /* Exact W_po and c = W_po x B in double. */
        double j[3], kk[3], wpo[3], c[3];
        ref_axes(qq, j, kk);
        for (int i = 0; i < 3; i++) {
            wpo[i] = w[i] + W_O * j[i];
        }
        cross(wpo, b, c);
        double cn = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        /* dH/dt = m . (B x W_po) = -m . c. */
        double dh = 0, dhx = 0, mn = 0;
        for (int i = 0; i < 3; i++) {
            dh -= (double)m[i] * c[i];
            dhx -= dq(mx[i], 24) * c[i];
            mn += fabs((double)m[i]);
        }
        /* Rounding can only flip the sign of a component whose c_i is at rounding level. */
        assert_true(dh <= 1e-6 * mn * cn + 1e-30);
        assert_true(dhx <= 1e-6 * mn * cn + 1e-12);
        /* Agreement with the double law, saturated the same way. */
        double ref[3], f = 1.0;
        for (int i = 0; i < 3; i++) {
            ref[i] = k * c[i];
        }
        for (int i = 0; i < 3; i++) {
            double lim = 0.2;
            if (p.sat == CTRL_SAT_PER_AXIS) {
                ref[i] = fmax(-lim, fmin(lim, ref[i]));
            } else if (fabs(ref[i]) * f > lim) {
                f = lim / fabs(ref[i]);
            }
        }
        /* Cancellation in W_po x B: rounding scales with k |W_po| |B|, not with |m_i|. */
        double mscale = fmin(k * sqrt(wpo[0] * wpo[0] + wpo[1] * wpo[1] + wpo[2] * wpo[2]) *
                                 sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]), 0.35);
        for (int i = 0; i < 3; i++) {
            if (p.sat == CTRL_SAT_SCALE) {
                ref[i] *= f;
            }
            /* The gain itself is quantised in Q28 (LSB 3.7e-9): relative k error up to 1.9e-9/k;
             * W_po in Q28 (LSB 3.7e-9 rad/s, two roundings) adds k |B| 1e-8. */
            double tol_x = 1e-4 * fabs(ref[i]) + 1e-6 + fabs(ref[i]) * 1.9e-9 / k + 1e-5 * mscale +
                           k * 1e-8 * sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
            assert_near(m[i], ref[i], 3e-5 * fabs(ref[i]) + 1e-6 * mscale + 1e-12);
            assert_near(dq(mx[i], 24), ref[i], tol_x);
            worst_m = fmax(worst_m, fabs(dq(mx[i], 24) - ref[i]) / tol_x);
        }
        /* Energy. */
        double h_ref = ref_energy(I3U, w, qq, W_O);
        float h;
        int64_t hx;
        assert_int_equal(fen(&p, wf, qf, (float)W_O, &h), ADCS_OK);
        assert_int_equal(xen(&px, wx, qx, q(W_O, 28), &hx), ADCS_OK);
        /* The reference uses the double inputs and the exact inertia; the float one rounds
         * I to float (1e-7), the fixed one to Q20 (LSB 9.5e-7 kg m^2 of 0.008: 1.2e-4). */
        assert_near(h, h_ref, 1e-5 * h_ref + 1e-13);
        double tol_hx = 2e-4 * h_ref + 2e-12;
        assert_near(dq(hx, FX_ENERGY_FRAC), h_ref, tol_hx);
        worst_h = fmax(worst_h, fabs(dq(hx, FX_ENERGY_FRAC) - h_ref) / tol_hx);
    }
    print_message("pointing random: %d of 2000 saturated; worst fixed m err/tol %.3g, H err/tol %.3g\n",
                  saturated, worst_m, worst_h);
    assert_true(saturated > 200 && saturated < 1800);
}

/* ---- closed loop in double against the reference dynamics ------------------------------ */

typedef struct {
    double qq[4];
    double w[3]; /* W_pi in p */
} ref_state_t;

/* Field in LVLH of a dipole seen from a polar circular orbit (u = w_o t): (cos u, 0, -2 sin u)
 * times 2e4 nT, resolved in p with A(q_po). */
static void ref_field_p(const double qq[4], double t, double b_p[3])
{
    double u = W_O * t;
    double b_o[3] = {2e4 * cos(u), 3e3, -4e4 * sin(u)};
    double j[3], k[3], i_col[3];
    ref_axes(qq, j, k);
    /* First column of A: i_o in p = j x k (A's columns are a right-handed triad). */
    cross(j, k, i_col);
    for (int r = 0; r < 3; r++) {
        b_p[r] = i_col[r] * b_o[0] + j[r] * b_o[1] + k[r] * b_o[2];
    }
}

static void ref_deriv(const ref_state_t *x, const double m[3], double t, ref_state_t *dx)
{
    double j[3], k[3], wpo[3], b[3];
    ref_axes(x->qq, j, k);
    for (int i = 0; i < 3; i++) {
        wpo[i] = x->w[i] + W_O * j[i];
    }
    /* q' = 1/2 q W (product of eq. 3.12, fsw/README.md), i.e. eq. (4.27):
     * q0' = -1/2 <W, q>, q' = 1/2 q0 W - 1/2 W x q. */
    const double *v = &x->qq[1];
    double wxq[3];
    cross(wpo, v, wxq);
    dx->qq[0] = -0.5 * (wpo[0] * v[0] + wpo[1] * v[1] + wpo[2] * v[2]);
    for (int i = 0; i < 3; i++) {
        dx->qq[1 + i] = 0.5 * x->qq[0] * wpo[i] - 0.5 * wxq[i];
    }
    /* Euler (5.4): I W' = -W x I W + 3 w_o^2 k x I k (5.12) + m x B (5.6), B in T. */
    double iw[3], ik[3], t1[3], t2[3], t3[3];
    for (int i = 0; i < 3; i++) {
        iw[i] = I3U[i] * x->w[i];
        ik[i] = I3U[i] * k[i];
    }
    ref_field_p(x->qq, t, b);
    for (int i = 0; i < 3; i++) {
        b[i] *= 1e-9;
    }
    cross(x->w, iw, t1);
    cross(k, ik, t2);
    cross(m, b, t3);
    for (int i = 0; i < 3; i++) {
        dx->w[i] = (-t1[i] + 3.0 * W_O * W_O * t2[i] + t3[i]) / I3U[i];
    }
}

static void law(const pointing_float_params_t *p, const ref_state_t *x, double t, bool on,
                double m[3])
{
    m[0] = m[1] = m[2] = 0;
    if (!on) {
        return;
    }
    double b[3];
    ref_field_p(x->qq, t, b);
    float qf[4] = {(float)x->qq[0], (float)x->qq[1], (float)x->qq[2], (float)x->qq[3]};
    float wf[3] = {(float)x->w[0], (float)x->w[1], (float)x->w[2]};
    float bf[3] = {(float)b[0], (float)b[1], (float)b[2]}, mf[3];
    adcs_status_t s = fps(p, wf, qf, (float)W_O, bf, mf);
    assert_true(s == ADCS_OK || s == ADCS_E_SATURATED);
    for (int i = 0; i < 3; i++) {
        m[i] = mf[i];
    }
}

static void rk4(const pointing_float_params_t *p, ref_state_t *x, double t, double h, bool on)
{
    ref_state_t k1, k2, k3, k4, y;
    double m[3];
    double *xs = (double *)x, *ys = (double *)&y;
    double *d1 = (double *)&k1, *d2 = (double *)&k2, *d3 = (double *)&k3, *d4 = (double *)&k4;
    law(p, x, t, on, m);
    ref_deriv(x, m, t, &k1);
    for (int i = 0; i < 7; i++) ys[i] = xs[i] + 0.5 * h * d1[i];
    law(p, &y, t + 0.5 * h, on, m);
    ref_deriv(&y, m, t + 0.5 * h, &k2);
    for (int i = 0; i < 7; i++) ys[i] = xs[i] + 0.5 * h * d2[i];
    law(p, &y, t + 0.5 * h, on, m);
    ref_deriv(&y, m, t + 0.5 * h, &k3);
    for (int i = 0; i < 7; i++) ys[i] = xs[i] + h * d3[i];
    law(p, &y, t + h, on, m);
    ref_deriv(&y, m, t + h, &k4);
    for (int i = 0; i < 7; i++) xs[i] += h / 6.0 * (d1[i] + 2 * d2[i] + 2 * d3[i] + d4[i]);
    double n = sqrt(x->qq[0] * x->qq[0] + x->qq[1] * x->qq[1] + x->qq[2] * x->qq[2] + x->qq[3] * x->qq[3]);
    for (int i = 0; i < 4; i++) x->qq[i] /= n;
}

static void run_loop(bool on, double *h0_out, double *h_end_out, double *worst_rise_rel)
{
    pointing_float_params_t p = fparams(5e-4);
    ref_state_t x;
    rand_quat(x.qq);
    double j[3], k[3];
    ref_axes(x.qq, j, k);
    for (int i = 0; i < 3; i++) {
        /* A slow tumble relative to LVLH, ~3 w_o. */
        x.w[i] = -W_O * j[i] + urand(-3.0 * W_O, 3.0 * W_O);
    }
    double h_prev = ref_energy(I3U, x.w, x.qq, W_O);
    *h0_out = h_prev;
    double rise = 0;
    const double dt = 2.0;
    for (int n = 0; n < 3000; n++) {
        rk4(&p, &x, n * dt, dt, on);
        /* H evaluated onboard (float) against the reference formula (double). */
        float qf[4] = {(float)x.qq[0], (float)x.qq[1], (float)x.qq[2], (float)x.qq[3]};
        float wf[3] = {(float)x.w[0], (float)x.w[1], (float)x.w[2]};
        float hf;
        assert_int_equal(fen(&p, wf, qf, (float)W_O, &hf), ADCS_OK);
        double h = ref_energy(I3U, x.w, x.qq, W_O);
        assert_near(hf, h, 1e-4 * h + 1e-13);
        rise = fmax(rise, (h - h_prev) / *h0_out);
        h_prev = h;
    }
    *h_end_out = h_prev;
    *worst_rise_rel = rise;
}

static void test_hamiltonian_conserved_coils_off(void **st)
{
    (void)st;
    for (int n = 0; n < 3; n++) {
        double h0, h1, rise;
        run_loop(false, &h0, &h1, &rise);
        print_message("coils off: H0 %.4g J, H(6000 s) %.4g J, rel change %.2g\n", h0, h1,
                      (h1 - h0) / h0);
        /* RK4 at 2 s on motions of period ~1000 s: truncation ~1e-10 relative. The potential
         * terms are ~1/3 of H here, so a wrong sign in (6.2) or (6.4) would move H by ~10%. */
        assert_near(h1, h0, 1e-7 * h0);
    }
}

static void test_hamiltonian_decreases_under_law(void **st)
{
    (void)st;
    for (int n = 0; n < 3; n++) {
        double h0, h1, rise;
        run_loop(true, &h0, &h1, &rise);
        print_message("law on: H0 %.4g J, H(6000 s) %.4g J, worst one-step rise %.2g of H0\n",
                      h0, h1, rise);
        assert_true(rise <= 1e-9);
        /* Magnetic control of the potential part is slow (it drains only through W_po); over one
         * orbit at this gain H at least loses 30 %. */
        assert_true(h1 < 0.7 * h0);
    }
}

static void test_validation(void **st)
{
    (void)st;
    pointing_float_params_t g = fparams(1e-3);
    pointing_fixed_params_t gx = xparams(&g);
    assert_int_equal(pointing_float_params_validate(&g), ADCS_OK);
    assert_int_equal(pointing_fixed_params_validate(&gx), ADCS_OK);
    assert_int_equal(pointing_float_params_validate(NULL), ADCS_E_NULL);
    assert_int_equal(pointing_fixed_params_validate(NULL), ADCS_E_NULL);
    for (int f = 0; f < 9; f++) {
        pointing_float_params_t p = g;
        pointing_fixed_params_t px = gx;
        switch (f) {
        case 0: AX(p.inertia_kgm2, 2) = 0; AX(px.inertia_kgm2, 2) = 0; break;          /* Iz > 0 */
        case 1: AX(p.inertia_kgm2, 0) = 0.005f; AX(px.inertia_kgm2, 0) = q(0.005, 20); break; /* Ix >= Iz */
        case 2: AX(p.inertia_kgm2, 1) = 0.02f; AX(px.inertia_kgm2, 1) = q(0.02, 20); break;   /* Iy >= Ix */
        case 3: AX(p.inertia_kgm2, 1) = 3000.0f; AX(px.inertia_kgm2, 1) = -1; break;
        case 4: p.k_Am2_per_radsnT = 0; px.k_Am2_per_radsnT = 0; break;
        case 5: p.k_Am2_per_radsnT = 8.0f; px.k_Am2_per_radsnT = INT32_MAX; break; /* 8 > 7.9 */
        case 6: p.sat = (ctrl_sat_t)7; px.sat = (ctrl_sat_t)7; break;
        case 7: AX(p.m_max_Am2, 1) = 0; AX(px.m_max_Am2, 1) = 0; break;
        default: AX(p.m_max_Am2, 2) = NAN; AX(px.m_max_Am2, 2) = INT32_MAX; break;
        }
        assert_int_equal(pointing_float_params_validate(&p), ADCS_E_PARAM);
        assert_int_equal(pointing_fixed_params_validate(&px), ADCS_E_PARAM);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_hand),
        cmocka_unit_test(test_dipole_hand),
        cmocka_unit_test(test_random_dhdt_sign_and_agreement),
        cmocka_unit_test(test_hamiltonian_conserved_coils_off),
        cmocka_unit_test(test_hamiltonian_decreases_under_law),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

