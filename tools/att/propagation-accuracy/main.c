/*
 * Propagation accuracy figures (README): constant-rate rotation and classic coning over one
 * 95-minute orbit at 10 Hz, first-order and exponential-map propagation, float, fixed and a
 * double-precision copy of the same algorithms, against the closed-form attitude. The scenarios
 * are tests/fsw/support/ref_prop.c, the ones tests/fsw/test_att.c asserts on.
 */
#include <stdio.h>

#include "../../../tests/fsw/support/ref_prop.h"

#define ARCSEC (180.0 * 3600.0 / 3.14159265358979323846)

int main(void)
{
    const char *names[2] = {"constant rate", "coning"};
    const char *rnames[2] = {"orbit rate", "10 deg/s"};
    const double rates[2] = {PROP_ORBIT_RATE, PROP_10DEG_S};
    const char *mnames[2] = {"first order", "exp map"};
    const char *nnames[3] = {"float", "fixed", "double"};
    const double dt = PROP_DT_US * 1e-6;

    printf("Propagation over %.0f s at %.0f Hz (%ld steps); error = rotation angle between the\n"
           "propagated and the closed-form attitude at the end of the span.\n"
           "Coning: cone half-angle 10 deg, cone rate as stated; mean rate over each step.\n\n",
           PROP_SPAN_S, 1.0 / dt, (long)(PROP_SPAN_S / dt + 0.5));
    printf("| motion | rate | method | numbers | error at end [arcsec] | largest error [arcsec] "
           "| norm error at end |\n");
    printf("|---|---|---|---|---:|---:|---:|\n");
    for (int c = 0; c < 2; c++) {
        for (int k = 0; k < 2; k++) {
            for (int m = 0; m < 2; m++) {
                for (int n = 0; n < 3; n++) {
                    const prop_scenario_t s = {(prop_case_t)c, rates[k], PROP_CONE_HALF_ANGLE,
                                               PROP_SPAN_S, PROP_DT_US, 0u};
                    prop_result_t r;
                    ref_prop_run(&r, &s, (prop_method_t)m, (prop_num_t)n);
                    printf("| %s | %s | %s | %s | %.4g | %.4g | %.2e |%s\n", names[c], rnames[k],
                           mnames[m], nnames[n], r.att_err_rad * ARCSEC, r.max_err_rad * ARCSEC,
                           r.norm_err, r.bad_status ? " (calls failed)" : "");
                }
            }
        }
    }
    const long steps = (long)(PROP_SPAN_S / dt + 0.5);
    printf("\nExpected first-order loss at constant rate, "
           "N * 2 (h - atan h) ~ N (|w| dt)^3 / 12:\n");
    for (int k = 0; k < 2; k++) {
        const double x = rates[k] * dt;
        printf("  %s: %.4g arcsec (%.4g deg); per step %.4g rad, (|w| dt)^3/12 = %.4g rad\n",
               rnames[k], ref_prop_first_order_loss(rates[k], dt, steps) * ARCSEC,
               ref_prop_first_order_loss(rates[k], dt, steps) * 180.0 / 3.14159265358979323846,
               ref_prop_first_order_loss(rates[k], dt, 1), x * x * x / 12.0);
    }
    printf("Expected coning drift of a constant-rate step, N/2 sin^2(a) (W dt - sin W dt):\n");
    for (int k = 0; k < 2; k++) {
        printf("  %s: %.4g arcsec\n", rnames[k],
               ref_prop_coning_drift(rates[k], PROP_CONE_HALF_ANGLE, dt, steps) * ARCSEC);
    }
    /* one run's end error is one draw of the rounding walk: the same over many axes and starts */
    printf("\nConstant rate, exp map, end error over %d runs with random axes and starts "
           "(seeds 1..%d) [arcsec]:\n\n", PROP_ENSEMBLE_TRIALS, PROP_ENSEMBLE_TRIALS);
    printf("| rate | numbers | mean | rms | largest |\n|---|---|---:|---:|---:|\n");
    for (int k = 0; k < 2; k++) {
        for (int n = 0; n < 2; n++) {
            const prop_scenario_t s = {PROP_CASE_CONSTANT, rates[k], 0.0, PROP_SPAN_S, PROP_DT_US, 0u};
            prop_stats_t st;
            ref_prop_ensemble(&st, &s, PROP_EXP, (prop_num_t)n, PROP_ENSEMBLE_TRIALS);
            printf("| %s | %s | %.3f | %.3f | %.3f |%s\n", rnames[k], nnames[n],
                   st.mean_rad * ARCSEC, st.rms_rad * ARCSEC, st.max_rad * ARCSEC,
                   st.bad_status ? " (calls failed)" : "");
        }
    }
    return 0;
}
