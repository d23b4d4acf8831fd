/*
 * libFuzzer target over the fault-spec parser (hil/fault.h): any bytes as a --fault SPEC.
 * Checks for any input: no crash or undefined behaviour; a refusal leaves the output untouched
 * and says why; an accepted fault keeps its text, has an 11-bit identifier, an argument inside
 * its kind's range and a window with T0 < T1, and its canonical text parses back to it.
 * FUZZ_MAX_LEN 96
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hil/fault.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char spec[128];
    if (size >= sizeof spec) {
        return 0;
    }
    memcpy(spec, data, size);
    spec[size] = '\0';
    hil_fault_t f;
    memset(&f, 0x5A, sizeof f);
    const hil_fault_t before = f;
    char err[256] = "";
    const adcs_status_t st = hil_fault_parse(&f, spec, err, sizeof err);
    if (st != ADCS_OK) {
        if (st != ADCS_E_PARAM || err[0] == '\0' || memcmp(&f, &before, sizeof f) != 0) {
            abort();
        }
        return 0;
    }
    if (strcmp(f.spec, spec) != 0 || f.id > 0x7FFu || f.t0_us >= f.t1_us || f.frames != 0u) {
        abort();
    }
    switch (f.kind) {
    case HIL_FAULT_DELAY:
        if (f.arg < 1u || f.arg > HIL_FAULT_DELAY_MAX_US) abort();
        break;
    case HIL_FAULT_BABBLE:
        if (f.arg < HIL_FAULT_BABBLE_MIN_US || f.arg > HIL_FAULT_BABBLE_MAX_US) abort();
        break;
    case HIL_FAULT_COIL_DEAD:
        if (f.arg > 2u) abort();
        break;
    case HIL_FAULT_BUSOFF:
        if (f.arg < 2u || f.arg > 4u) abort();
        break;
    default:
        if (f.arg != 0u) abort();
        break;
    }
    char canon[HIL_FAULT_SPEC_MAX + 32];
    hil_fault_t g;
    if (hil_fault_format(&f, canon, sizeof canon) != ADCS_OK ||
        hil_fault_parse(&g, canon, err, sizeof err) != ADCS_OK || g.kind != f.kind ||
        g.id != f.id || g.arg != f.arg || g.t0_us != f.t0_us || g.t1_us != f.t1_us) {
        abort();
    }
    return 0;
}
