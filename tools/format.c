/* Output formatting: CSV fields, JSON strings and numbers, quoted text. */
#include "cli.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- numbers: the shortest decimal that reads back to the same float ---- */

/* "%.*e" of v with `digits` significant digits reads back (strtof) as f. */
static int float_round_trips(char *buf, size_t cap, int digits, float f)
{
    snprintf(buf, cap, "%.*e", digits - 1, (double)f);
    return strtof(buf, NULL) == f;
}

/* The decimal exponent of the "%e" text in buf. */
static int text_exponent(const char *buf)
{
    const char *e = strchr(buf, 'e');
    return e ? atoi(e + 1) : 0;
}

const char *cli_number_text(double v, char *buf, size_t cap)
{
    float f;
    int digits, exponent, precision;
    if (!isfinite(v) || fabs(v) > FLT_MAX) {
        /* NaN, infinities as %.9g; doubles beyond the float range: %.17g */
        snprintf(buf, cap, isfinite(v) ? "%.17g" : "%.9g", v);
        return buf;
    }
    f = (float)v;
    /* from 6 digits down while the number still reads back, else up to 9
     * (9 always do: float32 needs at most 9 significant digits) */
    digits = 6;
    if (float_round_trips(buf, cap, digits, f)) {
        while (digits > 1 && float_round_trips(buf, cap, digits - 1, f)) digits--;
    } else {
        while (digits < 9 && !float_round_trips(buf, cap, ++digits, f))
            ;
    }
    float_round_trips(buf, cap, digits, f);
    exponent = text_exponent(buf);
    /* %g with as many digits as the integer part needs below 1e9, so that
     * 1000 stays 1000 (not 1e+03), as %.9g wrote it */
    precision = exponent >= digits && exponent < 9 ? exponent + 1 : digits;
    snprintf(buf, cap, "%.*g", precision, (double)f);
    return buf;
}

void cli_put_number(FILE *out, double v)
{
    char buf[CLI_NUMBER_MAX];
    fputs(cli_number_text(v, buf, sizeof buf), out);
}

static int csv_needs_quotes(const char *s)
{
    return s != NULL && strpbrk(s, ",\"") != NULL;
}

/* A cell a spreadsheet would run as a formula (the common CSV-injection
 * guidance: cells starting with = + - @). */
static int csv_formula_start(const char *s)
{
    return s[0] == '=' || s[0] == '+' || s[0] == '-' || s[0] == '@';
}

/* One byte or UTF-8 sequence of a file-controlled string, made safe for a
 * text file: control characters (C0, DEL, C1) become '?', a byte that is
 * no valid UTF-8 is read as Latin-1 and written as UTF-8 (the rule of the
 * JSON output), `quote` (if not 0) is doubled.  Returns the bytes used. */
static size_t put_clean_char(FILE *out, const unsigned char *s, int quote)
{
    uint32_t cp;
    size_t n;
    if (*s < 0x20 || *s == 0x7f) {
        fputc('?', out);
        return 1;
    }
    if (*s < 0x80) {
        if (quote && *s == quote) fputc(quote, out);
        fputc(*s, out);
        return 1;
    }
    n = cli_utf8_decode(s, &cp);
    if (n == 0) {
        cp = *s;
        n = 1;
    }
    if (cp < 0xa0) {
        fputc('?', out);
    } else if (n == 1) {
        fputc(0xc0 | (int)(cp >> 6), out);
        fputc(0x80 | (int)(cp & 0x3fu), out);
    } else {
        fwrite(s, 1, n, out);
    }
    return n;
}

void text_clean(FILE *out, const char *str, int quote)
{
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    while (*s) s += put_clean_char(out, s, quote);
}

