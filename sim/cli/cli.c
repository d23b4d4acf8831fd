/* Strict numbers from text; see sim/include/sim/cli.h for the grammar and the messages. */
#include "sim/cli.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sim_cli_errf(char *err, size_t len, const char *fmt, ...)
{
    if (err == NULL || len == 0u) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(err, len, fmt, ap);
    va_end(ap);
}


static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

const char *sim_cli_quote(char *buf, size_t len, const char *text)
{
    if (buf == NULL || len == 0u) {
        return "";
    }
    size_t o = 0u;
    size_t n = 0u;
    buf[0] = '\0';
    if (text == NULL) {
        (void)snprintf(buf, len, "(null)");
        return buf;
    }
    /* Bounded by the text and by the buffer. */
    for (const char *p = text; *p != '\0' && o + 5u < len; p++, n++) {
        if (n == SIM_CLI_QUOTE_MAX) {
            if (o + 4u <= len) {
                memcpy(buf + o, "...", 3u);
                o += 3u;
            }
            break;
        }
        unsigned char c = (unsigned char)*p;
        if (c >= 0x20u && c < 0x7Fu) {
            buf[o++] = (char)c;
        } else {
            (void)snprintf(buf + o, len - o, "\\x%02X", (unsigned)c);
            o += 4u;
        }
    }
    buf[o < len ? o : len - 1u] = '\0';
    return buf;
}

/* Length of the longest prefix of s in the real grammar ('-' allowed when sign_ok), 0 when
 * there is none. */
static size_t scan_real(const char *s, bool sign_ok)
{
    size_t i = 0u;
    if (s[i] == '+' || (sign_ok && s[i] == '-')) {
        i++;
    }
    size_t int_digits = 0u;
    while (is_digit(s[i])) {
        i++;
        int_digits++;
    }
    size_t frac_digits = 0u;
    if (s[i] == '.') {
        i++;
        while (is_digit(s[i])) {
            i++;
            frac_digits++;
        }
    }
    if (int_digits == 0u && frac_digits == 0u) {
        return 0u;
    }
    if (s[i] == 'e' || s[i] == 'E') {
        size_t j = i + 1u;
        if (s[j] == '+' || s[j] == '-') {
            j++;
        }
        if (!is_digit(s[j])) {
            return 0u; /* "1e" and "1e+" are not numbers */
        }
        while (is_digit(s[j])) {
            j++;
        }
        i = j;
    }
    return i;
}

adcs_status_t sim_cli_u64(uint64_t *out, const char *opt, const char *text, uint64_t min,
                          uint64_t max, char *err, size_t err_len)
{
    if (out == NULL || opt == NULL || text == NULL) {
        sim_cli_errf(err, err_len, "%s: no value", opt != NULL ? opt : "?");
        return ADCS_E_NULL;
    }
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    size_t n = 0u;
    while (is_digit(text[n])) {
        n++;
    }
    if (n == 0u || text[n] != '\0') {
        sim_cli_errf(err, err_len, "%s: `%s` is not a decimal integer (digits 0-9 only)", opt,
             sim_cli_quote(q, sizeof q, text));
        return ADCS_E_PARAM;
    }
    uint64_t v = 0u;
    bool over = false;
    for (size_t i = 0u; i < n; i++) {
        const uint64_t d = (uint64_t)(text[i] - '0');
        if (v > (UINT64_MAX - d) / 10u) {
            over = true;
            break;
        }
        v = v * 10u + d;
    }
    if (over || v < min || v > max) {
        sim_cli_errf(err, err_len, "%s: `%s` is outside [%llu, %llu]", opt,
             sim_cli_quote(q, sizeof q, text), (unsigned long long)min, (unsigned long long)max);
        return ADCS_E_RANGE;
    }
    *out = v;
    return ADCS_OK;
}

