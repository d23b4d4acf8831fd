/* Scenario files: the presets load; every kind of bad file is rejected with a message that
 * names the key, and leaves the output untouched. Run from the repository root. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "sim/plant.h"
#include "sim/run.h"
#include "sim/scenario.h"

static char base[65536];

static int setup(void **s)
{
    (void)s;
    FILE *f = fopen("sim/scenarios/cubesat-3u.scn", "rb");
    if (f == NULL) {
        fprintf(stderr, "run from the repository root\n");
        return -1;
    }
    size_t n = fread(base, 1, sizeof base - 1, f);
    fclose(f);
    base[n] = '\0';
    return 0;
}

/* base with the line starting with `key` replaced by `repl` (NULL: removed). */
static const char *edit(const char *key, const char *repl)
{
    static char out[65536];
    out[0] = '\0';
    const char *p = base;
    size_t kl = strlen(key);
    bool done = false;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p + 1) : strlen(p);
        if (!done && strncmp(p, key, kl) == 0 && (p[kl] == ' ' || p[kl] == '=')) {
            if (repl) {
                strcat(out, repl);
                strcat(out, "\n");
            }
            done = true;
        } else {
            strncat(out, p, n);
        }
        p += n;
    }
    assert_true(done);
    return out;
}

/* Parsing text fails, names `key` in the message, and leaves the output struct untouched. */
static void rejects(const char *text, const char *key)
{
    sim_scenario_t sc;
    memset(&sc, 0xA5, sizeof sc);
    sim_scenario_t copy = sc;
    char err[256] = "";
    assert_int_equal(sim_scenario_parse(&sc, text, err, sizeof err), ADCS_E_PARAM);
    if (strstr(err, key) == NULL) {
        fail_msg("message `%s` does not name %s", err, key);
    }
    assert_memory_equal(&sc, &copy, sizeof sc);
    printf("rejected: %s\n", err);
}

static void test_presets_load(void **s)
{
    (void)s;
    const char *files[] = {"sim/scenarios/cubesat-3u.scn", "sim/scenarios/orsted-boom.scn"};
    for (int i = 0; i < 2; i++) {
        sim_scenario_t sc;
        char err[256] = "";
        adcs_status_t st = sim_scenario_load(&sc, files[i], err, sizeof err);
        if (st != ADCS_OK) fail_msg("%s: %s", files[i], err);
        static sim_plant_t p;
        assert_int_equal(sim_plant_init(&p, &sc), ADCS_OK);
        assert_true(sc.torque_on[SIM_TQ_GG]);
    }
    sim_scenario_t sc;
    char err[256];
    assert_int_equal(sim_scenario_parse(&sc, base, err, sizeof err), ADCS_OK);
    assert_int_equal(sc.step_us, 100000);
    assert_int_equal(sc.control_period_us, 100000);
    assert_int_equal(sc.orbit_form, SIM_ORBIT_KEPLER);
    assert_true(fabs(sc.kepler.i_rad - 97.4 * M_PI / 180) < 1e-12);
    assert_string_equal(sc.output_path, "cubesat-3u.csv");
}

static void test_rejects_keys(void **s)
{
    (void)s;
    char buf[70000];
    snprintf(buf, sizeof buf, "%s\ncolour = blue\n", base);
    rejects(buf, "colour");                                    /* unknown key */
    rejects(edit("orbit_e", NULL), "orbit_e");                 /* missing key */
    snprintf(buf, sizeof buf, "%s\nstep_s = 0.2\n", base);
    rejects(buf, "step_s");                                    /* repeated key */
    snprintf(buf, sizeof buf, "%s\norbit_r_i_m = 7e6 0 0\n", base);
    rejects(buf, "orbit_r_i_m");                               /* key of the other orbit form */
    rejects(edit("torque_gg", "torque_gg = yes"), "torque_gg");
    rejects(edit("inertia_p_kgm2", "inertia_p_kgm2 = 1 2"), "inertia_p_kgm2");
    rejects(edit("step_s", "step_s = 0.1s"), "step_s");
    rejects(edit("epoch_utc", "epoch_utc = 2026-02-30T00:00:00Z"), "epoch_utc");
    rejects(edit("orbit", "orbit = tle"), "orbit");
    rejects(edit("field", "field = magnetic"), "field");
    rejects(edit("field_degree", "field_degree = 14"), "field_degree");
    rejects(edit("field_degree", NULL), "field_degree");
    rejects(edit("field", "field = dipole"), "field_degree"); /* degree without the IGRF */
    rejects(edit("epoch_utc", "epoch_utc = 2031-01-01T00:00:00Z"), "epoch_utc");
    rejects(edit("seed", "seed = -3"), "seed");
    rejects("just some words\n", "key = value");
}

