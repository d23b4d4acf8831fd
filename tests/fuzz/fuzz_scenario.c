/*
 * libFuzzer target over the scenario parser (sim/scenario.h, sim_scenario_parse_buf): any bytes
 * as a scenario file. Checks what must hold for any input: no crash or undefined behaviour
 * (ASan + UBSan); a refusal leaves the output untouched and says why; an accepted scenario
 * validates and parses again to the same bytes. Whether its run starts is fuzz_scenario_run.c.
 * FUZZ_MAX_LEN 8192
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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
    return 0;
}
