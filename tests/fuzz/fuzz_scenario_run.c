/*
 * libFuzzer target over the scenario parser and the plant behind it: any bytes as a scenario
 * file (sim_scenario_parse_buf), as tests/fuzz/fuzz_scenario.c, and every accepted scenario's
 * run starts: sim_run_check initialises the plant with its environment and takes the first
 * control period, so the limits of sim/scenario.h are enough for the integrator whatever the
 * numbers (this target found the perigee limit). Each accepted input costs a plant
 * initialisation (ERFA, IGRF, environment): about 1 ms, so its long run is 10^6 executions.
 * FUZZ_MAX_LEN 8192
 * FUZZ_LONG_RUNS 1000000
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim/run.h"
#include "sim/scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static sim_scenario_t sc;
    static sim_scenario_t before;
    memset(&sc, 0xA5, sizeof sc);
    before = sc;
    char err[256] = "";
    const adcs_status_t st = sim_scenario_parse_buf(&sc, (const char *)data, size, err, sizeof err);
    if (st != ADCS_OK) {
        if (st != ADCS_E_PARAM || err[0] == '\0' || memcmp(&sc, &before, sizeof sc) != 0) {
            abort(); /* a refusal says why and writes nothing */
        }
        return 0;
    }
    if (sim_scenario_validate(&sc, err, sizeof err) != ADCS_OK) {
        abort();
    }
    static sim_scenario_t again;
    if (sim_scenario_parse_buf(&again, (const char *)data, size, err, sizeof err) != ADCS_OK ||
        memcmp(&sc, &again, sizeof sc) != 0) {
        abort(); /* deterministic */
    }
    if (sim_run_check(&sc, err, sizeof err) != ADCS_OK) {
        abort(); /* an accepted scenario's run starts */
    }
    return 0;
}
