/* c3dtool export: rows of analog samples and plate outputs, shared by the
 * MOT/STO and CSV writers (export_text.c). */
#ifndef C3DTOOL_EXPORT_TEXT_H
#define C3DTOOL_EXPORT_TEXT_H

#include "export.h"

/* Plate outputs are computed this many rows at a time. */
#define EXPORT_CHUNK 1024u

/* The rows of the requested frames: analog samples, or frames with
 * --rate point (their samples averaged). */
typedef struct export_row_range {
    uint64_t first;       /* first sample (or frame) index             */
    uint64_t count;       /* 0 without analog samples                  */
    double rate;          /* rows per second                           */
    uint64_t number_base; /* added to a row index for its number:
                            * 0 for samples, first_frame for frames     */
    int per_frame;
    double origin; /* the time of row 0 (--time)               */
} export_row_range;

void export_rows(const export_request *req, const c3d_info *info, export_row_range *out);
/* Seconds in the --time base; NaN when the rate is not usable. */
double export_row_time(const export_row_range *r, uint64_t row);
/* Physical value of channel at an absolute row (the frame's mean with
 * --rate point). */
double export_analog_value(const export_row_range *r, const double *physical, const c3d_info *info,
                           uint64_t row, uint32_t channel);

/* One plate at one row, in the output frame and units. */
typedef struct export_load {
    double force[3];    /* N                                          */
    double moment[3];   /* about the plate origin, N x output length  */
    double cop[3];      /* output length; NaN while unloaded          */
    double torque[3];   /* the free moment along the outward normal   */
    double free_moment; /* its size (signed), N x output length       */
    int loaded;         /* normal force above the library's threshold */
} export_load;

typedef struct export_plates {
    const export_request *req;
    size_t nplates;   /* the usable plates written (--plates, else all) */
    uint32_t *number; /* [nplates]: 0-based plate in the file     */
    c3d_plate *plates;
    c3d_force_options *options; /* [nplates]: baseline settled (--zero) */
    cli_plate_set set;          /* owns number and options               */
    export_row_range rows;
    c3d_force_sample *buf; /* nplates x EXPORT_CHUNK */
} export_plates;

/* The plates to write (--plates, else every plate of the file) checked:
 * an unusable plate is left out with a warning line; one error line when
 * none is left (cli_plate_set_open). */
int export_plates_open(export_plates *p, const export_request *req, const c3d_info *info);
/* Rows [first, first + n) (n <= EXPORT_CHUNK) of every plate into buf. */
int export_plates_chunk(export_plates *p, uint64_t first, uint64_t n);
/* Plate `plate` at row i of the last chunk. */
void export_plate_load(const export_plates *p, size_t plate, size_t i, export_load *out);
void export_plates_free(export_plates *p);

/* Per selected point: 1 for a position (a marker: --units and --rotate
 * apply), 0 for a model output kept as stored.  NULL after the error line
 * (out of memory); free() it. */
unsigned char *export_position_flags(const export_request *req);
/* One point's x, y, z in the output (converted and rotated when position). */
void export_point_value(const export_request *req, const float *p, int position, double out[3]);

/* Text in a tab-separated line (TRC, MOT): text_clean, so tabs, line ends
 * and other control characters become '?' and non-UTF-8 bytes Latin-1. */
void export_tsv_text(FILE *out, const char *s);
/* The last component of a path. */
const char *export_base_name(const char *path);

#endif
