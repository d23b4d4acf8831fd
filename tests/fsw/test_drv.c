/*
 * Board drivers and the flight core step: every frame round-trips across its range, every bad
 * frame is rejected under its reason and changes nothing else, the core keeps its cycle under
 * a flood of garbage.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "adcs/fsw_core.h"

static adcs_can_frame_t mag_frame(int16_t x, int16_t y, int16_t z, uint8_t sync, uint8_t ctr,
                                  uint8_t coils, uint8_t valid)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_mag_meas_t s = {x, y, z, sync, ctr, coils, 0, valid};
    f.id = ADCS_ICD_MAG_MEAS_FRAME_ID;
    f.dlc = 8;
    (void)adcs_icd_mag_meas_pack(f.data, &s, 8);
    return f;
}

static void test_mag_range_roundtrip(void **state)
{
    (void)state;
    drv_mag_t d;
    drv_mag_init(&d);
    uint8_t ctr = 0, sync = 1;
    uint32_t n = 0;
    for (int32_t raw = -32767; raw <= 32767; raw += 331) {
        drv_mag_new_cycle(&d);
        const int16_t r = (int16_t)raw;
        const int16_t r2 = (int16_t)(-raw);
        adcs_can_frame_t f = mag_frame(r, r2, (int16_t)(raw / 2), sync, ctr, 0, 1);
        assert_int_equal(drv_mag_rx(&d, &f, sync), ADCS_OK);
        assert_int_equal(d.sample.b_s_nT[0], raw * 2);
        assert_int_equal(d.sample.b_s_nT[1], -raw * 2);
        assert_int_equal(d.sample.b_s_nT[2], (raw / 2) * 2);
        assert_int_equal(d.sample.sync_counter, sync);
        assert_true(d.fresh);
        ctr = (uint8_t)((ctr + 1) & 15);
        sync = drv_sync_counter_next(sync);
        n++;
    }
    /* The extremes exactly. */
    drv_mag_new_cycle(&d);
    adcs_can_frame_t f = mag_frame(32767, -32767, 0, sync, ctr, 1, 1);
    assert_int_equal(drv_mag_rx(&d, &f, sync), ADCS_OK);
    assert_int_equal(d.sample.b_s_nT[0], 65534);
    assert_int_equal(d.sample.b_s_nT[1], -65534);
    assert_true(d.sample.coils_active);
    assert_int_equal(d.board.cnt.accepted, n + 1);
    assert_int_equal(d.board.cnt.flagged, 1);
    assert_int_equal(drv_counters_rejected(&d.board.cnt), 0);
    assert_int_equal(d.board.cnt.missed, 0);
}

static void test_sync_counter_wraps_1_240(void **state)
{
    (void)state;
    assert_int_equal(drv_sync_counter_next(0), 1);
    assert_int_equal(drv_sync_counter_next(1), 2);
    assert_int_equal(drv_sync_counter_next(239), 240);
    assert_int_equal(drv_sync_counter_next(240), 1);
}

/* Every way a magnetometer frame can be bad: rejected under its reason, sample untouched. */
static void test_mag_rejects(void **state)
{
    (void)state;
    drv_mag_t d;
    drv_mag_init(&d);
    adcs_can_frame_t good = mag_frame(100, 200, 300, 7, 3, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &good, 7), ADCS_OK);
    const drv_mag_sample_t keep = d.sample;
    drv_mag_new_cycle(&d);
    adcs_can_frame_t f;

    f = mag_frame(1, 2, 3, 8, 4, 0, 1);
    f.dlc = 7;
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_DLC);
    f.dlc = 0;
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_DLC);
    /* raw -32768 on each axis: outside [-65534, 65534] nT */
    for (int ax = 0; ax < 3; ax++) {
        int16_t v[3] = {1, 2, 3};
        v[ax] = INT16_MIN;
        f = mag_frame(v[0], v[1], v[2], 8, 4, 0, 1);
        assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_RANGE);
    }
    /* SYNC counter echo 0 and 241: outside [1, 240] */
    f = mag_frame(1, 2, 3, 0, 4, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_RANGE);
    f = mag_frame(1, 2, 3, 241, 4, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_RANGE);
    /* the reserved bit 63 */
    f = mag_frame(1, 2, 3, 8, 4, 0, 1);
    f.data[7] |= 0x80;
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_RANGE);
    /* answers an older SYNC; or the window is closed */
    f = mag_frame(1, 2, 3, 7, 4, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_STALE);
    f = mag_frame(1, 2, 3, 8, 4, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 0), ADCS_E_STALE);
    /* repeated rolling counter */
    f = mag_frame(1, 2, 3, 8, 3, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_COUNTER);
    /* unknown identifier of the node, and an identifier of another node */
    f = mag_frame(1, 2, 3, 8, 4, 0, 1);
    f.id = 0x482;
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_ID);
    f.id = 0x183;
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_ID);
    assert_memory_equal(&d.sample, &keep, sizeof(keep));
    assert_false(d.fresh);

    const drv_counters_t *c = &d.board.cnt;
    assert_int_equal(c->rejected[DRV_REJ_DLC], 2);
    assert_int_equal(c->rejected[DRV_REJ_RANGE], 6);
    assert_int_equal(c->rejected[DRV_REJ_STALE], 2);
    assert_int_equal(c->rejected[DRV_REJ_COUNTER], 1);
    assert_int_equal(c->rejected[DRV_REJ_ID], 2);
    assert_int_equal(c->accepted, 1);
    assert_int_equal(c->received, 1 + 13);

    /* VALID 0: rejected as FLAG, but its counter is consumed (no gap counted next time). */
    f = mag_frame(1, 2, 3, 8, 4, 0, 0);
    assert_int_equal(drv_mag_rx(&d, &f, 8), ADCS_E_FLAG);
    drv_mag_new_cycle(&d);
    f = mag_frame(1, 2, 3, 9, 5, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 9), ADCS_OK);
    assert_int_equal(c->missed, 0);
    /* a second answer to the same SYNC */
    f = mag_frame(1, 2, 3, 9, 6, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 9), ADCS_E_COUNTER);
    /* a gap of 3 frames is accepted and counted missed */
    drv_mag_new_cycle(&d);
    f = mag_frame(1, 2, 3, 10, 9, 0, 1);
    assert_int_equal(drv_mag_rx(&d, &f, 10), ADCS_OK);
    assert_int_equal(c->missed, 3);
}

