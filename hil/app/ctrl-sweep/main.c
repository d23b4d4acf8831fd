/*
 * adcs-ctrl-sweep: closed-loop campaigns of the control laws around the plant (hil/ctrlloop.h;
 * the magnetometer is a STAND-IN: truth field + noise). Prints Markdown tables.
 *
 *   adcs-ctrl-sweep detumble   1U and 3U, 10 deg/s about each axis, float and fixed
 *   adcs-ctrl-sweep gain       gain 0.1x .. 30x Avanzini-Giulietti, both presets
 *   adcs-ctrl-sweep duty       actuation duty cycle 0.2 .. 0.95, both presets
 *   adcs-ctrl-sweep pointing   energy-based pointing, H step by step, float and fixed
 *   adcs-ctrl-sweep pointgain  energy-based pointing gain, 3U, 6 orbits, 5 seeds
 *   adcs-ctrl-sweep mission    SAFE -> DETUMBLE -> POINTING from random tumbles, 50 seeds
 * An unknown table is named (exit 2); a write error on stdout is exit 1.
 */
#include <stdio.h>
#include <string.h>

#include "hil/ctrlloop.h"
#include "sim/cli.h"

static const char *pname(ctrlloop_preset_t p)
{
    return p == CTRLLOOP_1U ? "1U" : "3U";
}

static int detumble_table(void)
{
    printf("| preset | axis | build | A-G gain [N m s] | below %s at [s] | [orbits] | |W| end [deg/s] | saturated steps |\n",
           "thresh");
    printf("|---|---|---|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        for (int axis = 0; axis < 3; axis++) {
            for (int num = 0; num < 2; num++) {
                ctrlloop_detumble_cfg_t c;
                ctrlloop_detumble_defaults(&c, (ctrlloop_preset_t)p);
                c.axis = axis;
                c.num = (ctrlloop_num_t)num;
                c.duration_s = (p == 0) ? 0.5 * 5677.0 : 6.0 * 5677.0;
                ctrlloop_detumble_result_t r;
                adcs_status_t st = ctrlloop_detumble(&c, &r);
                if (st != ADCS_OK) {
                    fprintf(stderr, "detumble failed: %d\n", (int)st);
                    return 1;
                }
                printf("| %s (< %.1f deg/s) | %c | %s | %.3g | %.0f | %.3f | %.3f | %u of %u |\n",
                       pname(c.preset), c.thresh_deg_s, "xyz"[axis], num ? "fixed" : "float",
                       r.k_ag_Nms, r.t_below_s, r.t_below_s / r.orbit_period_s, r.w_end_deg_s,
                       r.saturated_steps, r.steps);
                fflush(stdout);
            }
        }
    }
    return 0;
}

static int gain_table(void)
{
    static const double scale[] = {0.1, 0.3, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0};
    printf("| preset | gain x A-G | k [N m s] | time below threshold [s], mean of x/y/z | worst axis [s] |\n");
    printf("|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        for (unsigned g = 0; g < sizeof scale / sizeof scale[0]; g++) {
            double sum = 0.0, worst = 0.0, k = 0.0;
            int never = 0;
            for (int axis = 0; axis < 3; axis++) {
                ctrlloop_detumble_cfg_t c;
                ctrlloop_detumble_defaults(&c, (ctrlloop_preset_t)p);
                c.axis = axis;
                c.gain_scale = scale[g];
                c.duration_s = (p == 0) ? 2.0 * 5677.0 : 8.0 * 5677.0;
                ctrlloop_detumble_result_t r;
                if (ctrlloop_detumble(&c, &r) != ADCS_OK) {
                    return 1;
                }
                k = r.k_ag_Nms * scale[g];
                if (r.t_below_s < 0) {
                    never++;
                } else {
                    sum += r.t_below_s;
                    worst = worst > r.t_below_s ? worst : r.t_below_s;
                }
            }
            if (never) {
                printf("| %s | %.1f | %.3g | not below in %d of 3 runs | - |\n", pname((ctrlloop_preset_t)p), scale[g], k, never);
            } else {
                printf("| %s | %.1f | %.3g | %.0f | %.0f |\n", pname((ctrlloop_preset_t)p), scale[g], k, sum / 3.0, worst);
            }
            fflush(stdout);
        }
    }
    return 0;
}

