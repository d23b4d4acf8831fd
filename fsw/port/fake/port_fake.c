/*
 * Fake port for host tests: the functions of adcs/port.h (port_impl.h: their arguments checked
 * by the common layer) over per-interface frame queues and a clock variable, controlled through
 * adcs/port_fake.h. Static storage only, every loop bounded; builds for the Cortex-M3 as well,
 * so the flight units' tests run on the target with it.
 */
#include "adcs/port_fake.h"

#include <stddef.h>

#include "adcs/counter.h"
#include "adcs/port.h"
#include "adcs/status.h"
#include "port_impl.h"

#define FAKE_DEVICE_LEN (ADCS_PORT_CAN_DEVICE_MAX + 1u)

/* A ring of frames: head is the oldest, count how many are held. */
typedef struct {
    adcs_can_frame_t frame[ADCS_FAKE_QUEUE_LEN];
    uint32_t head;
    uint32_t count;
} fake_queue_t;

typedef struct {
    int open;
    char device[FAKE_DEVICE_LEN];
    adcs_can_filter_t filter[ADCS_PORT_CAN_MAX_FILTERS];
    uint32_t n_filters;
    fake_queue_t rx;
    fake_queue_t tx;
    uint32_t tx_withheld; /* transmit slots withheld: capacity = ADCS_FAKE_QUEUE_LEN - this, so
                             zeroed static storage is the full-capacity start-up state */
    uint32_t tx_fail_next;
    adcs_can_counters_t cnt;
} fake_if_t;

static fake_if_t fake_if[ADCS_PORT_CAN_MAX_IF];
static uint64_t fake_now_us;

static void queue_clear(fake_queue_t *q)
{
    q->head = 0u;
    q->count = 0u;
}

/* Append; the caller has checked there is room. */
static void queue_put(fake_queue_t *q, const adcs_can_frame_t *f)
{
    q->frame[(q->head + q->count) % ADCS_FAKE_QUEUE_LEN] = *f;
    q->count++;
}

static adcs_can_frame_t queue_take(fake_queue_t *q)
{
    adcs_can_frame_t f = q->frame[q->head];
    q->head = (q->head + 1u) % ADCS_FAKE_QUEUE_LEN;
    q->count--;
    return f;
}

void adcs_fake_reset(void)
{
    for (uint32_t k = 0u; k < ADCS_PORT_CAN_MAX_IF; k++) {
        fake_if_t *fi = &fake_if[k];
        fi->open = 0;
        fi->device[0] = '\0';
        fi->n_filters = 0u;
        queue_clear(&fi->rx);
        queue_clear(&fi->tx);
        fi->tx_withheld = 0u;
        fi->tx_fail_next = 0u;
        fi->cnt = (adcs_can_counters_t){0};
    }
    fake_now_us = 0u;
}

void adcs_fake_time_set_us(uint64_t t_us)
{
    fake_now_us = t_us;
}

void adcs_fake_time_advance_us(uint64_t dt_us)
{
    fake_now_us += dt_us;
}

uint64_t adcs_port_time_us(void)
{
    return fake_now_us;
}

void adcs_port_sleep_until_us(uint64_t t_us)
{
    if (t_us > fake_now_us) {
        fake_now_us = t_us;
    }
}

/* The interface at ifc, NULL if ifc is out of range. */
static fake_if_t *fake_get(uint32_t ifc)
{
    if (ifc >= ADCS_PORT_CAN_MAX_IF) {
        return NULL;
    }
    return &fake_if[ifc];
}

static uint32_t tx_capacity_of(const fake_if_t *fi)
{
    return ADCS_FAKE_QUEUE_LEN - fi->tx_withheld;
}

bool adcs_port_impl_is_open(uint32_t ifc)
{
    return fake_if[ifc].open != 0;
}

adcs_status_t adcs_port_impl_can_open(uint32_t ifc, const char *device,
                                      const adcs_can_filter_t *filters, uint32_t n_filters)
{
    fake_if_t *fi = &fake_if[ifc];
    uint32_t k = 0u;
    for (; k + 1u < FAKE_DEVICE_LEN && device[k] != '\0'; k++) {
        fi->device[k] = device[k];
    }
    fi->device[k] = '\0';
    for (k = 0u; k < n_filters; k++) {
        fi->filter[k] = filters[k];
    }
    fi->n_filters = n_filters;
    fi->cnt = (adcs_can_counters_t){0};
    fi->open = 1;
    return ADCS_OK;
}

void adcs_port_impl_can_close(uint32_t ifc)
{
    fake_if[ifc].open = 0;
}