static void test_mtq_cmd_encode_range(void **state)
{
    (void)state;
    drv_mtq_t d;
    drv_mtq_init(&d);
    adcs_can_frame_t f;
    struct adcs_icd_mtq_cmd_t s;
    for (int32_t m = -16000000; m <= 16000000; m += 12347) {
        const int32_t mv[3] = {m, -m, m / 3};
        assert_int_equal(drv_mtq_cmd_encode(&d, &f, mv, 70, true), ADCS_OK);
        assert_int_equal(f.id, 0x203);
        assert_int_equal(f.dlc, 8);
        assert_int_equal(adcs_icd_mtq_cmd_unpack(&s, f.data, 8), 0);
        /* rounding to the 500 uA m^2 LSB: error at most half an LSB */
        assert_true(s.mtq_cmd_x * 500 - m <= 250 && m - s.mtq_cmd_x * 500 <= 250);
        assert_true(s.mtq_cmd_y * 500 + m <= 250 && -m - s.mtq_cmd_y * 500 <= 250);
        assert_true(adcs_icd_mtq_cmd_mtq_cmd_x_is_in_range(s.mtq_cmd_x));
        assert_int_equal(s.mtq_cmd_duration, 70);
        assert_int_equal(s.mtq_cmd_enable, 1);
    }
    const int32_t big[3] = {INT32_MAX, INT32_MIN, 16000250};
    assert_int_equal(drv_mtq_cmd_encode(&d, &f, big, 10, true), ADCS_E_SATURATED);
    (void)adcs_icd_mtq_cmd_unpack(&s, f.data, 8);
    assert_int_equal(s.mtq_cmd_x, 32000);
    assert_int_equal(s.mtq_cmd_y, -32000);
    assert_int_equal(s.mtq_cmd_z, 32000);
    assert_int_equal(d.cmd_saturated, 1);
    const uint32_t sent = d.cmd_sent;
    assert_int_equal(drv_mtq_cmd_encode(&d, &f, big, 251, true), ADCS_E_RANGE);
    assert_int_equal(d.cmd_sent, sent);
    assert_int_equal(drv_mtq_cmd_encode(&d, 0, big, 1, true), ADCS_E_NULL);
    /* The counter rolls 0..15. */
    uint8_t first;
    const int32_t z[3] = {0, 0, 0};
    (void)drv_mtq_cmd_encode(&d, &f, z, 1, false);
    (void)adcs_icd_mtq_cmd_unpack(&s, f.data, 8);
    first = s.mtq_cmd_counter;
    for (int k = 0; k < 16; k++) {
        (void)drv_mtq_cmd_encode(&d, &f, z, 1, false);
    }
    (void)adcs_icd_mtq_cmd_unpack(&s, f.data, 8);
    assert_int_equal(s.mtq_cmd_counter, first);
    assert_int_equal(s.mtq_cmd_enable, 0);
}

static adcs_can_frame_t mtq_tlm_frame(int16_t i, uint8_t sync, uint8_t ctr)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_mtq_tlm_t s = {i, (int16_t)-i, 0, sync, ctr, 1, 0, 0};
    f.id = ADCS_ICD_MTQ_TLM_FRAME_ID;
    f.dlc = 8;
    (void)adcs_icd_mtq_tlm_pack(f.data, &s, 8);
    return f;
}

static void test_mtq_tlm(void **state)
{
    (void)state;
    drv_mtq_t d;
    drv_mtq_init(&d);
    uint8_t ctr = 0;
    for (int32_t i = -32000; i <= 32000; i += 1601) {
        drv_mtq_new_cycle(&d);
        adcs_can_frame_t f = mtq_tlm_frame((int16_t)i, 5, ctr);
        assert_int_equal(drv_mtq_rx(&d, &f, 5), ADCS_OK);
        assert_int_equal(d.tlm.i_uA[0], i * 50);
        assert_int_equal(d.tlm.i_uA[1], -i * 50);
        assert_true(d.tlm.on);
        ctr = (uint8_t)((ctr + 1) & 15);
    }
    drv_mtq_new_cycle(&d);
    adcs_can_frame_t f = mtq_tlm_frame(32001, 5, ctr);
    assert_int_equal(drv_mtq_rx(&d, &f, 5), ADCS_E_RANGE);
    f = mtq_tlm_frame(0, 4, ctr);
    assert_int_equal(drv_mtq_rx(&d, &f, 5), ADCS_E_STALE);
}

