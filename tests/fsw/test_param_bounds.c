/*
 * Parameter validation at the edges of the documented ranges (mode.h, rdip.h, mekf.h, know.h,
 * orb.h, fsw_core.h): each field at
 * its documented lowest and highest value is accepted, one step outside is refused
 * (ADCS_E_PARAM). The ranges are copied from the headers' comments, not from the code.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/consts.h"
#include "adcs/fsw_core.h"
#include "adcs/know.h"
#include "adcs/mekf.h"
#include "adcs/mode.h"
#include "adcs/orb.h"
#include "adcs/rdip.h"

static mode_params_t mode_ok(void)
{
    mode_params_t p = {
        .rate_src = MODE_RATE_SRC_GYRO,
        .filter_shift = 3u,
        .rate_enter = 1000u,
        .rate_exit = 3000u,
        .enter_dwell_cycles = 5u,
        .exit_dwell_cycles = 4u,
        .safe_min_cycles = 3u,
        .mag_ok_cycles = 2u,
        .mag_loss_cycles = 6u,
        .att_ok_cycles = 2u,
        .att_loss_cycles = 7u,
    };
    return p;
}

/* One field of mode_params_t with its documented range (mode.h). */
typedef struct {
    const char *name;
    size_t off;
    uint32_t lo, hi;
} field_t;

#define F(n, l, h) {#n, offsetof(mode_params_t, n), (l), (h)}
static const field_t MODE_FIELDS[] = {
    F(filter_shift, 0u, 10u),
    F(enter_dwell_cycles, 1u, 1000000u),
    F(exit_dwell_cycles, 1u, 1000000u),
    F(safe_min_cycles, 0u, 1000000u),
    F(mag_ok_cycles, 1u, 10000u),
    F(mag_loss_cycles, 1u, 10000u),
    F(att_ok_cycles, 1u, 10000u),
    F(att_loss_cycles, 1u, 10000u),
};
#undef F

static adcs_status_t mode_with(const field_t *f, uint32_t v)
{
    mode_params_t p = mode_ok();
    *(uint32_t *)((char *)&p + f->off) = v;
    return mode_params_validate(&p);
}

static void test_mode_ranges(void **state)
{
    (void)state;
    assert_int_equal(mode_params_validate(&(mode_params_t){0}), ADCS_E_PARAM);
    for (size_t i = 0; i < sizeof MODE_FIELDS / sizeof MODE_FIELDS[0]; i++) {
        const field_t *f = &MODE_FIELDS[i];
        print_message("mode %s: %u .. %u\n", f->name, (unsigned)f->lo, (unsigned)f->hi);
        assert_int_equal(mode_with(f, f->lo), ADCS_OK);
        assert_int_equal(mode_with(f, f->hi), ADCS_OK);
        assert_int_equal(mode_with(f, f->hi + 1u), ADCS_E_PARAM);
        if (f->lo > 0u) {
            assert_int_equal(mode_with(f, f->lo - 1u), ADCS_E_PARAM);
        }
    }
    /* rate_enter 1 .. 10^7, rate_enter < rate_exit <= 10^8 (hysteresis). */
    mode_params_t p = mode_ok();
    p.rate_enter = 1u;
    p.rate_exit = 2u;
    assert_int_equal(mode_params_validate(&p), ADCS_OK);
    p.rate_enter = 0u;
    assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
    p.rate_enter = 10000000u;
    p.rate_exit = 100000000u;
    assert_int_equal(mode_params_validate(&p), ADCS_OK);
    p.rate_exit = 100000001u;
    assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
    p.rate_exit = 10000001u; /* just above rate_enter */
    assert_int_equal(mode_params_validate(&p), ADCS_OK);
    p.rate_exit = 10000000u; /* equal: no hysteresis */
    assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
    p.rate_enter = 10000001u;
    p.rate_exit = 20000000u;
    assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
    /* Both rate sources, nothing else. */
    p = mode_ok();
    p.rate_src = MODE_RATE_SRC_BDOT;
    assert_int_equal(mode_params_validate(&p), ADCS_OK);
    p.rate_src = (mode_rate_src_t)2;
    assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
}

