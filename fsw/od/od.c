/*
 * The object dictionary (adcs/od.h). Integer only.
 */
#include <string.h>

#include "adcs/od.h"

const od_entry_t *od_find(uint16_t index, uint8_t sub)
{
    /* The generated table is sorted by (index, sub): binary search. */
    uint32_t lo = 0u, hi = OD_N_ENTRIES;
    const uint32_t key = ((uint32_t)index << 8) | sub;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2u;
        const uint32_t k = ((uint32_t)od_entries[mid].index << 8) | od_entries[mid].sub;
        if (k == key) {
            return &od_entries[mid];
        }
        if (k < key) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return 0;
}

bool od_index_exists(uint16_t index)
{
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        if (od_entries[k].index == index) {
            return true;
        }
    }
    return false;
}

uint32_t od_missing_abort(uint16_t index)
{
    return od_index_exists(index) ? OD_ABORT_NO_SUB : OD_ABORT_NO_OBJECT;
}

static void put_le(uint8_t *b, uint64_t v, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
}

static uint64_t get_le(const uint8_t *b, uint32_t n)
{
    uint64_t v = 0u;
    for (uint32_t i = 0u; i < n; i++) {
        v |= (uint64_t)b[i] << (8u * i);
    }
    return v;
}

/* The parameter's value as stored (size bytes of the field, host order) <-> bits. */
static uint64_t field_get(const fsw_params_t *p, const od_entry_t *e)
{
    const uint8_t *f = (const uint8_t *)p + e->ref;
    switch (e->size) {
    case 1u: {
        uint8_t v;
        memcpy(&v, f, 1u);
        return v;
    }
    case 2u: {
        uint16_t v;
        memcpy(&v, f, 2u);
        return v;
    }
    case 4u: {
        uint32_t v;
        memcpy(&v, f, 4u);
        return v;
    }
    default: {
        uint64_t v;
        memcpy(&v, f, 8u);
        return v;
    }
    }
}

static void field_set(fsw_params_t *p, const od_entry_t *e, uint64_t bits)
{
    uint8_t *f = (uint8_t *)p + e->ref;
    switch (e->size) {
    case 1u: {
        const uint8_t v = (uint8_t)bits;
        memcpy(f, &v, 1u);
        break;
    }
    case 2u: {
        const uint16_t v = (uint16_t)bits;
        memcpy(f, &v, 2u);
        break;
    }
    case 4u: {
        const uint32_t v = (uint32_t)bits;
        memcpy(f, &v, 4u);
        break;
    }
    default:
        memcpy(f, &bits, 8u);
        break;
    }
}

/* Sign-extends size bytes of bits. */
static int64_t sext(uint64_t bits, uint32_t size)
{
    if (size >= 8u) {
        return (int64_t)bits;
    }
    const uint64_t sign = (uint64_t)1 << (8u * size - 1u);
    const uint64_t mask = ((uint64_t)1 << (8u * size)) - 1u;
    bits &= mask;
    return (bits & sign) ? (int64_t)(bits | ~mask) : (int64_t)bits;
}

/* The table's layout is what the generator writes and what the flash budget assumes. */
_Static_assert(sizeof(od_entry_t) == 10u, "od_entry_t: 10 bytes (adcs/od.h)");
_Static_assert(OD_N_RANGES <= 256u && OD_N_RANGES64 <= 256u, "od_entry_t.range is 8 bits");

/* 0 if bits (size bytes as on the bus) lies in e's range, else the abort code. */
static uint32_t range_abort(const od_entry_t *e, uint64_t bits)
{
    if (e->type == OD_TYPE_BOOLEAN && (bits & 0xFFu) > 1u) {
        return OD_ABORT_VALUE;
    }
    uint64_t lo, hi;
    if (e->size == 8u) {
        lo = od_ranges64[e->range].min_bits;
        hi = od_ranges64[e->range].max_bits;
    } else if (e->is_signed) {
        lo = (uint64_t)(int64_t)(int32_t)od_ranges[e->range].min_bits;
        hi = (uint64_t)(int64_t)(int32_t)od_ranges[e->range].max_bits;
    } else {
        lo = od_ranges[e->range].min_bits;
        hi = od_ranges[e->range].max_bits;
    }
    if (e->is_signed) {
        const int64_t v = sext(bits, e->size);
        if (v < (int64_t)lo) {
            return OD_ABORT_VALUE_LOW;
        }
        if (v > (int64_t)hi) {
            return OD_ABORT_VALUE_HIGH;
        }
        return OD_ABORT_NONE;
    }
    if (bits < lo) {
        return OD_ABORT_VALUE_LOW;
    }
    if (bits > hi) {
        return OD_ABORT_VALUE_HIGH;
    }
    return OD_ABORT_NONE;
}

/* The sub-objects 1.. of record `index`, in order: first entry and count. */
static const od_entry_t *record_subs(uint16_t index, uint32_t *n)
{
    const od_entry_t *first = od_find(index, 1u);
    *n = 0u;
    if (first == 0) {
        return 0;
    }
    const od_entry_t *end = &od_entries[OD_N_ENTRIES];
    for (const od_entry_t *e = first; e < end && e->index == index; e++) {
        (*n)++;
    }
    return first;
}

