/*
 * Quaternions (fsw/num/{fixed,float}/quat.c), float and fixed, against the double reference written from the
 * seed (eqs. 3.12, 3.14, 3.19, 3.26, 3.32, 3.33). Property tests over random quaternions.
 *
 * Tolerances: float 2e-6 on matrix entries and quaternion components (a few ulp of single
 * precision); fixed 8 LSB of Q1.30 (7.5e-9) unless stated.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "adcs/quat.h"
#include "support/ref_math.h"

#define Q28 268435456.0
#define Q30 1073741824.0
#define N_RANDOM 2000
#define TOL_FL 2e-6
#define TOL_FX (8.0 / Q30)

static quat_fl_t q_fl(const ref_quat_t *q)
{
    const quat_fl_t r = {(float)q->q[0], (float)q->q[1], (float)q->q[2], (float)q->q[3]};
    return r;
}

static quat_fx_t q_fx(const ref_quat_t *q)
{
    const quat_fx_t r = {(int32_t)lround(q->q[0] * Q30), (int32_t)lround(q->q[1] * Q30),
                         (int32_t)lround(q->q[2] * Q30), (int32_t)lround(q->q[3] * Q30)};
    return r;
}

static ref_quat_t ref_of_fl(const quat_fl_t *q)
{
    const ref_quat_t r = {{q->q0, q->q1, q->q2, q->q3}};
    return r;
}

static ref_quat_t ref_of_fx(const quat_fx_t *q)
{
    const ref_quat_t r = {{q->q0 / Q30, q->q1 / Q30, q->q2 / Q30, q->q3 / Q30}};
    return r;
}

static ref_mat_t ref_of_mfl(const mat3_fl_t *m)
{
    ref_mat_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = m->m[i][j];
        }
    }
    return r;
}

static ref_mat_t ref_of_mfx(const mat3_fx_t *m)
{
    ref_mat_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = m->m[i][j] / Q30;
        }
    }
    return r;
}

static double qdiff(const ref_quat_t *a, const ref_quat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 4; i++) {
        d = fmax(d, fabs(a->q[i] - b->q[i]));
    }
    return d;
}

/* the same attitude: equal up to sign */
static double qdiff_sign(const ref_quat_t *a, const ref_quat_t *b)
{
    const ref_quat_t nb = {{-b->q[0], -b->q[1], -b->q[2], -b->q[3]}};
    return fmin(qdiff(a, b), qdiff(a, &nb));
}

static void check_rotation(const ref_mat_t *a, double tol)
{
    const ref_mat_t at = ref_mat_transpose(a);
    const ref_mat_t p = ref_mat_mul(a, &at);
    const ref_mat_t e = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    assert_true(ref_mat_maxdiff(&p, &e) <= tol);
    assert_true(fabs(ref_mat_det(a) - 1.0) <= tol);
}