static void test_rdip_ranges(void **state)
{
    (void)state;
    const rdip_params_t d = rdip_params_default;
    assert_int_equal(rdip_params_validate(&d), ADCS_OK);
    assert_int_equal(rdip_params_validate(NULL), ADCS_E_NULL);
    rdip_params_t p;
    /* window_steps: even, 20 .. 10000. */
    const struct {
        uint32_t v;
        adcs_status_t want;
    } win[] = {{20u, ADCS_OK},      {10000u, ADCS_OK},      {18u, ADCS_E_PARAM},
               {10002u, ADCS_E_PARAM}, {21u, ADCS_E_PARAM}, {9999u, ADCS_E_PARAM},
               {22u, ADCS_OK}};
    for (size_t i = 0; i < sizeof win / sizeof win[0]; i++) {
        p = d;
        p.window_steps = win[i].v;
        assert_int_equal(rdip_params_validate(&p), win[i].want);
    }
    /* min_intervals >= 3. */
    p = d;
    p.min_intervals = 3u;
    assert_int_equal(rdip_params_validate(&p), ADCS_OK);
    p.min_intervals = 2u;
    assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
    /* sigma_y_fnms 1 .. 2e9. */
    p = d;
    p.sigma_y_fnms = 1u;
    assert_int_equal(rdip_params_validate(&p), ADCS_OK);
    p.sigma_y_fnms = 2000000000u;
    assert_int_equal(rdip_params_validate(&p), ADCS_OK);
    p.sigma_y_fnms = 0u;
    assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
    p.sigma_y_fnms = 2000000001u;
    assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
    /* Inertia: symmetric, 0 < J_ii <= 4 kg m^2 (Q11.20). */
    for (int i = 0; i < 3; i++) {
        p = d;
        p.j_b_q20[i][i] = 4 << 20;
        assert_int_equal(rdip_params_validate(&p), ADCS_OK);
        p.j_b_q20[i][i] = (4 << 20) + 1;
        assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
        p.j_b_q20[i][i] = 1;
        assert_int_equal(rdip_params_validate(&p), ADCS_OK);
        p.j_b_q20[i][i] = 0;
        assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
        p.j_b_q20[i][i] = -1;
        assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (i == j) {
                continue;
            }
            p = d;
            p.j_b_q20[i][j] += 1; /* no longer symmetric */
            assert_int_equal(rdip_params_validate(&p), ADCS_E_PARAM);
            p.j_b_q20[j][i] = p.j_b_q20[i][j]; /* symmetric again */
            assert_int_equal(rdip_params_validate(&p), ADCS_OK);
        }
    }
}

/* A uint32_t field of a table at its documented edges: lo and hi accepted, lo - 1 and hi + 1
 * refused (a bound of 0 or UINT32_MAX has no outside). */
typedef adcs_status_t (*check_fn)(const void *p);

static void edges(const char *what, const void *d, size_t size, check_fn check, const field_t *f,
                  size_t n)
{
    static unsigned char p[256];
    assert_true(size <= sizeof p);
    for (size_t i = 0; i < n; i++) {
        print_message("%s %s: %u .. %u\n", what, f[i].name, (unsigned)f[i].lo, (unsigned)f[i].hi);
        const uint32_t v[4] = {f[i].lo, f[i].hi, f[i].lo - 1u, f[i].hi + 1u};
        const adcs_status_t want[4] = {ADCS_OK, ADCS_OK, ADCS_E_PARAM, ADCS_E_PARAM};
        for (int k = 0; k < 4; k++) {
            if ((k == 2 && f[i].lo == 0u) || (k == 3 && f[i].hi == UINT32_MAX)) {
                continue;
            }
            memcpy(p, d, size);
            memcpy(p + f[i].off, &v[k], sizeof(uint32_t));
            assert_int_equal(check(p), want[k]);
        }
    }
}

