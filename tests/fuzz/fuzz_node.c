/*
 * libFuzzer target over the flight node (adcs/fsw_node.h): whatever the bus delivers (SDO
 * requests, NMT commands, harness time ticks, any other frame, in any order) goes through
 * fsw_node_rx one frame at a time, the node lock-stepped on the ticks it is given. Checks what
 * must hold for any input: no crash or undefined behaviour (ASan + UBSan); every call returns
 * ADCS_OK (one frame in, room for its answers); every frame out is a valid CAN frame; at most
 * one SDO reply per request, none to a client's abort; the shadow set is always within the
 * dictionary's ranges and the active set always passes the commit's validation (nothing the
 * ground writes can make an inconsistent set fly); the active set's CRC (0x2F00:4) is always
 * the CRC of the active set, and it changes only by a commit or an NMT command; the NMT state
 * is always one of the four.
 *
 * Input: the first byte picks the number system; then records of 10 bytes, byte 0 the kind
 * (SDO request, NMT, tick, any identifier), byte 1 the DLC, bytes 2-9 the data (a tick: the
 * time step).
 *
 * FUZZ_MAX_LEN 1001 (100 records)
 * FUZZ_LONG_RUNS 1000000 (each execution steps up to 100 frames through a whole flight node:
 * about 1,400 executions a second under ASan + UBSan, so 10^6 take 12 minutes)
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static fsw_node_t node;
static fsw_params_t checked;                 /* the active set last validated */
static uint32_t checked_commits, checked_nmt; /* ... and the counters then */

static void check(const adcs_can_frame_t *out, uint32_t n_out, const adcs_can_frame_t *in,
                  bool force)
{
    uint32_t sdo_replies = 0u;
    for (uint32_t k = 0u; k < n_out; k++) {
        if (out[k].id > ADCS_CAN_ID_MAX || out[k].dlc > ADCS_CAN_DLC_MAX) {
            abort();
        }
        sdo_replies += out[k].id == SDO_TX_ID ? 1u : 0u;
    }
    if (in->id == SDO_RX_ID) {
        const bool client_abort = in->dlc == 8u && (in->data[0] >> 5) == 4u;
        if (sdo_replies > 1u || (client_abort && sdo_replies != 0u)) {
            abort();
        }
    }
    if (od_params_check(&node.shadow) != 0u) {
        abort();
    }
    if (node.nmt != FSW_NMT_BOOT && node.nmt != FSW_NMT_STOPPED &&
        node.nmt != FSW_NMT_OPERATIONAL && node.nmt != FSW_NMT_PREOP) {
        abort();
    }
    /* The active set changes only by a commit or an NMT reset (anything else is a bug), and
     * is validated again when it does (the whole check is costly). */
    const bool changed = memcmp(&node.active, &checked, sizeof(checked)) != 0;
    const bool allowed = node.cnt.commits != checked_commits || node.cnt.nmt_commands != checked_nmt;
    if (changed && !allowed) {
        abort();
    }
    if (!force && !changed) {
        return;
    }
    checked = node.active;
    checked_commits = node.cnt.commits;
    checked_nmt = node.cnt.nmt_commands;
    uint32_t refusal;
    if (fsw_node_params_check(node.cfg.binding, &node.active, &refusal) != ADCS_OK) {
        abort();
    }
    if (node.active_crc != od_crc32(0u, (const uint8_t *)&node.active, sizeof(node.active))) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u) {
        return 0;
    }
    const fsw_node_config_t cfg = {
        .clock = FSW_NODE_LOCKSTEP,
        .binding = (data[0] & 1u) ? &fsw_node_binding_float : &fsw_node_binding_fixed,
    };
    if (fsw_node_init(&node, &cfg) != ADCS_OK) {
        abort(); /* the defaults must pass */
    }
    checked = node.active;
    checked_commits = node.cnt.commits;
    checked_nmt = node.cnt.nmt_commands;
    adcs_can_frame_t none;
    memset(&none, 0, sizeof(none));
    none.id = 0x7FFu;
    check(NULL, 0u, &none, true);
    uint64_t t = 1000000u;
    for (size_t k = 1u; k + 10u <= size; k += 10u) {
        const uint8_t *r = &data[k];
        adcs_can_frame_t f;
        memset(&f, 0, sizeof(f));
        f.dlc = (uint8_t)(r[1] % (ADCS_CAN_DLC_MAX + 1u));
        memcpy(f.data, &r[2], 8u);
        switch (r[0] % 8u) {
        case 0: case 1: case 2: case 3:
            f.id = SDO_RX_ID;
            break;
        case 4:
            f.id = FSW_NODE_ID_NMT;
            break;
        case 5: {
            /* a tick, forward by up to 2^20 us (or, rarely, garbled) */
            t += (uint64_t)(r[2] | r[3] << 8 | (r[4] & 0x0Fu) << 16);
            const struct adcs_icd_harness_time_t ht = {.harness_time_t = t};
            f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
            if (r[1] != 0xFFu) {
                f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
                memset(f.data, 0, sizeof(f.data));
                (void)adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data));
            }
            break;
        }
        default:
            f.id = (uint16_t)((r[0] << 3 | r[1] >> 5) & ADCS_CAN_ID_MAX);
            break;
        }
        adcs_can_frame_t out[FSW_NODE_MIN_OUT + 8u];
        uint32_t n_out = 0u;
        if (fsw_node_rx(&node, 0u, &f, 1u, out, FSW_NODE_MIN_OUT + 8u, &n_out) != ADCS_OK) {
            abort();
        }
        check(out, n_out, &f, false);
        n_out = 0u;
        if (fsw_node_poll(&node, 0u, out, FSW_NODE_MIN_OUT + 8u, &n_out) != ADCS_OK) {
            abort();
        }
    }
    return 0;
}
