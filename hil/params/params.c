/*
 * The ground's parameter table (hil/params.h). One descriptor per field ties its SI value to
 * its object in the flight dictionary with one scale: flight = round(SI x scale), and the
 * builder's defaults come back from the dictionary's defaults as SI = flight / scale. The
 * descriptors are generated from the dictionary description (fsw/od/adcs_od.toml, "si" of each
 * parameter: params_gen.inc), and the validator holds each field to its object's range in the
 * dictionary: the description is the one home of every default that does not come from the
 * scenario, of every object, scale and single-field range, and each conversion is written once.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/bdot.h"
#include "adcs/consts.h"
#include "hil/params.h"
#include "sim/env_plant.h"


typedef enum {
    SC_FIXED = 0,       /* flight = SI x scale */
    SC_PER_CYCLE = 1,   /* flight = SI / cycle_s (a time in control cycles) */
} scale_kind_t;

typedef struct {
    const char *name;
    const char *unit;
    size_t off;         /* the double in hil_params_t */
    uint16_t index;     /* its object in the dictionary */
    uint8_t sub;
    scale_kind_t kind;
    double scale;
} desc_t;

#define F(field) offsetof(hil_params_t, field)
static const desc_t descs[] = {
#include "params_gen.inc"
};
#undef F
#define N_DESCS (sizeof(descs) / sizeof(descs[0]))

/* Why the flight software refuses a set: the rule of each record's consistency check and what
 * to change (fsw/od/adcs_od.toml [[refusal]], refusals_gen.inc). */
typedef struct {
    uint32_t code;      /* 0x2F00:3: index << 8 | sub */
    const char *rule;
    const char *fix;
} refusal_t;

static const refusal_t refusals[] = {
#include "refusals_gen.inc"
};
#define N_REFUSALS (sizeof(refusals) / sizeof(refusals[0]))

const char *hil_params_refusal_rule(uint32_t code, const char **fix)
{
    for (size_t k = 0; k < N_REFUSALS; k++) {
        if (refusals[k].code == code) {
            if (fix != 0) {
                *fix = refusals[k].fix;
            }
            return refusals[k].rule;
        }
    }
    if (fix != 0) {
        *fix = 0;
    }
    return 0;
}

static double *field(hil_params_t *p, const desc_t *d)
{
    return (double *)((char *)p + d->off);
}

static double cfield(const hil_params_t *p, const desc_t *d)
{
    return *(const double *)((const char *)p + d->off);
}

static double scale_of(const hil_params_t *p, const desc_t *d)
{
    return d->kind == SC_PER_CYCLE ? 1.0 / p->cycle_s : d->scale;
}

/* The raw field of a dictionary entry, as signed or unsigned 64-bit. */
static void raw_put(fsw_params_t *raw, const od_entry_t *e, int64_t v)
{
    uint8_t *f = (uint8_t *)raw + e->ref;
    switch (e->size) {
    case 1u: {
        const uint8_t x = (uint8_t)v;
        memcpy(f, &x, 1u);
        break;
    }
    case 2u: {
        const uint16_t x = (uint16_t)v;
        memcpy(f, &x, 2u);
        break;
    }
    case 4u: {
        const uint32_t x = (uint32_t)v;
        memcpy(f, &x, 4u);
        break;
    }
    default: {
        const uint64_t x = (uint64_t)v;
        memcpy(f, &x, 8u);
        break;
    }
    }
}

static double raw_get(const fsw_params_t *raw, const od_entry_t *e)
{
    const uint8_t *f = (const uint8_t *)raw + e->ref;
    switch (e->size) {
    case 1u: {
        uint8_t x;
        memcpy(&x, f, 1u);
        return e->is_signed ? (double)(int8_t)x : (double)x;
    }
    case 2u: {
        uint16_t x;
        memcpy(&x, f, 2u);
        return e->is_signed ? (double)(int16_t)x : (double)x;
    }
    case 4u: {
        uint32_t x;
        memcpy(&x, f, 4u);
        return e->is_signed ? (double)(int32_t)x : (double)x;
    }
    default: {
        uint64_t x;
        memcpy(&x, f, 8u);
        return e->is_signed ? (double)(int64_t)x : (double)x;
    }
    }
}

/* The object's range in the dictionary (the bits of its type, adcs/od.h). */
static void od_range_of(const od_entry_t *e, double *lo, double *hi)
{
    if (e->size == 8u) {
        const od_range64_t *r = &od_ranges64[e->range];
        *lo = e->is_signed ? (double)(int64_t)r->min_bits : (double)r->min_bits;
        *hi = e->is_signed ? (double)(int64_t)r->max_bits : (double)r->max_bits;
    } else {
        const od_range_t *r = &od_ranges[e->range];
        *lo = e->is_signed ? (double)(int32_t)r->min_bits : (double)r->min_bits;
        *hi = e->is_signed ? (double)(int32_t)r->max_bits : (double)r->max_bits;
    }
}

