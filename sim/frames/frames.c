/* Frames: ECI (GCRS), ECEF (TIRS), LVLH, WGS84; see sim/include/sim/frames.h. */
#include "sim/frames.h"

#include <erfa.h>
#include <erfam.h>
#include <math.h>
#include <stddef.h>

#include "sim/vec3.h"

adcs_status_t sim_frames_init(sim_frames_t *fr, const sim_epoch_t *ep)
{
    if (fr == NULL || ep == NULL) {
        return ADCS_E_NULL;
    }
    fr->epoch = *ep;
    double tt1, tt2;
    sim_time_jd_tt(ep, 0, &tt1, &tt2);
    eraC2i06a(tt1, tt2, fr->c2i);
    return ADCS_OK;
}

double sim_frames_era(const sim_frames_t *fr, int64_t t_us)
{
    double d1, d2;
    sim_time_jd_utc(&fr->epoch, t_us, &d1, &d2);
    return eraEra00(d1, d2);
}

void sim_frames_ecef_from_eci(const sim_frames_t *fr, int64_t t_us, double a_ei[3][3])
{
    double era = sim_frames_era(fr, t_us);
    double c = cos(era), s = sin(era);
    /* R3(ERA) of eq. (3.35) times the held GCRS->CIRS matrix. */
    double r3[3][3] = {{c, s, 0.0}, {-s, c, 0.0}, {0.0, 0.0, 1.0}};
    sim_m3_mul(a_ei, r3, fr->c2i);
}

adcs_status_t sim_geodetic_from_ecef(const double r_e_m[3], double *lat_rad, double *lon_rad,
                                     double *h_m)
{
    if (r_e_m == NULL || lat_rad == NULL || lon_rad == NULL || h_m == NULL) {
        return ADCS_E_NULL;
    }
    double xyz[3] = {r_e_m[0], r_e_m[1], r_e_m[2]};
    if (!(sim_v3_norm(xyz) >= 1.0)) {
        return ADCS_E_RANGE; /* ERFA answers at the centre, but no latitude means anything */
    }
    if (eraGc2gd(ERFA_WGS84, xyz, lon_rad, lat_rad, h_m) != 0) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

adcs_status_t sim_ecef_from_geodetic(double r_e_m[3], double lat_rad, double lon_rad, double h_m)
{
    if (r_e_m == NULL) {
        return ADCS_E_NULL;
    }
    if (!(fabs(lat_rad) <= 0.5 * ERFA_DPI)) {
        return ADCS_E_RANGE;
    }
    if (eraGd2gc(ERFA_WGS84, lon_rad, lat_rad, h_m, r_e_m) != 0) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

adcs_status_t sim_lvlh_from_eci(double a_oi[3][3], const double r_i_m[3], const double v_i_m_s[3])
{
    if (a_oi == NULL || r_i_m == NULL || v_i_m_s == NULL) {
        return ADCS_E_NULL;
    }
    double h[3];
    sim_v3_cross(h, r_i_m, v_i_m_s);
    double rn = sim_v3_norm(r_i_m), hn = sim_v3_norm(h);
    if (!(rn > 0.0) || !(hn > 1e-9 * rn * sim_v3_norm(v_i_m_s)) || !(hn > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    double x[3], y[3], z[3];
    sim_v3_scale(z, r_i_m, -1.0 / rn);  /* nadir */
    sim_v3_scale(y, h, -1.0 / hn);      /* negative orbit normal */
    sim_v3_cross(x, y, z);
    for (int j = 0; j < 3; j++) {
        a_oi[0][j] = x[j];
        a_oi[1][j] = y[j];
        a_oi[2][j] = z[j];
    }
    return ADCS_OK;
}