uint32_t od_read(const od_ctx_t *od, const od_entry_t *e, uint8_t *buf, uint32_t cap,
                 uint32_t *len)
{
    if (od == 0 || e == 0 || buf == 0 || len == 0) {
        return OD_ABORT_GENERAL;
    }
    if (e->access == OD_ACC_WO) {
        return OD_ABORT_WRITE_ONLY;
    }
    if (cap < e->size) {
        return OD_ABORT_GENERAL;
    }
    uint64_t v = 0u;
    switch (e->src) {
    case OD_SRC_PARAM:
        v = field_get(od->shadow, e);
        break;
    case OD_SRC_CONST:
        v = e->ref;
        break;
    case OD_SRC_VALUE: {
        const uint32_t ab = od->value_read != 0
                                ? od->value_read(od->ctx, (od_value_t)e->ref, &v)
                                : OD_ABORT_GENERAL;
        if (ab != OD_ABORT_NONE) {
            return ab;
        }
        break;
    }
    default: { /* a packed record */
        uint32_t n;
        const od_entry_t *s = record_subs(e->ref, &n);
        uint32_t pos = 0u;
        for (uint32_t k = 0u; k < n && s != 0; k++) {
            if (pos + s[k].size > cap) {
                return OD_ABORT_GENERAL;
            }
            put_le(&buf[pos], field_get(od->shadow, &s[k]), s[k].size);
            pos += s[k].size;
        }
        *len = pos;
        return OD_ABORT_NONE;
    }
    }
    put_le(buf, v, e->size);
    *len = e->size;
    return OD_ABORT_NONE;
}

static uint32_t write_checks(const od_ctx_t *od, const od_entry_t *e)
{
    if (e->access == OD_ACC_RO || e->access == OD_ACC_CONST) {
        return OD_ABORT_READ_ONLY;
    }
    if (e->when == OD_WHEN_PREOP && !od->preop) {
        return OD_ABORT_STATE;
    }
    return OD_ABORT_NONE;
}

uint32_t od_write(od_ctx_t *od, const od_entry_t *e, const uint8_t *buf, uint32_t len)
{
    if (od == 0 || e == 0 || (buf == 0 && len > 0u)) {
        return OD_ABORT_GENERAL;
    }
    uint32_t ab = write_checks(od, e);
    if (ab != OD_ABORT_NONE) {
        return ab;
    }
    if (len != e->size) {
        return len > e->size ? OD_ABORT_TOO_LONG : OD_ABORT_TOO_SHORT;
    }
    if (e->src == OD_SRC_PACKED) {
        uint32_t n;
        const od_entry_t *s = record_subs(e->ref, &n);
        /* Every sub-object checked before any is written: all or nothing. */
        uint32_t pos = 0u;
        for (uint32_t k = 0u; k < n && s != 0; k++) {
            ab = write_checks(od, &s[k]);
            if (ab == OD_ABORT_NONE) {
                ab = range_abort(&s[k], get_le(&buf[pos], s[k].size));
            }
            if (ab != OD_ABORT_NONE) {
                return ab;
            }
            pos += s[k].size;
        }
        pos = 0u;
        for (uint32_t k = 0u; k < n && s != 0; k++) {
            field_set(od->shadow, &s[k], get_le(&buf[pos], s[k].size));
            pos += s[k].size;
        }
        return OD_ABORT_NONE;
    }
    const uint64_t bits = get_le(buf, len);
    if (e->src == OD_SRC_VALUE) {
        return od->value_write != 0 ? od->value_write(od->ctx, (od_value_t)e->ref, bits)
                                    : OD_ABORT_GENERAL;
    }
    if (e->src != OD_SRC_PARAM) {
        return OD_ABORT_READ_ONLY;
    }
    ab = range_abort(e, bits);
    if (ab != OD_ABORT_NONE) {
        return ab;
    }
    field_set(od->shadow, e, bits);
    return OD_ABORT_NONE;
}

uint32_t od_params_check(const fsw_params_t *p)
{
    if (p == 0) {
        return 0xFFFFFFFFu;
    }
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        if (e->src == OD_SRC_PARAM && range_abort(e, field_get(p, e)) != OD_ABORT_NONE) {
            return ((uint32_t)e->index << 8) | e->sub;
        }
    }
    return 0u;
}

uint32_t od_params_diff_preop(const fsw_params_t *a, const fsw_params_t *b)
{
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        if (e->src == OD_SRC_PARAM && e->when == OD_WHEN_PREOP && field_get(a, e) != field_get(b, e)) {
            return ((uint32_t)e->index << 8) | e->sub;
        }
    }
    return 0u;
}

uint32_t od_crc32(uint32_t crc, const uint8_t *p, uint32_t n)
{
    crc = ~crc;
    for (uint32_t i = 0u; i < n; i++) {
        crc ^= p[i];
        for (uint32_t b = 0u; b < 8u; b++) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return ~crc;
}