static void test_rejects_values(void **s)
{
    (void)s;
    rejects(edit("inertia_p_kgm2", "inertia_p_kgm2 = 0.04 -0.04 0.007"), "inertia_p_kgm2");
    rejects(edit("inertia_p_kgm2", "inertia_p_kgm2 = 0.04 0.01 0.02"), "inertia_p_kgm2");
    rejects(edit("orbit_e", "orbit_e = 1.0"), "orbit_e");
    rejects(edit("orbit_e", "orbit_e = 1.5"), "orbit_e");
    rejects(edit("orbit_e", "orbit_e = 0.3"), "orbit_a_m");    /* perigee 4815 km */
    rejects(edit("orbit_a_m", "orbit_a_m = 6300000"), "orbit_a_m");
    rejects(edit("step_s", "step_s = 0"), "step_s");
    rejects(edit("duration_s", "duration_s = -5"), "duration_s");
    rejects(edit("att_q_po", "att_q_po = 1 1 0 0"), "att_q_po");
    rejects(edit("q_bp", "q_bp = 0 0 0 0"), "q_bp");
    /* State form: a hyperbolic velocity, a position inside the Earth. */
    char buf[70000];
    const char *st = edit("orbit", "orbit = state");
    snprintf(buf, sizeof buf, "%s", st);
    const char *drop[] = {"orbit_a_m", "orbit_e", "orbit_i_deg", "orbit_raan_deg",
                          "orbit_argp_deg", "orbit_nu_deg"};
    for (int i = 0; i < 6; i++) {
        char *p = strstr(buf, drop[i]);
        assert_non_null(p);
        char *nl = strchr(p, '\n');
        memmove(p, nl + 1, strlen(nl + 1) + 1);
    }
    char ok[70500], bad[70500];
    snprintf(ok, sizeof ok, "%sorbit_r_i_m = 6878137 0 0\norbit_v_i_m_s = 0 1000 7500\n", buf);
    sim_scenario_t sc;
    char err[256] = "";
    if (sim_scenario_parse(&sc, ok, err, sizeof err) != ADCS_OK) fail_msg("%s", err);
    snprintf(bad, sizeof bad, "%sorbit_r_i_m = 6878137 0 0\norbit_v_i_m_s = 0 0 11000\n", buf);
    rejects(bad, "orbit_v_i_m_s");
    snprintf(bad, sizeof bad, "%sorbit_r_i_m = 6000000 0 0\norbit_v_i_m_s = 0 0 8000\n", buf);
    rejects(bad, "orbit_r_i_m");
}

static void test_rejects_env(void **s)
{
    (void)s;
    rejects(edit("plate", "plate = 0.034 1 0 0 0.05 0 0.01 2.2 0.1"), "plate");
    rejects(edit("plate", "plate = 0.034 1 1 0 0.05 0 0.01 2.2 0.1 0.2"), "plate");
    rejects(edit("plate", "plate = 0.034 1 0 0 0.05 0 0.01 2.2 0.6 0.6"), "plate");
    rejects(edit("env_kp", "env_kp = 10"), "env_kp");
    rejects(edit("env_kp", NULL), "env_kp");
    rejects(edit("shadow", "shadow = penumbral"), "shadow");
    rejects(edit("mass_kg", "mass_kg = 0"), "mass_kg");
    rejects(edit("drag_cd", "drag_cd = 5"), "drag_cd");
    /* All environment terms off: its parameters must go too. */
    char buf[70000];
    snprintf(buf, sizeof buf, "%s", edit("orbit_drag", "orbit_drag = off"));
    const char *terms[] = {"torque_residual", "torque_aero", "torque_srp"};
    for (int i = 0; i < 3; i++) {
        char *p = strstr(buf, terms[i]);
        assert_non_null(p);
        char *on = strstr(p, "= on");
        assert_non_null(on);
        memmove(on + 5, on + 4, strlen(on + 4) + 1); /* "= on" -> "= off" */
        memcpy(on + 2, "off", 3);
    }
    rejects(buf, "env_f107_sfu");
    /* Every plate line is read. */
    sim_scenario_t sc;
    char err[256];
    assert_int_equal(sim_scenario_parse(&sc, base, err, sizeof err), ADCS_OK);
    assert_int_equal(sc.env.n_plates, 6);
    assert_true(sc.env.present);
    assert_true(fabs(sc.env.plates[5].cp_b_m[2] + 0.16) < 1e-15);
}

