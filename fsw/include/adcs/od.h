/*
 * The object dictionary of the onboard computer (CiA 301 style): entries generated from
 * fsw/od/adcs_od.toml by tools/od_gen.py (adcs/od_gen.h, fsw/od/od_gen.c), read and written by
 * the SDO server (adcs/sdo.h) with CiA 301 abort codes. No heap, integer only.
 *
 * An entry is a parameter (a field of fsw_params_t, range-checked on write), a node variable
 * (od_value_t: read and written through the node's callbacks), a constant (a record's highest
 * sub-index) or a packed view of a record (a DOMAIN holding every sub-object of the record in
 * order, little-endian, written all or nothing). Values travel little-endian, as in CANopen.
 */
#ifndef ADCS_OD_H
#define ADCS_OD_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/od_gen.h"

/* CiA 301 SDO abort codes (the subset this dictionary answers with). */
#define OD_ABORT_NONE 0x00000000u
#define OD_ABORT_TOGGLE 0x05030000u       /* toggle bit not alternated */
#define OD_ABORT_TIMEOUT 0x05040000u      /* SDO protocol timed out */
#define OD_ABORT_COMMAND 0x05040001u      /* client/server command specifier not valid */
#define OD_ABORT_WRITE_ONLY 0x06010001u   /* attempt to read a write-only object */
#define OD_ABORT_READ_ONLY 0x06010002u    /* attempt to write a read-only object */
#define OD_ABORT_NO_OBJECT 0x06020000u    /* object does not exist in the dictionary */
#define OD_ABORT_LENGTH 0x06070010u       /* data type does not match, length does not match */
#define OD_ABORT_TOO_LONG 0x06070012u     /* length of service parameter too high */
#define OD_ABORT_TOO_SHORT 0x06070013u    /* length of service parameter too low */
#define OD_ABORT_NO_SUB 0x06090011u       /* sub-index does not exist */
#define OD_ABORT_VALUE 0x06090030u        /* invalid value for parameter */
#define OD_ABORT_VALUE_HIGH 0x06090031u   /* value of parameter written too high */
#define OD_ABORT_VALUE_LOW 0x06090032u    /* value of parameter written too low */
#define OD_ABORT_GENERAL 0x08000000u      /* general error */
#define OD_ABORT_STORE 0x08000020u        /* data cannot be transferred or stored */
#define OD_ABORT_STATE 0x08000022u        /* ... because of the present device state */

/* An entry's access over SDO: constant, read-only, write-only, read-write. */
typedef enum { OD_ACC_CONST = 0, OD_ACC_RO = 1, OD_ACC_WO = 2, OD_ACC_RW = 3 } od_access_t;
/* When an entry may be written: in any NMT state, or only pre-operational. */
typedef enum { OD_WHEN_ANY = 0, OD_WHEN_PREOP = 1 } od_when_t;
/* Where an entry's value lives (the kinds of entry of the file's description). */
typedef enum { OD_SRC_PARAM = 0, OD_SRC_VALUE = 1, OD_SRC_CONST = 2, OD_SRC_PACKED = 3 } od_src_t;

#define OD_TYPE_BOOLEAN 0x0001u /* CiA 301 data type code of BOOLEAN */
#define OD_TYPE_DOMAIN 0x000Fu  /* CiA 301 data type code of DOMAIN */

/* A parameter's range. Entries share them: each distinct range is held once, a 64-bit type's
 * in od_ranges64 (the two's-complement bits of a signed type), any other's in od_ranges as the
 * low 32 bits (sign-extended for a signed type). */
typedef struct {
    uint32_t min_bits;  /* smallest value accepted (its low 32 bits) */
    uint32_t max_bits;  /* largest value accepted (its low 32 bits) */
} od_range_t;
/* The range of a 64-bit parameter (as od_range_t, all 64 bits). */
typedef struct {
    uint64_t min_bits;  /* smallest value accepted */
    uint64_t max_bits;  /* largest value accepted */
} od_range64_t;

