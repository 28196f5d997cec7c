/* c3dtool plot -o OUT.png: the plot's SVG rendered to PNG through librsvg
 * and cairo, when c3dtool was built with them (HAVE_RSVG). */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include "plot_png.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int plot_is_png(const char *path)
{
    size_t n = strlen(path);
    return n >= 4 && cli_strcaseeq(path + n - 4, ".png");
}

#ifdef HAVE_RSVG
#include <cairo.h>
#include <librsvg/rsvg.h>

/* cairo's PNG writer into the atomic output. */
static cairo_status_t write_png_bytes(void *fp, const unsigned char *data, unsigned int n)
{
    return fwrite(data, 1, n, fp) == n ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

/* svg[0..len) rendered at its own pixel size into out (a FILE). */
static int render(const char *svg, size_t len, FILE *out, const char **why)
{
    GError *error = NULL;
    RsvgHandle *h = rsvg_handle_new_from_data((const guint8 *)svg, (gsize)len, &error);
    gdouble w = 0, ht = 0;
    int ok = 0;
    *why = "the SVG could not be rendered";
    if (h != NULL && rsvg_handle_get_intrinsic_size_in_pixels(h, &w, &ht) && w >= 1 && ht >= 1 &&
        w <= 100000 && ht <= 100000) {
        cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)w, (int)ht);
        cairo_t *cr = cairo_create(surface);
        RsvgRectangle viewport = {0.0, 0.0, w, ht};
        cairo_set_source_rgb(cr, 1.0, 1.0, 1.0); /* opaque white page */
        cairo_paint(cr);
        ok = rsvg_handle_render_document(h, cr, &viewport, &error) &&
             cairo_surface_write_to_png_stream(surface, write_png_bytes, out) ==
                 CAIRO_STATUS_SUCCESS;
        if (!ok && error == NULL) *why = "writing the PNG failed";
        cairo_destroy(cr);
        cairo_surface_destroy(surface);
    }
    if (error != NULL) g_error_free(error);
    if (h != NULL) g_object_unref(h);
    return ok;
}

int plot_png_write(const char *in_path, const char *out_path, unsigned flags,
                   void (*write_svg)(FILE *, const void *), const void *ctx)
{
    char *svg = NULL;
    size_t len = 0;
    const char *why = NULL;
    FILE *mem = open_memstream(&svg, &len);
    cli_output o;
    int rc;
    if (mem == NULL) return cli_file_error(in_path, 0, "out of memory");
    write_svg(mem, ctx);
    if (fclose(mem) != 0) {
        free(svg);
        return cli_file_error(in_path, 0, "out of memory");
    }
    if (cli_output_open(&o, out_path, flags) != CLI_OK) {
        free(svg);
        return CLI_FAIL;
    }
    if (!render(svg, len, o.fp, &why)) {
        free(svg);
        cli_output_abort(&o);
        return cli_error(out_path, "cannot write PNG: %s", why);
    }
    free(svg);
    rc = cli_output_commit(&o);
    return rc;
}
#else
int plot_png_write(const char *in_path, const char *out_path, unsigned flags,
                   void (*write_svg)(FILE *, const void *), const void *ctx)
{
    (void)in_path;
    (void)flags;
    (void)write_svg;
    (void)ctx;
    return cli_error(out_path, "PNG output needs librsvg and cairo (this c3dtool was "
                               "built without them); write OUT.svg instead");
}
#endif