adcs_status_t adcs_port_impl_can_send(uint32_t ifc, const adcs_can_frame_t *frame,
                                      uint32_t timeout_us)
{
    fake_if_t *fi = &fake_if[ifc];
    if (fi->tx_fail_next > 0u) {
        fi->tx_fail_next--;
        adcs_count(&fi->cnt.tx_errors);
        return ADCS_E_IO;
    }
    /* Same retry schedule as the Linux port; nothing drains the queue while we wait. */
    const uint32_t wait_us = timeout_us / ADCS_PORT_CAN_TX_RETRIES;
    uint32_t attempts = (timeout_us == 0u) ? 1u : ADCS_PORT_CAN_TX_RETRIES + 1u;
    for (uint32_t a = 0u; a < attempts; a++) {
        if (fi->tx.count < tx_capacity_of(fi)) {
            adcs_can_frame_t f = *frame;
            f.t_us = fake_now_us;
            for (uint32_t k = f.dlc; k < ADCS_CAN_DLC_MAX; k++) {
                f.data[k] = 0u;
            }
            queue_put(&fi->tx, &f);
            adcs_count(&fi->cnt.tx_frames);
            return ADCS_OK;
        }
        if (a + 1u < attempts) {
            adcs_count(&fi->cnt.tx_retries);
            fake_now_us += wait_us;
        }
    }
    adcs_count(&fi->cnt.tx_drops);
    return ADCS_E_FULL;
}

adcs_status_t adcs_port_impl_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us)
{
    fake_if_t *fi = &fake_if[ifc];
    /* Bounded by the queue length: each pass removes one frame. */
    for (uint32_t k = 0u; k < ADCS_FAKE_QUEUE_LEN && fi->rx.count > 0u; k++) {
        adcs_can_frame_t f = queue_take(&fi->rx);
        if (adcs_can_filter_accepts(fi->filter, fi->n_filters, f.id)) {
            *frame = f;
            adcs_count(&fi->cnt.rx_frames);
            return ADCS_OK;
        }
    }
    fake_now_us += timeout_us;
    return ADCS_E_TIMEOUT;
}

void adcs_port_impl_can_counters(uint32_t ifc, adcs_can_counters_t *out)
{
    *out = fake_if[ifc].cnt;
}

adcs_status_t adcs_fake_rx_push(uint32_t ifc, const adcs_can_frame_t *frame)
{
    fake_if_t *fi = fake_get(ifc);
    if (fi == NULL) {
        return ADCS_E_RANGE;
    }
    adcs_status_t st = adcs_can_frame_check(frame);
    if (st != ADCS_OK) {
        return st;
    }
    if (fi->rx.count >= ADCS_FAKE_QUEUE_LEN) {
        adcs_count(&fi->cnt.rx_drops);
        return ADCS_E_FULL;
    }
    adcs_can_frame_t f = *frame;
    if (f.t_us == 0u) {
        f.t_us = fake_now_us;
    }
    for (uint32_t k = f.dlc; k < ADCS_CAN_DLC_MAX; k++) {
        f.data[k] = 0u;
    }
    queue_put(&fi->rx, &f);
    return ADCS_OK;
}

adcs_status_t adcs_fake_rx_error(uint32_t ifc, uint32_t err_class)
{
    fake_if_t *fi = fake_get(ifc);
    if (fi == NULL) {
        return ADCS_E_RANGE;
    }
    adcs_count(&fi->cnt.err_frames);
    fi->cnt.err_class = err_class;
    if ((err_class & (uint32_t)ADCS_CAN_ERR_BUSOFF) != 0u) {
        adcs_count(&fi->cnt.bus_off);
    }
    return ADCS_OK;
}

adcs_status_t adcs_fake_tx_pop(uint32_t ifc, adcs_can_frame_t *frame)
{
    fake_if_t *fi = fake_get(ifc);
    if (fi == NULL) {
        return ADCS_E_RANGE;
    }
    if (frame == NULL) {
        return ADCS_E_NULL;
    }
    if (fi->tx.count == 0u) {
        return ADCS_E_TIMEOUT;
    }
    *frame = queue_take(&fi->tx);
    return ADCS_OK;
}

uint32_t adcs_fake_tx_pending(uint32_t ifc)
{
    const fake_if_t *fi = fake_get(ifc);
    return (fi == NULL) ? 0u : fi->tx.count;
}

adcs_status_t adcs_fake_tx_capacity(uint32_t ifc, uint32_t capacity)
{
    fake_if_t *fi = fake_get(ifc);
    if (fi == NULL || capacity > ADCS_FAKE_QUEUE_LEN) {
        return ADCS_E_RANGE;
    }
    fi->tx_withheld = ADCS_FAKE_QUEUE_LEN - capacity;
    return ADCS_OK;
}

adcs_status_t adcs_fake_tx_fail_next(uint32_t ifc, uint32_t n)
{
    fake_if_t *fi = fake_get(ifc);
    if (fi == NULL) {
        return ADCS_E_RANGE;
    }
    fi->tx_fail_next = n;
    return ADCS_OK;
}

const char *adcs_fake_device(uint32_t ifc)
{
    const fake_if_t *fi = fake_get(ifc);
    return (fi == NULL) ? NULL : fi->device;
}
