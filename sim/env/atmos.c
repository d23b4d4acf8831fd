/*
 * Jacchia 1971 thermospheric density. See sim/include/sim/env_atmos.h for the source and
 * what is modelled. Heights z in km inside this file (the model's own unit); SI at the API.
 */
#include "sim/env_atmos.h"

#include "adcs/consts.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define DEG (M_PI / 180.0)

/* J71 constants. */
#define J71_Z0_KM 90.0          /* lower boundary */
#define J71_ZX_KM 125.0         /* inflection point of T(z) */
#define J71_T0_K 183.0          /* temperature at 90 km */
#define J71_RHO90_KG_M3 3.46e-6 /* 3.46e-9 g/cm^3 at 90 km */
#define J71_M0 28.960           /* sea-level mean molecular mass [g/mol] */
#define J71_G0 9.80665          /* [m/s^2] */
#define J71_RE_KM 6356.766      /* Earth radius of the gravity law g0 / (1 + z/Re)^2 [km] */
#define J71_RGAS 8.31432        /* gas constant [J / (mol K)] (CIRA 1972) */
#define J71_NA 6.022045e23      /* Avogadro [1/mol] */

/* Mean molecular mass 90-100 km, M(z) = sum A_n (z - 90)^n [g/mol] (J71). */
static const double k_mm_poly[7] = {28.82678, -7.40066e-2, -1.19407e-2, 4.51103e-4,
                                    -8.21895e-6, 1.07561e-5, -6.97444e-7};
/* Sea-level fractions by volume and molecular masses [g/mol]: N2, O2, O, Ar, He, H. */
static const double k_q0[ENV_N_SPECIES] = {0.78110, 0.20955, 0.0, 0.0093432, 6.1471e-6, 0.0};
static const double k_mass[ENV_N_SPECIES] = {28.0134, 31.9988, 15.9994, 39.948, 4.0026, 1.00797};
/* Thermal diffusion factors alpha_i. */
static const double k_alpha[ENV_N_SPECIES] = {0.0, 0.0, 0.0, 0.0, -0.38, 0.0};

/* Inflection temperature Tx(Tinf) at 125 km [K]. */
static double j71_tx(double tinf)
{
    return 371.6678 + 0.0518806 * tinf - 294.3505 * exp(-0.00216222 * tinf);
}

/* Temperature profile T(z) [K], z [km] >= 90. */
static double j71_temp(double z, double tinf, double tx)
{
    if (z <= J71_ZX_KM) {
        /* T = Tx + (Tx - T0)/35^4 sum c_n z^n, c = {-89284375, 3542400, -52687.5, 340.5, -0.8};
         * T(90) = T0, T(125) = Tx, T'(125) = 1.9 (Tx - T0) / 35. */
        const double p = -89284375.0 + z * (3542400.0 + z * (-52687.5 + z * (340.5 + z * -0.8)));
        return tx + (tx - J71_T0_K) / 1500625.0 * p;
    }
    const double gx = 1.9 * (tx - J71_T0_K) / (J71_ZX_KM - J71_Z0_KM);
    const double dz = z - J71_ZX_KM;
    const double a = 2.0 / M_PI * (tinf - tx);
    return tx + a * atan(gx / a * dz * (1.0 + 4.5e-6 * pow(dz, 2.5)));
}

/* Gravity [m/s^2] at height z [km]. */
static double j71_g(double z)
{
    const double q = 1.0 + z / J71_RE_KM;
    return J71_G0 / (q * q);
}

static double j71_mm(double z)
{
    const double x = z - J71_Z0_KM;
    double m = 0.0;
    for (int n = 6; n >= 0; n--) {
        m = m * x + k_mm_poly[n];
    }
    return m;
}

/* Integrand of the barometric equation, M g / (R T) [1/km] (M = 1 above 100 km: multiplied by
 * each species' mass later), z [km]. */
static double j71_integrand(double z, double tinf, double tx, int mixed)
{
    const double m = mixed ? j71_mm(z) : 1.0;
    /* g [m/s^2] * 1000 m/km * M [g/mol] * 1e-3 kg/g / (R T): the two factors cancel. */
    return m * j71_g(z) / (J71_RGAS * j71_temp(z, tinf, tx));
}

/* Composite Simpson rule of the integrand over [z1, z2] with n_panels (even) panels. */
static double simpson(double z1, double z2, int n_panels, double tinf, double tx, int mixed)
{
    const double h = (z2 - z1) / n_panels;
    double s = j71_integrand(z1, tinf, tx, mixed) + j71_integrand(z2, tinf, tx, mixed);
    for (int k = 1; k < n_panels; k++) {
        s += (k % 2 ? 4.0 : 2.0) * j71_integrand(z1 + k * h, tinf, tx, mixed);
    }
    return s * h / 3.0;
}

