/* PNG output of c3dtool plot (tools/plot_png.c). */
#ifndef C3DTOOL_PLOT_PNG_H
#define C3DTOOL_PLOT_PNG_H

#include <stdio.h>

#include "cli.h"

/* Whether path ends in .png (case-insensitive): plot writes PNG there. */
int plot_is_png(const char *path);
/* Writes the SVG write_svg(fp, ctx) gives, rendered to PNG, to out_path
 * atomically (cli_output, with cli_output_open's flags); without librsvg at build time, or when the
 * rendering fails, the error line for out_path and nothing written.
 * CLI_OK or CLI_FAIL. */
int plot_png_write(const char *in_path, const char *out_path, unsigned flags,
                   void (*write_svg)(FILE *, const void *), const void *ctx);

#endif /* C3DTOOL_PLOT_PNG_H */