static adcs_can_frame_t quat_frame(int16_t a, int16_t b, int16_t c, uint8_t sync, uint8_t ctr,
                                   uint8_t valid)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_asb_quat_t s = {a, b, c, sync, ctr, valid};
    f.id = ADCS_ICD_ASB_QUAT_FRAME_ID;
    f.dlc = 8;
    (void)adcs_icd_asb_quat_pack(f.data, &s, 8);
    return f;
}

static void test_asb_quat_and_gyro(void **state)
{
    (void)state;
    drv_asb_t d;
    drv_asb_init(&d);
    uint8_t ctr = 0;
    /* Vector parts on and inside the unit ball: q0 from the square root, |q| = 1 to 2 LSB. */
    const int16_t v[][3] = {{0, 0, 0}, {32767, 0, 0}, {0, -32767, 0}, {18918, 18918, 18918},
                            {-1000, 20000, -25000}, {23170, -23170, 0}};
    for (size_t k = 0; k < sizeof(v) / sizeof(v[0]); k++) {
        drv_asb_new_cycle(&d);
        adcs_can_frame_t f = quat_frame(v[k][0], v[k][1], v[k][2], 3, ctr, 1);
        assert_int_equal(drv_asb_rx(&d, &f, 3), ADCS_OK);
        int64_t n2 = 0;
        for (int i = 0; i < 4; i++) {
            n2 += ((int64_t)d.quat.q_si[i] * d.quat.q_si[i]) >> 30;
        }
        const int64_t one = (int64_t)1 << 30;
        assert_true(n2 - one < 4 && one - n2 < ((int64_t)1 << 17));
        assert_true(d.quat.q_si[0] >= 0);
        assert_int_equal(d.quat.q_si[1], (int32_t)v[k][0] * 32768);
        ctr = (uint8_t)((ctr + 1) & 15);
    }
    /* |q_vec| > 1: the scalar part would be sqrt of a negative number (NaN after scaling). */
    drv_asb_new_cycle(&d);
    adcs_can_frame_t f = quat_frame(32767, 32767, 0, 3, ctr, 1);
    assert_int_equal(drv_asb_rx(&d, &f, 3), ADCS_E_RANGE);
    f = quat_frame(INT16_MIN, 0, 0, 3, ctr, 1);
    assert_int_equal(drv_asb_rx(&d, &f, 3), ADCS_E_RANGE);
    /* outage: VALID 0 */
    f = quat_frame(0, 0, 0, 3, ctr, 0);
    assert_int_equal(drv_asb_rx(&d, &f, 3), ADCS_E_FLAG);

    /* gyro across its range */
    uint8_t gc = 0;
    for (int32_t r = -32767; r <= 32767; r += 2999) {
        drv_asb_new_cycle(&d);
        struct adcs_icd_asb_gyro_t s = {(int16_t)r, 0, (int16_t)-r, 9, gc, 1, 0};
        memset(&f, 0, sizeof(f));
        f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
        f.dlc = 8;
        (void)adcs_icd_asb_gyro_pack(f.data, &s, 8);
        assert_int_equal(drv_asb_rx(&d, &f, 9), ADCS_OK);
        assert_int_equal(d.gyro.w_bi_g_urad_s[0], r * 20);
        assert_int_equal(d.gyro.w_bi_g_urad_s[2], -r * 20);
        assert_false(d.gyro.saturated);
        gc = (uint8_t)((gc + 1) & 15);
    }
    /* the SATURATED bit: taken (the rate is still the board's), flagged and counted */
    const uint32_t flagged = d.board.cnt.flagged;
    for (uint8_t sat = 0u; sat <= 1u; sat++) {
        drv_asb_new_cycle(&d);
        struct adcs_icd_asb_gyro_t s = {100, -200, 300, 9, gc, 1, sat};
        memset(&f, 0, sizeof(f));
        f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
        f.dlc = 8;
        (void)adcs_icd_asb_gyro_pack(f.data, &s, 8);
        assert_int_equal(drv_asb_rx(&d, &f, 9), ADCS_OK);
        assert_int_equal(d.gyro.saturated, sat != 0u);
        assert_int_equal(d.gyro.w_bi_g_urad_s[1], -4000);
        assert_int_equal(d.board.cnt.flagged, flagged + sat);
        gc = (uint8_t)((gc + 1) & 15);
    }
}

static void test_isqrt(void **state)
{
    (void)state;
    const uint64_t vals[] = {0, 1, 2, 3, 4, 15, 16, 17, 1u << 20, (uint64_t)1 << 60,
                             ((uint64_t)1 << 60) - 1, UINT64_MAX};
    for (size_t k = 0; k < sizeof(vals) / sizeof(vals[0]); k++) {
        const uint64_t r = drv_isqrt64(vals[k]);
        assert_true(r * r <= vals[k]);
        assert_true((r + 1) * (r + 1) > vals[k] || r == UINT32_MAX);
    }
}