/* Integral of g/(R T) from zl to zh [km], 100 <= zl <= zh. Simpson panels of at most 1 km up
 * to 200 km (where T(z) bends), at most 5 km above. */
static double diffusion_integral(double zl, double zh, double tinf, double tx)
{
    const double zm = fmin(fmax(200.0, zl), zh);
    double total = 0.0;
    if (zm > zl) {
        total += simpson(zl, zm, 2 * (int)ceil((zm - zl) / 2.0), tinf, tx, 0);
    }
    if (zh > zm) {
        total += simpson(zm, zh, 2 * (int)ceil((zh - zm) / 10.0), tinf, tx, 0);
    }
    return total;
}

/* Bartels' Kp -> ap table: Kp 0o, 0+, 1-, 1o, 1+, ..., 9-, 9o (thirds). */
static const double k_ap_table[28] = {0,   2,   3,   4,   5,   6,   7,   9,   12,  15,
                                      18,  22,  27,  32,  39,  48,  56,  67,  80,  94,
                                      111, 132, 154, 179, 207, 236, 300, 400};

double env_ap_from_kp(double kp)
{
    if (!(kp > 0.0)) {
        return 0.0;
    }
    /* Table index = 3 Kp: 0o (0) -> 0, 0+ (1/3) -> 1, 1- (2/3) -> 2, 1o (1) -> 3, ... */
    double x = 3.0 * kp;
    if (x >= 27.0) {
        return 400.0;
    }
    int i = (int)floor(x);
    double f = x - i;
    return k_ap_table[i] + f * (k_ap_table[i + 1] - k_ap_table[i]);
}

double env_kp_from_ap(double ap)
{
    if (!(ap > 0.0)) {
        return 0.0;
    }
    if (ap >= 400.0) {
        return 9.0;
    }
    for (int i = 0; i < 27; i++) {
        if (ap <= k_ap_table[i + 1]) {
            const double f = (ap - k_ap_table[i]) / (k_ap_table[i + 1] - k_ap_table[i]);
            return (i + f) / 3.0;
        }
    }
    return 9.0;
}

/* Static J71 number densities [m^-3] at z [km] (90..2500) for the exospheric temperature
 * tinf [K]; writes the temperature there. */
static void j71_static(double n[ENV_N_SPECIES], double *t_out, double z, double tinf)
{
    const double tx = j71_tx(tinf);

    /* Mixed region 90-100 km: barometric equation with M(z). */
    const double t90 = j71_temp(90.0, tinf, tx);
    const double t100 = j71_temp(100.0, tinf, tx);
    const double m100 = j71_mm(100.0);
    const double rho100 = J71_RHO90_KG_M3 * (m100 / j71_mm(90.0)) * (t90 / t100) *
                          exp(-simpson(90.0, 100.0, 20, tinf, tx, 1));
    /* Number densities at 100 km: N2, Ar, He keep their sea-level share of n_base =
     * rho N_A / M0; the mass lost from M0 to M(100) is O2 dissociated into O. */
    const double n_base = rho100 * J71_NA / (J71_M0 * 1e-3);
    double n100[ENV_N_SPECIES];
    for (int i = 0; i < ENV_N_SPECIES; i++) {
        n100[i] = k_q0[i] * n_base;
    }
    n100[ENV_O2] = n_base * (1.0 + k_q0[ENV_O2] - J71_M0 / m100);
    n100[ENV_O] = 2.0 * n_base * (J71_M0 / m100 - 1.0);

    const double tz = j71_temp(z, tinf, tx);
    for (int i = 0; i < ENV_N_SPECIES; i++) {
        n[i] = 0.0;
    }
    if (z <= 100.0) {
        /* Still mixed: scale the 100 km composition to the mixed density here. */
        const double rho_z = J71_RHO90_KG_M3 * (j71_mm(z) / j71_mm(90.0)) * (t90 / tz) *
                             (z > 90.0 ? exp(-simpson(90.0, z, 20, tinf, tx, 1)) : 1.0);
        for (int i = 0; i < ENV_N_SPECIES; i++) {
            n[i] = n100[i] * rho_z / rho100;
        }
    } else {
        /* One pass split at 500 km serves the heavy species (from 100 km) and hydrogen
         * (from 500 km). */
        const double i_lo = diffusion_integral(100.0, fmin(z, 500.0), tinf, tx);
        const double i_hi = z > 500.0 ? diffusion_integral(500.0, z, tinf, tx) : 0.0;
        const double integ = i_lo + i_hi;
        for (int i = 0; i < ENV_N_SPECIES; i++) {
            if (i == ENV_H) {
                continue;
            }
            n[i] = n100[i] * pow(t100 / tz, 1.0 + k_alpha[i]) * exp(-k_mass[i] * integ);
        }
        /* Hydrogen: fixed at 500 km, diffusive equilibrium up and down from there. */
        const double t500 = j71_temp(500.0, tinf, tx);
        const double lt = log10(t500);
        const double nh500 = pow(10.0, 73.13 - (39.4 - 5.5 * lt) * lt) * 1e6; /* cm^-3 -> m^-3 */
        const double integ_h = z >= 500.0 ? i_hi : -diffusion_integral(z, 500.0, tinf, tx);
        n[ENV_H] = nh500 * pow(t500 / tz, 1.0 + k_alpha[ENV_H]) * exp(-k_mass[ENV_H] * integ_h);
    }

    *t_out = tz;
}