void csv_field(FILE *out, const char *s, const char *suffix)
{
    int formula;
    if (s == NULL) s = "";
    formula = csv_formula_start(s);
    if (formula || csv_needs_quotes(s) || csv_needs_quotes(suffix)) {
        fputc('"', out);
        if (formula) fputc('\'', out); /* shown as text, not run */
        text_clean(out, s, '"');
        text_clean(out, suffix, '"');
        fputc('"', out);
    } else {
        text_clean(out, s, 0);
        text_clean(out, suffix, 0);
    }
}

void csv_xyz_fields(FILE *out, const char *label)
{
    static const char *const suffix[3] = {"_X", "_Y", "_Z"};
    int c;
    for (c = 0; c < 3; c++) {
        fputc(',', out);
        csv_field(out, label, suffix[c]);
    }
}

void csv_number(FILE *out, double v)
{
    if (!isnan(v)) cli_put_number(out, v);
}

size_t cli_utf8_decode(const unsigned char *s, uint32_t *cp)
{
    unsigned char c = s[0], lo = 0x80, hi = 0xbf;
    size_t n, i;
    uint32_t v;

    if (c < 0x80) {
        *cp = c;
        return 1;
    }
    if (c >= 0xc2 && c <= 0xdf) {
        n = 2;
        v = c & 0x1fu;
    } else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        v = c & 0x0fu;
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        v = c & 0x07u;
    } else {
        return 0;
    }
    if (c == 0xe0)
        lo = 0xa0;
    else if (c == 0xed)
        hi = 0x9f;
    else if (c == 0xf0)
        lo = 0x90;
    else if (c == 0xf4)
        hi = 0x8f;
    if (s[1] < lo || s[1] > hi) return 0;
    for (i = 1; i < n; i++) {
        if (i > 1 && (s[i] < 0x80 || s[i] > 0xbf)) return 0;
        v = (v << 6) | (s[i] & 0x3fu);
    }
    *cp = v;
    return n;
}

void json_string(FILE *out, const char *str)
{
    const unsigned char *s = (const unsigned char *)(str ? str : "");

    fputc('"', out);
    while (*s) {
        unsigned char c = *s;
        size_t n;
        uint32_t cp;
        switch (c) {
        case '"':
            fputs("\\\"", out);
            s++;
            continue;
        case '\\':
            fputs("\\\\", out);
            s++;
            continue;
        case '\b':
            fputs("\\b", out);
            s++;
            continue;
        case '\f':
            fputs("\\f", out);
            s++;
            continue;
        case '\n':
            fputs("\\n", out);
            s++;
            continue;
        case '\r':
            fputs("\\r", out);
            s++;
            continue;
        case '\t':
            fputs("\\t", out);
            s++;
            continue;
        default: break;
        }
        if (c < 0x20 || c == 0x7f) {
            fprintf(out, "\\u%04x", (unsigned)c);
            s++;
            continue;
        }
        n = cli_utf8_decode(s, &cp);
        if (n == 0) {
            /* Not UTF-8: read the byte as Latin-1, code point == byte. */
            fprintf(out, "\\u%04x", (unsigned)c);
            s++;
            continue;
        }
        fwrite(s, 1, n, out);
        s += n;
    }
    fputc('"', out);
}

void json_number(FILE *out, double v)
{
    if (isfinite(v))
        cli_put_number(out, v);
    else
        fputs("null", out);
}

void text_one_line(FILE *out, const char *s)
{
    for (; s != NULL && *s; s++) {
        unsigned char c = (unsigned char)*s;
        fputc(c < 0x20 || c == 0x7f ? '?' : c, out);
    }
}

void text_quoted(FILE *out, const char *str)
{
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    fputc('"', out);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') {
            fputc('\\', out);
            fputc(*s, out);
        } else if (*s < 0x20 || *s == 0x7f) {
            fprintf(out, "\\x%02x", (unsigned)*s);
        } else {
            fputc(*s, out);
        }
    }
    fputc('"', out);
}

void text_number(FILE *out, double v)
{
    cli_put_number(out, v);
}