/* One entry, 10 bytes: the 16-bit fields first, then the bytes, the flags in one byte (the
 * table is most of the dictionary's flash on the Cortex-M3 image). The generator writes the
 * initialisers in this order. No name: the EDS (fsw/od/adcs_obc.eds) has them. */
typedef struct {
    uint16_t index;     /* object index */
    uint16_t type;      /* CiA 301 data type code */
    uint16_t ref;       /* PARAM: offset in fsw_params_t; VALUE: od_value_t; CONST: the value;
                           PACKED: the record's index */
    uint8_t sub;        /* sub-index */
    uint8_t size;       /* bytes on the bus (a DOMAIN: its fixed size) */
    uint8_t range;      /* PARAM: its range, od_ranges64[range] if size is 8, else od_ranges[range];
                           otherwise 0 and unused */
    uint8_t is_signed : 1; /* a signed type (ranges compared as signed) */
    uint8_t access : 2; /* od_access_t */
    uint8_t when : 1;   /* od_when_t */
    uint8_t src : 2;    /* od_src_t */
} od_entry_t;

/* Every entry, sorted by index and sub-index (generated, fsw/od/od_gen.c). */
extern const od_entry_t od_entries[OD_N_ENTRIES];
/* The distinct ranges of the parameters up to 32 bits (generated). */
extern const od_range_t od_ranges[OD_N_RANGES];
/* The distinct ranges of the 64-bit parameters (generated). */
extern const od_range64_t od_ranges64[OD_N_RANGES64];
/* The dictionary's default parameter set (adcs_od.toml's defaults; generated). */
extern const fsw_params_t fsw_params_default;

/* What the dictionary needs of its node: the parameter set writes go to, the node's state,
 * and its variables. */
typedef struct {
    fsw_params_t *shadow;   /* the set SDO writes go to (made active by a commit) */
    bool preop;         /* the node is in NMT pre-operational: OD_WHEN_PREOP objects writable */
    /* A node variable: read into *v, or written from v; return an abort code (0: done). */
    uint32_t (*value_read)(void *ctx, od_value_t id, uint64_t *v);
    uint32_t (*value_write)(void *ctx, od_value_t id, uint64_t v); /* a node variable written from v */
    void *ctx;          /* the callbacks' ctx */
} od_ctx_t;

/* The entry (index, sub), or NULL. */
const od_entry_t *od_find(uint16_t index, uint8_t sub);
/* Does any entry have this index? (tells OD_ABORT_NO_OBJECT from OD_ABORT_NO_SUB) */
bool od_index_exists(uint16_t index);
/* The abort code for a request on (index, sub) that found no entry. */
uint32_t od_missing_abort(uint16_t index);

/* Reads entry e into buf[0..*len-1] (cap >= e->size). Returns 0 or an abort code. */
uint32_t od_read(const od_ctx_t *od, const od_entry_t *e, uint8_t *buf, uint32_t cap,
                 uint32_t *len);
/* Writes len bytes to entry e: access, node state, length and range checked, nothing written
 * unless every check passes. Returns 0 or an abort code. */
uint32_t od_write(od_ctx_t *od, const od_entry_t *e, const uint8_t *buf, uint32_t len);

/* Range-checks every parameter of p against the dictionary. Returns 0, or index << 8 | sub
 * of the first one out of range. */
uint32_t od_params_check(const fsw_params_t *p);

/* The first OD_WHEN_PREOP parameter in which a and b differ: index << 8 | sub, or 0. */
uint32_t od_params_diff_preop(const fsw_params_t *a, const fsw_params_t *b);

/* CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of n bytes, continuing from crc (0 to
 * start). */
uint32_t od_crc32(uint32_t crc, const uint8_t *p, uint32_t n);

#endif /* ADCS_OD_H */