/* Products (3.12), conjugate (3.14), norm (3.18), inverse (3.19), units (3.20)-(3.21). */
static void test_algebra(void **state)
{
    (void)state;
    /* i j = k, j k = i, k i = j, i^2 = -e (3.20)-(3.21) */
    const quat_fl_t i = {0, 1, 0, 0}, j = {0, 0, 1, 0}, k = {0, 0, 0, 1};
    quat_fl_t r;
    assert_int_equal(fl_quat_mul(&r, &i, &j), ADCS_OK);
    assert_true(r.q3 == 1.0f && r.q0 == 0.0f && r.q1 == 0.0f && r.q2 == 0.0f);
    assert_int_equal(fl_quat_mul(&r, &j, &k), ADCS_OK);
    assert_true(r.q1 == 1.0f);
    assert_int_equal(fl_quat_mul(&r, &k, &i), ADCS_OK);
    assert_true(r.q2 == 1.0f);
    assert_int_equal(fl_quat_mul(&r, &i, &i), ADCS_OK);
    assert_true(r.q0 == -1.0f);

    uint64_t s = 21u;
    for (int n = 0; n < N_RANDOM; n++) {
        ref_quat_t a = ref_rand_quat(&s), b = ref_rand_quat(&s);
        const double sc = ref_rand_uniform(&s, 0.75, 1.25); /* non-unit for norm and inverse */
        for (int c = 0; c < 4; c++) {
            a.q[c] *= sc;
        }
        const ref_quat_t ab = ref_quat_mul(&a, &b);
        const quat_fl_t fa = q_fl(&a), fb = q_fl(&b);
        const quat_fx_t xa = q_fx(&a), xb = q_fx(&b);
        quat_fl_t fr;
        quat_fx_t xr;
        ref_quat_t g;
        assert_int_equal(fl_quat_mul(&fr, &fa, &fb), ADCS_OK);
        g = ref_of_fl(&fr);
        assert_true(qdiff(&g, &ab) <= TOL_FL);
        assert_int_equal(fx_quat_mul(&xr, &xa, &xb), ADCS_OK);
        g = ref_of_fx(&xr);
        assert_true(qdiff(&g, &ab) <= TOL_FX);
        /* conjugate (3.14) and (3.16) (ab)* = b* a* */
        quat_fl_t ca, cb, l, rr;
        assert_int_equal(fl_quat_conj(&ca, &fa), ADCS_OK);
        assert_true(ca.q0 == fa.q0 && ca.q1 == -fa.q1 && ca.q2 == -fa.q2 && ca.q3 == -fa.q3);
        assert_int_equal(fl_quat_conj(&cb, &fb), ADCS_OK);
        assert_int_equal(fl_quat_conj(&l, &fr), ADCS_OK);
        assert_int_equal(fl_quat_mul(&rr, &cb, &ca), ADCS_OK);
        const ref_quat_t gl = ref_of_fl(&l), gr = ref_of_fl(&rr);
        assert_true(qdiff(&gl, &gr) <= TOL_FL);
        quat_fx_t xc;
        assert_int_equal(fx_quat_conj(&xc, &xa), ADCS_OK);
        assert_true(xc.q0 == xa.q0 && xc.q2 == -xa.q2);
        /* norm (3.18) |ab| = |a||b| */
        float na, nab;
        assert_int_equal(fl_quat_norm(&na, &fa), ADCS_OK);
        assert_int_equal(fl_quat_norm(&nab, &fr), ADCS_OK);
        assert_float_equal(na, sc, 1e-6);
        assert_float_equal(nab, sc, 1e-6);
        int32_t xn;
        assert_int_equal(fx_quat_norm(&xn, &xa), ADCS_OK);
        assert_true(fabs(xn / Q30 - sc) <= 2.0 / Q30);
        /* inverse (3.19): a a^-1 = e */
        quat_fl_t inv, e;
        assert_int_equal(fl_quat_inv(&inv, &fa), ADCS_OK);
        assert_int_equal(fl_quat_mul(&e, &fa, &inv), ADCS_OK);
        assert_float_equal(e.q0, 1.0, TOL_FL);
        assert_float_equal(e.q1, 0.0, TOL_FL);
        quat_fx_t xi, xe;
        assert_int_equal(fx_quat_inv(&xi, &xa), ADCS_OK);
        assert_int_equal(fx_quat_mul(&xe, &xa, &xi), ADCS_OK);
        assert_true(fabs(xe.q0 / Q30 - 1.0) <= TOL_FX && fabs(xe.q3 / Q30) <= TOL_FX);
        /* normalize */
        assert_int_equal(fl_quat_normalize(&fr, &fa), ADCS_OK);
        assert_int_equal(fl_quat_norm(&na, &fr), ADCS_OK);
        assert_float_equal(na, 1.0, 1e-6);
        assert_int_equal(fx_quat_normalize(&xr, &xa), ADCS_OK);
        assert_int_equal(fx_quat_norm(&xn, &xr), ADCS_OK);
        assert_true(abs(xn - (1 << 30)) <= 2);
        g = ref_of_fx(&xr);
        assert_true(fabs(g.q[2] - a.q[2] / sc) <= 2.0 / Q30);
    }
}

