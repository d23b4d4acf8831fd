/*
 * Full IGRF-14 for the plant, double precision: the recursion of fsw/igrf/README.md over the
 * generated degree-13 table of every epoch (sim/igrf/igrf_tab_double.c), the WGS84 conversions.
 */
#include <math.h>

#include "sim/igrf.h"

#define NCOEF(n) ((n) * ((n) + 2u))
#define IG(n, m) ((n) * (n) - 1u + ((m) == 0u ? 0u : 2u * (m) - 1u))
#define IRC(n, m) (((n) - 1u) * ((n) + 2u) / 2u + (m))

double sim_igrf_year_min(void)
{
    return (double)sim_igrf_tab.epoch0_yr;
}

double sim_igrf_year_max(void)
{
    return (double)(sim_igrf_tab.epoch0_yr + sim_igrf_tab.step_yr * (int)(sim_igrf_tab.n_epochs - 1u));
}

static int is_leap(int y)
{
    return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

adcs_status_t sim_igrf_decimal_year(double *t, int year, int month, int day, double sec_of_day)
{
    static const int mdays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (t == 0) {
        return ADCS_E_NULL;
    }
    if (month < 1 || month > 12 || day < 1 || !(sec_of_day >= 0.0 && sec_of_day < 86401.0)) {
        return ADCS_E_RANGE;
    }
    int dim = mdays[month - 1] + ((month == 2 && is_leap(year)) ? 1 : 0);
    if (day > dim) {
        return ADCS_E_RANGE;
    }
    int doy = day - 1;
    for (int i = 0; i < month - 1; i++) {
        doy += mdays[i] + ((i == 1 && is_leap(year)) ? 1 : 0);
    }
    double ndays = is_leap(year) ? 366.0 : 365.0;
    *t = (double)year + ((double)doy + sec_of_day / 86400.0) / ndays;
    return ADCS_OK;
}

/* Field from cos/sin of colatitude, of longitude, and a/r; as field_core in fsw/num/fixed/igrf.c. */
static void field_core(sim_igrf_field_t *b, unsigned nmax, double t, double c, double s, double cp,
                       double sp, double ratio)
{
    const sim_igrf_tab_t *tab = &sim_igrf_tab;
    double dt = t - (double)tab->epoch0_yr;
    int k = (int)floor(dt / (double)tab->step_yr);
    if (k > (int)tab->n_epochs - 2) {
        k = (int)tab->n_epochs - 2;
    }
    if (k < 0) {
        k = 0;
    }
    double w = (dt - (double)(k * tab->step_yr)) / (double)tab->step_yr;
    const double *c0 = tab->coef + (unsigned)k * NCOEF(tab->nmax);
    const double *c1 = c0 + NCOEF(tab->nmax);
    double gh[NCOEF(SIM_IGRF_NMAX)];
    for (unsigned i = 0u; i < NCOEF(nmax); i++) {
        gh[i] = c0[i] + w * (c1[i] - c0[i]);
    }

    double zn[SIM_IGRF_NMAX + 1u] = {0.0};
    double xn[SIM_IGRF_NMAX + 1u] = {0.0};
    double yn[SIM_IGRF_NMAX + 1u] = {0.0};
    double p1 = 1.0;
    double p2 = 0.0;
    for (unsigned n = 1u; n <= nmax; n++) {
        const double *kk = tab->rc + 3u * IRC(n, 0u);
        double p = kk[0] * c * p1 - kk[1] * p2;
        zn[n] += gh[IG(n, 0u)] * p;
        p2 = p1;
        p1 = p;
    }
    double cm = 1.0;
    double sm = 0.0;
    double sdiag = 1.0;
    for (unsigned m = 1u; m <= nmax; m++) {
        double cm_next = cm * cp - sm * sp;
        sm = sm * cp + cm * sp;
        cm = cm_next;
        if (m >= 2u) {
            sdiag = tab->rc[3u * IRC(m, m)] * s * sdiag;
        }
        double s_n1 = 0.0;
        double s_n2 = 0.0;
        for (unsigned n = m; n <= nmax; n++) {
            const double *kk = tab->rc + 3u * IRC(n, m);
            double snm = (n == m) ? sdiag : kk[0] * c * s_n1 - kk[1] * s_n2;
            double p = s * snm;
            double dp = (double)n * c * snm - kk[2] * s_n1;
            double g = gh[IG(n, m)];
            double h = gh[IG(n, m) + 1u];
            double a = g * cm + h * sm;
            double bb = g * sm - h * cm;
            zn[n] += a * p;
            xn[n] += a * dp;
            yn[n] += (double)m * bb * snm;
            if (m == 1u) {
                xn[n] -= gh[IG(n, 0u)] * tab->rc[3u * IRC(n, 0u) + 2u] * s * snm;
            }
            s_n2 = s_n1;
            s_n1 = snm;
        }
    }
    double rho = ratio * ratio;
    double br = 0.0;
    double bt = 0.0;
    double bp = 0.0;
    for (unsigned n = 1u; n <= nmax; n++) {
        rho *= ratio;
        br += (double)(n + 1u) * rho * zn[n];
        bt -= rho * xn[n];
        bp += rho * yn[n];
    }
    b->ned_nT[0] = -bt;
    b->ned_nT[1] = bp;
    b->ned_nT[2] = -br;
    double hz = br * s + bt * c;
    b->e_nT[0] = hz * cp - bp * sp;
    b->e_nT[1] = hz * sp + bp * cp;
    b->e_nT[2] = br * c - bt * s;
}

static adcs_status_t check_common(const sim_igrf_field_t *b, double t, unsigned nmax)
{
    if (b == 0) {
        return ADCS_E_NULL;
    }
    if (!isfinite(t)) {
        return ADCS_E_NAN;
    }
    if (nmax < 1u || nmax > SIM_IGRF_NMAX || t < sim_igrf_year_min() || t > sim_igrf_year_max()) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

adcs_status_t sim_igrf_ecef(sim_igrf_field_t *b, double t, const double r_e_m[3], unsigned nmax)
{
    if (r_e_m == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = check_common(b, t, nmax);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(r_e_m[0]) || !isfinite(r_e_m[1]) || !isfinite(r_e_m[2])) {
        return ADCS_E_NAN;
    }
    double rho = hypot(r_e_m[0], r_e_m[1]);
    double r = hypot(rho, r_e_m[2]);
    if (r < SIM_IGRF_R_MIN_M || r > SIM_IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    double cp = 1.0;
    double sp = 0.0;
    if (rho > 0.0) {
        cp = r_e_m[0] / rho;
        sp = r_e_m[1] / rho;
    }
    field_core(b, nmax, t, r_e_m[2] / r, rho / r, cp, sp, SIM_IGRF_A_M / r);
    return ADCS_OK;
}

adcs_status_t sim_igrf_sph(sim_igrf_field_t *b, double t, double r_m, double lat_rad,
                           double lon_rad, unsigned nmax)
{
    adcs_status_t st = check_common(b, t, nmax);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(r_m) || !isfinite(lat_rad) || !isfinite(lon_rad)) {
        return ADCS_E_NAN;
    }
    if (fabs(lat_rad) > M_PI / 2.0 || r_m < SIM_IGRF_R_MIN_M || r_m > SIM_IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    double s = cos(lat_rad);
    if (s < 0.0) {
        s = 0.0;
    }
    field_core(b, nmax, t, sin(lat_rad), s, cos(lon_rad), sin(lon_rad), SIM_IGRF_A_M / r_m);
    return ADCS_OK;
}

void sim_wgs84_to_ecef(double r_e_m[3], double lat_gd_rad, double lon_rad, double h_m)
{
    const double e2 = SIM_WGS84_F * (2.0 - SIM_WGS84_F);
    double sl = sin(lat_gd_rad);
    double cl = cos(lat_gd_rad);
    double nu = SIM_WGS84_A_M / sqrt(1.0 - e2 * sl * sl); /* prime-vertical radius */
    r_e_m[0] = (nu + h_m) * cl * cos(lon_rad);
    r_e_m[1] = (nu + h_m) * cl * sin(lon_rad);
    r_e_m[2] = (nu * (1.0 - e2) + h_m) * sl;
}

void sim_wgs84_to_geocentric(double *r_m, double *lat_gc_rad, double lat_gd_rad, double h_m)
{
    const double e2 = SIM_WGS84_F * (2.0 - SIM_WGS84_F);
    double sl = sin(lat_gd_rad);
    double cl = cos(lat_gd_rad);
    double nu = SIM_WGS84_A_M / sqrt(1.0 - e2 * sl * sl);
    double rho = (nu + h_m) * cl;
    double z = (nu * (1.0 - e2) + h_m) * sl;
    *r_m = hypot(rho, z);
    *lat_gc_rad = atan2(z, rho);
}

void sim_igrf_ned_gc_to_gd(double ned_nT[3], double lat_gd_rad, double lat_gc_rad)
{
    double psi = lat_gd_rad - lat_gc_rad;
    double cs = cos(psi);
    double sn = sin(psi);
    double x = ned_nT[0];
    double z = ned_nT[2];
    ned_nT[0] = x * cs + z * sn;
    ned_nT[2] = z * cs - x * sn;
}

void sim_igrf_e_to_ned(double ned[3], const double v_e[3], double c_th, double s_th, double c_ph,
                       double s_ph)
{
    /* north = -theta^ = (-c cp, -c sp, s), east = phi^ = (-sp, cp, 0), down = -r^. */
    ned[0] = -c_th * c_ph * v_e[0] - c_th * s_ph * v_e[1] + s_th * v_e[2];
    ned[1] = -s_ph * v_e[0] + c_ph * v_e[1];
    ned[2] = -s_th * c_ph * v_e[0] - s_th * s_ph * v_e[1] - c_th * v_e[2];
}

adcs_status_t sim_igrf_geodetic(sim_igrf_field_t *b, double t, double lat_gd_rad, double lon_rad,
                                double h_m, unsigned nmax)
{
    if (b == 0) {
        return ADCS_E_NULL;
    }
    if (!isfinite(lat_gd_rad) || !isfinite(lon_rad) || !isfinite(h_m)) {
        return ADCS_E_NAN;
    }
    if (fabs(lat_gd_rad) > M_PI / 2.0) {
        return ADCS_E_RANGE;
    }
    double r_m;
    double lat_gc;
    sim_wgs84_to_geocentric(&r_m, &lat_gc, lat_gd_rad, h_m);
    adcs_status_t st = sim_igrf_sph(b, t, r_m, lat_gc, lon_rad, nmax);
    if (st != ADCS_OK) {
        return st;
    }
    sim_igrf_ned_gc_to_gd(b->ned_nT, lat_gd_rad, lat_gc);
    return ADCS_OK;
}