adcs_status_t env_atmos_j71(env_atmos_out_t *out, const env_atmos_point_t *pt,
                            const env_space_weather_t *sw)
{
    if (out == NULL || pt == NULL || sw == NULL) {
        return ADCS_E_NULL;
    }
    memset(out, 0, sizeof(*out));
    if (!isfinite(pt->h_m) || !isfinite(pt->lat_rad) || !isfinite(pt->sun_hour_rad) ||
        !isfinite(pt->sun_dec_rad) || !isfinite(pt->mjd_utc) || !isfinite(sw->f107_sfu) ||
        !isfinite(sw->f107a_sfu) || !isfinite(sw->kp)) {
        return ADCS_E_NAN;
    }
    const double z = pt->h_m / 1000.0;
    if (z < 90.0 || z > 2500.0 || sw->kp < 0.0 || sw->kp > 9.0 || sw->f107_sfu < 0.0 ||
        sw->f107a_sfu < 0.0 || fabs(pt->lat_rad) > M_PI / 2.0 + 1e-9) {
        return ADCS_E_RANGE;
    }
    const double phi = pt->lat_rad;
    const double dec = pt->sun_dec_rad;

    /* Exospheric temperature. Nighttime global minimum (J71 eq. for Tc). */
    const double tc = 379.0 + 3.24 * sw->f107a_sfu + 1.3 * (sw->f107_sfu - sw->f107a_sfu);
    /* Diurnal variation. */
    const double eta = 0.5 * fabs(phi - dec);
    const double theta = 0.5 * fabs(phi + dec);
    double tau = pt->sun_hour_rad + (-37.0 * DEG) + 6.0 * DEG * sin(pt->sun_hour_rad + 43.0 * DEG);
    tau = remainder(tau, 2.0 * M_PI); /* -pi .. pi */
    const double st = pow(sin(theta), 2.2);
    const double ce = pow(cos(eta), 2.2);
    const double tl = tc * (1.0 + 0.3 * (st + (ce - st) * pow(fabs(cos(0.5 * tau)), 3.0)));
    /* Geomagnetic activity, blended between the low- and high-altitude forms. */
    const double kp = sw->kp;
    const double f_hi = 0.5 * (1.0 + tanh(0.04 * (z - 350.0)));
    const double dt_geo = f_hi * (28.0 * kp + 0.03 * exp(kp)) + (1.0 - f_hi) * (14.0 * kp + 0.02 * exp(kp));
    const double tinf = tl + dt_geo;
    double n[ENV_N_SPECIES];
    double tz;
    j71_static(n, &tz, z, tinf);

    /* Seasonal-latitudinal variation of helium (J71). */
    if (fabs(dec) > 1e-9) {
        const double eps = 23.44 * DEG;
        const double s = sin(M_PI / 4.0 - phi * dec / (2.0 * fabs(dec)));
        n[ENV_HE] *= pow(10.0, 0.65 * fabs(dec / eps) * (s * s * s - 0.35355));
    }
    double rho = 0.0;
    for (int i = 0; i < ENV_N_SPECIES; i++) {
        rho += n[i] * k_mass[i] * 1e-3 / J71_NA;
    }

    /* Density corrections (log10): geomagnetic at low altitude, semiannual, seasonal-latitudinal
     * of the lower thermosphere. Phi: tropical years since 1958 Jan 1 (MJD 36204). */
    const double dlog_geo = (1.0 - f_hi) * (0.012 * kp + 1.2e-5 * exp(kp));
    const double yrs = (pt->mjd_utc - 36204.0) / 365.2422;
    const double tau_sa = yrs + 0.09544 * (pow(0.5 + 0.5 * sin(2.0 * M_PI * yrs + 6.035), 1.65) - 0.5);
    const double f_sa = (5.876e-7 * pow(z, 2.331) + 0.06328) * exp(-0.002868 * z);
    const double g_sa = 0.02835 + 0.3817 * (1.0 + 0.4671 * sin(2.0 * M_PI * tau_sa + 4.137)) *
                                      sin(4.0 * M_PI * tau_sa + 4.259);
    const double sphi = sin(phi);
    const double dlog_lt = 0.014 * (z - 90.0) * exp(-0.0013 * (z - 90.0) * (z - 90.0)) *
                           sin(2.0 * M_PI * yrs + 1.72) * sphi * fabs(sphi);
    rho *= pow(10.0, dlog_geo + f_sa * g_sa + dlog_lt);

    out->rho_kg_m3 = rho;
    out->t_exo_K = tinf;
    out->t_K = tz;
    memcpy(out->n_m3, n, sizeof(n));
    return ADCS_OK;
}