/* A(q) of (3.32): matches the printed columns, orthonormal with det 1, A(q) = A(-q); the
 * composition satisfies (3.33) and the plain product (3.12) gives the reversed order. */
static void test_matrix(void **state)
{
    (void)state;
    uint64_t s = 22u;
    for (int n = 0; n < N_RANDOM; n++) {
        const ref_quat_t a = ref_rand_quat(&s), b = ref_rand_quat(&s);
        const ref_mat_t ra = ref_quat_to_mat(&a), rb = ref_quat_to_mat(&b);
        const quat_fl_t fa = q_fl(&a), fb = q_fl(&b);
        const quat_fl_t fna = {-fa.q0, -fa.q1, -fa.q2, -fa.q3};
        mat3_fl_t m, mn;
        assert_int_equal(fl_quat_to_mat(&m, &fa), ADCS_OK);
        ref_mat_t g = ref_of_mfl(&m);
        assert_true(ref_mat_maxdiff(&g, &ra) <= TOL_FL);
        check_rotation(&g, 4 * TOL_FL);
        assert_int_equal(fl_quat_to_mat(&mn, &fna), ADCS_OK);
        ref_mat_t gn = ref_of_mfl(&mn);
        assert_true(ref_mat_maxdiff(&g, &gn) == 0.0); /* q and -q: the same matrix */

        const quat_fx_t xa = q_fx(&a), xb = q_fx(&b);
        const quat_fx_t xna = {-xa.q0, -xa.q1, -xa.q2, -xa.q3};
        mat3_fx_t xm, xmn;
        assert_int_equal(fx_quat_to_mat(&xm, &xa), ADCS_OK);
        g = ref_of_mfx(&xm);
        assert_true(ref_mat_maxdiff(&g, &ra) <= TOL_FX);
        check_rotation(&g, 4 * TOL_FX);
        assert_int_equal(fx_quat_to_mat(&xmn, &xna), ADCS_OK);
        gn = ref_of_mfx(&xmn);
        assert_true(ref_mat_maxdiff(&g, &gn) == 0.0);

        /* (3.33): A(comp(a, b)) = A(a) A(b); the (3.12) product a b gives A(b) A(a) */
        const ref_mat_t ab = ref_mat_mul(&ra, &rb), ba = ref_mat_mul(&rb, &ra);
        quat_fl_t c, p;
        assert_int_equal(fl_quat_comp(&c, &fa, &fb), ADCS_OK);
        assert_int_equal(fl_quat_to_mat(&m, &c), ADCS_OK);
        g = ref_of_mfl(&m);
        assert_true(ref_mat_maxdiff(&g, &ab) <= 2 * TOL_FL);
        assert_int_equal(fl_quat_mul(&p, &fa, &fb), ADCS_OK);
        assert_int_equal(fl_quat_to_mat(&m, &p), ADCS_OK);
        g = ref_of_mfl(&m);
        assert_true(ref_mat_maxdiff(&g, &ba) <= 2 * TOL_FL);
        quat_fx_t xc;
        assert_int_equal(fx_quat_comp(&xc, &xa, &xb), ADCS_OK);
        assert_int_equal(fx_quat_to_mat(&xm, &xc), ADCS_OK);
        g = ref_of_mfx(&xm);
        assert_true(ref_mat_maxdiff(&g, &ab) <= 2 * TOL_FX);
    }
    /* double-precision check of the README's statement itself: the (3.12) product composes in
     * the reverse order of (3.33) */
    const ref_quat_t a = ref_rand_quat(&s), b = ref_rand_quat(&s);
    const ref_quat_t ab = ref_quat_mul(&a, &b);
    const ref_mat_t ra = ref_quat_to_mat(&a), rb = ref_quat_to_mat(&b), rab = ref_quat_to_mat(&ab);
    const ref_mat_t pab = ref_mat_mul(&ra, &rb), pba = ref_mat_mul(&rb, &ra);
    assert_true(ref_mat_maxdiff(&rab, &pba) < 1e-14);
    assert_true(ref_mat_maxdiff(&rab, &pab) > 1e-3);
}

