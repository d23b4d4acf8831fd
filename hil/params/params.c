/*
 * The ground's parameter table (hil/params.h). One descriptor per field ties its SI value to
 * its object in the flight dictionary with one scale: flight = round(SI x scale), and the
 * builder's defaults come back from the dictionary's defaults as SI = flight / scale. So the
 * dictionary description (fsw/od/adcs_od.toml) is the one home of every default that does not
 * come from the scenario, and each conversion is written once.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/bdot.h"
#include "adcs/igrf.h"
#include "adcs/qformat.h"
#include "hil/params.h"
#include "sim/env_plant.h"

#define MU_EARTH_M3_S2 3.986004418e14 /* what the flight's orbit model uses (adcs/orb.h) */
#define DEG 0.017453292519943295
#define Q(frac) ((double)((int64_t)1 << (frac)))

typedef enum {
    SC_FIXED = 0,       /* flight = SI x scale */
    SC_PER_CYCLE = 1,   /* flight = SI / cycle_s (a time in control cycles) */
} scale_kind_t;

typedef struct {
    const char *name;
    const char *unit;
    size_t off;         /* the double in hil_params_t */
    uint16_t index;     /* its object in the dictionary */
    uint8_t sub;
    scale_kind_t kind;
    double scale;
    double lo, hi;      /* SI range the validator holds it to */
} desc_t;