void env_geodetic_from_xyz(double *h_m, double *lat_rad, const double r_m[3])
{
    /* WGS84, iterated on the latitude (converges to < 1e-12 rad in 5 steps in LEO). */
    const double a = ADCS_R_EARTH_M;
    const double f = 1.0 / 298.257223563;
    const double e2 = f * (2.0 - f);
    const double p = hypot(r_m[0], r_m[1]);
    double lat = atan2(r_m[2], p * (1.0 - e2));
    double h = 0.0;
    for (int k = 0; k < 8; k++) {
        const double s = sin(lat);
        const double nrad = a / sqrt(1.0 - e2 * s * s);
        h = p > 1e-3 ? p / cos(lat) - nrad : fabs(r_m[2]) - nrad * (1.0 - e2);
        lat = atan2(r_m[2], p * (1.0 - e2 * nrad / (nrad + h)));
    }
    *h_m = h;
    *lat_rad = lat;
}

adcs_status_t env_atmos_density_eci(double *rho_kg_m3, const double r_i_m[3],
                                    const double sun_i_m[3], double mjd_utc,
                                    const env_space_weather_t *sw)
{
    if (rho_kg_m3 == NULL || r_i_m == NULL || sun_i_m == NULL || sw == NULL) {
        return ADCS_E_NULL;
    }
    *rho_kg_m3 = 0.0;
    for (int k = 0; k < 3; k++) {
        if (!isfinite(r_i_m[k]) || !isfinite(sun_i_m[k])) {
            return ADCS_E_NAN;
        }
    }
    /* The ellipsoid's axis is the ECI z axis to within precession-nutation (< 0.5 deg),
     * negligible for the density's latitude dependence. */
    env_atmos_point_t pt;
    env_geodetic_from_xyz(&pt.h_m, &pt.lat_rad, r_i_m);
    pt.sun_hour_rad = atan2(r_i_m[1], r_i_m[0]) - atan2(sun_i_m[1], sun_i_m[0]);
    pt.sun_dec_rad = atan2(sun_i_m[2], hypot(sun_i_m[0], sun_i_m[1]));
    pt.mjd_utc = mjd_utc;
    env_atmos_out_t out;
    const adcs_status_t st = env_atmos_j71(&out, &pt, sw);
    if (st == ADCS_OK) {
        *rho_kg_m3 = out.rho_kg_m3;
    }
    return st;
}

adcs_status_t env_atmos_j71_static(env_atmos_out_t *out, double h_m, double t_exo_K)
{
    if (out == NULL) {
        return ADCS_E_NULL;
    }
    memset(out, 0, sizeof(*out));
    if (!isfinite(h_m) || !isfinite(t_exo_K)) {
        return ADCS_E_NAN;
    }
    const double z = h_m / 1000.0;
    if (z < 90.0 || z > 2500.0 || t_exo_K < 300.0 || t_exo_K > 3000.0) {
        return ADCS_E_RANGE;
    }
    j71_static(out->n_m3, &out->t_K, z, t_exo_K);
    for (int i = 0; i < ENV_N_SPECIES; i++) {
        out->rho_kg_m3 += out->n_m3[i] * k_mass[i] * 1e-3 / J71_NA;
    }
    out->t_exo_K = t_exo_K;
    return ADCS_OK;
}