static int duty_table(void)
{
    static const unsigned len_ms[] = {200, 400, 600, 800, 900, 950};
    printf("| preset | coils on per 1 s period | time below threshold [s], mean of x/y/z |\n");
    printf("|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        for (unsigned d = 0; d < sizeof len_ms / sizeof len_ms[0]; d++) {
            double sum = 0.0;
            int never = 0;
            for (int axis = 0; axis < 3; axis++) {
                ctrlloop_detumble_cfg_t c;
                ctrlloop_detumble_defaults(&c, (ctrlloop_preset_t)p);
                c.axis = axis;
                c.sched.act_start_us = 40000u;
                c.sched.act_len_us = len_ms[d] * 1000u;
                if (c.sched.act_start_us + c.sched.act_len_us > c.sched.period_us) {
                    c.sched.act_len_us = c.sched.period_us - c.sched.act_start_us;
                }
                c.duration_s = (p == 0) ? 2.0 * 5677.0 : 8.0 * 5677.0;
                ctrlloop_detumble_result_t r;
                if (ctrlloop_detumble(&c, &r) != ADCS_OK) {
                    return 1;
                }
                if (r.t_below_s < 0) {
                    never++;
                } else {
                    sum += r.t_below_s;
                }
            }
            if (never) {
                printf("| %s | %u ms | not below in %d of 3 runs |\n", pname((ctrlloop_preset_t)p), len_ms[d], never);
            } else {
                printf("| %s | %u ms | %.0f |\n", pname((ctrlloop_preset_t)p), len_ms[d], sum / 3.0);
            }
            fflush(stdout);
        }
    }
    return 0;
}

static int pointing_table(void)
{
    printf("| preset | build | seed | H0 [J] | H after 2 orbits [J] | steps with H rising | largest rise [J] | largest rise / H0 | onboard H error [J] | tilt end [deg] |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        for (int num = 0; num < 2; num++) {
            for (uint64_t seed = 1; seed <= 3; seed++) {
                ctrlloop_pointing_cfg_t c;
                ctrlloop_pointing_defaults(&c, (ctrlloop_preset_t)p);
                c.num = (ctrlloop_num_t)num;
                c.seed = seed;
                ctrlloop_pointing_result_t r;
                adcs_status_t st = ctrlloop_pointing(&c, &r);
                if (st != ADCS_OK) {
                    fprintf(stderr, "pointing failed: %d\n", (int)st);
                    return 1;
                }
                printf("| %s | %s | %llu | %.3g | %.3g | %u of %u | %.2g | %.2g | %.2g | %.1f |\n",
                       pname(c.preset), num ? "fixed" : "float", (unsigned long long)seed, r.h0_J,
                       r.h_end_J, r.rises, r.steps, r.max_rise_J, r.max_rise_J / r.h0_J,
                       r.h_onboard_max_err_J, r.tilt_end_deg);
                fflush(stdout);
            }
        }
    }
    return 0;
}

static int pointgain_table(void)
{
    static const double k[] = {2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2};
    printf("| preset | k [A m^2/(rad/s nT)] | H(6 orbits)/H0, median of 5 | tilt to the nearest vertical at 6 orbits: median / worst [deg] | upright of 5 |\n");
    printf("|---|---|---|---|---|\n");
    for (unsigned g = 0; g < sizeof k / sizeof k[0]; g++) {
        double hr[5], tl[5];
        int up = 0;
        for (int seed = 0; seed < 5; seed++) {
            ctrlloop_pointing_cfg_t c;
            ctrlloop_pointing_defaults(&c, CTRLLOOP_3U);
            c.k_Am2_per_radsnT = k[g];
            c.seed = (uint64_t)seed + 1u;
            c.duration_s = 6.0 * 5677.0;
            c.dyn_step_s = 1.0;
            ctrlloop_pointing_result_t r;
            if (ctrlloop_pointing(&c, &r) != ADCS_OK) {
                return 1;
            }
            hr[seed] = r.h_end_J / r.h0_J;
            tl[seed] = r.tilt_end_deg < 90.0 ? r.tilt_end_deg : 180.0 - r.tilt_end_deg;
            up += r.tilt_end_deg < 90.0;
        }
        for (int i = 1; i < 5; i++) {
            for (int j = i; j > 0 && hr[j - 1] > hr[j]; j--) {
                double t = hr[j]; hr[j] = hr[j - 1]; hr[j - 1] = t;
            }
            for (int j = i; j > 0 && tl[j - 1] > tl[j]; j--) {
                double t = tl[j]; tl[j] = tl[j - 1]; tl[j - 1] = t;
            }
        }
        printf("| 3U | %.1e | %.3g | %.1f / %.1f | %d |\n", k[g], hr[2], tl[2], tl[4], up);
        fflush(stdout);
    }
    return 0;
}

