/*
 * The shared command line of adcs-sil and adcs-plant (hil/runopts.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hil/runopts.h"
#include "sim/board_keys.h"
#include "sim/cli.h"
#include "sim/orbit.h"
#include "sim/rng.h"
#include "sim/run.h"

void hil_runopts_usage(const char *prog, bool hil)
{
    fprintf(stderr,
            "usage: %s SCENARIO [--seed N] [--orbits X | --duration-s S] [--out DIR] [--quiet]\n"
            "         [--law adcs|adcs-float|adcs-tilt|adcs-tilt-float|bdot|bdot-float|manual|none]\n"
            "         [--gain X] [--kpoint K]\n"
            "         [--mtq-max AM2] [--duty-ms MS] [--set NAME=VALUE]... [--print-params]\n"
            "         [--w-po X Y Z] [--tumble DEG_S] [--ideal-boards] [--fault SPEC]...\n"
            "         [--fault-at S] [--fault-end S] [--boards mag,mtq,asb,css]\n"
            "         [--knowledge tracker|mekf] [--css-albedo|--no-css-albedo]\n"
            "         [--css-cal measured|nominal] [--grants on|off]%s\n",
            prog, hil ? "\n         [--can IF] [--link-timeout-ms N] [--real-time] [--progress-s S] [--pace X]\n"
                  "         [--node-wait-s S] [--sdo-optional]" : "");
}

/* Seconds of simulated time a run may ask for (the scenario's own limit, sim/scenario.h). */
#define MAX_RUN_S (10.0 * 365.25 * 86400.0)