#define F(field) offsetof(hil_params_t, field)
static const desc_t descs[] = {
    {"law", "", F(law), 0x2000, 0, SC_FIXED, 1, 0, 3},
    {"initial_mode", "", F(initial_mode), 0x2001, 0, SC_FIXED, 1, 0, 3},
    {"manual.m_x_Am2", "A m^2", F(manual_m_Am2[0]), 0x2020, 1, SC_FIXED, Q(FX_DIPOLE_FRAC), -16, 16},
    {"manual.m_y_Am2", "A m^2", F(manual_m_Am2[1]), 0x2020, 2, SC_FIXED, Q(FX_DIPOLE_FRAC), -16, 16},
    {"manual.m_z_Am2", "A m^2", F(manual_m_Am2[2]), 0x2020, 3, SC_FIXED, Q(FX_DIPOLE_FRAC), -16, 16},
    {"heartbeat_s", "s", F(heartbeat_s), 0x1017, 0, SC_FIXED, 1e3, 0.1, 10},
    {"cycle_s", "s", F(cycle_s), 0x2010, 1, SC_FIXED, 1e6, 0.01, 10},
    {"cmd_phase_s", "s", F(cmd_phase_s), 0x2010, 2, SC_FIXED, 1e6, 1e-6, 5},
    {"pulse_s", "s", F(pulse_s), 0x2010, 3, SC_FIXED, 1e3, 0, 0.25},
    {"quiet_s", "s", F(quiet_s), 0x2010, 4, SC_FIXED, 1e6, 0, 5},
    {"board_timeout_s", "s", F(board_timeout_s), 0x2010, 5, SC_FIXED, 1e6, 0.01, 60},
    {"need_gyro", "", F(need_gyro), 0x2010, 6, SC_FIXED, 1, 0, 1},
    {"bdot.variant", "", F(bdot_variant), 0x2100, 1, SC_FIXED, 1, 0, 2},
    {"bdot.sat", "", F(bdot_sat), 0x2100, 2, SC_FIXED, 1, 0, 1},
    {"bdot.k_Nms", "N m s", F(bdot_k_Nms), 0x2100, 3, SC_FIXED, 1e9, 0, 1},
    {"bdot.tau_s", "s", F(bdot_tau_s), 0x2100, 4, SC_FIXED, 1e6, 0, 100},
    {"bdot.m_max_x_Am2", "A m^2", F(bdot_m_max_Am2[0]), 0x2100, 5, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"bdot.m_max_y_Am2", "A m^2", F(bdot_m_max_Am2[1]), 0x2100, 6, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"bdot.m_max_z_Am2", "A m^2", F(bdot_m_max_Am2[2]), 0x2100, 7, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"bdot.b_min_nT", "nT", F(bdot_b_min_nT), 0x2100, 8, SC_FIXED, 1, 100, 20000},
    {"bdot.deadband_nT_s", "nT/s", F(bdot_deadband_nT_s), 0x2100, 9, SC_FIXED, Q(FX_FIELD_RATE_FRAC), 0, 10000},
    {"bdot.dt_max_s", "s", F(bdot_dt_max_s), 0x2100, 10, SC_FIXED, 1e6, 1e-3, 60},
    {"point.inertia_x_kgm2", "kg m^2", F(inertia_kgm2[0]), 0x2200, 1, SC_FIXED, Q(FX_INERTIA_FRAC), 1e-6, 2047},
    {"point.inertia_y_kgm2", "kg m^2", F(inertia_kgm2[1]), 0x2200, 2, SC_FIXED, Q(FX_INERTIA_FRAC), 1e-6, 2047},
    {"point.inertia_z_kgm2", "kg m^2", F(inertia_kgm2[2]), 0x2200, 3, SC_FIXED, Q(FX_INERTIA_FRAC), 1e-6, 2047},
    {"point.k", "A m^2/(rad/s nT)", F(point_k), 0x2200, 4, SC_FIXED, Q(FX_PGAIN_FRAC), 1e-9, 7.9},
    {"point.sat", "", F(point_sat), 0x2200, 5, SC_FIXED, 1, 0, 1},
    {"point.m_max_x_Am2", "A m^2", F(point_m_max_Am2[0]), 0x2200, 6, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"point.m_max_y_Am2", "A m^2", F(point_m_max_Am2[1]), 0x2200, 7, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"point.m_max_z_Am2", "A m^2", F(point_m_max_Am2[2]), 0x2200, 8, SC_FIXED, Q(FX_DIPOLE_FRAC), 1e-6, 100},
    {"tilt.on", "", F(tilt_on), 0x2210, 1, SC_FIXED, 1, 0, 1},
    {"tilt.kp_Nm_rad", "N m/rad", F(tilt_kp_Nm_rad), 0x2210, 2, SC_FIXED, 1e12, 0, 1e-3},
    {"tilt.kd_Nms_rad", "N m s/rad", F(tilt_kd_Nms_rad), 0x2210, 3, SC_FIXED, 1e9, 0, 1},
    {"tilt.ki_Nm_rad_s", "N m/(rad s)", F(tilt_ki_Nm_rad_s), 0x2210, 4, SC_FIXED, 1e12, 0, 1e-3},
    {"tilt.n_i_max_Nm", "N m", F(tilt_n_i_max_Nm), 0x2210, 5, SC_FIXED, 1e12, 0, 1e-3},
    {"mode.rate_src", "", F(mode_rate_src), 0x2300, 1, SC_FIXED, 1, 0, 1},
    {"mode.filter_shift", "", F(mode_filter_shift), 0x2300, 2, SC_FIXED, 1, 0, 10},
    {"mode.rate_enter_deg_s", "deg/s", F(rate_enter_deg_s), 0x2300, 3, SC_FIXED, DEG * 1e6, 1e-4, 500},
    {"mode.rate_exit_deg_s", "deg/s", F(rate_exit_deg_s), 0x2300, 4, SC_FIXED, DEG * 1e6, 1e-4, 5000},
    {"mode.enter_dwell_s", "s", F(enter_dwell_s), 0x2300, 5, SC_PER_CYCLE, 1, 0, 1e5},
    {"mode.exit_dwell_s", "s", F(exit_dwell_s), 0x2300, 6, SC_PER_CYCLE, 1, 0, 1e5},
    {"mode.safe_min_s", "s", F(safe_min_s), 0x2300, 7, SC_PER_CYCLE, 1, 0, 1e5},
    {"mode.mag_ok_s", "s", F(mag_ok_s), 0x2300, 8, SC_PER_CYCLE, 1, 0, 1e3},
    {"mode.mag_loss_s", "s", F(mag_loss_s), 0x2300, 9, SC_PER_CYCLE, 1, 0, 1e3},
    {"mode.att_ok_s", "s", F(att_ok_s), 0x2300, 10, SC_PER_CYCLE, 1, 0, 1e3},
    {"mode.att_loss_s", "s", F(att_loss_s), 0x2300, 11, SC_PER_CYCLE, 1, 0, 1e3},
    {"mode.mag_tol_pct", "%", F(mag_tol_pct), 0x2300, 12, SC_FIXED, 1, 1, 100},
    {"know.st_sigma_rad", "rad", F(st_sigma_rad), 0x2400, 1, SC_FIXED, 1e6, 1e-6, 0.1},
    {"know.unc_growth_rad_s", "rad/s", F(unc_growth_rad_s), 0x2400, 2, SC_FIXED, 1e6, 0, 0.1},
    {"know.unc_max_rad", "rad", F(unc_max_rad), 0x2400, 3, SC_FIXED, 1e6, 1e-6, 1},
    {"know.gyro_max_age_s", "s", F(gyro_max_age_s), 0x2400, 4, SC_FIXED, 1e6, 0.01, 10},
    {"know.bias_shift", "", F(bias_shift), 0x2400, 5, SC_FIXED, 1, 1, 16},
    {"know.gate_rad", "rad", F(gate_rad), 0x2400, 6, SC_FIXED, 1e6, 1e-6, 1},
    {"know.rate_shift", "", F(rate_shift), 0x2400, 7, SC_FIXED, 1, 0, 8},
    {"uplink.a_m", "m", F(uplink.a_m), 0x2600, 1, SC_FIXED, 1, 6.5e6, 4.3e7},
    {"uplink.n_rad_s", "rad/s", F(uplink.n_rad_s), 0x2600, 2, SC_FIXED, 86400.0 / (2.0 * M_PI) * Q(32), 1e-6, 1.3e-3},
    {"uplink.e", "", F(uplink.e), 0x2600, 3, SC_FIXED, Q(FX_UNIT_FRAC), 0, 0.1},
    {"uplink.i_rad", "rad", F(uplink.i_rad), 0x2600, 4, SC_FIXED, Q(FX_ANGLE_FRAC), 0, M_PI},
    {"uplink.raan_rad", "rad", F(uplink.raan_rad), 0x2600, 5, SC_FIXED, Q(FX_ANGLE_FRAC), -M_PI, M_PI},
    {"uplink.argp_rad", "rad", F(uplink.argp_rad), 0x2600, 6, SC_FIXED, Q(FX_ANGLE_FRAC), -M_PI, M_PI},
    {"uplink.m_rad", "rad", F(uplink.m_rad), 0x2600, 7, SC_FIXED, Q(FX_ANGLE_FRAC), -M_PI, M_PI},
    {"uplink.t_epoch_s", "s", F(uplink.t_epoch_s), 0x2600, 8, SC_FIXED, 1e6, -1e9, 1e9},
    {"uplink.era0_rad", "rad", F(uplink.era0_rad), 0x2600, 9, SC_FIXED, Q(FX_ANGLE_FRAC), -M_PI, M_PI},
    {"uplink.year0", "year", F(uplink.year0), 0x2600, 11, SC_FIXED, Q(IGRF_YEAR_FRAC), 1900, 2047},
    {"magcal.c11", "", F(magcal_c[0]), 0x2700, 1, SC_FIXED, Q(29), -2, 2},
    {"magcal.c12", "", F(magcal_c[1]), 0x2700, 2, SC_FIXED, Q(29), -2, 2},
    {"magcal.c13", "", F(magcal_c[2]), 0x2700, 3, SC_FIXED, Q(29), -2, 2},
    {"magcal.c21", "", F(magcal_c[3]), 0x2700, 4, SC_FIXED, Q(29), -2, 2},
    {"magcal.c22", "", F(magcal_c[4]), 0x2700, 5, SC_FIXED, Q(29), -2, 2},
    {"magcal.c23", "", F(magcal_c[5]), 0x2700, 6, SC_FIXED, Q(29), -2, 2},
    {"magcal.c31", "", F(magcal_c[6]), 0x2700, 7, SC_FIXED, Q(29), -2, 2},
    {"magcal.c32", "", F(magcal_c[7]), 0x2700, 8, SC_FIXED, Q(29), -2, 2},
    {"magcal.c33", "", F(magcal_c[8]), 0x2700, 9, SC_FIXED, Q(29), -2, 2},
    {"magcal.bias_x_nT", "nT", F(magcal_bias_nT[0]), 0x2700, 10, SC_FIXED, 1, -1e5, 1e5},
    {"magcal.bias_y_nT", "nT", F(magcal_bias_nT[1]), 0x2700, 11, SC_FIXED, 1, -1e5, 1e5},
    {"magcal.bias_z_nT", "nT", F(magcal_bias_nT[2]), 0x2700, 12, SC_FIXED, 1, -1e5, 1e5},
    {"mtqcal.scale_x", "", F(mtqcal_scale[0]), 0x2710, 1, SC_FIXED, Q(29), 0.5, 2},
    {"mtqcal.scale_y", "", F(mtqcal_scale[1]), 0x2710, 2, SC_FIXED, Q(29), 0.5, 2},
    {"mtqcal.scale_z", "", F(mtqcal_scale[2]), 0x2710, 3, SC_FIXED, Q(29), 0.5, 2},
    {"est.src", "", F(est_src), 0x2800, 1, SC_FIXED, 1, 0, 1},
    {"est.rdip_on", "", F(est_rdip_on), 0x2800, 2, SC_FIXED, 1, 0, 1},
    {"est.sig_mag_rad", "rad", F(est_sig_mag_rad), 0x2800, 3, SC_FIXED, 1e6, 1e-5, 1},
    {"est.sig_sun_rad", "rad", F(est_sig_sun_rad), 0x2800, 4, SC_FIXED, 1e6, 1e-5, 1},
    {"est.tt0_s", "s", F(est_tt0_s), 0x2800, 5, SC_FIXED, 1e6, -1.57788e9, 3.15576e9},
    {"est.lit_min", "", F(est_lit_min), 0x2800, 6, SC_FIXED, Q(FX_UNIT_FRAC), 0.001, 1},
    {"mekf.arw_rad_sqrt_s", "rad/sqrt(s)", F(mekf_arw_rad_sqrt_s), 0x2810, 1, SC_FIXED, 1e9, 1e-9, 1e-3},
    {"mekf.rrw_rad_s_sqrt_s", "rad/s/sqrt(s)", F(mekf_rrw_rad_s_sqrt_s), 0x2810, 2, SC_FIXED, 1e12, 1e-12, 1e-5},
    {"mekf.att0_sigma_rad", "rad", F(mekf_att0_sigma_rad), 0x2810, 3, SC_FIXED, 1e6, 1e-5, 1},
    {"mekf.bias0_sigma_rad_s", "rad/s", F(mekf_bias0_sigma_rad_s), 0x2810, 4, SC_FIXED, 1e9, 1e-9, 3.9e-3},
    {"mekf.q_period_s", "s", F(mekf_q_period_s), 0x2810, 5, SC_FIXED, 1e6, 0.01, 4},
    {"mekf.gate_nis", "", F(mekf_gate_nis), 0x2810, 6, SC_FIXED, Q(16), 1, 1000},
    {"mekf.nis_shift", "", F(mekf_nis_shift), 0x2810, 7, SC_FIXED, 1, 1, 10},
    {"mekf.nis_max", "", F(mekf_nis_max), 0x2810, 8, SC_FIXED, Q(16), 0, 1000},
    {"mekf.nis_div", "", F(mekf_nis_div), 0x2810, 9, SC_FIXED, Q(16), 0, 1000},
    {"mekf.conv_sigma_rad", "rad", F(mekf_conv_sigma_rad), 0x2810, 10, SC_FIXED, 1e6, 1e-5, 1},
    {"mekf.conv_updates", "", F(mekf_conv_updates), 0x2810, 11, SC_FIXED, 1, 0, 1e6},
    {"mekf.div_sigma_rad", "rad", F(mekf_div_sigma_rad), 0x2810, 12, SC_FIXED, 1e6, 1.1e-5, 1},
    {"mekf.gated_max", "", F(mekf_gated_max), 0x2810, 13, SC_FIXED, 1, 1, 1e6},
    {"rdip.window_s", "s", F(rdip_window_s), 0x2820, 1, SC_PER_CYCLE, 1, 0, 1e5},
    {"rdip.min_intervals", "", F(rdip_min_intervals), 0x2820, 2, SC_FIXED, 1, 3, 1e6},
    {"rdip.sigma_y_Nms", "N m s", F(rdip_sigma_y_Nms), 0x2820, 3, SC_FIXED, 1e15, 1e-15, 2e-6},
    {"rdip.sigma_valid_Am2", "A m^2", F(rdip_sigma_valid_Am2), 0x2820, 4, SC_FIXED, 1e6, 1e-6, 1},
    {"rdip.w_max_rad_s", "rad/s", F(rdip_w_max_rad_s), 0x2820, 5, SC_FIXED, 1e6, 1e-6, 0.2},
    {"css.n", "", F(css_n), 0x2830, 1, SC_FIXED, 1, 1, 6},
    {"css.n0_x", "", F(css_normal_b[0][0]), 0x2830, 2, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n0_y", "", F(css_normal_b[0][1]), 0x2830, 3, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n0_z", "", F(css_normal_b[0][2]), 0x2830, 4, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n1_x", "", F(css_normal_b[1][0]), 0x2830, 5, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n1_y", "", F(css_normal_b[1][1]), 0x2830, 6, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n1_z", "", F(css_normal_b[1][2]), 0x2830, 7, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n2_x", "", F(css_normal_b[2][0]), 0x2830, 8, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n2_y", "", F(css_normal_b[2][1]), 0x2830, 9, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n2_z", "", F(css_normal_b[2][2]), 0x2830, 10, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n3_x", "", F(css_normal_b[3][0]), 0x2830, 11, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n3_y", "", F(css_normal_b[3][1]), 0x2830, 12, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n3_z", "", F(css_normal_b[3][2]), 0x2830, 13, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n4_x", "", F(css_normal_b[4][0]), 0x2830, 14, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n4_y", "", F(css_normal_b[4][1]), 0x2830, 15, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n4_z", "", F(css_normal_b[4][2]), 0x2830, 16, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n5_x", "", F(css_normal_b[5][0]), 0x2830, 17, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n5_y", "", F(css_normal_b[5][1]), 0x2830, 18, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.n5_z", "", F(css_normal_b[5][2]), 0x2830, 19, SC_FIXED, Q(FX_UNIT_FRAC), -1, 1},
    {"css.gain0_uA", "uA", F(css_gain_uA[0]), 0x2830, 20, SC_FIXED, 1, 100, 1020},
    {"css.gain1_uA", "uA", F(css_gain_uA[1]), 0x2830, 21, SC_FIXED, 1, 100, 1020},
    {"css.gain2_uA", "uA", F(css_gain_uA[2]), 0x2830, 22, SC_FIXED, 1, 100, 1020},
    {"css.gain3_uA", "uA", F(css_gain_uA[3]), 0x2830, 23, SC_FIXED, 1, 100, 1020},
    {"css.gain4_uA", "uA", F(css_gain_uA[4]), 0x2830, 24, SC_FIXED, 1, 100, 1020},
    {"css.gain5_uA", "uA", F(css_gain_uA[5]), 0x2830, 25, SC_FIXED, 1, 100, 1020},
    {"css.dark_uA", "uA", F(css_dark_uA), 0x2830, 26, SC_FIXED, 1, 0, 100},
    {"css.lit_min_uA", "uA", F(css_lit_min_uA), 0x2830, 27, SC_FIXED, 1, 1, 500},
    {"css.det_min", "", F(css_det_min), 0x2830, 28, SC_FIXED, Q(FX_UNIT_FRAC), 0.001, 1},
};
#undef F
#define N_DESCS (sizeof(descs) / sizeof(descs[0]))

static double *field(hil_params_t *p, const desc_t *d)
{
    return (double *)((char *)p + d->off);
}

static double cfield(const hil_params_t *p, const desc_t *d)
{
    return *(const double *)((const char *)p + d->off);
}

static double scale_of(const hil_params_t *p, const desc_t *d)
{
    return d->kind == SC_PER_CYCLE ? 1.0 / p->cycle_s : d->scale;
}

/* The raw field of a dictionary entry, as signed or unsigned 64-bit. */
static void raw_put(fsw_params_t *raw, const od_entry_t *e, int64_t v)
{
    uint8_t *f = (uint8_t *)raw + e->ref;
    switch (e->size) {
    case 1u: {
        const uint8_t x = (uint8_t)v;
        memcpy(f, &x, 1u);
        break;
    }
    case 2u: {
        const uint16_t x = (uint16_t)v;
        memcpy(f, &x, 2u);
        break;
    }
    case 4u: {
        const uint32_t x = (uint32_t)v;
        memcpy(f, &x, 4u);
        break;
    }
    default: {
        const uint64_t x = (uint64_t)v;
        memcpy(f, &x, 8u);
        break;
    }
    }
}

static double raw_get(const fsw_params_t *raw, const od_entry_t *e)
{
    const uint8_t *f = (const uint8_t *)raw + e->ref;
    switch (e->size) {
    case 1u: {
        uint8_t x;
        memcpy(&x, f, 1u);
        return e->is_signed ? (double)(int8_t)x : (double)x;
    }
    case 2u: {
        uint16_t x;
        memcpy(&x, f, 2u);
        return e->is_signed ? (double)(int16_t)x : (double)x;
    }
    case 4u: {
        uint32_t x;
        memcpy(&x, f, 4u);
        return e->is_signed ? (double)(int32_t)x : (double)x;
    }
    default: {
        uint64_t x;
        memcpy(&x, f, 8u);
        return e->is_signed ? (double)(int64_t)x : (double)x;
    }
    }
}

/* The dictionary defaults, in SI. */
static void from_flight(hil_params_t *p, const fsw_params_t *raw)
{
    /* the cycle first: the per-cycle scales need it */
    const od_entry_t *ce = od_find(0x2010, 1u);
    p->cycle_s = raw_get(raw, ce) / 1e6;
    for (size_t k = 0; k < N_DESCS; k++) {
        const od_entry_t *e = od_find(descs[k].index, descs[k].sub);
        *field(p, &descs[k]) = raw_get(raw, e) / scale_of(p, &descs[k]);
    }
    p->uplink.j2 = raw->up_j2 != 0u;
}

void hil_params_opts_default(hil_params_opts_t *o)
{
    o->law = FSW_NODE_LAW_ADCS;
    o->bdot_gain = 1.0;
    o->point_k = 0.0;
    o->m_max_Am2 = 0.192;
    o->pulse_s = 0.0;
    o->know_src = 0.0;
    o->tilt_on = 0.0;
}

adcs_status_t hil_params_build(hil_params_t *p, const sim_scenario_t *sc, const hil_params_opts_t *o,
                               char *err, size_t cap)
{
    if (p == 0 || sc == 0 || o == 0) {
        return ADCS_E_NULL;
    }
    memset(p, 0, sizeof(*p));
    from_flight(p, &fsw_params_default);
    p->law = (double)o->law;
    p->initial_mode = o->law == FSW_NODE_LAW_BDOT     ? (double)FSW_MODE_DETUMBLE
                      : o->law == FSW_NODE_LAW_MANUAL ? (double)FSW_MODE_SCRIPTED
                                                      : (double)FSW_MODE_SAFE;
    if (llround(p->cycle_s * 1e6) != (long long)sc->control_period_us) {
        snprintf(err, cap, "control_period_s: the flight cycle is %.3f s", p->cycle_s);
        return ADCS_E_PARAM;
    }
    if (o->pulse_s > 0.0) {
        p->pulse_s = o->pulse_s;
    }
    if (hil_uplink_elements(&p->uplink, sc) != ADCS_OK) {
        snprintf(err, cap, "orbit: the ground cannot fit mean elements to it");
        return ADCS_E_RANGE;
    }
    /* B-dot: Avanzini-Giulietti k = 2 n (1 + sin xi_m) J_min with the uplink's mean motion and
     * the orbit inclination folded into [0, 90] deg as xi_m (adcs/bdot.h) */
    const double *in = sc->inertia_p_kgm2;
    const double jmin = fmin(in[0], fmin(in[1], in[2]));
    double xi = p->uplink.i_rad;
    xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
    float k_ag;
    if (!(o->bdot_gain > 0.0 && o->bdot_gain <= 100.0) ||
        bdot_float_gain_ag((float)p->uplink.n_rad_s, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
        snprintf(err, cap, "bdot.k_Nms: no gain for this gain factor and scenario");
        return ADCS_E_PARAM;
    }
    p->bdot_k_Nms = o->bdot_gain * (double)k_ag;
    for (int i = 0; i < 3; i++) {
        p->bdot_m_max_Am2[i] = o->m_max_Am2;
        p->point_m_max_Am2[i] = o->m_max_Am2;
        p->inertia_kgm2[i] = in[i];
    }
    p->point_k = o->point_k > 0.0 ? o->point_k : fmin(5e-5 * in[1] / 0.0425, 7.0);
    /* estimation: the source chosen, the Sun model's epoch from the scenario's (TT); the sun
     * sensors' calibration stays the dictionary's nominal layout (what a ground team knows
     * before flight: the board's true misalignments and gain errors are not uploaded) */
    if (!(o->know_src == 0.0 || o->know_src == 1.0)) {
        snprintf(err, cap, "est.src: 0 (star tracker) or 1 (MEKF)");
        return ADCS_E_PARAM;
    }
    p->est_src = o->know_src;
    p->tilt_on = o->tilt_on;
    p->est_tt0_s = env_plant_days_tt(&sc->epoch, 0.0) * 86400.0;
    return ADCS_OK;
}

adcs_status_t hil_params_to_flight(const hil_params_t *p, fsw_params_t *raw, char *err, size_t cap)
{
    if (p == 0 || raw == 0) {
        return ADCS_E_NULL;
    }
    *raw = fsw_params_default;
    for (size_t k = 0; k < N_DESCS; k++) {
        const desc_t *d = &descs[k];
        const od_entry_t *e = od_find(d->index, d->sub);
        const double v = cfield(p, d) * scale_of(p, d);
        /* the range of the entry's type (the dictionary's own range is the flight's check) */
        const double lo = e->is_signed ? -ldexp(1.0, 8 * e->size - 1) : 0.0;
        const double hi = e->is_signed ? ldexp(1.0, 8 * e->size - 1) - 1.0 : ldexp(1.0, 8 * e->size) - 1.0;
        if (!isfinite(v) || v < lo - 0.5 || v > hi + 0.5) {
            snprintf(err, cap, "%s: %.17g does not fit its flight format", d->name, cfield(p, d));
            return ADCS_E_RANGE;
        }
        if (e->size == 8u && !e->is_signed) {
            raw_put(raw, e, (int64_t)(uint64_t)llround(v));
        } else {
            raw_put(raw, e, (int64_t)llround(v));
        }
    }
    raw->up_j2 = p->uplink.j2 ? 1u : 0u;
    return ADCS_OK;
}

adcs_status_t hil_params_validate(const hil_params_t *p, const fsw_node_binding_t *b, char *err,
                                  size_t cap)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    for (size_t k = 0; k < N_DESCS; k++) {
        const double v = cfield(p, &descs[k]);
        if (!isfinite(v) || v < descs[k].lo || v > descs[k].hi) {
            snprintf(err, cap, "%s: %.9g outside [%.9g, %.9g] %s", descs[k].name, v, descs[k].lo,
                     descs[k].hi, descs[k].unit);
            return ADCS_E_PARAM;
        }
    }
    /* Kepler's third law between the two uplinked elements (the flight checks 1 %). */
    const double a = p->uplink.a_m, n = p->uplink.n_rad_s;
    if (fabs(n * n * a * a * a / MU_EARTH_M3_S2 - 1.0) > 0.01) {
        snprintf(err, cap, "uplink.n_rad_s: n^2 a^3 differs from mu by more than 1 %%");
        return ADCS_E_PARAM;
    }
    fsw_params_t raw;
    adcs_status_t st = hil_params_to_flight(p, &raw, err, cap);
    if (st != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    uint32_t refusal = 0u;
    if (fsw_node_params_check(b != 0 ? b : &fsw_node_binding_fixed, &raw, &refusal) != ADCS_OK) {
        /* name the first field of the refused object or record */
        const char *name = "?";
        for (size_t k = 0; k < N_DESCS; k++) {
            const uint32_t key = ((uint32_t)descs[k].index << 8) | descs[k].sub;
            const bool hit = (refusal & 0xFFu) != 0u ? key == refusal
                                                      : descs[k].index == (refusal >> 8);
            if (hit) {
                name = descs[k].name;
                break;
            }
        }
        snprintf(err, cap, "%s: the flight software refuses the set (object 0x%04X:%u)", name,
                 (unsigned)(refusal >> 8), (unsigned)(refusal & 0xFFu));
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t hil_params_set(hil_params_t *p, const char *name, const char *value, char *err,
                             size_t cap)
{
    if (p == 0 || name == 0 || value == 0) {
        return ADCS_E_NULL;
    }
    for (size_t k = 0; k < N_DESCS; k++) {
        if (strcmp(descs[k].name, name) != 0) {
            continue;
        }
        char *end = 0;
        errno = 0;
        const double v = strtod(value, &end);
        if (end == value || *end != '\0' || errno == ERANGE || !isfinite(v)) {
            snprintf(err, cap, "%s: '%s' is not a finite number", name, value);
            return ADCS_E_PARAM;
        }
        *field(p, &descs[k]) = v;
        return ADCS_OK;
    }
    if (strcmp(name, "uplink.j2") == 0 && (strcmp(value, "0") == 0 || strcmp(value, "1") == 0)) {
        p->uplink.j2 = value[0] == '1';
        return ADCS_OK;
    }
    snprintf(err, cap, "%s: no such parameter (adcs-sil --print-params lists them)", name);
    return ADCS_E_PARAM;
}

int hil_params_print(const hil_params_t *p, FILE *out)
{
    int n = 0;
    for (size_t k = 0; k < N_DESCS; k++) {
        fprintf(out, "%s %.17g %s\n", descs[k].name, cfield(p, &descs[k]), descs[k].unit);
        n++;
    }
    fprintf(out, "uplink.j2 %d\n", p->uplink.j2 ? 1 : 0);
    return n + 1;
}
