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

static void test_load_errors(void **s)
{
    (void)s;
    sim_scenario_t sc;
    char err[256];
    assert_int_equal(sim_scenario_load(&sc, "no/such/file.scn", err, sizeof err), ADCS_E_IO);
    assert_non_null(strstr(err, "no/such/file.scn"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_presets_load),
        cmocka_unit_test(test_rejects_keys),
        cmocka_unit_test(test_rejects_values),
        cmocka_unit_test(test_load_errors),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