/* The dictionary defaults, in SI. */
static void from_flight(hil_params_t *p, const fsw_params_t *raw)
{
    /* the cycle first: the per-cycle scales need it */
    const od_entry_t *ce = od_find(OD_IX_CYCLE_US, OD_SUB_CYCLE_US);
    p->cycle_s = raw_get(raw, ce) / 1e6;
    for (size_t k = 0; k < N_DESCS; k++) {
        const od_entry_t *e = od_find(descs[k].index, descs[k].sub);
        *field(p, &descs[k]) = raw_get(raw, e) / scale_of(p, &descs[k]);
    }
    p->uplink.j2 = raw->up_j2 != 0u;
}

void hil_params_opts_default(hil_params_opts_t *o)
{
    o->law = FSW_NODE_LAW_ADCS;
    o->bdot_gain = 1.0;
    o->point_k = 0.0;
    o->m_max_Am2 = 0.192;
    o->pulse_s = 0.0;
    o->know_src = 0.0;
    o->tilt_on = 0.0;
}

adcs_status_t hil_params_build(hil_params_t *p, const sim_scenario_t *sc, const hil_params_opts_t *o,
                               char *err, size_t cap)
{
    if (p == 0 || sc == 0 || o == 0) {
        return ADCS_E_NULL;
    }
    memset(p, 0, sizeof(*p));
    from_flight(p, &fsw_params_default);
    p->law = (double)o->law;
    p->initial_mode = o->law == FSW_NODE_LAW_BDOT     ? (double)FSW_MODE_DETUMBLE
                      : o->law == FSW_NODE_LAW_MANUAL ? (double)FSW_MODE_SCRIPTED
                                                      : (double)FSW_MODE_SAFE;
    if (llround(p->cycle_s * 1e6) != (long long)sc->control_period_us) {
        snprintf(err, cap, "control_period_s: the flight cycle is %.3f s", p->cycle_s);
        return ADCS_E_PARAM;
    }
    if (o->pulse_s > 0.0) {
        p->pulse_s = o->pulse_s;
    }
    if (hil_uplink_elements(&p->uplink, sc) != ADCS_OK) {
        snprintf(err, cap, "orbit: the ground cannot fit mean elements to it");
        return ADCS_E_RANGE;
    }
    /* B-dot: Avanzini-Giulietti k = 2 n (1 + sin xi_m) J_min with the uplink's mean motion and
     * the orbit inclination folded into [0, 90] deg as xi_m (adcs/bdot.h) */
    const double *in = sc->inertia_p_kgm2;
    const double jmin = fmin(in[0], fmin(in[1], in[2]));
    double xi = p->uplink.i_rad;
    xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
    float k_ag;
    if (!(o->bdot_gain > 0.0 && o->bdot_gain <= 100.0) ||
        bdot_float_gain_ag((float)p->uplink.n_rad_s, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
        snprintf(err, cap, "bdot.k_Nms: no gain for this gain factor and scenario");
        return ADCS_E_PARAM;
    }
    p->bdot_k_Nms = o->bdot_gain * (double)k_ag;
    for (int i = 0; i < 3; i++) {
        p->bdot_m_max_Am2[i] = o->m_max_Am2;
        p->point_m_max_Am2[i] = o->m_max_Am2;
        p->inertia_kgm2[i] = in[i];
    }
    p->point_k = o->point_k > 0.0 ? o->point_k : fmin(5e-5 * in[1] / 0.0425, 7.0);
    /* estimation: the source chosen, the Sun model's epoch from the scenario's (TT); the sun
     * sensors' calibration stays the dictionary's nominal layout (what a ground team knows
     * before flight: the board's true misalignments and gain errors are not uploaded) */
    if (!(o->know_src == 0.0 || o->know_src == 1.0)) {
        snprintf(err, cap, "est.src: 0 (star tracker) or 1 (MEKF)");
        return ADCS_E_PARAM;
    }
    p->est_src = o->know_src;
    p->tilt_on = o->tilt_on;
    p->est_tt0_s = env_plant_days_tt(&sc->epoch, 0.0) * 86400.0;
    return ADCS_OK;
}

adcs_status_t hil_params_to_flight(const hil_params_t *p, fsw_params_t *raw, char *err, size_t cap)
{
    if (p == 0 || raw == 0) {
        return ADCS_E_NULL;
    }
    *raw = fsw_params_default;
    for (size_t k = 0; k < N_DESCS; k++) {
        const desc_t *d = &descs[k];
        const od_entry_t *e = od_find(d->index, d->sub);
        const double v = cfield(p, d) * scale_of(p, d);
        /* the range of the entry's type (the dictionary's own range is the flight's check) */
        const double lo = e->is_signed ? -ldexp(1.0, 8 * e->size - 1) : 0.0;
        const double hi = e->is_signed ? ldexp(1.0, 8 * e->size - 1) - 1.0 : ldexp(1.0, 8 * e->size) - 1.0;
        if (!isfinite(v) || v < lo - 0.5 || v > hi + 0.5) {
            snprintf(err, cap, "%s: %.17g does not fit its flight format", d->name, cfield(p, d));
            return ADCS_E_RANGE;
        }
        if (e->size == 8u && !e->is_signed) {
            raw_put(raw, e, (int64_t)(uint64_t)llround(v));
        } else {
            raw_put(raw, e, (int64_t)llround(v));
        }
    }
    raw->up_j2 = p->uplink.j2 ? 1u : 0u;
    return ADCS_OK;
}

adcs_status_t hil_params_validate(const hil_params_t *p, const fsw_node_binding_t *b, char *err,
                                  size_t cap)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    /* every field in its object's range (the dictionary's, the flight's own check) */
    fsw_params_t raw;
    if (hil_params_to_flight(p, &raw, err, cap) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    for (size_t k = 0; k < N_DESCS; k++) {
        const desc_t *d = &descs[k];
        const od_entry_t *e = od_find(d->index, d->sub);
        double lo, hi;
        od_range_of(e, &lo, &hi);
        const double v = raw_get(&raw, e);
        if (v < lo || v > hi) {
            const double s = scale_of(p, d);
            snprintf(err, cap, "%s: %.9g outside [%.9g, %.9g] %s", d->name, cfield(p, d), lo / s,
                     hi / s, d->unit);
            return ADCS_E_PARAM;
        }
    }
    /* Kepler's third law between the two uplinked elements (the flight checks 1 %). */
    const double a = p->uplink.a_m, n = p->uplink.n_rad_s;
    if (fabs(n * n * a * a * a / ADCS_MU_EARTH_M3_S2 - 1.0) > 0.01) {
        snprintf(err, cap, "uplink.n_rad_s: n^2 a^3 differs from mu by more than 1 %%");
        return ADCS_E_PARAM;
    }
    uint32_t refusal = 0u;
    if (fsw_node_params_check(b != 0 ? b : &fsw_node_binding_fixed, &raw, &refusal) != ADCS_OK) {
        /* name the first field of the refused object or record */
        const char *name = "?";
        for (size_t k = 0; k < N_DESCS; k++) {
            const uint32_t key = ((uint32_t)descs[k].index << 8) | descs[k].sub;
            const bool hit = (refusal & 0xFFu) != 0u ? key == refusal
                                                      : descs[k].index == (refusal >> 8);
            if (hit) {
                name = descs[k].name;
                break;
            }
        }
        const char *fix = 0;
        const char *rule = hil_params_refusal_rule(refusal, &fix);
        if (rule != 0) {
            snprintf(err, cap, "%s: the flight software refuses the set (object 0x%04X:%u): %s; %s",
                     name, (unsigned)(refusal >> 8), (unsigned)(refusal & 0xFFu), rule, fix);
        } else {
            snprintf(err, cap,
                     "%s: the flight software refuses the set (object 0x%04X:%u): outside its range "
                     "in the flight format (docs/reference/object-dictionary.md)",
                     name, (unsigned)(refusal >> 8), (unsigned)(refusal & 0xFFu));
        }
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t hil_params_set(hil_params_t *p, const char *name, const char *value, char *err,
                             size_t cap)
{
    if (p == 0 || name == 0 || value == 0) {
        return ADCS_E_NULL;
    }
    for (size_t k = 0; k < N_DESCS; k++) {
        if (strcmp(descs[k].name, name) != 0) {
            continue;
        }
        char *end = 0;
        errno = 0;
        const double v = strtod(value, &end);
        if (end == value || *end != '\0' || errno == ERANGE || !isfinite(v)) {
            snprintf(err, cap, "%s: '%s' is not a finite number", name, value);
            return ADCS_E_PARAM;
        }
        *field(p, &descs[k]) = v;
        return ADCS_OK;
    }
    if (strcmp(name, "uplink.j2") == 0 && (strcmp(value, "0") == 0 || strcmp(value, "1") == 0)) {
        p->uplink.j2 = value[0] == '1';
        return ADCS_OK;
    }
    snprintf(err, cap, "%s: no such parameter (adcs-sil --print-params lists them)", name);
    return ADCS_E_PARAM;
}

int hil_params_print(const hil_params_t *p, FILE *out)
{
    int n = 0;
    for (size_t k = 0; k < N_DESCS; k++) {
        fprintf(out, "%s %.17g %s\n", descs[k].name, cfield(p, &descs[k]), descs[k].unit);
        n++;
    }
    fprintf(out, "uplink.j2 %d\n", p->uplink.j2 ? 1 : 0);
    return n + 1;
}