adcs_status_t sim_cli_double(double *out, const char *opt, const char *text, double min,
                             double max, char *err, size_t err_len)
{
    if (out == NULL || opt == NULL || text == NULL) {
        sim_cli_errf(err, err_len, "%s: no value", opt != NULL ? opt : "?");
        return ADCS_E_NULL;
    }
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    const size_t n = scan_real(text, true);
    if (n == 0u || text[n] != '\0') {
        sim_cli_errf(err, err_len, "%s: `%s` is not a decimal number", opt,
             sim_cli_quote(q, sizeof q, text));
        return ADCS_E_PARAM;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    /* The grammar is a subset of strtod's: it consumes exactly what scan_real did. */
    if (end != text + n) {
        sim_cli_errf(err, err_len, "%s: `%s` is not a decimal number", opt,
             sim_cli_quote(q, sizeof q, text));
        return ADCS_E_PARAM;
    }
    if (!isfinite(v)) {
        sim_cli_errf(err, err_len, "%s: `%s` is beyond the range of a double (%g)", opt,
             sim_cli_quote(q, sizeof q, text), DBL_MAX);
        return ADCS_E_PARAM;
    }
    if (!(v >= min && v <= max)) {
        sim_cli_errf(err, err_len, "%s: `%s` is outside [%.9g, %.9g]", opt,
             sim_cli_quote(q, sizeof q, text), min, max);
        return ADCS_E_RANGE;
    }
    *out = v;
    return ADCS_OK;
}

/* "12.5" for 12500000 us: seconds with the microseconds, trailing zeros dropped. */
static const char *us_text(char *buf, size_t len, int64_t us)
{
    const long long s = (long long)(us / 1000000);
    const long long f = (long long)(us % 1000000);
    if (f == 0) {
        (void)snprintf(buf, len, "%lld", s);
        return buf;
    }
    (void)snprintf(buf, len, "%lld.%06lld", s, f);
    size_t n = strlen(buf);
    while (n > 0u && buf[n - 1u] == '0') {
        buf[--n] = '\0';
    }
    return buf;
}

adcs_status_t sim_cli_duration_us(int64_t *out_us, const char *opt, const char *text,
                                  int64_t min_us, int64_t max_us, char *err, size_t err_len)
{
    if (out_us == NULL || opt == NULL || text == NULL) {
        sim_cli_errf(err, err_len, "%s: no value", opt != NULL ? opt : "?");
        return ADCS_E_NULL;
    }
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    char lo[32];
    char hi[32];
    const size_t n = scan_real(text, false);
    if (n == 0u || text[n] != '\0') {
        if (text[0] == '-' && scan_real(text, true) == strlen(text)) {
            sim_cli_errf(err, err_len, "%s: `%s` is negative (a duration in seconds)", opt,
                 sim_cli_quote(q, sizeof q, text));
        } else {
            sim_cli_errf(err, err_len, "%s: `%s` is not a duration in seconds", opt,
                 sim_cli_quote(q, sizeof q, text));
        }
        return ADCS_E_PARAM;
    }
    /* value = N x 10^shift us: N the significant digits up to the last non-zero one (L of
     * them, of T significant digits in all), shift = exp - frac + 6 + (T - L). Only the first
     * 19 significant digits are kept: a whole number with more than 19 is beyond 2^63 us. */
    size_t i = (text[0] == '+') ? 1u : 0u;
    char keep[19];
    long long t_sig = 0;   /* T */
    long long l_sig = 0;   /* L */
    long long frac = 0;
    bool in_frac = false;
    for (; text[i] != '\0' && text[i] != 'e' && text[i] != 'E'; i++) {
        if (text[i] == '.') {
            in_frac = true;
            continue;
        }
        if (in_frac) {
            frac++;
        }
        if (t_sig == 0 && text[i] == '0') {
            continue; /* leading zero */
        }
        t_sig++;
        if (t_sig <= (long long)sizeof keep) {
            keep[t_sig - 1] = text[i];
        }
        if (text[i] != '0') {
            l_sig = t_sig;
        }
    }
    long long ex = 0;
    if (text[i] == 'e' || text[i] == 'E') {
        i++;
        const bool neg = text[i] == '-';
        if (text[i] == '+' || text[i] == '-') {
            i++;
        }
        for (; is_digit(text[i]); i++) {
            if (ex < 100000000LL) { /* saturates: far beyond any meaning either way */
                ex = ex * 10 + (text[i] - '0');
            }
        }
        ex = neg ? -ex : ex;
    }
    int64_t us = 0;
    bool too_large = false;
    if (l_sig > 0) {
        const long long shift = ex - frac + 6 + (t_sig - l_sig);
        if (shift < 0) {
            sim_cli_errf(err, err_len, "%s: `%s` is not a whole number of microseconds", opt,
                 sim_cli_quote(q, sizeof q, text));
            return ADCS_E_PARAM;
        }
        if (l_sig + shift > 19) {
            too_large = true;
        } else {
            uint64_t v = 0u;
            for (long long k = 0; k < l_sig; k++) {
                v = v * 10u + (uint64_t)(keep[k] - '0');
            }
            for (long long k = 0; k < shift && !too_large; k++) {
                too_large = v > (uint64_t)INT64_MAX / 10u;
                v *= 10u;
            }
            too_large = too_large || v > (uint64_t)INT64_MAX;
            us = too_large ? 0 : (int64_t)v;
        }
    }
    if (too_large || us < min_us || us > max_us) {
        sim_cli_errf(err, err_len, "%s: `%s` s is outside [%s, %s] s", opt,
             sim_cli_quote(q, sizeof q, text), us_text(lo, sizeof lo, min_us),
             us_text(hi, sizeof hi, max_us));
        return ADCS_E_RANGE;
    }
    *out_us = us;
    return ADCS_OK;
}

adcs_status_t sim_cli_choice(size_t *index, const char *opt, const char *text,
                             const char *const *words, size_t n, char *err, size_t err_len)
{
    if (index == NULL || opt == NULL || text == NULL || words == NULL) {
        sim_cli_errf(err, err_len, "%s: no value", opt != NULL ? opt : "?");
        return ADCS_E_NULL;
    }
    for (size_t k = 0u; k < n; k++) {
        if (words[k] != NULL && strcmp(text, words[k]) == 0) {
            *index = k;
            return ADCS_OK;
        }
    }
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    char list[256];
    size_t o = 0u;
    list[0] = '\0';
    for (size_t k = 0u; k < n && o + 1u < sizeof list; k++) {
        int w = snprintf(list + o, sizeof list - o, "%s%s", k > 0u ? ", " : "",
                         words[k] != NULL ? words[k] : "?");
        if (w < 0) {
            break;
        }
        o += (size_t)w;
    }
    sim_cli_errf(err, err_len, "%s: `%s` is not one of %s", opt, sim_cli_quote(q, sizeof q, text), list);
    return ADCS_E_PARAM;
}

const char *sim_cli_value(int argc, char *const *argv, int *i, char *err, size_t err_len)
{
    if (argv == NULL || i == NULL || *i < 0 || *i >= argc) {
        sim_cli_errf(err, err_len, "?: missing value");
        return NULL;
    }
    if (*i + 1 >= argc) {
        sim_cli_errf(err, err_len, "%s: missing value", argv[*i]);
        return NULL;
    }
    *i += 1;
    return argv[*i];
}

adcs_status_t sim_cli_unknown(const char *arg, char *err, size_t err_len)
{
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    if (arg != NULL && arg[0] == '-') {
        sim_cli_errf(err, err_len, "unknown option %s", sim_cli_quote(q, sizeof q, arg));
    } else {
        sim_cli_errf(err, err_len, "unexpected argument `%s`", sim_cli_quote(q, sizeof q, arg));
    }
    return ADCS_E_PARAM;
}