static adcs_status_t mekf_check(const void *p)
{
    return mekf_params_validate((const mekf_params_t *)p);
}

static adcs_status_t know_check(const void *p)
{
    return know_params_validate((const know_params_t *)p);
}

/* mekf.h: arw 1..10^6, rrw 1..10^7, att0 10..10^6, bias0 1..3.9e6 (10^9 / MEKF_BIAS_SCALE_S),
 * q_period 10^4..4 10^6, gate 1..1000 (Q16), nis_shift 1..10, gated_max >= 1; nis_max <=
 * nis_div <= 1000 (Q16), 10 <= conv_sigma < div_sigma <= 10^6. */
static void test_mekf_ranges(void **state)
{
    (void)state;
    assert_int_equal(mekf_params_validate(NULL), ADCS_E_NULL);
    const mekf_params_t d = mekf_params_default;
    assert_int_equal(mekf_params_validate(&d), ADCS_OK);
#define M(n, l, h) {#n, offsetof(mekf_params_t, n), (l), (h)}
    const field_t f[] = {
        M(arw_nrad_sqrt_s, 1u, 1000000u), M(rrw_prad_s_sqrt_s, 1u, 10000000u),
        M(att0_sigma_urad, 10u, 1000000u), M(bias0_sigma_nrad_s, 1u, 1000000000u / MEKF_BIAS_SCALE_S),
        M(q_period_us, 10000u, 4000000u), M(gate_nis_q16, 65536u, 1000u * 65536u),
        M(nis_shift, 1u, 10u), M(gated_max, 1u, UINT32_MAX), M(conv_updates, 0u, UINT32_MAX),
    };
#undef M
    edges("mekf", &d, sizeof d, mekf_check, f, sizeof f / sizeof f[0]);
    mekf_params_t p = d;
    p.nis_max_q16 = p.nis_div_q16; /* equal: in */
    assert_int_equal(mekf_params_validate(&p), ADCS_OK);
    p.nis_max_q16 = p.nis_div_q16 + 1u;
    assert_int_equal(mekf_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.nis_div_q16 = 1000u * 65536u;
    assert_int_equal(mekf_params_validate(&p), ADCS_OK);
    p.nis_div_q16++;
    assert_int_equal(mekf_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.conv_sigma_urad = 10u;
    assert_int_equal(mekf_params_validate(&p), ADCS_OK);
    p.conv_sigma_urad = 9u;
    assert_int_equal(mekf_params_validate(&p), ADCS_E_PARAM);
    p.conv_sigma_urad = p.div_sigma_urad - 1u;
    assert_int_equal(mekf_params_validate(&p), ADCS_OK);
    p.conv_sigma_urad = p.div_sigma_urad; /* no band between converged and diverged */
    assert_int_equal(mekf_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.div_sigma_urad = 1000000u;
    assert_int_equal(mekf_params_validate(&p), ADCS_OK);
    p.div_sigma_urad = 1000001u;
    assert_int_equal(mekf_params_validate(&p), ADCS_E_PARAM);
}

/* know.h: st_sigma 1..10^5, gyro_bias 0..10^5, unc_max st_sigma..10^6, gyro_max_age
 * 10^4..10^7, bias_shift 1..16, gate 1..10^6, rate_shift 0..8. */
static void test_know_ranges(void **state)
{
    (void)state;
    assert_int_equal(know_params_validate(NULL), ADCS_E_NULL);
    know_params_t d = know_params_default;
    d.unc_max_urad = 100000u; /* st_sigma's top is then in */
    assert_int_equal(know_params_validate(&d), ADCS_OK);
#define K(n, l, h) {#n, offsetof(know_params_t, n), (l), (h)}
    const field_t f[] = {
        K(st_sigma_urad, 1u, 100000u), K(gyro_bias_urad_s, 0u, 100000u),
        K(gyro_max_age_us, 10000u, 10000000u), K(bias_shift, 1u, 16u), K(gate_urad, 1u, 1000000u),
        K(rate_shift, 0u, 8u),
    };
#undef K
    edges("know", &d, sizeof d, know_check, f, sizeof f / sizeof f[0]);
    know_params_t p = d;
    p.unc_max_urad = 1000000u;
    assert_int_equal(know_params_validate(&p), ADCS_OK);
    p.unc_max_urad = 1000001u;
    assert_int_equal(know_params_validate(&p), ADCS_E_PARAM);
    p.unc_max_urad = p.st_sigma_urad;
    assert_int_equal(know_params_validate(&p), ADCS_OK);
    p.unc_max_urad = p.st_sigma_urad - 1u;
    assert_int_equal(know_params_validate(&p), ADCS_E_PARAM);
}

/* orb.h: a 6.5e6 .. 4.3e7 m (with the mean motion of Kepler's third law, within 1 %),
 * e 0 .. 0.1, i 0 .. pi, the angles -pi .. pi, the year 1900 .. 2047, j2 0 or 1. */
static orb_uplink_t kepler(double a_m)
{
    const double n = sqrt(ADCS_MU_EARTH_M3_S2 / (a_m * a_m * a_m)) * 86400.0 / 6.283185307179586;
    const orb_uplink_t u = {
        .a_m = (int32_t)a_m, .n_rev_day_q32 = (uint64_t)llround(n * 4294967296.0), .e_q30 = 0,
        .i_q28 = 0, .year0_q20 = 2026 << 20,
    };
    return u;
}

static void test_orb_ranges(void **state)
{
    (void)state;
    assert_int_equal(orb_uplink_validate(NULL), ADCS_E_NULL);
    const double a[4] = {6.5e6, 4.3e7, 6.5e6 - 1.0, 4.3e7 + 1.0};
    for (int k = 0; k < 4; k++) {
        const orb_uplink_t u = kepler(a[k]);
        assert_int_equal(orb_uplink_validate(&u), k < 2 ? ADCS_OK : ADCS_E_PARAM);
    }
    /* the mean motion 0.25 % off the semi-major axis's (n^2 a^3 0.5 % off mu): in; 1.5 % off
     * (3 %): refused */
    orb_uplink_t u = kepler(6.878e6);
    const uint64_t n = u.n_rev_day_q32;
    u.n_rev_day_q32 = n + n / 400u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_OK);
    u.n_rev_day_q32 = n + n / 66u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u.n_rev_day_q32 = n - n / 66u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u.n_rev_day_q32 = 0u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    const int32_t pi = 843314857; /* pi [Q3.28] */
    const struct {
        size_t off;
        int32_t lo, hi;
    } f[] = {
        {offsetof(orb_uplink_t, e_q30), 0, 107374182}, /* 0.1 [Q1.30] */
        {offsetof(orb_uplink_t, i_q28), 0, pi},
        {offsetof(orb_uplink_t, raan_q28), -pi, pi},
        {offsetof(orb_uplink_t, argp_q28), -pi, pi},
        {offsetof(orb_uplink_t, m_q28), -pi, pi},
        {offsetof(orb_uplink_t, era0_q28), -pi, pi},
        {offsetof(orb_uplink_t, year0_q20), 1900 << 20, 2047 << 20},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        const int32_t v[4] = {f[i].lo, f[i].hi, f[i].lo - 1, f[i].hi + 1};
        for (int k = 0; k < 4; k++) {
            u = kepler(6.878e6);
            memcpy((char *)&u + f[i].off, &v[k], sizeof(int32_t));
            assert_int_equal(orb_uplink_validate(&u), k < 2 ? ADCS_OK : ADCS_E_PARAM);
        }
    }
    u = kepler(6.878e6);
    u.j2 = 1u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_OK);
    u.j2 = 2u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
}

/* fsw_core.h: cycle 10^4..10^7 us, deadline 1..cycle/2, pulse 0..250 ms, deadline + quiet
 * below the cycle, board timeout at least a cycle, heartbeat every 1..1000 cycles, a mode of
 * fsw_mode_t. */
static void test_core_config_ranges(void **state)
{
    (void)state;
    assert_int_equal(fsw_core_config_check(NULL), ADCS_E_NULL);
    fsw_core_config_t d;
    memset(&d, 0xA5, sizeof d); /* the default sets every field: no law, no gyro, no mode owner */
    fsw_core_config_default(&d);
    assert_null(d.law);
    assert_null(d.law_ctx);
    assert_false(d.law_owns_mode);
    assert_false(d.need_gyro);
    assert_int_equal(d.initial_mode, FSW_MODE_SAFE);
    assert_int_equal(fsw_core_config_check(&d), ADCS_OK);
    const struct {
        uint64_t cycle, deadline, quiet, timeout;
        uint32_t duration, heartbeat;
        uint8_t mode;
        adcs_status_t want;
    } c[] = {
        {10000u, 5000u, 4999u, 10000u, 0u, 1u, 0u, ADCS_OK},          /* every lowest value */
        {9999u, 4999u, 0u, 10000u, 0u, 1u, 0u, ADCS_E_PARAM},
        {10000000u, 5000000u, 4999999u, 10000000u, 250u, 1000u, FSW_MODE_SCRIPTED, ADCS_OK},
        {10000001u, 5000000u, 0u, 10000001u, 0u, 1u, 0u, ADCS_E_PARAM},
        {100000u, 0u, 0u, 100000u, 0u, 1u, 0u, ADCS_E_PARAM},         /* no command phase */
        {100000u, 50001u, 0u, 100000u, 0u, 1u, 0u, ADCS_E_PARAM},     /* past half the cycle */
        {100000u, 20000u, 0u, 100000u, 251u, 1u, 0u, ADCS_E_PARAM},   /* pulse too long */
        {100000u, 20000u, 80000u, 100000u, 0u, 1u, 0u, ADCS_E_PARAM}, /* deadline + quiet = cycle */
        {100000u, 20000u, 79999u, 100000u, 0u, 1u, 0u, ADCS_OK},
        {100000u, 20000u, 0u, 99999u, 0u, 1u, 0u, ADCS_E_PARAM},      /* timeout below a cycle */
        {100000u, 20000u, 0u, 100000u, 0u, 0u, 0u, ADCS_E_PARAM},     /* no heartbeat */
        {100000u, 20000u, 0u, 100000u, 0u, 1001u, 0u, ADCS_E_PARAM},
        {100000u, 20000u, 0u, 100000u, 0u, 1u, FSW_MODE_SCRIPTED + 1, ADCS_E_PARAM},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        fsw_core_config_t p = d;
        p.cycle_us = c[i].cycle;
        p.deadline_us = c[i].deadline;
        p.quiet_us = c[i].quiet;
        p.board_timeout_us = c[i].timeout;
        p.duration_ms = c[i].duration;
        p.heartbeat_cycles = c[i].heartbeat;
        p.initial_mode = c[i].mode;
        print_message("core config %zu: cycle %llu deadline %llu quiet %llu\n", i,
                      (unsigned long long)c[i].cycle, (unsigned long long)c[i].deadline,
                      (unsigned long long)c[i].quiet);
        assert_int_equal(fsw_core_config_check(&p), c[i].want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mode_ranges),
        cmocka_unit_test(test_rdip_ranges),
        cmocka_unit_test(test_mekf_ranges),
        cmocka_unit_test(test_know_ranges),
        cmocka_unit_test(test_orb_ranges),
        cmocka_unit_test(test_core_config_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