/* Shepperd: each of the four branches, and random round trips q -> A -> q. */
static void test_from_mat(void **state)
{
    (void)state;
    const double h = sqrt(0.5);
    /* dominant q0, q1, q2, q3 (180 deg about x, y, z have q0 = 0), and mixed */
    const ref_quat_t cases[] = {
        {{1, 0, 0, 0}}, {{0, 1, 0, 0}}, {{0, 0, 1, 0}}, {{0, 0, 0, 1}},
        {{0.1, 0.9, 0.3, -0.2}}, {{0.1, -0.2, 0.95, 0.1}}, {{0.05, 0.1, -0.2, -0.97}},
        {{h, h, 0, 0}}, {{0, h, -h, 0}}, {{0.5, -0.5, 0.5, -0.5}},
    };
    uint64_t s = 23u;
    int branches[4] = {0, 0, 0, 0};
    for (int n = 0; n < N_RANDOM + 10; n++) {
        ref_quat_t a = (n < 10) ? cases[n] : ref_rand_quat(&s);
        double nn = 0.0;
        for (int c = 0; c < 4; c++) {
            nn += a.q[c] * a.q[c];
        }
        for (int c = 0; c < 4; c++) {
            a.q[c] /= sqrt(nn);
        }
        int b = 0;
        for (int c = 1; c < 4; c++) {
            if (fabs(a.q[c]) > fabs(a.q[b])) {
                b = c;
            }
        }
        branches[b]++;
        const ref_mat_t ra = ref_quat_to_mat(&a);
        mat3_fl_t m;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                m.m[i][j] = (float)ra.m[i][j];
            }
        }
        quat_fl_t fq;
        assert_int_equal(fl_quat_from_mat(&fq, &m), ADCS_OK);
        assert_true(fq.q0 >= 0.0f);
        ref_quat_t g = ref_of_fl(&fq);
        assert_true(qdiff_sign(&g, &a) <= 4 * TOL_FL);
        mat3_fx_t xm;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                xm.m[i][j] = (int32_t)lround(ra.m[i][j] * Q30);
            }
        }
        quat_fx_t xq;
        assert_int_equal(fx_quat_from_mat(&xq, &xm), ADCS_OK);
        assert_true(xq.q0 >= 0);
        g = ref_of_fx(&xq);
        assert_true(qdiff_sign(&g, &a) <= TOL_FX);
    }
    for (int b = 0; b < 4; b++) {
        assert_true(branches[b] > 10);
    }
    mat3_fl_t z = {{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}; /* not a rotation: still a unit q */
    quat_fl_t q;
    assert_int_equal(fl_quat_from_mat(&q, &z), ADCS_OK);
    assert_float_equal(q.q0 * q.q0 + q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3, 1.0, 1e-6);
    z.m[0][0] = NAN;
    assert_int_equal(fl_quat_from_mat(&q, &z), ADCS_E_NAN);
}

