/* Session epoch and tick conversions; see sim/include/sim/time.h. */
#include "sim/time.h"

#include <erfa.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

adcs_status_t sim_epoch_set(sim_epoch_t *ep, int year, int month, int day, int hour, int minute,
                            double second)
{
    if (ep == NULL) {
        return ADCS_E_NULL;
    }
    if (year < 1960 || year > 2200 || month < 1 || month > 12 || day < 1 || day > 31 ||
        hour < 0 || hour > 23 || minute < 0 || minute > 59 || !(second >= 0.0) ||
        !(second < 61.0)) {
        return ADCS_E_RANGE;
    }
    double d1, d2;
    int j = eraDtf2d("UTC", year, month, day, hour, minute, second, &d1, &d2);
    if (j < 0) {
        return ADCS_E_RANGE;
    }
    double fd = (hour + (minute + second / 60.0) / 60.0) / 24.0;
    double dat;
    if (eraDat(year, month, day, fd, &dat) < 0) {
        return ADCS_E_RANGE;
    }
    ep->year = year; ep->month = month; ep->day = day;
    ep->hour = hour; ep->minute = minute; ep->second = second;
    ep->jd_utc1 = d1;
    ep->jd_utc2 = d2;
    ep->tai_utc_s = dat;
    return ADCS_OK;
}

adcs_status_t sim_epoch_parse(sim_epoch_t *ep, const char *iso)
{
    if (ep == NULL || iso == NULL) {
        return ADCS_E_NULL;
    }
    int y, mo, d, h, mi, n = 0;
    double s;
    if (sscanf(iso, "%4d-%2d-%2dT%2d:%2d:%lf%n", &y, &mo, &d, &h, &mi, &s, &n) != 6) {
        return ADCS_E_RANGE;
    }
    const char *rest = iso + n;
    if (strcmp(rest, "") != 0 && strcmp(rest, "Z") != 0) {
        return ADCS_E_RANGE;
    }
    return sim_epoch_set(ep, y, mo, d, h, mi, s);
}

void sim_time_jd_utc(const sim_epoch_t *ep, int64_t t_us, double *jd1, double *jd2)
{
    /* Whole days and the remainder apart so that the fraction keeps its resolution. */
    int64_t day_us = 86400LL * SIM_US_PER_S;
    int64_t days = t_us / day_us;
    int64_t rem = t_us % day_us;
    *jd1 = ep->jd_utc1 + (double)days;
    *jd2 = ep->jd_utc2 + (double)rem / (double)day_us;
}

void sim_time_jd_tt(const sim_epoch_t *ep, int64_t t_us, double *jd1, double *jd2)
{
    sim_time_jd_utc(ep, t_us, jd1, jd2);
    *jd2 += (ep->tai_utc_s + 32.184) / 86400.0;
}

double sim_time_decimal_year(const sim_epoch_t *ep, int64_t t_us)
{
    double y0a, y0b, y1a, y1b, a, b;
    (void)eraCal2jd(ep->year, 1, 1, &y0a, &y0b);
    (void)eraCal2jd(ep->year + 1, 1, 1, &y1a, &y1b);
    sim_time_jd_utc(ep, t_us, &a, &b);
    double days = (a - y0a) + (b - y0b);
    double len = (y1a - y0a) + (y1b - y0b);
    /* A session may run past the end of the epoch's year: the fraction then exceeds 1, which
     * is the right decimal year for a year of the same length, to within 1/365 of a day. */
    return (double)ep->year + days / len;
}