static void test_board_frames(void **state)
{
    (void)state;
    drv_mag_t d;
    drv_mag_init(&d);
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = 0x702;
    f.dlc = 1;
    f.data[0] = 5;
    f.t_us = 1000;
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_OK);
    assert_true(drv_board_alive(&d.board, 2000, 3000000));
    assert_false(drv_board_alive(&d.board, 3002000, 3000000));
    f.data[0] = 3;
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_E_RANGE);
    f.dlc = 2;
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_E_DLC);

    struct adcs_icd_mag_status_t st = {1, 0, 0x04, -10, 3, 12345};
    f.id = 0x282;
    f.dlc = 8;
    (void)adcs_icd_mag_status_pack(f.data, &st, 8);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_OK);
    assert_int_equal(d.board.uptime_s, 12345);
    assert_int_equal(d.board.temp_halfdeg, -10);
    assert_int_equal(d.board.status_errors, 4);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_E_COUNTER);   /* repeated */
    st.mag_status_state = 4;
    st.mag_status_counter = 1;
    (void)adcs_icd_mag_status_pack(f.data, &st, 8);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_E_RANGE);

    struct adcs_icd_mag_emcy_t e = {0xFF01, 1, 0, 77};
    f.id = 0x082;
    (void)adcs_icd_mag_emcy_pack(f.data, &e, 8);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_OK);
    assert_int_equal(d.board.cnt.emergencies, 1);
    assert_int_equal(d.board.emcy_code, 0xFF01);

    struct adcs_icd_mag_cfg_rep_t r = {0x80, 0x2001, 0, 0x06090030};
    f.id = 0x582;
    (void)adcs_icd_mag_cfg_rep_pack(f.data, &r, 8);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_OK);
    assert_int_equal(d.board.cnt.cfg_aborts, 1);
    r.mag_cfg_rep_cmd = 0x11;
    (void)adcs_icd_mag_cfg_rep_pack(f.data, &r, 8);
    assert_int_equal(drv_mag_rx(&d, &f, 1), ADCS_E_RANGE);

    assert_int_equal(drv_cfg_req_encode(&f, DRV_NODE_MTQ, DRV_CFG_WRITE, 0x2001, 0, 150), ADCS_OK);
    assert_int_equal(f.id, 0x603);
    assert_int_equal(drv_cfg_req_encode(&f, DRV_NODE_OBC, DRV_CFG_WRITE, 0x2001, 0, 150),
                     ADCS_E_RANGE);
    assert_int_equal(drv_cfg_req_encode(&f, DRV_NODE_MAG, 0x99, 0x2001, 0, 150), ADCS_E_RANGE);
}

/* ---- every board's common frames, laid out by hand from fsw/icd/adcs.dbc ---- */

static adcs_can_frame_t raw_frame(uint16_t id, uint8_t dlc, const uint8_t *bytes)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = id;
    f.dlc = dlc;
    memcpy(f.data, bytes, dlc);
    return f;
}

/* Status (0x280+node), emergency (0x080+node) and configuration reply (0x580+node) of each of
 * the four boards through drv_board_rx; requests (0x600+node) by drv_cfg_req_encode. Byte
 * layouts: STATE 0|4, COUNTER 4|4, ERRORS 8|8, TEMP 16|8 signed, RX_REJECTED 24|8, UPTIME
 * 32|32; EMCY CODE 0|16, REGISTER 16|8, COUNTER 24|4, INFO 32|32; CFG CMD 0|8, INDEX 8|16,
 * SUBINDEX 24|8, VALUE 32|32 signed; all little-endian. */
