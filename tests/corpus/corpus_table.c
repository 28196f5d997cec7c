/*
 * Every sample file: the summary libc3d must report (c3d_file_info), the
 * header pointers, and the diagnostics it must (or must not) raise.
 *
 * How the numbers were checked (never by running libc3d):
 *
 *  [R]  figure printed in the sample folder's README.txt (sample_02,
 *       sample_07, sample_08 table, sample_10 table, sample_35 rates); the
 *       Python decoder agrees with every README figure except where noted.
 *  [P]  independent Python decoder (struct-level, written from
 *       shared/spec/C3D-FORMAT.md, not committed): processor = parameter
 *       header byte 3; storage = sign of POINT:SCALE; points/analog = USED;
 *       samples per frame = ANALOG:RATE / POINT:RATE (equal to header word
 *       10 in every file that has analog data); frames = min(POINT:FRAMES,
 *       whole frames present between DATA_START and end of file); first
 *       frame = header word 4 (equal to TRIAL:ACTUAL_START_FIELD wherever
 *       that exists); rates, scales, GEN_SCALE decoded in the file's own
 *       float format; events = header word 151 + EVENT:USED.
 *       Missing parameters fall back to the header copy.
 *
 * Float columns are the float32 values stored in the files, printed
 * exactly (repr of the decoded value), so they compare with tolerance 0.
 */
#include "corpus.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NO_RATE (-1.0)      /* analog rate not checked (no analog data) */
#define EV_ANY  0xFFFFFFFFu /* event count not pinned */

#define DG(code) (1u << (unsigned)(code))
#define CLEAN    1 /* no diagnostic at all is expected */
#define ANY      0 /* diagnostics not constrained beyond need_all/need_any */

typedef struct row {
    const char *file;
    c3d_processor proc;
    c3d_storage storage;
    uint32_t points, analog, spf, frames, frames_declared, first_frame;
    double point_rate, analog_rate;
    float point_scale, gen_scale;
    uint32_t data_start, param_block, param_blocks, force_plates, events;
    uint64_t file_size;
    /* diagnostics */
    int clean;         /* CLEAN: c3d_diagnostic_count must be 0 */
    unsigned need_all; /* each of these codes must be reported */
    unsigned need_any; /* at least one of these (when nonzero) */
} row;

#define I  C3D_PROC_INTEL
#define V  C3D_PROC_DEC
#define M  C3D_PROC_MIPS
#define SI C3D_STORAGE_INT
#define SF C3D_STORAGE_FLOAT

