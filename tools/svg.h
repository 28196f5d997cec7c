/*
 * c3dtool plot: the SVG side (XML text, numbers, nice ticks) and the
 * atomic output file.  Knows nothing about C3D.
 */
#ifndef C3DTOOL_SVG_H
#define C3DTOOL_SVG_H

#include <stddef.h>
#include <stdio.h>

/* s as XML character data or attribute value: & < > " ' escaped; valid
 * UTF-8 passes through, a byte that is not part of one is taken as Latin-1
 * (&#xNN;), and characters XML 1.0 forbids (control characters other than
 * tab, LF and CR; U+FFFE, U+FFFF) become U+FFFD. */
void svg_text(FILE *out, const char *s);

/* An XML name made of s: letters, digits, '-', '_' and '.' kept, anything
 * else '_'; prefix (a letter first) is put in front.  Always NUL-terminated
 * within cap. */
void svg_name(char *buf, size_t cap, const char *prefix, const char *s);

/* A pixel coordinate with two decimals ("-0.00" never printed). */
void svg_coord(FILE *out, double v);

/* 1-2-5 tick steps: the step of the form {1,2,5} x 10^k giving about
 * `target` intervals over span (> 0, finite); 1 otherwise. */
double svg_nice_step(double span, int target);

/* Tick label text of v for ticks `step` apart: just enough decimals for the
 * step, %g for very large or very small magnitudes. */
void svg_tick_label(char *buf, size_t cap, double v, double step);

#endif /* C3DTOOL_SVG_H */