static void test_board_frames_every_node(void **state)
{
    (void)state;
    const uint8_t nodes[4] = {DRV_NODE_MAG, DRV_NODE_MTQ, DRV_NODE_ASB, DRV_NODE_CSS};
    for (int k = 0; k < 4; k++) {
        const uint8_t n = nodes[k];
        drv_board_t b;
        drv_board_init(&b, n);
        /* status: DEGRADED, counter 1, errors 0x5A, -3.5 degC, 9 rejected, uptime 0x01020304 s */
        const uint8_t st[8] = {0x12u, 0x5Au, 0xF9u, 9u, 0x04u, 0x03u, 0x02u, 0x01u};
        adcs_can_frame_t f = raw_frame((uint16_t)(0x280u + n), 8u, st);
        assert_int_equal(drv_board_rx(&b, &f), ADCS_OK);
        assert_int_equal(b.status_state, 2u);
        assert_int_equal(b.status_errors, 0x5Au);
        assert_int_equal(b.temp_halfdeg, -7);
        assert_int_equal(b.uptime_s, 0x01020304u);
        f.data[0] = 0x24u; /* state 4: outside [0|3] */
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_RANGE);
        f.data[0] = 0x21u;
        f.dlc = 7u;
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_DLC);
        f.dlc = 8u;
        assert_int_equal(drv_board_rx(&b, &f), ADCS_OK);
        assert_int_equal(b.status_state, 1u);
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_COUNTER); /* the same counter again */
        /* another board's status */
        f.id = (uint16_t)(0x280u + (n == DRV_NODE_CSS ? DRV_NODE_MAG : n + 1u));
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_ID);

        /* emergency: code 0x5000 (hardware), register 1, counter 1, info 0xCAFE0001 */
        const uint8_t em[8] = {0x00u, 0x50u, 0x01u, 0x01u, 0x01u, 0x00u, 0xFEu, 0xCAu};
        f = raw_frame((uint16_t)(0x080u + n), 8u, em);
        assert_int_equal(drv_board_rx(&b, &f), ADCS_OK);
        assert_int_equal(b.emcy_code, 0x5000u);
        assert_int_equal(b.emcy_info, 0xCAFE0001u);
        assert_int_equal(b.cnt.emergencies, 1u);
        f.dlc = 2u;
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_DLC);

        /* configuration reply: read data 0x43, index 0x2002, subindex 1, value -123456 */
        const uint8_t cr[8] = {0x43u, 0x02u, 0x20u, 0x01u, 0xC0u, 0x1Du, 0xFEu, 0xFFu};
        f = raw_frame((uint16_t)(0x580u + n), 8u, cr);
        assert_int_equal(drv_board_rx(&b, &f), ADCS_OK);
        assert_int_equal(b.cfg_cmd, 0x43u);
        assert_int_equal(b.cfg_index, 0x2002u);
        assert_int_equal(b.cfg_subindex, 1u);
        assert_int_equal(b.cfg_value, -123456);
        assert_int_equal(b.cnt.cfg_replies, 1u);
        assert_int_equal(b.cnt.cfg_aborts, 0u);
        f.data[0] = DRV_CFG_ABORT;
        assert_int_equal(drv_board_rx(&b, &f), ADCS_OK);
        assert_int_equal(b.cnt.cfg_aborts, 1u);
        f.data[0] = 0x11u; /* not a reply command */
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_RANGE);
        f.data[0] = DRV_CFG_WRITE_ACK;
        f.dlc = 4u;
        assert_int_equal(drv_board_rx(&b, &f), ADCS_E_DLC);
        assert_int_equal(b.cnt.cfg_replies, 2u);

        /* configuration request to this board: write 0x2001:0 = -2 */
        adcs_can_frame_t q;
        memset(&q, 0xEE, sizeof(q));
        assert_int_equal(drv_cfg_req_encode(&q, n, DRV_CFG_WRITE, 0x2001u, 0u, -2), ADCS_OK);
        const uint8_t want[8] = {0x23u, 0x01u, 0x20u, 0x00u, 0xFEu, 0xFFu, 0xFFu, 0xFFu};
        assert_int_equal(q.id, 0x600u + n);
        assert_int_equal(q.dlc, 8u);
        assert_memory_equal(q.data, want, 8u);
        assert_int_equal(drv_cfg_req_encode(&q, n, DRV_CFG_READ, 0xFFFFu, 255u, 0), ADCS_OK);
        const uint8_t want_r[8] = {0x40u, 0xFFu, 0xFFu, 0xFFu, 0u, 0u, 0u, 0u};
        assert_memory_equal(q.data, want_r, 8u);
        assert_int_equal(drv_cfg_req_encode(&q, n, DRV_CFG_READ_REPLY, 0x2001u, 0u, 0),
                         ADCS_E_RANGE);
    }
    assert_int_equal(drv_cfg_req_encode(NULL, DRV_NODE_MAG, DRV_CFG_READ, 0x2001u, 0u, 0),
                     ADCS_E_NULL);
    adcs_can_frame_t q;
    assert_int_equal(drv_cfg_req_encode(&q, 6u, DRV_CFG_READ, 0x2001u, 0u, 0), ADCS_E_RANGE);
}

/* The ground's mode command (OBC_MODE_CMD 0x201, 2 bytes: MODE 0|4, COUNTER 4|4, KEY 8|8 0xA5). */
static void test_mode_cmd_frames(void **state)
{
    (void)state;
    adcs_can_frame_t f;
    assert_int_equal(drv_mode_cmd_encode(NULL, 1u, 0u), ADCS_E_NULL);
    assert_int_equal(drv_mode_cmd_encode(&f, 4u, 0u), ADCS_E_RANGE);
    assert_int_equal(drv_mode_cmd_encode(&f, 2u, 0x13u), ADCS_OK); /* counter taken mod 16 */
    assert_int_equal(f.id, 0x201u);
    assert_int_equal(f.dlc, 2u);
    assert_int_equal(f.data[0], 0x32u);
    assert_int_equal(f.data[1], 0xA5u);
    drv_mode_cmd_t d;
    drv_mode_cmd_init(&d);
    uint8_t mode = 0xFFu;
    assert_int_equal(drv_mode_cmd_rx(&d, &f, &mode), ADCS_OK);
    assert_int_equal(mode, 2u);
    const uint8_t bad_key[2] = {0x41u, 0xA4u};
    adcs_can_frame_t g = raw_frame(0x201u, 2u, bad_key);
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_E_RANGE);
    g.data[1] = 0xA5u;
    g.data[0] = 0x44u; /* mode 4 */
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_E_RANGE);
    g.data[0] = 0x41u;
    g.dlc = 3u;
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_E_DLC);
    g.dlc = 2u;
    g.id = 0x202u;
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_E_ID);
    g.id = 0x201u;
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_OK);
    assert_int_equal(mode, 1u);
    assert_int_equal(drv_mode_cmd_rx(&d, &g, &mode), ADCS_E_COUNTER); /* counter 4 again */
    assert_int_equal(d.cnt.received, 7u);
    assert_int_equal(d.cnt.rejected[DRV_REJ_RANGE], 2u);
    assert_int_equal(d.cnt.rejected[DRV_REJ_DLC], 1u);
    assert_int_equal(d.cnt.rejected[DRV_REJ_ID], 1u);
    assert_int_equal(d.cnt.rejected[DRV_REJ_COUNTER], 1u);
}

