/* SVG text, numbers, ticks and the atomic output file of c3dtool plot. */
#define _POSIX_C_SOURCE 200809L /* fdopen, fsync, fchmod */
#include "svg.h"
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* XML 1.0 Char production (surrogates cannot come out of cli_utf8_decode). */
static int xml_char_allowed(uint32_t cp)
{
    if (cp < 0x20) return cp == 0x09 || cp == 0x0a || cp == 0x0d;
    return cp != 0xfffe && cp != 0xffff;
}

void svg_text(FILE *out, const char *str)
{
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    while (*s) {
        uint32_t cp = 0;
        size_t n = cli_utf8_decode(s, &cp);
        if (n == 0) {
            fprintf(out, "&#x%X;", (unsigned)*s); /* a Latin-1 byte */
            s++;
            continue;
        }
        if (!xml_char_allowed(cp))
            fputs("&#xFFFD;", out);
        else if (cp == '&')
            fputs("&amp;", out);
        else if (cp == '<')
            fputs("&lt;", out);
        else if (cp == '>')
            fputs("&gt;", out);
        else if (cp == '"')
            fputs("&quot;", out);
        else if (cp == '\'')
            fputs("&apos;", out);
        else if (cp < 0x20)
            fprintf(out, "&#x%X;", (unsigned)cp); /* attribute values keep them */
        else
            fwrite(s, 1, n, out);
        s += n;
    }
}

void svg_name(char *buf, size_t cap, const char *prefix, const char *s)
{
    size_t n = 0;
    if (cap == 0) return;
    for (; prefix && *prefix && n + 1 < cap; prefix++) buf[n++] = *prefix;
    for (; s && *s && n + 1 < cap; s++) {
        char c = *s;
        int keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                   c == '-' || c == '_' || c == '.';
        buf[n++] = keep ? c : '_';
    }
    buf[n] = '\0';
}

void svg_coord(FILE *out, double v)
{
    if (!isfinite(v)) v = 0.0;
    if (fabs(v) < 0.005) v = 0.0; /* "-0.00" */
    fprintf(out, "%.2f", v);
}

double svg_nice_step(double span, int target)
{
    double raw, magnitude, norm;
    if (!(span > 0.0) || !isfinite(span) || target < 1) return 1.0;
    raw = span / target;
    magnitude = pow(10.0, floor(log10(raw)));
    if (!(magnitude > 0.0) || !isfinite(magnitude)) return raw;
    norm = raw / magnitude;
    if (norm <= 1.0) return magnitude;
    if (norm <= 2.0) return 2.0 * magnitude;
    if (norm <= 5.0) return 5.0 * magnitude;
    return 10.0 * magnitude;
}

void svg_tick_label(char *buf, size_t cap, double v, double step)
{
    int decimals = 0;
    if (fabs(v) < fabs(step) * 1e-9) v = 0.0; /* k * step rounding: no "-0" or "1e-17" */
    if (fabs(v) >= 1e7 || (step > 0.0 && step < 1e-6)) {
        snprintf(buf, cap, "%g", v);
        return;
    }
    if (step > 0.0 && step < 1.0) decimals = (int)ceil(-log10(step) - 1e-9);
    snprintf(buf, cap, "%.*f", decimals, v);
}

/* ---- the output file ---------------------------------------------------- */