int hil_runopts_parse(hil_runopts_t *o, int argc, char **argv, const char *prog, bool hil)
{
    memset(o, 0, sizeof(*o));
    o->out_dir = hil ? "plant-out" : "sil-out";
    o->law = "adcs";
    o->knowledge = "tracker";
    o->orbits = o->duration_s = o->tumble_deg_s = -1.0;
    o->fault_at_s = o->fault_end_s = -1.0;
    o->gain = 1.0;
    o->mtq_max = 0.2;
    o->can = "vcan0";
    o->link_timeout_ms = 2000u;
    o->progress_s = 60.0;
    o->node_wait_s = 5.0;
    o->boards = HIL_BOARDS_ALL;
    char err[300];
    adcs_status_t st = ADCS_OK;
    for (int a = 1; a < argc && st == ADCS_OK; a++) {
        const char *s = argv[a];
        const char *v = 0;
        uint64_t u = 0u;
        int64_t us = 0;
        /* options that take a value read it here; a missing one is an error naming the option */
#define VALUE() (v = sim_cli_value(argc, argv, &a, err, sizeof err), v != 0)
        if (strcmp(s, "--seed") == 0) {
            st = VALUE() ? sim_cli_u64(&o->seed, s, v, 0u, UINT64_MAX, err, sizeof err) : ADCS_E_PARAM;
            o->have_seed = true;
        } else if (strcmp(s, "--orbits") == 0) {
            st = VALUE() ? sim_cli_double(&o->orbits, s, v, 1e-6, 1000.0, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--duration-s") == 0) {
            st = VALUE() ? sim_cli_duration_us(&us, s, v, 1, (int64_t)(MAX_RUN_S * 1e6), err, sizeof err)
                         : ADCS_E_PARAM;
            o->duration_s = (double)us * 1e-6;
        } else if (strcmp(s, "--out") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            o->out_dir = v;
        } else if (strcmp(s, "--law") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            o->law = v;
        } else if (strcmp(s, "--gain") == 0) {
            st = VALUE() ? sim_cli_double(&o->gain, s, v, 1e-6, 100.0, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--kpoint") == 0) {
            st = VALUE() ? sim_cli_double(&o->kpoint, s, v, 0.0, 7.9, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--mtq-max") == 0) {
            st = VALUE() ? sim_cli_double(&o->mtq_max, s, v, 1e-6, 16.0, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--duty-ms") == 0) {
            st = VALUE() ? sim_cli_u64(&u, s, v, 0u, 250u, err, sizeof err) : ADCS_E_PARAM;
            o->duty_ms = (uint32_t)u;
        } else if (strcmp(s, "--set") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            if (st == ADCS_OK && o->n_sets >= HIL_RUNOPTS_MAX_SETS) {
                sim_cli_errf(err, sizeof err, "--set: at most %d", HIL_RUNOPTS_MAX_SETS);
                st = ADCS_E_PARAM;
            } else if (st == ADCS_OK) {
                o->sets[o->n_sets++] = v;
            }
        } else if (strcmp(s, "--print-params") == 0) {
            o->print_params = true;
        } else if (strcmp(s, "--fault") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            if (st == ADCS_OK && o->n_faults >= HIL_MAX_FAULTS) {
                sim_cli_errf(err, sizeof err, "--fault: at most %d", HIL_MAX_FAULTS);
                st = ADCS_E_PARAM;
            } else if (st == ADCS_OK) {
                o->faults[o->n_faults++] = v;
            }
        } else if (strcmp(s, "--fault-at") == 0 || strcmp(s, "--fault-end") == 0) {
            st = VALUE() ? sim_cli_duration_us(&us, s, v, 0, (int64_t)(MAX_RUN_S * 1e6), err, sizeof err)
                         : ADCS_E_PARAM;
            *(strcmp(s, "--fault-at") == 0 ? &o->fault_at_s : &o->fault_end_s) = (double)us * 1e-6;
        } else if (strcmp(s, "--w-po") == 0) {
            for (int i = 0; i < 3 && st == ADCS_OK; i++) {
                st = VALUE() ? sim_cli_double(&o->w_po[i], s, v, -10.0, 10.0, err, sizeof err) : ADCS_E_PARAM;
            }
            o->have_w_po = true;
        } else if (strcmp(s, "--tumble") == 0) {
            st = VALUE() ? sim_cli_double(&o->tumble_deg_s, s, v, 0.0, 360.0, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--ideal-boards") == 0) {
            o->ideal = true;
        } else if (strcmp(s, "--knowledge") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            if (st == ADCS_OK && strcmp(v, "tracker") != 0 && strcmp(v, "mekf") != 0) {
                sim_cli_errf(err, sizeof err, "--knowledge %s: not tracker or mekf", v);
                st = ADCS_E_PARAM;
            }
            o->knowledge = v;
        } else if (strcmp(s, "--css-albedo") == 0) {
            o->css_albedo = true;
            o->no_css_albedo = false;
        } else if (strcmp(s, "--no-css-albedo") == 0) {
            o->no_css_albedo = true;
            o->css_albedo = false;
        } else if (strcmp(s, "--css-cal") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            if (st == ADCS_OK && strcmp(v, "measured") != 0 && strcmp(v, "nominal") != 0) {
                sim_cli_errf(err, sizeof err, "--css-cal %s: not measured or nominal", v);
                st = ADCS_E_PARAM;
            }
            o->css_nominal = st == ADCS_OK && strcmp(v, "nominal") == 0;
        } else if (strcmp(s, "--quiet") == 0) {
            o->quiet = true;
        } else if (strcmp(s, "--grants") == 0) {
            /* lock-step time grants (default on), or the two-tick barrier */
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            if (st == ADCS_OK && strcmp(v, "on") != 0 && strcmp(v, "off") != 0) {
                sim_cli_errf(err, sizeof err, "--grants %s: not on or off", v);
                st = ADCS_E_PARAM;
            }
            o->no_grants = st == ADCS_OK && strcmp(v, "off") == 0;
        } else if (hil && strcmp(s, "--can") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            o->can = v;
        } else if (hil && strcmp(s, "--link-timeout-ms") == 0) {
            st = VALUE() ? sim_cli_u64(&u, s, v, 1u, 60000u, err, sizeof err) : ADCS_E_PARAM;
            o->link_timeout_ms = (uint32_t)u;
        } else if (hil && strcmp(s, "--real-time") == 0) {
            o->real_time = true;
        } else if (hil && strcmp(s, "--progress-s") == 0) {
            st = VALUE() ? sim_cli_double(&o->progress_s, s, v, 0.0, 1e6, err, sizeof err) : ADCS_E_PARAM;
        } else if (strcmp(s, "--boards") == 0) {
            st = VALUE() ? ADCS_OK : ADCS_E_PARAM;
            o->boards = 0u;
            char list[64];
            snprintf(list, sizeof list, "%s", st == ADCS_OK ? v : "");
            for (char *tok = strtok(list, ","); st == ADCS_OK && tok != 0; tok = strtok(0, ",")) {
                static const char *const names[] = {"mag", "mtq", "asb", "css"};
                size_t idx = 0u;
                st = sim_cli_choice(&idx, s, tok, names, 4u, err, sizeof err);
                o->boards |= 1u << idx;
            }
            if (st == ADCS_OK && o->boards == 0u) {
                sim_cli_errf(err, sizeof err, "--boards: name one or more of mag, mtq, asb, css");
                st = ADCS_E_PARAM;
            }
        } else if (hil && strcmp(s, "--node-wait-s") == 0) {
            st = VALUE() ? sim_cli_double(&o->node_wait_s, s, v, 0.1, 600.0, err, sizeof err) : ADCS_E_PARAM;
        } else if (hil && strcmp(s, "--sdo-optional") == 0) {
            o->sdo_optional = true;
        } else if (hil && strcmp(s, "--pace") == 0) {
            st = VALUE() ? sim_cli_double(&o->pace, s, v, 0.0, 1e6, err, sizeof err) : ADCS_E_PARAM;
        } else if ((s[0] != '-' || s[1] == '\0') && o->scn == 0) {
            o->scn = s;
        } else {
            st = sim_cli_unknown(s, err, sizeof err);
        }
#undef VALUE
    }
    if (st != ADCS_OK) {
        fprintf(stderr, "%s: %s\n", prog, err);
        hil_runopts_usage(prog, hil);
        return 2;
    }
    if (o->scn == 0) {
        fprintf(stderr, "%s: no scenario given\n", prog);
        hil_runopts_usage(prog, hil);
        return 2;
    }
    if (o->orbits > 0.0 && o->duration_s > 0.0) {
        fprintf(stderr, "%s: --orbits and --duration-s: one or the other\n", prog);
        return 2;
    }
    return 0;
}

/* Every sensor and actuator error off but the ICD's quantisation (2 nT, 2e-5 rad/s, 2^-15
 * quaternion LSB, 8-bit PWM): the law's own behaviour, for the H check. */
static void ideal_boards(sim_mag_params_t *mp, sim_mtq_params_t *qp, sim_asb_params_t *ap,
                         sim_css_params_t *cp)
{
    /* the sun sensors: nominal boresights and gains, no noise (the 4 uA LSB stays) */
    sim_css_params_t nominal;
    sim_css_params_default(&nominal);
    for (uint32_t k = 0u; k < SIM_CSS_MAX; k++) {
        for (int i = 0; i < 3; i++) {
            cp->normal_b[k][i] = nominal.normal_b[k][i] > 0.5 ? 1.0 : (nominal.normal_b[k][i] < -0.5 ? -1.0 : 0.0);
        }
        cp->gain_uA[k] = 800.0;
    }
    cp->noise_uA = 0.0;
    for (int i = 0; i < 3; i++) {
        mp->scale[i] = 0.0;
        mp->bias_nT[i] = 0.0;
        mp->drift_nT_per_degC[i] = 0.0;
        ap->bias_rad_s[i] = 0.0;
        qp->residual_Am2[i] = 0.0;
    }
    mp->noise_density_nT = 0.0;
    mp->gm_sigma_nT = 0.0;
    ap->st_sigma_rad = 0.0;
    ap->st_outage_prob = 0.0;
    ap->arw_rad_sqrt_s = 0.0;
    ap->bias_sigma_rad_s = 0.0;
}

/* The sun sensor calibration the ground uploads (dictionary 0x2830): the board's boresights
 * and gains as measured before flight, to 0.1 deg per axis (each boresight turned by a small
 * random rotation) and 0.5 % (1 sigma), drawn once for the board as its misalignments are
 * (the same in every run, whatever the run's seed); or (--css-cal nominal) the nominal layout
 * of the dictionary, the board's 0.5-1 deg misalignments and 2 % gain errors unknown. */
#define CSS_CAL_SIGMA_RAD (0.1 * M_PI / 180.0)
#define CSS_CAL_GAIN_SIGMA 0.005
static void css_calibration(hil_params_t *p, const sim_css_params_t *cp)
{
    sim_rng_t r;
    sim_rng_seed(&r, 0u, 0x63616cu);
    p->css_n = (double)cp->n_sensors;
    for (uint32_t k = 0u; k < SIM_CSS_MAX; k++) {
        const double *n = cp->normal_b[k];
        const double e[3] = {CSS_CAL_SIGMA_RAD * sim_rng_normal(&r), CSS_CAL_SIGMA_RAD * sim_rng_normal(&r),
                             CSS_CAL_SIGMA_RAD * sim_rng_normal(&r)};
        /* n + e x n, renormalised: a rotation by |e| (small angle) */
        double m[3] = {n[0] + e[1] * n[2] - e[2] * n[1], n[1] + e[2] * n[0] - e[0] * n[2],
                       n[2] + e[0] * n[1] - e[1] * n[0]};
        const double nm = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        for (int i = 0; i < 3; i++) {
            p->css_normal_b[k][i] = m[i] / nm;
        }
        p->css_gain_uA[k] = round(cp->gain_uA[k] * (1.0 + CSS_CAL_GAIN_SIGMA * sim_rng_normal(&r)));
    }
    p->css_dark_uA = round(cp->dark_uA);
}

/* A random tumble from the seed: attitude uniform on SO(3) (normalised 4-D Gaussian), rate
 * direction uniform, magnitude uniform in [0, tumble] deg/s. */
static void tumble(sim_scenario_t *sc, double tumble_deg_s)
{
    sim_rng_t r;
    sim_rng_seed(&r, sc->seed, 0x7475u);
    double q[4], nq = 0.0, w[3], nw = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = sim_rng_normal(&r);
        nq += q[i] * q[i];
    }
    for (int i = 0; i < 3; i++) {
        w[i] = sim_rng_normal(&r);
        nw += w[i] * w[i];
    }
    const double mag = sim_rng_uniform(&r) * tumble_deg_s * M_PI / 180.0;
    for (int i = 0; i < 4; i++) {
        sc->q_po0[i] = q[i] / sqrt(nq);
    }
    for (int i = 0; i < 3; i++) {
        sc->w_po0_p_rad_s[i] = w[i] / sqrt(nw) * mag;
    }
}

int hil_runopts_config(const hil_runopts_t *o, hil_harness_config_t *hc, hil_params_t *p,
                       const fsw_node_binding_t **binding, char *err, size_t cap)
{
    memset(hc, 0, sizeof(*hc));
    hil_params_opts_t po;
    hil_params_opts_default(&po);
    *binding = &fsw_node_binding_fixed;
    if (strcmp(o->law, "adcs") == 0 || strcmp(o->law, "adcs-float") == 0) {
        po.law = FSW_NODE_LAW_ADCS;
    } else if (strcmp(o->law, "adcs-tilt") == 0 || strcmp(o->law, "adcs-tilt-float") == 0) {
        po.law = FSW_NODE_LAW_ADCS; /* with the tilt hold in POINTING (0x2210:1) */
        po.tilt_on = 1.0;
    } else if (strcmp(o->law, "bdot") == 0 || strcmp(o->law, "bdot-float") == 0) {
        po.law = FSW_NODE_LAW_BDOT;
    } else if (strcmp(o->law, "none") == 0) {
        po.law = FSW_NODE_LAW_NONE;
    } else if (strcmp(o->law, "manual") == 0) {
        po.law = FSW_NODE_LAW_MANUAL;
    } else {
        snprintf(err, cap, "--law %s: not adcs, adcs-float, adcs-tilt, adcs-tilt-float, bdot, bdot-float, manual or none", o->law);
        return 2;
    }
    if (strstr(o->law, "-float") != 0) {
        *binding = &fsw_node_binding_float;
    }
    if (!(o->mtq_max > 0.0 && o->mtq_max <= 16.0) || o->duty_ms > 250u) {
        snprintf(err, cap, "--mtq-max must be in (0, 16] A m^2, --duty-ms in 0..250");
        return 2;
    }
    po.bdot_gain = o->gain;
    po.point_k = o->kpoint;
    po.m_max_Am2 = fmin(o->mtq_max, 0.192 * o->mtq_max / 0.2);
    po.pulse_s = (double)o->duty_ms * 1e-3;
    po.know_src = strcmp(o->knowledge, "mekf") == 0 ? 1.0 : 0.0;

    sim_scenario_t *sc = &hc->sc;
    char serr[200];
    if (sim_scenario_load(sc, o->scn, serr, sizeof(serr)) != ADCS_OK) {
        snprintf(err, cap, "%s: %s", o->scn, serr);
        return 1;
    }
    if (o->have_seed) {
        sc->seed = o->seed;
    }
    if (o->have_w_po) {
        memcpy(sc->w_po0_p_rad_s, o->w_po, sizeof(o->w_po));
    }
    if (o->tumble_deg_s > 0.0) {
        tumble(sc, o->tumble_deg_s);
    }
    if (hil_params_build(p, sc, &po, err, cap) != ADCS_OK) {
        return 1;
    }
    /* the boards (the sun sensors' calibration goes into the parameters, before --set) */
    sim_mag_params_default(&hc->mag);
    sim_mtq_params_default(&hc->mtq);
    sim_asb_params_default(&hc->asb);
    sim_css_params_default(&hc->css);
    /* the albedo: the scenario's key, unless a flag decides */
    hc->css.albedo = (sc->css_albedo != SIM_CSS_ALBEDO_OFF || o->css_albedo) && !o->no_css_albedo;
    hc->css.albedo_map = sc->css_albedo == SIM_CSS_ALBEDO_CERES || o->css_albedo;
    if (sim_scenario_apply_boards(sc, &hc->mag, &hc->mtq, &hc->asb, serr, sizeof(serr)) != ADCS_OK) {
        snprintf(err, cap, "%s: %s", o->scn, serr);
        return 1;
    }
    if (o->ideal) {
        ideal_boards(&hc->mag, &hc->mtq, &hc->asb, &hc->css);
        /* noise-free boards repeat an axis exactly whenever it holds still: fault management's
         * stuck tests (fsw/fdir/README.md) judge exactly that, so they are off (a --set below may
         * turn them on again) */
        if (hil_params_set(p, "fdir.stuck_n", "0", err, cap) != ADCS_OK) {
            return 1;
        }
    }
    if (!o->css_nominal) {
        css_calibration(p, &hc->css);
    }
    /* the scenario's dispersion of the photodiodes after the calibration is taken: the flight
     * flies the board's calibration, not the dispersed photodiodes (--ideal-boards: none) */
    if (!o->ideal && sim_scenario_apply_css(sc, &hc->css, serr, sizeof(serr)) != ADCS_OK) {
        snprintf(err, cap, "%s: %s", o->scn, serr);
        return 1;
    }
    for (int i = 0; i < o->n_sets; i++) {
        char name[64];
        const char *eq = strchr(o->sets[i], '=');
        if (eq == 0 || (size_t)(eq - o->sets[i]) >= sizeof(name)) {
            snprintf(err, cap, "--set %s: expected NAME=VALUE", o->sets[i]);
            return 2;
        }
        memcpy(name, o->sets[i], (size_t)(eq - o->sets[i]));
        name[eq - o->sets[i]] = '\0';
        if (hil_params_set(p, name, eq + 1, err, cap) != ADCS_OK) {
            return 2;
        }
    }
    if (o->print_params) {
        return 0;
    }
    if (hil_params_validate(p, *binding, err, cap) != ADCS_OK ||
        hil_params_to_flight(p, &hc->flight, err, cap) != ADCS_OK) {
        return 1;
    }
    for (int i = 0; i < o->n_faults; i++) {
        char spec[64];
        const char *name = strcmp(o->faults[i], "coil-dead-x") == 0 ? "coil-dead:0" : o->faults[i];
        if (o->fault_at_s >= 0.0 && strchr(name, '@') == 0) {
            if (o->fault_end_s > o->fault_at_s) {
                snprintf(spec, sizeof(spec), "%s@%.6f-%.6f", name, o->fault_at_s, o->fault_end_s);
            } else {
                snprintf(spec, sizeof(spec), "%s@%.6f-", name, o->fault_at_s);
            }
        } else {
            snprintf(spec, sizeof(spec), "%s", name);
        }
        if (hil_fault_parse(&hc->faults[hc->n_faults], spec, err, cap) != ADCS_OK) {
            return 2;
        }
        hc->n_faults++;
    }
    double dur = (double)sc->duration_us * 1e-6;
    if (o->duration_s > 0.0) {
        dur = o->duration_s;
    } else if (o->orbits > 0.0) {
        const double a = sc->kepler.a_m > 0.0 ? sc->kepler.a_m : 6878137.0;
        dur = sim_orbit_period_s(o->orbits, a, SIM_MU_EARTH_M3_S2);
    }
    /* the run as asked for goes through the scenario's own limits, and its first control
     * period is taken once before anything is written (sim/run.h) */
    sc->duration_us = (int64_t)llround(dur * 1e6);
    char serr2[200];
    if (sim_run_check(sc, serr2, sizeof(serr2)) != ADCS_OK) {
        snprintf(err, cap, "%s: %s", o->scn, serr2);
        return 1;
    }
    hc->n_cycles = (uint32_t)(sc->duration_us / sc->control_period_us);
    for (int i = 0; i < 3; i++) {
        hc->mtq.na_m2[i] *= o->mtq_max / 0.2; /* a larger torquer: more turns x area, same drive */
    }
    hc->mtq.m_max_Am2 = o->mtq_max;
    hc->out_every = sc->output_period_us > 0 ? (uint32_t)(sc->output_period_us / sc->control_period_us) : 1u;
    if (hc->out_every == 0u) {
        hc->out_every = 1u;
    }
    hc->ifname = o->can != 0 ? o->can : "vcan0";
    hc->boards = o->boards;
    hc->sdo_optional = o->sdo_optional;
    hc->no_grants = o->no_grants;
    return 0;
}
