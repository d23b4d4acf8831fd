/* In-process CAN bus (hil/bus.h). */
#include <inttypes.h>
#include <string.h>

#include "hil/bus.h"

void hil_bus_init(hil_bus_t *b, FILE *log, const char *ifname)
{
    memset(b, 0, sizeof(*b));
    b->bitrate = 1000000u;
    b->log = log;
    snprintf(b->ifname, sizeof(b->ifname), "%s", ifname != 0 ? ifname : "vcan0");
}

int hil_bus_attach(hil_bus_t *b, hil_bus_rx_fn fn, void *ctx)
{
    if (b->n_nodes >= HIL_BUS_MAX_NODES) {
        return -1;
    }
    b->node[b->n_nodes].fn = fn;
    b->node[b->n_nodes].ctx = ctx;
    return (int)b->n_nodes++;
}

adcs_status_t hil_bus_send(hil_bus_t *b, uint32_t src, const adcs_can_frame_t *f)
{
    if (f->id > ADCS_CAN_ID_MAX || f->dlc > ADCS_CAN_DLC_MAX || src >= HIL_BUS_MAX_NODES) {
        b->dropped++;
        return ADCS_E_RANGE;
    }
    if (b->n >= HIL_BUS_QUEUE) {
        b->dropped++;
        return ADCS_E_FULL;
    }
    hil_bus_pending_t *p = &b->q[b->n++];
    p->f = *f;
    /* Bytes beyond the DLC are not on the wire. */
    for (uint32_t k = f->dlc; k < ADCS_CAN_DLC_MAX; k++) {
        p->f.data[k] = 0u;
    }
    p->seq = b->seq++;
    p->src = src;
    return ADCS_OK;
}

uint64_t hil_bus_frame_us(const hil_bus_t *b, uint8_t dlc)
{
    const uint64_t bits = 47u + 8u * dlc;
    return (bits * 1000000u + b->bitrate - 1u) / b->bitrate;
}

/* Index of the arbitration winner and its start time. */
static bool winner(const hil_bus_t *b, uint32_t *idx, uint64_t *start)
{
    if (b->n == 0u) {
        return false;
    }
    uint64_t earliest = UINT64_MAX;
    for (uint32_t k = 0u; k < b->n; k++) {
        if (b->q[k].f.t_us < earliest) {
            earliest = b->q[k].f.t_us;
        }
    }
    const uint64_t s = earliest > b->free_us ? earliest : b->free_us;
    uint32_t best = UINT32_MAX;
    for (uint32_t k = 0u; k < b->n; k++) {
        const hil_bus_pending_t *p = &b->q[k];
        if (p->f.t_us > s) {
            continue;
        }
        if (best == UINT32_MAX || p->f.id < b->q[best].f.id ||
            (p->f.id == b->q[best].f.id && p->seq < b->q[best].seq)) {
            best = k;
        }
    }
    *idx = best;
    *start = s;
    return true;
}

bool hil_bus_peek_us(const hil_bus_t *b, uint64_t *t_us)
{
    uint32_t idx;
    uint64_t s;
    if (!winner(b, &idx, &s)) {
        return false;
    }
    *t_us = s + hil_bus_frame_us(b, b->q[idx].f.dlc);
    return true;
}

/* Digits of v, most significant first, at p; at least `min` of them (zeros before). */
static char *put_dec(char *p, uint64_t v, unsigned min)
{
    char d[20];
    unsigned n = 0u;
    do {
        d[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    while (n < min) {
        d[n++] = '0';
    }
    while (n > 0u) {
        *p++ = d[--n];
    }
    return p;
}

/* One line by hand, not through fprintf: the same bytes as "(%llu.%06llu) %s %03X#%s\n" (the
 * test holds them against snprintf) at a fraction of the cost; every frame of bus.log and of
 * the logger's bus-wall.log goes through it, on the lock-step cycle's one CPU. */
void hil_candump_write(FILE *out, const char *ifname, const adcs_can_frame_t *f)
{
    static const char hex[] = "0123456789ABCDEF";
    char line[96];
    char *p = line;
    *p++ = '(';
    p = put_dec(p, f->t_us / 1000000u, 1u);
    *p++ = '.';
    p = put_dec(p, f->t_us % 1000000u, 6u);
    *p++ = ')';
    *p++ = ' ';
    const size_t nl = strlen(ifname);
    if (nl <= 32u) { /* an interface's name has 15 characters at most (IFNAMSIZ) */
        memcpy(p, ifname, nl);
        p += nl;
    } else {
        (void)fwrite(line, 1u, (size_t)(p - line), out);
        (void)fputs(ifname, out);
        p = line;
    }
    *p++ = ' ';
    char id[8];
    unsigned n = 0u;
    uint32_t v = f->id;
    do {
        id[n++] = hex[v & 0x0Fu];
        v >>= 4;
    } while (v != 0u);
    while (n < 3u) {
        id[n++] = '0';
    }
    while (n > 0u) {
        *p++ = id[--n];
    }
    *p++ = '#';
    for (uint32_t k = 0u; k < f->dlc && k < 8u; k++) {
        *p++ = hex[f->data[k] >> 4];
        *p++ = hex[f->data[k] & 0x0Fu];
    }
    *p++ = '\n';
    (void)fwrite(line, 1u, (size_t)(p - line), out);
}

bool hil_bus_deliver_one(hil_bus_t *b)
{
    uint32_t idx;
    uint64_t s;
    if (!winner(b, &idx, &s)) {
        return false;
    }
    hil_bus_pending_t p = b->q[idx];
    /* Keep send order among the rest. */
    memmove(&b->q[idx], &b->q[idx + 1u], (size_t)(b->n - idx - 1u) * sizeof(b->q[0]));
    b->n--;
    const uint64_t dur = hil_bus_frame_us(b, p.f.dlc);
    p.f.t_us = s + dur;
    b->free_us = p.f.t_us;
    b->busy_us += dur;
    b->delivered++;
    b->count_by_id[p.f.id & 0x7FFu]++;
    if (b->log != 0) {
        hil_candump_write(b->log, b->ifname, &p.f);
    }
    for (uint32_t k = 0u; k < b->n_nodes; k++) {
        if (k != p.src && b->node[k].fn != 0) {
            b->node[k].fn(b->node[k].ctx, &p.f);
        }
    }
    return true;
}