static void test_load_errors(void **s)
{
    (void)s;
    sim_scenario_t sc;
    char err[256];
    assert_int_equal(sim_scenario_load(&sc, "no/such/file.scn", err, sizeof err), ADCS_E_IO);
    assert_non_null(strstr(err, "no/such/file.scn"));
    assert_int_equal(sim_scenario_load(&sc, "sim/scenarios", err, sizeof err), ADCS_E_IO);
    assert_string_equal(err, "sim/scenarios: is a directory, not a scenario file");
}

/* Parsing text fails with a message that contains `what`. */
static void rejects_with(const char *text, size_t n, const char *what)
{
    sim_scenario_t sc;
    char err[256] = "";
    assert_int_equal(sim_scenario_parse_buf(&sc, text, n, err, sizeof err), ADCS_E_PARAM);
    if (strstr(err, what) == NULL) {
        fail_msg("message `%s` lacks `%s`", err, what);
    }
    printf("rejected: %s\n", err);
}

/* The limits that keep a run bounded, each naming its key (sim/scenarios/README.md "Limits"). */
static void test_limits(void **s)
{
    (void)s;
    rejects(edit("step_s", "step_s = 0.000001"), "step_s");
    rejects(edit("output_period_s", "output_period_s = 0.000001"), "output_period_s");
    rejects(edit("control_period_s", "control_period_s = 0.0005"), "control_period_s");
    /* 5677 s at 1 ms: 5.7e6 rows of up to 1 KiB, more than 2 GB */
    rejects_with(edit("output_period_s", "output_period_s = 0.001"),
                 strlen(edit("output_period_s", "output_period_s = 0.001")),
                 "output_period_s: 5677001 telemetry rows of up to 1024 bytes");
    /* 23 days at 1 ms steps: 2e9 steps */
    char buf[70000];
    snprintf(buf, sizeof buf, "%s", edit("step_s", "step_s = 0.001"));
    const char *d = edit("duration_s", "duration_s = 2000000");
    (void)d;
    {
        static char b2[70000];
        snprintf(b2, sizeof b2, "%s", buf);
        char *p = strstr(b2, "duration_s");
        char *nl = strchr(p, '\n');
        char tail[70000];
        snprintf(tail, sizeof tail, "%s", nl);
        snprintf(p, sizeof b2 - (size_t)(p - b2), "duration_s = 2000000%s", tail);
        rejects_with(b2, strlen(b2), "step_s: 2000000000 dynamics steps");
    }
    rejects_with(edit("duration_s", "duration_s = 20.0000005"),
                 strlen(edit("duration_s", "duration_s = 20.0000005")),
                 "duration_s: `20.0000005` is not a whole number of microseconds");
    rejects_with(edit("duration_s", "duration_s = 9.3e15"),
                 strlen(edit("duration_s", "duration_s = 9.3e15")),
                 "duration_s: `9.3e15` s is outside [0.000001, 315576000] s");
    rejects_with(edit("att_w_po_p_rad_s", "att_w_po_p_rad_s = 1e300 0 0"),
                 strlen(edit("att_w_po_p_rad_s", "att_w_po_p_rad_s = 1e300 0 0")),
                 "att_w_po_p_rad_s: |w| = 1e+300 rad/s is more than the integrator takes");
    /* 3 rad/s at 0.1 s steps turns 0.3 rad a step (limit 0.25); 2 rad/s is taken */
    rejects(edit("att_w_po_p_rad_s", "att_w_po_p_rad_s = 0 3 0"), "att_w_po_p_rad_s");
    sim_scenario_t sc;
    char err[256] = "";
    if (sim_scenario_parse(&sc, edit("att_w_po_p_rad_s", "att_w_po_p_rad_s = 0 2 0"), err,
                           sizeof err) != ADCS_OK) {
        fail_msg("%s", err);
    }
    rejects(edit("wheel_h_b_Nms", "wheel_h_b_Nms = 0 -1 0"), "wheel_h_b_Nms");
    rejects(edit("coil_dipole_b_Am2", "coil_dipole_b_Am2 = 1e4 0 0"), "coil_dipole_b_Am2");
    rejects(edit("inertia_p_kgm2", "inertia_p_kgm2 = 2e9 2e9 2e9"), "inertia_p_kgm2");
    rejects(edit("orbit_nu_deg", "orbit_nu_deg = 1e20"), "orbit_nu_deg");
    rejects(edit("orbit_a_m", "orbit_a_m = 1e12"), "orbit_a_m");
    /* perigee 80 km: above the surface, below the atmosphere model (found by fuzz_scenario:
     * its first step failed) */
    rejects(edit("orbit_a_m", "orbit_a_m = 6464602"), "orbit_a_m: perigee altitude 80000 m");
    rejects(edit("mass_kg", "mass_kg = 1e300"), "mass_kg");
    rejects(edit("residual_dipole_b_Am2", "residual_dipole_b_Am2 = 0 0 1e300"),
            "residual_dipole_b_Am2");
    /* strict numbers: hexadecimal, infinity, trailing text */
    rejects_with(edit("orbit_e", "orbit_e = 0x0"), strlen(edit("orbit_e", "orbit_e = 0x0")),
                 "orbit_e: `0x0` is not a decimal number");
    rejects(edit("orbit_i_deg", "orbit_i_deg = inf"), "orbit_i_deg");
    rejects(edit("q_bp", "q_bp = 1 0 0 0x"), "q_bp");
    rejects(edit("q_bp", "q_bp = 1 0 0 0 0"), "q_bp");
    rejects(edit("seed", "seed = 18446744073709551616"), "seed");
}