static const row rows[] = {
    /* file  proc storage  P  A spf frames declared first  rate arate  scale gen
     *   data_start pblock pblocks plates events size  diag */

    /* sample_01 [P]: six encodings of one trial (README: identical data). */
    {"sample_01/Eb015pi.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 11, 2,  9,  2, 3,   156672, CLEAN, 0,    0},
    {"sample_01/Eb015pr.c3d", I,    SF, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     -0.0833333358168602f,    0.5f, 11, 2,  9,  2, 3,   307712, CLEAN, 0,    0},
    {"sample_01/Eb015si.c3d", M,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 11, 2,  9,  2, 3,   156672, CLEAN, 0,    0},
    {"sample_01/Eb015sr.c3d", M,    SF, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     -0.0833333358168602f,    0.5f, 11, 2,  9,  2, 3,   307712, CLEAN, 0,    0},
    {"sample_01/Eb015vi.c3d", V,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 11, 2,  9,  2, 3,   156672, CLEAN, 0,    0},
    {"sample_01/Eb015vr.c3d", V,    SF, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     -0.0833333358168602f,    0.5f, 11, 2,  9,  2, 3,   307712, CLEAN, 0,    0},

    /* sample_02 [R]: 36 markers, 16 channels, frames 1..89, 50/200 Hz,
     * scale 0.28 (0.28118187), data start 13, first parameter block 2.
     * dec_int has 8 header events, the others 9 (the EOF event) [P].
     * sgi_int/sgi_real: the last parameter record (POINT:LABELS) has its
     * next-record offset byte-swapped (0x3f01 instead of 0x013f) [P]: a
     * reader that follows it leaves the 11-block parameter section and
     * reads data bytes as parameters; the other 43 records are exactly
     * those of pc_int.  A diagnostic about the parameter chain is due. */
    {"sample_02/dec_int.c3d", V,    SI, 36, 16, 4, 89, 89,    1,     50.0, 200.0,
     0.28118187189102173f,    0.5f, 13, 2,  11, 2, 8,  43520, CLEAN, 0,    0},
    {"sample_02/dec_real.c3d", V,    SF, 36, 16, 4, 89, 89,    1,     50.0, 200.0,
     -0.28118187189102173f,    0.5f, 13, 2,  11, 2, 9,  80384, CLEAN, 0,    0},
    {"sample_02/pc_int.c3d", I,    SI, 36, 16, 4, 89, 89,    1,     50.0, 200.0,
     0.28118187189102173f,   0.5f, 13, 2,  11, 2, 9,  43520, CLEAN, 0,    0},
    {"sample_02/pc_real.c3d", I,    SF, 36, 16, 4, 89, 89,    1,     50.0, 200.0,
     -0.28118187189102173f,   0.5f, 13, 2,  11, 2, 9,  80384, CLEAN, 0,    0},
    {"sample_02/sgi_int.c3d",
     M,
     SI,
     36,
     16,
     4,
     89,
     89,
     1,
     50.0,
     200.0,
     0.28118187189102173f,
     0.5f,
     13,
     2,
     11,
     2,
     9,
     43520,
     ANY,
     0,
     DG(C3D_DIAG_PARAM_RECORD) | DG(C3D_DIAG_PARAM_BLOCKS)},
    {"sample_02/sgi_real.c3d",
     M,
     SF,
     36,
     16,
     4,
     89,
     89,
     1,
     50.0,
     200.0,
     -0.28118187189102173f,
     0.5f,
     13,
     2,
     11,
     2,
     9,
     80384,
     ANY,
     0,
     DG(C3D_DIAG_PARAM_RECORD) | DG(C3D_DIAG_PARAM_BLOCKS)},

    /* sample_03 [P].  README calls gait-pig-nz "DEC, REAL": its processor
     * byte is 84 and its floats decode as IEEE (POINT:RATE 120.0), so it is
     * Intel REAL.  First frame 300 (header word 4 = TRIAL start field). */
    {"sample_03/gait-pig-nz.c3d", I,     SF, 85, 18, 15, 301, 301,    300,   120.0, 1800.0,
     -0.10000000149011612f,       -1.0f, 38, 2,  36, 3,  7,   753384, CLEAN, 0,     0},
    {"sample_03/gait-pig.c3d",
     V,
     SI,
     77,
     30,
     16,
     142,
     142,
     1,
     50.0,
     800.0,
     0.1091621071100235f,
     0.004879999905824661f,
     38,
     2,
     36,
     2,
     9,
     242736,
     CLEAN,
     0,
     0},
    {"sample_03/gait-raw.c3d",
     V,
     SI,
     27,
     30,
     16,
     142,
     142,
     1,
     50.0,
     800.0,
     0.16682934761047363f,
     0.004879999905824661f,
     22,
     2,
     20,
     2,
     0,
     177744,
     CLEAN,
     0,
     0},

    /* sample_04 [P] (README: DEC-INT; 41-block parameter section). */
    {"sample_04/sub_labels.c3d", V,    SI, 114, 36, 20, 333, 333,    1,     60.0, 1200.0,
     0.08049680292606354f,       1.0f, 43, 2,   41, 2,  8,   804864, CLEAN, 0,    0},

    /* sample_06 [P].  MACsample (README: SGI INT): header POINT:SCALE copy
     * 0.0551136 but POINT:SCALE 0.0215412 -> HEADER_MISMATCH, parameter
     * wins (c3d.h: parameters are the master copy); ANALOG:LABELS 7..16
     * blank -> LABEL_GENERATED; group is misspelled FORCE_PLATEFORM, so
     * FORCE_PLATFORM:USED is absent -> 0 plates.  (Marker geometry suggests
     * the header scale is the physically right one: shoulder width 406 mm
     * vs 159 mm; not pinned.) */
    {"sample_06/MACsample.c3d",
     M,
     SI,
     33,
     16,
     17,
     180,
     180,
     1,
     60.0,
     1020.0,
     0.021541154012084007f,
     1.0f,
     8,
     2,
     8,
     0,
     0,
     149504,
     ANY,
     DG(C3D_DIAG_HEADER_MISMATCH) | DG(C3D_DIAG_LABEL_GENERATED) | DG(C3D_DIAG_DUPLICATE),
     0},
    /* Labels repeated in the file (checked with an independent decoder:
     * newwalk RANK/RKNE/LKNE/LANK twice, TYPE-3 FX12, FY14..., 04 channels
     * "1".."8" twice, sample21 RTHI/RKNE/RSHA/RANK; bigparlove repeats the
     * PROCESSING group) are reported as DUPLICATE and suffixed. */
    {"sample_06/newwalk.c3d",
     V,
     SI,
     25,
     20,
     16,
     360,
     360,
     1,
     60.0,
     960.0,
     0.058462802320718765f,
     1.0f,
     9,
     2,
     7,
     2,
     0,
     306688,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_07 [R]: 27 markers, 40 channels, 1..237, 60/600 Hz, scale
     * -0.10, data start 20, Intel float.  Every point's fourth word is
     * 65535.0 (invalid); diagnostics not constrained. */
    /* No ANALOG:FORMAT, but every OFFSET is 32767 or -32768 (0x8000) and the
     * float samples sit around 32768: offset-binary data, inferred with a
     * BAD_VALUE diagnostic. */
    {"sample_07/16bitanalog.c3d",
     I,
     SF,
     27,
     40,
     10,
     237,
     237,
     1,
     60.0,
     600.0,
     -0.10000000149011612f,
     1.0f,
     20,
     2,
     18,
     2,
     0,
     491312,
     ANY,
     DG(C3D_DIAG_BAD_VALUE),
     0},

    /* sample_08 [R] table: first parameter block 2/2/11/2/7, data start
     * 11/11/20/20/20, 26 markers, 16 channels, 1..450, 50/200 Hz, 0.08. */
    {"sample_08/EB015PI.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 11, 2,  9,  2, 3,   156672, CLEAN, 0,    0},
    {"sample_08/TESTAPI.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 11, 2,  9,  2, 3,   156672, CLEAN, 0,    0},
    {"sample_08/TESTBPI.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 20, 11, 9,  2, 3,   161280, CLEAN, 0,    0},
    {"sample_08/TESTCPI.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 20, 2,  9,  2, 3,   161280, CLEAN, 0,    0},
    {"sample_08/TESTDPI.c3d", I,    SI, 26, 16, 4, 450, 450,    1,     50.0, 200.0,
     0.0833333358168602f,     0.5f, 20, 7,  9,  2, 3,   161280, CLEAN, 0,    0},

    /* sample_09 [P] (README: DEC integer). */
    {"sample_09/PlugInC3D.c3d", V,    SI, 86, 36, 20, 281, 281,    1,     60.0, 1200.0,
     0.09664926677942276f,      1.0f, 34, 2,  32, 2,  8,   614864, CLEAN, 0,    0},
    {"sample_09/PolygonC3D.c3d", V,    SI, 86, 36, 20, 281, 281,    1,     60.0, 1200.0,
     0.09664926677942276f,       1.0f, 34, 2,  32, 2,  8,   614864, CLEAN, 0,    0},
    {"sample_09/VER4C3D.c3d", V,    SI, 18, 36, 20, 281, 281,    1,     60.0, 1200.0,
     0.09664926677942276f,    1.0f, 21, 2,  19, 2,  8,   455344, CLEAN, 0,    0},

    /* sample_10 [R] table for TYPE-2/2a/4/4a (markers, channels, 1..last,
     * rates, scale 0.17/0.06, data start 9/10/9/9, DEC integer); TYPE-3 [P].
     * TYPE-2/TYPE-4 [P]: 9 parameters (IS_STATIC, USES_PREFIXES, USED,
     * NAMES, LABEL_PREFIXES, ... from byte 709) carry group id 7, and no
     * group record has id 7 (groups 1-4 only) -> PARAM_ORPHAN. */
    {"sample_10/TYPE-2.C3D",
     V,
     SI,
     13,
     6,
     20,
     199,
     199,
     1,
     60.0,
     1200.0,
     0.16682900488376617f,
     1.0f,
     9,
     2,
     7,
     1,
     0,
     72704,
     ANY,
     DG(C3D_DIAG_PARAM_ORPHAN),
     0},
    {"sample_10/TYPE-2a.c3d",
     V,
     SI,
     25,
     20,
     16,
     360,
     360,
     1,
     60.0,
     960.0,
     0.058462802320718765f,
     1.0f,
     10,
     2,
     8,
     2,
     0,
     307200,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_10/TYPE-3.c3d",
     V,
     SI,
     21,
     28,
     1,
     515,
     515,
     1,
     60.0,
     60.0,
     0.13611698150634766f,
     0.0004879999905824661f,
     22,
     2,
     8,
     4,
     0,
     126112,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_10/TYPE-4.C3D",
     V,
     SI,
     13,
     6,
     20,
     199,
     199,
     1,
     60.0,
     1200.0,
     0.16682900488376617f,
     1.0f,
     9,
     2,
     7,
     1,
     0,
     72704,
     ANY,
     DG(C3D_DIAG_PARAM_ORPHAN),
     0},
    {"sample_10/TYPE-4a.c3d",
     V,
     SI,
     25,
     20,
     16,
     360,
     360,
     1,
     60.0,
     960.0,
     0.058462802320718765f,
     1.0f,
     9,
     2,
     7,
     2,
     0,
     306688,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_13 [P], damaged (README: POINT:DATA_START 0, ...):
     * Dance/golfswing: POINT:DATA_START 0 -> header word 9 (8 / 7);
     * Dance1/golfswing1: POINT:DATA_START 1 (the header block itself) ->
     * header word 9 (13 / 11).  In all four POINT:FRAMES is one more than
     * the frames present (500/499, 499/498, 515/514, 514/513; the header
     * range w4..w5 gives the present count) -> TRUNCATED_DATA.  First frame
     * is 2 in the "1" files (header word 4).  FORCE_PLATFORM:USED missing
     * (Dance1 has a misspelled FORCE_PLATFORMS group) -> 0 plates.
     * The parameter header declares 3 blocks (bytes 512..2047) but the
     * records run on to bytes 3135 / 6072 / 2585 / 4972 -> PARAM_BLOCKS.
     * POINT:DATA_START is present (int16 at byte 554) with an unusable
     * value, so BAD_VALUE ("parameter value unusable, fallback used") or
     * HEADER_MISMATCH is due -- not MISSING_PARAM. */
    {"sample_13/Dance.c3d",
     I,
     SF,
     40,
     8,
     1,
     499,
     500,
     1,
     65.0533447265625,
     65.0533447265625,
     -1.0f,
     -1.0f,
     8,
     2,
     3,
     0,
     0,
     338912,
     ANY,
     DG(C3D_DIAG_TRUNCATED_DATA) | DG(C3D_DIAG_PARAM_BLOCKS),
     DG(C3D_DIAG_BAD_VALUE) | DG(C3D_DIAG_HEADER_MISMATCH)},
    {"sample_13/Dance1.c3d",
     I,
     SF,
     40,
     8,
     1,
     498,
     499,
     2,
     65.03642272949219,
     65.03642272949219,
     -1.0f,
     -1.0f,
     13,
     2,
     3,
     0,
     0,
     340800,
     ANY,
     DG(C3D_DIAG_TRUNCATED_DATA) | DG(C3D_DIAG_PARAM_BLOCKS),
     DG(C3D_DIAG_BAD_VALUE) | DG(C3D_DIAG_HEADER_MISMATCH)},
    {"sample_13/golfswing.c3d",
     I,
     SF,
     29,
     8,
     1,
     514,
     515,
     1,
     107.5268783569336,
     107.5268783569336,
     -1.0f,
     -1.0f,
     7,
     2,
     3,
     0,
     0,
     258016,
     ANY,
     DG(C3D_DIAG_TRUNCATED_DATA) | DG(C3D_DIAG_PARAM_BLOCKS),
     DG(C3D_DIAG_BAD_VALUE) | DG(C3D_DIAG_HEADER_MISMATCH)},
    {"sample_13/golfswing1.c3d",
     I,
     SF,
     29,
     8,
     1,
     513,
     514,
     2,
     107.5268783569336,
     107.5268783569336,
     -1.0f,
     -1.0f,
     11,
     2,
     3,
     0,
     0,
     259568,
     ANY,
     DG(C3D_DIAG_TRUNCATED_DATA) | DG(C3D_DIAG_PARAM_BLOCKS),
     DG(C3D_DIAG_BAD_VALUE) | DG(C3D_DIAG_HEADER_MISMATCH)},

    /* sample_15 [P]: README gives no figures; 480 frames fill the file
     * exactly; the parameter header declares 3 blocks (to byte 2047) but
     * the records run on to byte 2591 -> PARAM_BLOCKS. */
    {"sample_15/FP1.C3D",
     I,
     SF,
     8,
     12,
     10,
     480,
     480,
     1,
     60.0,
     600.0,
     -1.0f,
     1.0f,
     7,
     2,
     3,
     1,
     4,
     294912,
     ANY,
     DG(C3D_DIAG_PARAM_BLOCKS),
     0},
    {"sample_15/FP2.C3D",
     I,
     SF,
     8,
     12,
     10,
     480,
     480,
     1,
     60.0,
     600.0,
     -1.0f,
     1.0f,
     7,
     2,
     3,
     1,
     4,
     294912,
     ANY,
     DG(C3D_DIAG_PARAM_BLOCKS),
     0},

    /* sample_16 [P]: points only, every fourth word -1.0 (all invalid). */
    {"sample_16/basketball.c3d",
     I,
     SF,
     22,
     0,
     0,
     34,
     34,
     1,
     25.000001907348633,
     NO_RATE,
     -1.0f,
     1.0f,
     10,
     2,
     8,
     0,
     0,
     16896,
     ANY,
     0,
     0},
    {"sample_16/giant.c3d",
     I,
     SF,
     29,
     0,
     0,
     355,
     355,
     1,
     50.0,
     NO_RATE,
     -1.0f,
     1.0f,
     10,
     2,
     8,
     0,
     0,
     169472,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_16/golf.c3d",
     I,
     SF,
     21,
     0,
     0,
     137,
     137,
     1,
     200.0,
     NO_RATE,
     -1.0f,
     1.0f,
     10,
     2,
     8,
     0,
     0,
     50688,
     ANY,
     0,
     0},

    /* sample_18 [P]: the parameter header declares 12 blocks (2..13) but
     * the data start at block 12; EVENT:LABELS (at byte 5564) runs into the
     * data and the following "records" (from byte 5771) are data bytes with
     * non-ASCII names -> PARAM_RECORD.  Everything the reader needs lies
     * before that and is intact.  Event count not pinned (EVENT group is
     * cut: no TIMES). */
    {"sample_18/bad_parameter_section.c3d",
     I,
     SI,
     45,
     32,
     10,
     332,
     332,
     1,
     120.0,
     1200.0,
     0.0889550969004631f,
     1.0f,
     12,
     2,
     12,
     2,
     EV_ANY,
     337920,
     ANY,
     DG(C3D_DIAG_PARAM_RECORD) | DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_20 [P]: no parameters at all (parameter header 01 50 00 54,
     * first record byte 0).  The header carries everything: 40 points,
     * scale -1 (float), data start 3, 30 Hz, frames 1..701, which fill the
     * file exactly and decode to plausible coordinates -> should open with
     * MISSING_PARAM and generated labels. */
    {"sample_20/phasespace_sample.c3d",
     I,
     SF,
     40,
     0,
     0,
     701,
     701,
     1,
     30.0,
     NO_RATE,
     -1.0f,
     1.0f,
     3,
     2,
     0,
     0,
     0,
     449664,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM) | DG(C3D_DIAG_LABEL_GENERATED),
     0},

    /* sample_21 [P]: README says the true rates are 200/1000 Hz, but the
     * file consistently says 60 / 1020 (header and parameters agree,
     * 1020/60 = 17 = header word 10), which is all a reader can report;
     * nothing detectable, diagnostics not constrained. */
    {"sample_21/sample21.c3d",
     V,
     SI,
     14,
     12,
     17,
     574,
     574,
     1,
     60.0,
     1020.0,
     0.0429389551281929f,
     1.0f,
     8,
     2,
     6,
     2,
     0,
     302080,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_22 [P]: valid (README); vendor EVENTS group is not EVENT. */
    {"sample_22/BKINtechnologies.c3d",
     I,
     SF,
     2,
     20,
     1,
     5065,
     5065,
     1,
     1000.0,
     1000.0,
     -1.0f,
     1.0f,
     32,
     2,
     30,
     0,
     0,
     583152,
     CLEAN,
     0,
     0},

    /* sample_24 [P]: header word 3 = 16 but ANALOG:USED 16 x 7 samples
     * (980/140 Hz, header word 10 = 7) = 112 -> HEADER_MISMATCH; 840 frames
     * of 8 points + 112 analog floats fill the file exactly.  POINT:LABELS
     * [0] and ANALOG:LABELS [8..15] blank -> LABEL_GENERATED. */
    {"sample_24/MotionMonitorC3D.c3d",
     I,
     SF,
     8,
     16,
     7,
     840,
     840,
     1,
     140.0,
     980.0,
     -1.0f,
     0.0048828125f,
     66,
     2,
     64,
     1,
     0,
     517120,
     ANY,
     DG(C3D_DIAG_HEADER_MISMATCH) | DG(C3D_DIAG_LABEL_GENERATED),
     0},

    /* sample_25 [P] (README: 03/04 Intel REAL, 04i DEC integer). */
    {"sample_25/analogfpscale03.c3d", I,    SF, 18, 28, 9, 358, 358,    1,     120.0, 1080.0,
     -0.10000000149011612f,           1.0f, 13, 2,  11, 2, 0,   470112, CLEAN, 0,     0},
    {"sample_25/analogfpscale04.c3d",
     I,
     SF,
     17,
     28,
     9,
     397,
     397,
     1,
     120.0,
     1080.0,
     -0.10000000149011612f,
     1.0f,
     13,
     2,
     11,
     2,
     0,
     514304,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_25/analogfpscale04i.c3d",
     V,
     SI,
     17,
     28,
     9,
     397,
     397,
     1,
     120.0,
     1080.0,
     0.10000000149011612f,
     1.0f,
     13,
     2,
     11,
     2,
     0,
     260608,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_27 [P]: POINT:USED says 12, the header says 11 and so does
     * POINT:LABELS (11 entries).  With 12 points the 152 declared frames
     * do not fit (145.8) and the decoded data are garbage from frame 2 on
     * (analog -4494 on 12-bit channels offset 2047, marker positions
     * shifted); with 11 points all 152 frames fit and every frame decodes
     * coherently.  Pinned: 11 points, 152 frames, HEADER_MISMATCH.
     * First frame 33 (header 33..184). */
    {"sample_27/kyowadengyo.c3d",
     V,
     SI,
     11,
     24,
     1,
     152,
     152,
     33,
     60.0,
     60.0,
     0.054561760276556015f,
     1.0f,
     21,
     2,
     19,
     3,
     0,
     31232,
     ANY,
     DG(C3D_DIAG_HEADER_MISMATCH),
     0},

    /* sample_28 [P]: dynamic/standing lack POINT:SCALE, RATE, DATA_START,
     * FRAMES (there is a POINT:FRAME) and ANALOG:RATE -> header copies
     * (scale -1, 100 Hz, data start 6/5, 1..296/200; analog rate = 100 x
     * header word 10 = 100); type1 lacks only ANALOG:RATE (required when
     * ANALOG:USED > 0; derived from the header), which is reported too. */
    {"sample_28/dynamic.C3D",
     I,
     SF,
     34,
     6,
     1,
     296,
     296,
     1,
     100.0,
     100.0,
     -1.0f,
     1.0f,
     6,
     2,
     4,
     1,
     0,
     170688,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM) | DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_28/standing.C3D",
     I,
     SF,
     38,
     6,
     1,
     200,
     200,
     1,
     100.0,
     100.0,
     -1.0f,
     1.0f,
     5,
     2,
     3,
     1,
     0,
     128448,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM) | DG(C3D_DIAG_DUPLICATE),
     0},
    {"sample_28/type1.C3D",
     I,
     SF,
     28,
     6,
     1,
     296,
     296,
     1,
     100.0,
     100.0,
     -1.0f,
     1.0f,
     8,
     2,
     6,
     1,
     0,
     143360,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM),
     0},

    /* sample_30 [P]: first frames 65 / 0 (header word 4 is 0 in emgwl,
     * 0..500 = 501 = POINT:FRAMES) / 984.  admarche2 and marche281 are
     * float files whose fourth point words are mostly the bytes
     * 00 7f 00 7f (float 1.7e38, not an int16 value): 2649 of 2703 and
     * 27869 of 27869 words -> DATA_VALUE. */
    {"sample_30/admarche2.c3d",
     I,
     SF,
     17,
     8,
     1,
     159,
     159,
     65,
     50.0,
     50.0,
     -1.0f,
     0.0048828125f,
     7,
     2,
     5,
     1,
     0,
     51408,
     ANY,
     DG(C3D_DIAG_DATA_VALUE),
     0},
    {"sample_30/emgwl.c3d", I, SF, 0, 4, 32, 501,    501, 0, 50.0, 1600.0, -1.0f,
     0.004150390625f,       5, 2,  3, 0, 3,  258560, ANY, 0, 0},
    {"sample_30/marche281.c3d",
     I,
     SF,
     29,
     0,
     0,
     961,
     961,
     984,
     240.0,
     NO_RATE,
     -1.0f,
     1.0f,
     6,
     2,
     4,
     0,
     0,
     448464,
     ANY,
     DG(C3D_DIAG_DATA_VALUE),
     0},

    /* sample_33 [R] data start 188 (> 127), [P] the rest; 186-block
     * parameter section, two PROCESSING groups. */
    {"sample_33/bigparlove.c3d",
     I,
     SF,
     205,
     30,
     5,
     323,
     323,
     1,
     200.0,
     1000.0,
     -0.009999999776482582f,
     1.0f,
     188,
     2,
     186,
     5,
     0,
     1349120,
     ANY,
     DG(C3D_DIAG_DUPLICATE),
     0},

    /* sample_34 [P]: POINT:RATE missing -> header 120 Hz.  README calls
     * AlbertoREAL a REAL file, but its POINT:SCALE (and header copy) is
     * +0.3076 and 4921 frames of 64 int16 points fill the file: integer. */
    {"sample_34/AlbertoINT.c3d",
     I,
     SI,
     40,
     0,
     0,
     4921,
     4921,
     1,
     120.0,
     NO_RATE,
     0.30761489272117615f,
     1.0f,
     9,
     2,
     7,
     0,
     0,
     1579008,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM),
     0},
    {"sample_34/AlbertoREAL.c3d",
     I,
     SI,
     64,
     0,
     0,
     4921,
     4921,
     1,
     120.0,
     NO_RATE,
     0.3076152503490448f,
     1.0f,
     11,
     2,
     9,
     0,
     0,
     2525184,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM),
     0},
    {"sample_34/Basketball.c3d",
     I,
     SI,
     64,
     0,
     0,
     774,
     774,
     1,
     120.0,
     NO_RATE,
     0.4701955318450928f,
     1.0f,
     11,
     2,
     9,
     0,
     0,
     401920,
     ANY,
     DG(C3D_DIAG_MISSING_PARAM),
     0},

    /* sample_35 [R] POINT:RATE 1, ANALOG:RATE 1250; [P] the rest (no
     * points, 4 channels, POINT:DATA_START stored as a byte).  The name
     * has spaces.  The parameter header declares 1 block (to byte 1023)
     * but the last record (ANALOG:UNITS at 1004) ends at 1046 ->
     * PARAM_BLOCKS. */
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d",
     I,
     SF,
     0,
     4,
     1250,
     29,
     29,
     1,
     1.0,
     1250.0,
     -1.0f,
     1.0f,
     4,
     2,
     1,
     0,
     0,
     602112,
     ANY,
     DG(C3D_DIAG_PARAM_BLOCKS),
     0},
};

#undef I
#undef V
#undef M
#undef SI
#undef SF

size_t corpus_file_count(void)
{
    return sizeof rows / sizeof rows[0];
}

const char *corpus_file_at(size_t i)
{
    return i < corpus_file_count() ? rows[i].file : NULL;
}

static void check_diags(corpus_ctx *cx, const c3d_file *f, const row *r)
{
    size_t n = c3d_diagnostic_count(f);
    int ok = 1;
    if (r->clean == CLEAN) {
        ok &= CX_EQ_U(cx, "diagnostic count (file is clean)", n, 0);
    }
    for (int code = 1; code <= C3D_DIAG_DUPLICATE; code++) {
        if ((r->need_all & DG(code)) != 0) {
            cx->checks++;
            if (corpus_diag_count(f, (c3d_diagnostic_code)code) == 0)
                ok = CX_FAIL(cx, "expected a %s diagnostic", corpus_diag_name(code));
        }
    }
    if (r->need_any != 0) {
        int found = 0;
        for (int code = 1; code <= C3D_DIAG_DUPLICATE; code++)
            if ((r->need_any & DG(code)) != 0 &&
                corpus_diag_count(f, (c3d_diagnostic_code)code) > 0)
                found = 1;
        cx->checks++;
        if (!found) {
            char names[160] = "";
            for (int code = 1; code <= C3D_DIAG_DUPLICATE; code++)
                if ((r->need_any & DG(code)) != 0) {
                    strncat(names, " ", sizeof names - strlen(names) - 1);
                    strncat(names, corpus_diag_name(code), sizeof names - strlen(names) - 1);
                }
            ok = CX_FAIL(cx, "expected one of these diagnostics:%s", names);
        }
    }
    if (!ok) {
        fprintf(stderr, "    diagnostics reported (%zu):\n", n);
        corpus_print_diags(f);
    }
    /* Every diagnostic is well formed. */
    for (size_t i = 0; i < n; i++) {
        c3d_diagnostic d;
        memset(&d, 0, sizeof d);
        if (!CX_CHECK(cx, c3d_diagnostic_at(f, i, &d) == C3D_OK, "c3d_diagnostic_at(%zu)", i))
            continue;
        CX_CHECK(cx, d.code >= C3D_DIAG_HEADER_MISMATCH && d.code <= C3D_DIAG_DUPLICATE,
                 "diagnostic %zu has code %d", i, (int)d.code);
        CX_CHECK(cx, d.message != NULL && d.message[0] != '\0' && strchr(d.message, '\n') == NULL,
                 "diagnostic %zu message is not one non-empty line", i);
        CX_CHECK(cx, d.offset <= r->file_size, "diagnostic %zu offset %llu beyond the file", i,
                 (unsigned long long)d.offset);
    }
}

static void check_row(corpus_ctx *cx, const row *r)
{
    corpus_set_file(cx, r->file);
    c3d_file *f = corpus_open(cx, r->file, 0);
    if (f == NULL) return;
    c3d_info in;
    memset(&in, 0, sizeof in);
    if (!CX_CHECK(cx, c3d_file_info(f, &in) == C3D_OK, "c3d_file_info")) {
        c3d_close(f);
        return;
    }
    CX_EQ_I(cx, "processor", in.processor, r->proc);
    CX_EQ_I(cx, "storage", in.storage, r->storage);
    /* No sample declares UNSIGNED; sample_07's offsets make it inferred. */
    int offset_binary = strcmp(r->file, "sample_07/16bitanalog.c3d") == 0;
    CX_EQ_I(cx, "analog_format", in.analog_format,
            offset_binary ? C3D_ANALOG_UNSIGNED : C3D_ANALOG_SIGNED);
    CX_EQ_U(cx, "points", in.points, r->points);
    CX_EQ_U(cx, "analog_channels", in.analog_channels, r->analog);
    CX_EQ_U(cx, "samples_per_frame", in.samples_per_frame, r->spf);
    CX_EQ_U(cx, "frames", in.frames, r->frames);
    CX_EQ_U(cx, "frames_declared", in.frames_declared, r->frames_declared);
    CX_EQ_U(cx, "first_frame", in.first_frame, r->first_frame);
    CX_EQ_I(cx, "last_frame", (long long)in.last_frame,
            (long long)r->first_frame + (long long)r->frames - 1);
    CX_NEAR(cx, "point_rate", in.point_rate, r->point_rate, 0.0);
    if (r->analog_rate != NO_RATE) CX_NEAR(cx, "analog_rate", in.analog_rate, r->analog_rate, 0.0);
    CX_NEAR(cx, "point_scale", in.point_scale, (double)r->point_scale, 0.0);
    CX_NEAR(cx, "gen_scale", in.gen_scale, (double)r->gen_scale, 0.0);
    CX_EQ_U(cx, "data_start", in.data_start, r->data_start);
    CX_EQ_U(cx, "parameter_block", in.parameter_block, r->param_block);
    CX_EQ_U(cx, "parameter_blocks", in.parameter_blocks, r->param_blocks);
    CX_EQ_U(cx, "force_plates", in.force_plates, r->force_plates);
    if (r->events != EV_ANY) {
        CX_EQ_U(cx, "info.events", in.events, r->events);
        CX_EQ_U(cx, "c3d_event_count", c3d_event_count(f), r->events);
    }
    CX_EQ_U(cx, "file_size", in.file_size, r->file_size);

    const c3d_header *h = c3d_file_header(f);
    if (CX_CHECK(cx, h != NULL, "c3d_file_header returned NULL")) {
        CX_EQ_U(cx, "header.parameter_block", h->parameter_block, r->param_block);
        CX_EQ_U(cx, "header.key", h->key, 0x50);
        CX_EQ_U(cx, "header.raw[0]", h->raw[0], r->param_block);
        CX_EQ_U(cx, "header.raw[1]", h->raw[1], 0x50);
    }

    /* Arrays exist exactly when there is data of that kind. */
    uint64_t samples = (uint64_t)r->frames * r->spf;
    CX_EQ_U(cx, "c3d_analog_samples", c3d_analog_samples(f), samples);
    int has_points = r->frames > 0 && r->points > 0;
    int has_analog = samples > 0 && r->analog > 0;
    CX_CHECK(cx, (c3d_points(f) != NULL) == has_points, "c3d_points %s",
             has_points ? "is NULL" : "should be NULL");
    CX_CHECK(cx, (c3d_residuals(f) != NULL) == has_points, "c3d_residuals %s",
             has_points ? "is NULL" : "should be NULL");
    CX_CHECK(cx, (c3d_cameras(f) != NULL) == has_points, "c3d_cameras %s",
             has_points ? "is NULL" : "should be NULL");
    CX_CHECK(cx, (c3d_point_word4(f) != NULL) == has_points, "c3d_point_word4 %s",
             has_points ? "is NULL" : "should be NULL");
    CX_CHECK(cx, (c3d_analog_raw(f) != NULL) == has_analog, "c3d_analog_raw %s",
             has_analog ? "is NULL" : "should be NULL");
    CX_CHECK(cx, (c3d_analog_physical(f) != NULL) == has_analog, "c3d_analog_physical %s",
             has_analog ? "is NULL" : "should be NULL");

    /* Every point and channel has a non-empty label (generated if need be). */
    for (uint32_t p = 0; p < in.points; p++) {
        const char *l = c3d_point_label(f, p);
        if (!CX_CHECK(cx, l != NULL && l[0] != '\0', "point %u has no label", p)) break;
    }
    for (uint32_t c = 0; c < in.analog_channels; c++) {
        const char *l = c3d_analog_label(f, c);
        if (!CX_CHECK(cx, l != NULL && l[0] != '\0', "channel %u has no label", c)) break;
    }
    CX_CHECK(cx, c3d_point_label(f, in.points) == NULL, "label beyond the last point is not NULL");

    check_diags(cx, f, r);
    c3d_close(f);
}

void corpus_test_table(corpus_ctx *cx)
{
    for (size_t i = 0; i < corpus_file_count(); i++) check_row(cx, &rows[i]);
}
