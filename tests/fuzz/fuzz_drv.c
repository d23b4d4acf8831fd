/*
 * libFuzzer target over the flight frame decoders, the sun sensor board's among them (and the
 * emulated boards' decoders): the
 * input is cut into frames
 * (2 bytes identifier, 1 byte DLC, 8 bytes data, 1 byte time increment) fed to the flight core
 * step (which runs every driver) and to each driver directly. Checks what must hold for any
 * input: no crash or undefined behaviour (built with ASan + UBSan), every frame counted once,
 * the core's next wake-up always ahead of the time it was given (its cycle never stalls).
 * FUZZ_MAX_LEN 1200 (100 frames)
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/drv.h"
#include "adcs/drv_css.h"
#include "adcs/fsw_core.h"
#include "sim/boards.h"

/* The emulated boards get the same frames: the plant node must survive a bad bus too. */
static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    (void)ctx;
    (void)t_us;
    *out = (sim_mag_truth_t){{2e-5, -3e-5, 1e-5}, {0.0, 0.0, 0.0}};
}

static void asb_truth(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    (void)ctx;
    (void)t_us;
    *out = (sim_asb_truth_t){{1.0, 0.0, 0.0, 0.0}, {0.01, 0.0, -0.01}};
}

static void css_truth(void *ctx, uint64_t t_us, sim_css_truth_t *out)
{
    (void)ctx;
    (void)t_us;
    *out = (sim_css_truth_t){{0.6, 0.48, 0.64}, 1.0, 0.5, {0.0, 0.0, -1.0}, 6878137.0,
                             {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
}

static adcs_status_t tx_count(void *ctx, const adcs_can_frame_t *f)
{
    if (f->id > 0x7FFu || f->dlc > 8u) {
        abort();  /* a board never sends a malformed frame */
    }
    (*(uint32_t *)ctx)++;
    return ADCS_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fsw_core_t c;
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    if (fsw_core_init(&c, &cfg) != ADCS_OK) {
        abort();
    }
    drv_mag_t mag;
    drv_mtq_t mtq;
    drv_asb_t asb;
    drv_mag_init(&mag);
    drv_mtq_init(&mtq);
    drv_asb_init(&asb);
    drv_css_t css;
    drv_css_init(&css);
    static sim_css_board_t bcss;
    static sim_mag_board_t bmag;
    static sim_mtq_board_t bmtq;
    static sim_asb_board_t basb;
    sim_mag_params_t mp;
    sim_mtq_params_t qp;
    sim_asb_params_t ap;
    sim_mag_params_default(&mp);
    sim_mtq_params_default(&qp);
    sim_asb_params_default(&ap);
    sim_css_params_t cp;
    sim_css_params_default(&cp);
    cp.albedo = true;
    uint32_t board_tx = 0;
    const sim_tx_t tx = {tx_count, &board_tx};
    if (sim_mag_init(&bmag, &mp, 1u, mag_truth, 0, tx) != ADCS_OK ||
        sim_mtq_init(&bmtq, &qp, tx) != ADCS_OK ||
        sim_asb_init(&basb, &ap, 1u, asb_truth, 0, tx) != ADCS_OK ||
        sim_css_init(&bcss, &cp, 1u, css_truth, 0, tx) != ADCS_OK) {
        abort();
    }
    uint64_t t = 0;
    adcs_can_frame_t out[8];
    uint32_t n;
    uint32_t syncs = 0, offered = 0;
    for (size_t off = 0; off + 12u <= size; off += 12u) {
        adcs_can_frame_t f;
        memset(&f, 0, sizeof(f));
        f.id = (uint16_t)((data[off] | (data[off + 1] << 8)) & 0x7FF);
        f.dlc = (uint8_t)(data[off + 2] % 9u);
        memcpy(f.data, &data[off + 3], 8);
        t += (uint64_t)data[off + 11] * 1000u;
        f.t_us = t;
        const uint8_t sync = data[off + 3];
        (void)drv_mag_rx(&mag, &f, sync);
        (void)drv_mtq_rx(&mtq, &f, sync);
        (void)drv_asb_rx(&asb, &f, sync);
        if (drv_css_rx(&css, &f, sync) == ADCS_OK && css.fresh) {
            for (int k = 0; k < DRV_CSS_MAX; k++) {
                if (css.sample.i_uA[k] < 0 || css.sample.i_uA[k] > 1020) {
                    abort(); /* the driver's output is inside the DBC's range */
                }
            }
        }
        sim_mag_tick(&bmag, t);
        sim_mtq_tick(&bmtq, t);
        sim_asb_tick(&basb, t);
        sim_mag_rx(&bmag, &f);
        sim_mtq_rx(&bmtq, &f);
        sim_asb_rx(&basb, &f);
        sim_css_tick(&bcss, t);
        sim_css_rx(&bcss, &f);
        double m[3];
        sim_mtq_dipole_mean_Am2(&bmtq, t, t + 100000u, m);
        if (!(fabs(m[0]) <= 0.21 && fabs(m[1]) <= 0.21 && fabs(m[2]) <= 0.21)) {
            abort();  /* limits hold whatever the commands were */
        }
        if (fsw_core_step(&c, t, &f, 1, out, 8, &n) != ADCS_OK) {
            abort();
        }
        for (uint32_t k = 0; k < n; k++) {
            syncs += out[k].id == 0x080;
        }
        /* The core is never left behind: its next wake-up is in the future. */
        if (fsw_core_next_wake_us(&c) <= t) {
            abort();
        }
        offered += f.id != 0x010;
    }
    const drv_counters_t *cs[] = {&c.mag.board.cnt, &c.mtq.board.cnt, &c.asb.board.cnt,
                                  &c.css.board.cnt, &c.mode_cmd.cnt, &c.other};
    uint32_t received = 0, accounted = 0;
    for (size_t k = 0; k < sizeof(cs) / sizeof(cs[0]); k++) {
        received += cs[k]->received;
        accounted += cs[k]->accepted + drv_counters_rejected(cs[k]);
    }
    if (received != offered || accounted != received) {
        abort();
    }
    if (size >= 12u && syncs == 0u) {
        abort();
    }
    if (drv_counters_rejected(&mag.board.cnt) + mag.board.cnt.accepted != mag.board.cnt.received) {
        abort();
    }
    if (drv_counters_rejected(&css.board.cnt) + css.board.cnt.accepted != css.board.cnt.received) {
        abort();
    }
    return 0;
}