/* Bytes that are not scenario text: a UTF-8 byte-order mark is taken, a NUL byte and an
 * over-long line are named by line. */
static void test_bytes(void **s)
{
    (void)s;
    static char buf[70000];
    sim_scenario_t sc;
    char err[256] = "";
    int n = snprintf(buf, sizeof buf, "\xEF\xBB\xBF%s", base);
    if (sim_scenario_parse_buf(&sc, buf, (size_t)n, err, sizeof err) != ADCS_OK) {
        fail_msg("with a byte-order mark: %s", err);
    }
    assert_int_equal(sc.step_us, 100000);
    /* a mark anywhere else is text */
    n = snprintf(buf, sizeof buf, "%s\xEF\xBB\xBF\n", base);
    rejects_with(buf, (size_t)n, "expected `key = value`");
    /* NUL inside line 3 */
    static const char nul[] = "# a\n# b\n#x\0y\n";
    memcpy(buf, nul, sizeof nul - 1);
    n = snprintf(buf + sizeof nul - 1, sizeof buf - sizeof nul, "%s", base) + (int)sizeof nul - 1;
    rejects_with(buf, (size_t)n, "line 3: contains a NUL byte");
    /* a line of 512 characters after the 2nd line; 511 in a comment is fine */
    n = snprintf(buf, sizeof buf, "# a\n# b\n#%0511d\n%s", 0, base);
    rejects_with(buf, (size_t)n, "line 3: longer than 511 characters");
    n = snprintf(buf, sizeof buf, "# a\n# b\n#%0510d\n%s", 0, base);
    if (sim_scenario_parse_buf(&sc, buf, (size_t)n, err, sizeof err) != ADCS_OK) {
        fail_msg("511 characters: %s", err);
    }
}

/* sim_run_check takes the first control period: the presets pass; what validation refuses it
 * refuses with the same key. */
static void test_run_check(void **s)
{
    (void)s;
    const char *files[] = {"sim/scenarios/cubesat-3u.scn", "sim/scenarios/orsted-boom.scn",
                           "sim/scenarios/ctrl-detumble-3u.scn"};
    for (int i = 0; i < 3; i++) {
        sim_scenario_t sc;
        char err[256] = "";
        assert_int_equal(sim_scenario_load(&sc, files[i], err, sizeof err), ADCS_OK);
        if (sim_run_check(&sc, err, sizeof err) != ADCS_OK) {
            fail_msg("%s: %s", files[i], err);
        }
        sc.w_po0_p_rad_s[0] = 1e300;
        assert_int_equal(sim_run_check(&sc, err, sizeof err), ADCS_E_PARAM);
        assert_non_null(strstr(err, "att_w_po_p_rad_s"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_presets_load),
        cmocka_unit_test(test_rejects_keys),
        cmocka_unit_test(test_rejects_values),
        cmocka_unit_test(test_rejects_env),
        cmocka_unit_test(test_load_errors),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_bytes),
        cmocka_unit_test(test_run_check),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
