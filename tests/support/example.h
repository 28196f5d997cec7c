/*
 * The fixed example file (documented in EXAMPLE.md), built with c3dgen.
 * Used by mkexample (build/example.c3d, the CLI's golden tests) and by the
 * unit tests, which check the reader against the formulas below.
 */
#ifndef C3D_EXAMPLE_H
#define C3D_EXAMPLE_H

#include "c3dgen.h"

#define EXAMPLE_FRAMES            10
#define EXAMPLE_POINTS            3
#define EXAMPLE_CHANNELS          2
#define EXAMPLE_SAMPLES_PER_FRAME 4
#define EXAMPLE_POINT_RATE        100.0
#define EXAMPLE_ANALOG_RATE       400.0

/* A builder holding the example; proc C3DGEN_INTEL/DEC/MIPS, storage
 * C3DGEN_INT/C3DGEN_FLOAT.  Free with c3dgen_free(). */
c3dgen *example_new(int proc, int storage);

/* Physical values, p and f 0-based. */
double example_x(int p, int f);
double example_y(int p, int f);
double example_z(int p, int f);
int example_point_valid(int p, int f); /* LHEE invalid in frames 3, 4 */
int example_residual_byte(int p);      /* 10 + p */
int example_camera_mask(int p);        /* 0x05 << p */
/* Fourth word as an int16 value: mask << 8 | residual byte, -1 invalid. */
int example_word4(int p, int f);
/* Raw analog count of channel c at sample s (0-based over the file). */
long example_analog_raw(int c, long s);
extern const char *const example_point_labels[EXAMPLE_POINTS];
extern const char *const example_analog_labels[EXAMPLE_CHANNELS];

#endif
