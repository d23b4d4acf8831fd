/*
 * Strict numbers from text: the one parser of every host program's command line (sim/ and hil/
 * programs, tools), of the scenario files (sim/scenario) and of the fault specs (hil/fault).
 *
 * Grammar (ASCII only; no blanks, no underscores, no hexadecimal, nothing after the number):
 *   integer   [0-9]+                                   decimal, no sign, no wrap-around
 *   real      [+-]? ( [0-9]+ ( . [0-9]* )? | . [0-9]+ ) ( [eE] [+-]? [0-9]+ )?
 *             finite (1e400 is refused, not read as infinity; nan and inf are refused), the
 *             nearest double of the decimal text (glibc strtod rounds correctly, as Python's
 *             float() does; tests/py/test_cli.py holds the two against each other)
 *   duration  an unsigned real in seconds ([+]? then the real grammar) that is a whole number of
 *             microseconds exactly, decided on the decimal digits, not on a double:
 *             20.0000005 is refused, 20.000001 and 2e-6 are 20000001 and 2 us, 1.5e3 is 1.5e9 us
 * Every range is closed, [min, max], and given by the caller.
 *
 * Every error message names the option (or key) and quotes the value, e.g.
 *   --seed: `-1` is not a decimal integer (digits 0-9 only)
 *   --duration-s: `20.0000005` is not a whole number of microseconds
 *   --orbits: `1e12` is outside [0.001, 1000]
 * and is written to err (truncated to err_len, always NUL-terminated when err_len > 0). The
 * output is written only on success.
 */
#ifndef SIM_CLI_H
#define SIM_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/status.h"

/* Longest value text quoted in a message; longer values are cut with "...". */
#define SIM_CLI_QUOTE_MAX 40

/* Decimal unsigned integer in [min, max]. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM (not the
 * grammar), ADCS_E_RANGE (outside [min, max], including beyond 2^64 - 1). */
adcs_status_t sim_cli_u64(uint64_t *out, const char *opt, const char *text, uint64_t min,
                          uint64_t max, char *err, size_t err_len);

/* Real number in [min, max] (min <= max, both finite). Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM (not the grammar or not finite), ADCS_E_RANGE. */
adcs_status_t sim_cli_double(double *out, const char *opt, const char *text, double min,
                             double max, char *err, size_t err_len);

/* Duration in seconds -> whole microseconds in [min_us, max_us] (0 <= min_us <= max_us).
 * Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM (not the grammar, negative, or not whole
 * microseconds), ADCS_E_RANGE. */
adcs_status_t sim_cli_duration_us(int64_t *out_us, const char *opt, const char *text,
                                  int64_t min_us, int64_t max_us, char *err, size_t err_len);

/* One of n words; *index is its position. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM (the
 * message lists the words). */
adcs_status_t sim_cli_choice(size_t *index, const char *opt, const char *text,
                             const char *const *words, size_t n, char *err, size_t err_len);

/* The value of option argv[*i] (argv[*i + 1]), advancing *i; NULL with "OPT: missing value" in
 * err when there is none. */
const char *sim_cli_value(int argc, char *const *argv, int *i, char *err, size_t err_len);

/* The message for an argument no rule took: "unknown option --foo" for one that starts with
 * '-', else "unexpected argument `foo`". Returns ADCS_E_PARAM. */
adcs_status_t sim_cli_unknown(const char *arg, char *err, size_t err_len);

/* printf into err (truncated to err_len, NUL-terminated; nothing when err is NULL or err_len 0):
 * the message writer of the parsers built on this one (scenario, fault specs). */
void sim_cli_errf(char *err, size_t err_len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Writes text into buf as a quoted value for a message (cut to SIM_CLI_QUOTE_MAX characters,
 * bytes outside printable ASCII as \xNN). Returns buf. */
const char *sim_cli_quote(char *buf, size_t len, const char *text);

#endif /* SIM_CLI_H */