/* ---- the core ---- */

/* What the law saw of the sun sensor board in its last call. */
static int32_t law_css_c0 = -1;

static adcs_status_t law_const(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    (void)ctx;
    law_css_c0 = in->css != 0 ? in->css->i_uA[0] : -1;
    out->m_uAm2[0] = 100000;
    out->m_uAm2[1] = -50000;
    out->m_uAm2[2] = 0;
    out->enable = true;
    out->duration_ms = 0;
    /* estimator telemetry: rounding (ties up), saturation, the NIS rounded */
    out->est = (fsw_est_tlm_t){{12345, -67895, 400000}, 2u, 3u, 1u, true, 2u, 163840u};
    return ADCS_OK;
}

static adcs_can_frame_t css_frame(uint8_t c0, uint8_t sync, uint8_t ctr)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    const struct adcs_icd_css_meas_t s = {.css_meas_c0 = c0, .css_meas_sync_counter = sync,
                                          .css_meas_counter = ctr, .css_meas_valid = 1};
    f.id = ADCS_ICD_CSS_MEAS_FRAME_ID;
    f.dlc = 8;
    (void)adcs_icd_css_meas_pack(f.data, &s, 8);
    return f;
}

static adcs_status_t law_long(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    (void)ctx;
    (void)in;
    out->m_uAm2[0] = 100000;
    out->m_uAm2[1] = 0;
    out->m_uAm2[2] = 0;
    out->enable = true;
    out->duration_ms = 200;
    return ADCS_OK;
}

static uint32_t count_id(const adcs_can_frame_t *f, uint32_t n, uint16_t id)
{
    uint32_t c = 0;
    for (uint32_t k = 0; k < n; k++) {
        c += f[k].id == id;
    }
    return c;
}

