/*
 * c3dtool export: what the format writers share.
 *
 * cmd_export.c parses the options into an export_request (the file, the
 * selected frames, points and channels, the output units and the axis
 * mapping) and hands it to the writer of the chosen format.  Every writer
 * takes its values from the library through the request, so a selection,
 * a unit or an axis rotation means the same thing in every format.
 */
#ifndef C3DTOOL_EXPORT_H
#define C3DTOOL_EXPORT_H

#include "cli.h"

typedef enum export_format {
    EXPORT_TRC,
    EXPORT_MOT, /* .mot and .sto: OpenSim storage files */
    EXPORT_CSV,
    EXPORT_JSON,
    EXPORT_MAT
} export_format;

typedef struct export_request {
    const c3d_file *file;
    const char *in_path; /* for error lines                        */
    const char *out_path;
    export_format format;
    /* frames [frame_lo, frame_end) as 0-based rows of the file's frames */
    uint64_t frame_lo, frame_end;
    cli_selection points;   /* 0-based point indices, in output order  */
    cli_selection channels; /* 0-based analog channel indices          */
    int analog;             /* --analog: MOT/STO of analog channels     */
    /* output = axes * lab, applied to positions, forces, moments and
     * centres of pressure alike; the identity unless --rotate */
    double axes[3][3];
    /* factor from the file's POINT:UNITS length to the output length unit
     * (1 when unchanged) and the output unit's name ("mm", "m") */
    double length_factor;
    const char *length_unit;
    int mat_version; /* 5 or 73 (v7.3, HDF5) for .mat          */
    int quiet;
    int forces;              /* --forces: CSV of the plate outputs      */
    int per_frame;           /* --rate point: one row per frame (analog
                               * samples and plate outputs averaged)     */
    cli_selection plates;    /* --plates: 0-based plates, in output
                               * order (index NULL: every plate)         */
    double threshold;        /* --threshold: N below which a plate is
                               * unloaded (0: the library's 10 N)        */
    cli_zero zero;           /* --zero: the plates' baseline            */
    unsigned save_flags;     /* --break-links: C3D_SAVE_BREAK_LINKS     */
    c3d_time_base time_base; /* --time: of every time written          */
    double time_origin;      /* the first frame's time in that base     */
} export_request;

/* out = req->axes * v (the --rotate mapping; lengths are not scaled). */
void export_rotate(const export_request *req, const double v[3], double out[3]);

/* Metres in one `unit` (POINT:UNITS spelling: mm, cm, dm, m, in, ft,
 * case-insensitive, blanks trimmed); 0 and *metres untouched when the unit
 * is not one of those. */
int export_unit_metres(const char *unit, double *metres);

/* Each writer creates req->out_path (through a temporary file renamed over
 * it, so a failed export leaves no partial file) and returns CLI_OK, or
 * CLI_FAIL after printing the one-line error. */
int export_trc(const export_request *req);
int export_mot(const export_request *req);
int export_csv(const export_request *req);
int export_json(const export_request *req);
/* In export_mat.c; when c3dtool is built without libmatio it prints
 * "MAT export needs libmatio (this c3dtool was built without it)". */
int export_mat(const export_request *req);

/* The command itself (cmd_export.c), in c3dtool.c's table. */
extern const cli_command cmd_export;

#endif