static int mission_table(void)
{
    printf("| preset | build | seeds | POINTING within 1 orbit | within 2 | within 3 | in POINTING at 3 orbits | median time to POINTING [s] | tilt to the nearest vertical at 3 orbits: median / worst [deg] | upright |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        for (int num = 0; num < 2; num++) {
            enum { N = 50 };
            double tp[N], tilt[N];
            int within[3] = {0, 0, 0}, at_end = 0, np = 0, up = 0;
            double period = 5677.0;
            for (int seed = 0; seed < N; seed++) {
                ctrlloop_mission_cfg_t c;
                ctrlloop_mission_defaults(&c, (ctrlloop_preset_t)p);
                c.num = (ctrlloop_num_t)num;
                c.seed = (uint64_t)seed + 1u;
                ctrlloop_mission_result_t r;
                adcs_status_t st = ctrlloop_mission(&c, &r);
                if (st != ADCS_OK) {
                    fprintf(stderr, "mission failed: %d\n", (int)st);
                    return 1;
                }
                period = r.orbit_period_s;
                for (int o = 0; o < 3; o++) {
                    within[o] += (r.t_pointing_s >= 0.0 && r.t_pointing_s <= (o + 1) * period);
                }
                if (r.mode_end == 2) {
                    tilt[at_end++] = r.tilt_end_deg < 90.0 ? r.tilt_end_deg : 180.0 - r.tilt_end_deg;
                    up += r.tilt_end_deg < 90.0;
                }
                if (r.t_pointing_s >= 0.0) {
                    tp[np++] = r.t_pointing_s;
                }
            }
            /* insertion sorts, N = 50 */
            for (int i = 1; i < np; i++) {
                for (int j = i; j > 0 && tp[j - 1] > tp[j]; j--) {
                    double t = tp[j]; tp[j] = tp[j - 1]; tp[j - 1] = t;
                }
            }
            for (int i = 1; i < at_end; i++) {
                for (int j = i; j > 0 && tilt[j - 1] > tilt[j]; j--) {
                    double t = tilt[j]; tilt[j] = tilt[j - 1]; tilt[j - 1] = t;
                }
            }
            printf("| %s | %s | %d | %d/%d | %d/%d | %d/%d | %d/%d | %.0f | %.1f / %.1f | %d/%d |\n", pname((ctrlloop_preset_t)p),
                   num ? "fixed" : "float", N, within[0], N, within[1], N, within[2], N, at_end, N,
                   np ? tp[np / 2] : -1.0, at_end ? tilt[at_end / 2] : -1.0,
                   at_end ? tilt[at_end - 1] : -1.0, up, at_end);
            fflush(stdout);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const char *const tables[] = {"detumble", "gain", "duty", "pointing", "pointgain",
                                         "mission"};
    int (*const run[])(void) = {detumble_table, gain_table, duty_table, pointing_table,
                                pointgain_table, mission_table};
    char err[256];
    size_t k = 0u;
    if (argc != 2) {
        if (argc > 2) {
            (void)sim_cli_unknown(argv[2], err, sizeof err);
            fprintf(stderr, "adcs-ctrl-sweep: %s\n", err);
        }
        fprintf(stderr, "usage: adcs-ctrl-sweep detumble|gain|duty|pointing|pointgain|mission\n");
        return 2;
    }
    if (sim_cli_choice(&k, "table", argv[1], tables, 6u, err, sizeof err) != ADCS_OK) {
        fprintf(stderr, "adcs-ctrl-sweep: %s\n", err);
        return 2;
    }
    const int rc = run[k]();
    if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
        fprintf(stderr, "adcs-ctrl-sweep: write error on standard output\n");
        return 1;
    }
    return rc;
}