static void test_core_cycle(void **state)
{
    (void)state;
    static fsw_core_t c;
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    cfg.initial_mode = FSW_MODE_SCRIPTED;
    cfg.law = law_const;
    assert_int_equal(fsw_core_init(&c, &cfg), ADCS_OK);
    adcs_can_frame_t out[8];
    uint32_t n;
    assert_int_equal(fsw_core_step(&c, 0, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(count_id(out, n, 0x080), 1);
    assert_int_equal(out[n - 1].id, 0x080); /* SYNC last: the end of the cycle start */
    assert_int_equal(out[n - 1].data[0], 1);
    assert_int_equal(count_id(out, n, 0x701), 1);
    assert_int_equal(fsw_core_next_wake_us(&c), 20000);
    /* the magnetometer and the sun sensors answer; the command waits for the command phase
     * (SYNC + 20 ms) */
    adcs_can_frame_t m = mag_frame(10, 20, 30, 1, 0, 0, 1);
    m.t_us = 11000;
    assert_int_equal(fsw_core_step(&c, 11000, &m, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(n, 0);
    adcs_can_frame_t cs = css_frame(100, 1, 0);
    cs.t_us = 12000;
    assert_int_equal(fsw_core_step(&c, 12000, &cs, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(fsw_core_next_wake_us(&c), 20000);
    assert_int_equal(fsw_core_step(&c, 20000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(law_css_c0, 400); /* 100 x 4 uA: the sample reached the law */
    /* MTQ_CMD, OBC_EST, OBC_TLM, stamped in that order */
    assert_int_equal(n, 3);
    assert_int_equal(out[0].id, 0x203);
    assert_int_equal(out[1].id, 0x381);
    assert_int_equal(out[2].id, 0x181);
    assert_true(out[0].t_us < out[1].t_us && out[1].t_us < out[2].t_us);
    assert_int_equal(out[1].t_us, 20000 + FSW_CORE_EST_DELAY_US);
    struct adcs_icd_obc_est_t est;
    assert_int_equal(adcs_icd_obc_est_unpack(&est, out[1].data, 8), 0);
    assert_int_equal(est.obc_est_mx, 1235);   /* 12345 uA m^2 / 10, ties up */
    assert_int_equal(est.obc_est_my, -6789);  /* -67895 / 10 = -6789.5 -> -6789 */
    assert_int_equal(est.obc_est_mz, 32767);  /* saturated */
    assert_int_equal(est.obc_est_filter, 2);
    assert_int_equal(est.obc_est_rdip, 3);
    assert_int_equal(est.obc_est_src, 1);
    assert_int_equal(est.obc_est_lit, 1);
    assert_int_equal(est.obc_est_vec, 2);
    assert_int_equal(est.obc_est_nis, 3);     /* 2.5 -> 3 */
    assert_int_equal(est.obc_est_counter, 0);
    assert_int_equal(c.css.board.cnt.accepted, 1);
    struct adcs_icd_mtq_cmd_t cmd;
    (void)adcs_icd_mtq_cmd_unpack(&cmd, out[0].data, 8);
    assert_int_equal(cmd.mtq_cmd_x, 200);
    assert_int_equal(cmd.mtq_cmd_y, -100);
    assert_int_equal(cmd.mtq_cmd_duration, 65);
    assert_int_equal(cmd.mtq_cmd_enable, 1);
    assert_int_equal(c.mag.board.cnt.missed, 0);
    assert_int_equal(fsw_core_next_wake_us(&c), 100000);
    /* next cycle: nothing arrives; the command phase sends the command anyway, counted missed */
    assert_int_equal(fsw_core_step(&c, 100000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(count_id(out, n, 0x080), 1);
    assert_int_equal(fsw_core_step(&c, 120000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(count_id(out, n, 0x203), 1);
    assert_int_equal(count_id(out, n, 0x381), 1);
    assert_int_equal(c.mag.board.cnt.missed, 1);
    assert_int_equal(law_css_c0, -1);
    /* the sun sensor board never sent a heartbeat (not alive): its silence is not missed */
    assert_int_equal(c.css.board.cnt.missed, 0);
    /* the late sample is stale */
    m = mag_frame(10, 20, 30, 2, 1, 0, 1);
    m.t_us = 125000;
    assert_int_equal(fsw_core_step(&c, 125000, &m, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(n, 0);
    assert_int_equal(fsw_core_stale(&c), 1);
    /* a mode command to SAFE: the next command switches the coils off */
    adcs_can_frame_t mc;
    assert_int_equal(drv_mode_cmd_encode(&mc, FSW_MODE_SAFE, 0), ADCS_OK);
    assert_int_equal(fsw_core_step(&c, 150000, &mc, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(c.mode, FSW_MODE_SAFE);
    assert_int_equal(c.transitions, 1);
    mc.data[1] = 0x5A; /* wrong key */
    mc.data[0] = (uint8_t)(FSW_MODE_DETUMBLE | (1 << 4));
    assert_int_equal(fsw_core_step(&c, 160000, &mc, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(c.mode, FSW_MODE_SAFE);
    assert_int_equal(c.mode_cmd.cnt.rejected[DRV_REJ_RANGE], 1);
    assert_int_equal(fsw_core_step(&c, 200000, 0, 0, out, 8, &n), ADCS_OK);
    m = mag_frame(10, 20, 30, 3, 2, 0, 1);
    m.t_us = 211000;
    /* stepped late, at 230 ms, with a frame that came before the command phase: the frame is
     * taken for this cycle, then the command goes out */
    assert_int_equal(fsw_core_step(&c, 230000, &m, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(out[0].id, 0x203);
    (void)adcs_icd_mtq_cmd_unpack(&cmd, out[0].data, 8);
    assert_int_equal(cmd.mtq_cmd_enable, 0);
    assert_int_equal(cmd.mtq_cmd_x, 0);
    assert_true(c.mag.fresh);
    /* a law asking for a pulse into the next cycle gets it shortened to end quiet_us before
     * the next SYNC: command at 20 ms, SYNC at 100 ms, quiet 15 ms -> 65 ms; stepped late, at
     * 30 ms, -> 55 ms */
    static fsw_core_t c2;
    fsw_core_config_t cfg2;
    fsw_core_config_default(&cfg2);
    cfg2.initial_mode = FSW_MODE_SCRIPTED;
    cfg2.law = law_long;
    assert_int_equal(fsw_core_init(&c2, &cfg2), ADCS_OK);
    assert_int_equal(fsw_core_step(&c2, 0, 0, 0, out, 8, &n), ADCS_OK);
    m = mag_frame(10, 20, 30, 1, 0, 0, 1);
    m.t_us = 11000;
    assert_int_equal(fsw_core_step(&c2, 30000, &m, 1, out, 8, &n), ADCS_OK);
    (void)adcs_icd_mtq_cmd_unpack(&cmd, out[0].data, 8);
    assert_int_equal(cmd.mtq_cmd_duration, 55);
    /* and a window closed late (the caller slept through the cycle) gives no pulse at all */
    assert_int_equal(fsw_core_step(&c2, 100000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(fsw_core_step(&c2, 250000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(out[0].id, 0x203);
    (void)adcs_icd_mtq_cmd_unpack(&cmd, out[0].data, 8);
    assert_int_equal(cmd.mtq_cmd_duration, 0);
    /* time going backwards is refused */
    assert_int_equal(fsw_core_step(&c, 100, 0, 0, out, 8, &n), ADCS_E_RANGE);
    /* bad configuration */
    cfg.deadline_us = 90000;
    assert_int_equal(fsw_core_init(&c, &cfg), ADCS_E_PARAM);
}

/* The sun sensor board: once alive (a heartbeat in operational state), a cycle without its
 * sample counts one missed; stale echoes and rejects are counted in the core's totals. */
static void test_core_css_missed(void **state)
{
    (void)state;
    static fsw_core_t c;
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    cfg.initial_mode = FSW_MODE_SCRIPTED;
    cfg.law = law_const;
    assert_int_equal(fsw_core_init(&c, &cfg), ADCS_OK);
    adcs_can_frame_t out[8], hb;
    uint32_t n;
    assert_int_equal(fsw_core_step(&c, 0, 0, 0, out, 8, &n), ADCS_OK);
    drv_heartbeat_encode(&hb, DRV_NODE_CSS, 5u);
    hb.t_us = 1000;
    adcs_can_frame_t cs = css_frame(50, 1, 0);
    cs.t_us = 2000;
    const adcs_can_frame_t in[2] = {hb, cs};
    assert_int_equal(fsw_core_step(&c, 2000, in, 2, out, 8, &n), ADCS_OK);
    assert_int_equal(fsw_core_step(&c, 20000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(c.css.board.cnt.missed, 0);
    assert_int_equal(fsw_core_missed(&c), 1); /* the magnetometer */
    /* next cycle: the sample echoes the old SYNC (stale), so none is fresh: missed */
    assert_int_equal(fsw_core_step(&c, 100000, 0, 0, out, 8, &n), ADCS_OK);
    cs = css_frame(50, 1, 1);
    cs.t_us = 102000;
    assert_int_equal(fsw_core_step(&c, 102000, &cs, 1, out, 8, &n), ADCS_OK);
    assert_int_equal(fsw_core_step(&c, 120000, 0, 0, out, 8, &n), ADCS_OK);
    assert_int_equal(c.css.board.cnt.missed, 1);
    assert_int_equal(c.css.board.cnt.rejected[DRV_REJ_STALE], 1);
    assert_int_equal(fsw_core_stale(&c), 1);
    assert_int_equal(fsw_core_missed(&c), 4); /* + magnetometer and torquer telemetry */
    assert_int_equal(fsw_core_rejected(&c), 1);
}

/* A flood of garbage (random identifiers, lengths, bytes) with the real traffic: every frame
 * is counted exactly once as accepted or rejected, and SYNC keeps its period. */
static void test_core_flood(void **state)
{
    (void)state;
    static fsw_core_t c;
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    assert_int_equal(fsw_core_init(&c, &cfg), ADCS_OK);
    uint64_t x = 0x1234567u;
    adcs_can_frame_t in[64], out[8];
    uint32_t n, syncs = 0, offered = 0, mode_cmds = 0, harness = 0;
    for (uint32_t cycle = 0; cycle < 200; cycle++) {
        const uint64_t t = (uint64_t)cycle * 100000u;
        assert_int_equal(fsw_core_step(&c, t, 0, 0, out, 8, &n), ADCS_OK);
        syncs += count_id(out, n, 0x080);
        for (uint32_t k = 0; k < 64; k++) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            memset(&in[k], 0, sizeof(in[k]));
            in[k].id = (uint16_t)((x >> 33) & 0x7FF);
            if (k % 4 == 0) {
                in[k].id = (uint16_t)(0x082 + (x >> 40) % 4); /* emergencies of the boards */
            } else if (k % 4 == 1) {
                in[k].id = (uint16_t)(0x182 + (x >> 40) % 4); /* measurement identifiers */
            }
            in[k].dlc = (uint8_t)((x >> 20) % 9);
            for (int b = 0; b < 8; b++) {
                in[k].data[b] = (uint8_t)(x >> (8 * b));
            }
            in[k].t_us = t + 1000 + k;
            mode_cmds += in[k].id == 0x201;
            harness += in[k].id == 0x010;
        }
        offered += 64;
        assert_int_equal(fsw_core_step(&c, t + 1000 + 64, in, 64, out, 8, &n), ADCS_OK);
    }
    assert_int_equal(syncs, 200);
    const drv_counters_t *cs[] = {&c.mag.board.cnt, &c.mtq.board.cnt, &c.asb.board.cnt,
                                  &c.css.board.cnt, &c.mode_cmd.cnt, &c.other};
    uint32_t received = 0, accounted = 0;
    for (int k = 0; k < 6; k++) {
        received += cs[k]->received;
        accounted += cs[k]->accepted + drv_counters_rejected(cs[k]);
    }
    assert_int_equal(received + harness, offered);
    assert_int_equal(accounted, received);
    assert_true(fsw_core_rejected(&c) > offered / 2);
    (void)mode_cmds;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mag_range_roundtrip),
        cmocka_unit_test(test_sync_counter_wraps_1_240),
        cmocka_unit_test(test_mag_rejects),
        cmocka_unit_test(test_mtq_cmd_encode_range),
        cmocka_unit_test(test_mtq_tlm),
        cmocka_unit_test(test_asb_quat_and_gyro),
        cmocka_unit_test(test_isqrt),
        cmocka_unit_test(test_board_frames),
        cmocka_unit_test(test_core_cycle),
        cmocka_unit_test(test_core_css_missed),
        cmocka_unit_test(test_core_flood),
        cmocka_unit_test(test_board_frames_every_node),
        cmocka_unit_test(test_mode_cmd_frames),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