/* Axis-angle (3.26) both ways, and rotating a vector v_s = A(q) v_r = q* v q. */
static void test_axis_angle_rotate(void **state)
{
    (void)state;
    uint64_t s = 24u;
    double worst = 0.0;
    for (int n = 0; n < N_RANDOM; n++) {
        /* axis and angle quantised to Q3.28 first, so that float, fixed and the reference see
         * the same input */
        double ax[3];
        for (int c = 0; c < 3; c++) {
            ax[c] = lround(ref_rand_uniform(&s, -1, 1) * Q28) / Q28;
        }
        const double nax = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
        const double phi = lround(ref_rand_uniform(&s, 0.0, REF_PI) * Q28) / Q28;
        const ref_quat_t a = {{cos(phi / 2), ax[0] / nax * sin(phi / 2), ax[1] / nax * sin(phi / 2),
                               ax[2] / nax * sin(phi / 2)}};
        const vec3_fl_t fax = {(float)ax[0], (float)ax[1], (float)ax[2]};
        quat_fl_t fq;
        assert_int_equal(fl_quat_from_axis_angle(&fq, &fax, (float)phi), ADCS_OK);
        ref_quat_t g = ref_of_fl(&fq);
        assert_true(qdiff(&g, &a) <= TOL_FL);
        vec3_fl_t e;
        float ang;
        assert_int_equal(fl_quat_to_axis_angle(&e, &ang, &fq), ADCS_OK);
        assert_float_equal(ang, phi, 1e-5);
        if (phi > 1e-3) {
            assert_float_equal(e.x, ax[0] / nax, 1e-4);
            assert_float_equal(e.z, ax[2] / nax, 1e-4);
        }
        const vec3_fx_t xax = {(int32_t)lround(ax[0] * Q28), (int32_t)lround(ax[1] * Q28),
                               (int32_t)lround(ax[2] * Q28)};
        quat_fx_t xq;
        assert_int_equal(fx_quat_from_axis_angle(&xq, &xax, (int32_t)lround(phi * Q28)), ADCS_OK);
        g = ref_of_fx(&xq);
        worst = fmax(worst, qdiff(&g, &a) * Q30);
        assert_true(qdiff(&g, &a) <= TOL_FX);
        vec3_fx_t xe;
        int32_t xang;
        assert_int_equal(fx_quat_to_axis_angle(&xe, &xang, &xq), ADCS_OK);
        assert_true(fabs(xang / Q28 - phi) <= 16.0 / Q28);
        if (phi > 1e-3) {
            assert_true(fabs(xe.y / Q30 - ax[1] / nax) <= 1e-6);
        }
        /* rotation of a vector: A(q) v, and the quaternion sandwich q* v q of fsw/README.md */
        const double v[3] = {ref_rand_uniform(&s, -1, 1), ref_rand_uniform(&s, -1, 1),
                             ref_rand_uniform(&s, -1, 1)};
        const ref_mat_t ra = ref_quat_to_mat(&a);
        const ref_quat_t vq = {{0, v[0], v[1], v[2]}}, ac = {{a.q[0], -a.q[1], -a.q[2], -a.q[3]}};
        const ref_quat_t t = ref_quat_mul(&ac, &vq), sw = ref_quat_mul(&t, &a);
        double av[3];
        for (int i = 0; i < 3; i++) {
            av[i] = ra.m[i][0] * v[0] + ra.m[i][1] * v[1] + ra.m[i][2] * v[2];
            assert_true(fabs(av[i] - sw.q[i + 1]) < 1e-12);
        }
        const vec3_fl_t fv = {(float)v[0], (float)v[1], (float)v[2]};
        vec3_fl_t fr;
        assert_int_equal(fl_quat_rotate(&fr, &fq, &fv), ADCS_OK);
        assert_float_equal(fr.x, av[0], 4 * TOL_FL);
        assert_float_equal(fr.y, av[1], 4 * TOL_FL);
        assert_float_equal(fr.z, av[2], 4 * TOL_FL);
        const vec3_fx_t xv = {(int32_t)lround(v[0] * Q30), (int32_t)lround(v[1] * Q30),
                              (int32_t)lround(v[2] * Q30)};
        vec3_fx_t xr;
        assert_int_equal(fx_quat_rotate(&xr, &xq, &xv), ADCS_OK);
        assert_true(fabs(xr.x / Q30 - av[0]) <= 2 * TOL_FX);
        assert_true(fabs(xr.z / Q30 - av[2]) <= 2 * TOL_FX);
    }
    print_message("fx_quat_from_axis_angle worst %.1f LSB\n", worst);
    /* identity: axis (1, 0, 0), angle 0 */
    const quat_fl_t e1 = {1, 0, 0, 0};
    vec3_fl_t e;
    float ang;
    assert_int_equal(fl_quat_to_axis_angle(&e, &ang, &e1), ADCS_OK);
    assert_true(e.x == 1.0f && ang == 0.0f);
    const quat_fx_t x1 = {1 << 30, 0, 0, 0};
    vec3_fx_t xe;
    int32_t xang;
    assert_int_equal(fx_quat_to_axis_angle(&xe, &xang, &x1), ADCS_OK);
    assert_true(xe.x == (1 << 30) && xang == 0);
}

static void test_errors(void **state)
{
    (void)state;
    const quat_fl_t ok = {1, 0, 0, 0}, nan = {NAN, 0, 0, 0}, inf = {0, 0, -INFINITY, 0};
    const quat_fl_t zero = {0, 0, 0, 0};
    quat_fl_t r = {7, 7, 7, 7};
    mat3_fl_t m;
    vec3_fl_t v = {1, 2, 3};
    float f;
    assert_int_equal(fl_quat_mul(&r, &ok, &nan), ADCS_E_NAN);
    assert_int_equal(fl_quat_conj(&r, &inf), ADCS_E_NAN);
    assert_int_equal(fl_quat_norm(&f, &nan), ADCS_E_NAN);
    assert_int_equal(fl_quat_normalize(&r, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_quat_inv(&r, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_quat_to_mat(&m, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_quat_to_mat(&m, &inf), ADCS_E_NAN);
    assert_int_equal(fl_quat_rotate(&v, &zero, &v), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_quat_to_axis_angle(&v, &f, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_quat_from_axis_angle(&r, &v, NAN), ADCS_E_NAN);
    const vec3_fl_t vz = {0, 0, 0};
    assert_int_equal(fl_quat_from_axis_angle(&r, &vz, 1.0f), ADCS_E_ZERO_NORM);
    assert_true(r.q0 == 7.0f); /* nothing written */
    assert_int_equal(fl_quat_mul(0, &ok, &ok), ADCS_E_NULL);
    assert_int_equal(fl_quat_identity(&r), ADCS_OK);
    assert_true(r.q0 == 1.0f && r.q1 == 0.0f);
    const quat_fl_t neg = {-0.5f, 0.5f, -0.5f, 0.5f};
    assert_int_equal(fl_quat_canonical(&r, &neg), ADCS_OK);
    assert_true(r.q0 == 0.5f && r.q1 == -0.5f && r.q2 == 0.5f && r.q3 == -0.5f);
    assert_int_equal(fl_quat_canonical(&r, &nan), ADCS_E_NAN);

    /* fixed: saturation is reported, the clipped result written */
    const quat_fx_t big = {INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX}; /* |q| ~ 4 */
    const quat_fx_t xz = {0, 0, 0, 0}, xs = {1 << 28, 0, 0, 0};       /* |q| = 1/4 */
    quat_fx_t x;
    mat3_fx_t xm;
    assert_int_equal(fx_quat_mul(&x, &big, &big), ADCS_E_SATURATED);
    assert_int_equal(x.q1, INT32_MAX);
    assert_int_equal(fx_quat_to_mat(&xm, &big), ADCS_E_SATURATED);
    assert_int_equal(fx_quat_inv(&x, &xs), ADCS_E_SATURATED); /* 4 does not fit Q1.30 */
    assert_int_equal(x.q0, INT32_MAX);
    assert_int_equal(fx_quat_inv(&x, &xz), ADCS_E_ZERO_NORM);
    assert_int_equal(fx_quat_normalize(&x, &xz), ADCS_E_ZERO_NORM);
    assert_int_equal(fx_quat_normalize(&x, &big), ADCS_OK);
    assert_true(abs(x.q2 - (1 << 29)) <= 1);
    const quat_fx_t xneg = {-(1 << 29), 1 << 29, -(1 << 29), 1 << 29};
    assert_int_equal(fx_quat_canonical(&x, &xneg), ADCS_OK);
    assert_true(x.q0 == (1 << 29) && x.q1 == -(1 << 29) && x.q3 == -(1 << 29));
    const quat_fx_t qmin = {INT32_MIN, 0, 0, 0};
    assert_int_equal(fx_quat_canonical(&x, &qmin), ADCS_E_SATURATED);
    assert_int_equal(x.q0, INT32_MAX);
    assert_int_equal(fx_quat_identity(&x), ADCS_OK);
    assert_int_equal(fx_quat_mul(&x, 0, &x), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_algebra),
        cmocka_unit_test(test_matrix),
        cmocka_unit_test(test_from_mat),
        cmocka_unit_test(test_axis_angle_rotate),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
