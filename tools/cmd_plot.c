/* c3dtool plot: time series of analog channels, force-plate forces and
 * marker coordinates as one SVG file, one panel per quantity group. */
#include "cli.h"
#include "plot_png.h"
#include "progress.h"
#include "svg.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char plot_help[] =
    "Usage: c3dtool plot FILE -o OUT.svg|OUT.png [--analog C1,C2,...]...\n"
    "                    [--forces] [--points L1,L2,...]... [--frames A:B]\n"
    "                    [--quiet] [--zero A:B|auto] [--break-links]\n"
    "\n"
    "Draw time series of FILE as an SVG image in OUT (written beside it and\n"
    "renamed over it; no other program is used); an OUT ending in .png gets\n"
    "the same image as PNG, rendered through librsvg and cairo (a c3dtool\n"
    "built without them refuses .png).  Panels are stacked\n"
    "vertically on one time axis in seconds (capture time, the base of\n"
    "EVENT:TIMES: frame n at (n - 1) / point_rate; --time trial: 0 at the\n"
    "first frame):\n"
    "  analog   one panel per unit (ANALOG:UNITS), the physical values of\n"
    "           the channels in that unit\n"
    "  forces   one panel per force plate: Fx, Fy, Fz in N, lab frame, at\n"
    "           the analog rate (as c3dtool forces)\n"
    "  points   one panel per point: X, Y, Z in POINT:UNITS\n"
    "Each panel has y ticks, an axis label with the unit and a legend.\n"
    "Invalid samples (invalid points, NaN) break the line.  A series with\n"
    "more samples than twice the panel's pixel columns is drawn from the\n"
    "lowest and highest value of each column, so spikes stay visible.\n"
    "Without --analog, --forces and --points: the first four analog\n"
    "channels, or when the file has none the first three points.\n"
    "Every curve is a <path class=\"series\"> whose <title> is its label.\n"
    "\n"
    "  -o OUT              the SVG file to write (required).\n"
    "  --analog C1,C2,...  these analog channels, each a label\n"
    "                      (case-insensitive) or a 1-based index; may be\n"
    "                      repeated.\n"
    "  --forces            the forces of every force plate (a plate that\n"
    "                      cannot be computed is left out with a warning).\n"
    "  --zero A:B|auto     with --forces: the plates' baseline from frames A\n"
    "                      to B (the file's numbering), or each plate's\n"
    "                      quietest unloaded window of at least 0.1 s (auto,\n"
    "                      reported on stderr), not FORCE_PLATFORM:ZERO.\n"
    "  --points L1,L2,...  these points (labels or 1-based indices); may be\n"
    "                      repeated.\n"
    "  --frames A:B        frames A to B inclusive, in the file's numbering\n"
    "                      (A: and :B leave one end open).\n"
    "  --quiet             no progress bar (one is shown on stderr while a\n"
    "                      large file is read, when stderr is a terminal).\n"
    "  --break-links       replace OUT even when it has other hard links\n"
    "                      (they keep the old contents).  OUT '-' is\n"
    "                      standard output.\n";

static const cli_option plot_options[] = {{"-o", 1},       {"--analog", 1}, {"--forces", 0},
                                          {"--points", 1}, {"--frames", 1}, {"--quiet", 0},
                                          {"--zero", 1},   CLI_OUT_OPTIONS};

/* ---- geometry (pixels) ---------------------------------------------------- */
#define IMAGE_WIDTH      1000
#define AREA_LEFT        90  /* y tick labels and the y axis label     */
#define AREA_WIDTH       720 /* pixel columns of every panel            */
#define LEGEND_LEFT      (AREA_LEFT + AREA_WIDTH + 16)
#define TITLE_HEIGHT     40
#define PANEL_HEIGHT     200
#define PANEL_GAP        60 /* x tick labels, x axis label             */
#define LEGEND_STEP      16
#define DEFAULT_CHANNELS 4
#define DEFAULT_POINTS   3
#define FORCE_CHUNK      4096
/* Files this large are read with a progress bar. */
#define PROGRESS_MIN_BYTES ((uint64_t)16 << 20)

static const char *const palette[] = {"#1b64b0", "#d1495b", "#2e8b57", "#e08e0b",
                                      "#7a4fbf", "#00a6a6", "#8c564b", "#5f6b7a"};
#define NCOLOURS (sizeof palette / sizeof palette[0])

/* ---- one series: its vertices, decimated while the samples come --------- */

typedef struct vertex {
    double t, v;
    int move; /* starts a new subpath (the line is broken before it) */
} vertex;

typedef struct series {
    const char *label;  /* owned by the file handle              */
    const char *suffix; /* " X", " Fx" ... or ""                 */
    char id[96];
    size_t panel;
    vertex *vx;
    size_t nvx, cap;
    double vmin, vmax; /* over the finite samples               */
    uint64_t nfinite;
    int failed; /* out of memory                         */
    /* decimation: per pixel column the lowest and highest sample */
    int decimate;
    int pen;  /* the next vertex may join the last one */
    long col; /* column being gathered, -1: none       */
    int col_any, col_broken;
    double lo_t, lo_v, hi_t, hi_v;
} series;

typedef struct panel {
    char ylabel[160];
    size_t first, count; /* series [first, first + count)        */
    double lo, hi, step; /* y axis                               */
    int top, height;
} panel;

typedef struct plot {
    const char *path;
    const c3d_file *file;
    c3d_info info;
    uint64_t row_lo, row_end; /* frames [row_lo, row_end), 0-based */
    double t0, t1;            /* the time axis                     */
    double origin;            /* time of frame index 0 (--time)    */
    series *series;
    size_t nseries, series_cap;
    panel *panels;
    size_t npanels, panels_cap;
} plot;

static int push_vertex(series *s, double t, double v, int move)
{
    if (s->nvx == s->cap) {
        size_t cap = s->cap ? s->cap * 2u : 256u;
        vertex *p = realloc(s->vx, cap * sizeof *p);
        if (p == NULL) {
            s->failed = 1;
            return -1;
        }
        s->vx = p;
        s->cap = cap;
    }
    s->vx[s->nvx].t = t;
    s->vx[s->nvx].v = v;
    s->vx[s->nvx].move = move;
    s->nvx++;
    return 0;
}

/* The gathered column as one or two vertices in the order the samples
 * came; a column holding an invalid sample stands alone (the gap shows
 * even when it is narrower than a pixel). */
static void flush_column(series *s)
{
    if (s->col < 0) return;
    if (s->col_any) {
        int move = s->col_broken || !s->pen;
        int lo_first = s->lo_t <= s->hi_t;
        push_vertex(s, lo_first ? s->lo_t : s->hi_t, lo_first ? s->lo_v : s->hi_v, move);
        if (s->lo_t != s->hi_t)
            push_vertex(s, lo_first ? s->hi_t : s->lo_t, lo_first ? s->hi_v : s->lo_v, 0);
    }
    s->pen = s->col_any && !s->col_broken;
    s->col = -1;
    s->col_any = s->col_broken = 0;
}

static long column_of(const plot *p, double t)
{
    double f = (t - p->t0) / (p->t1 - p->t0) * AREA_WIDTH;
    if (!(f >= 0.0)) return 0;
    if (f >= AREA_WIDTH - 1) return AREA_WIDTH - 1;
    return (long)f;
}

/* One sample at time t, in time order. */
static void series_add(const plot *p, series *s, double t, double v)
{
    int finite = isfinite(v);
    if (finite) {
        if (s->nfinite == 0 || v < s->vmin) s->vmin = v;
        if (s->nfinite == 0 || v > s->vmax) s->vmax = v;
        s->nfinite++;
    }
    if (!s->decimate) {
        if (finite) push_vertex(s, t, v, !s->pen);
        s->pen = finite;
        return;
    }
    {
        long col = column_of(p, t);
        if (col != s->col) {
            flush_column(s);
            s->col = col;
        }
    }
    if (!finite) {
        s->col_broken = 1;
        return;
    }
    if (!s->col_any || v < s->lo_v) {
        s->lo_v = v;
        s->lo_t = t;
    }
    if (!s->col_any || v > s->hi_v) {
        s->hi_v = v;
        s->hi_t = t;
    }
    s->col_any = 1;
}

static void series_done(series *s)
{
    if (s->decimate) flush_column(s);
}

/* ---- building the plot ----------------------------------------------------- */

static int add_panel(plot *p, const char *ylabel, size_t *index)
{
    panel *pn;
    if (p->npanels == p->panels_cap) {
        size_t cap = p->panels_cap ? p->panels_cap * 2u : 8u;
        pn = realloc(p->panels, cap * sizeof *pn);
        if (pn == NULL) return cli_file_error(p->path, 0, "out of memory");
        p->panels = pn;
        p->panels_cap = cap;
    }
    pn = &p->panels[p->npanels];
    memset(pn, 0, sizeof *pn);
    snprintf(pn->ylabel, sizeof pn->ylabel, "%s", ylabel);
    pn->first = p->nseries;
    *index = p->npanels++;
    return CLI_OK;
}

/* Unique among the ids given so far: a repeated label gets -2, -3 ... */
static void unique_id(const plot *p, char *id, size_t cap)
{
    size_t k, base = strlen(id);
    unsigned n = 1;
    for (;;) {
        int taken = 0;
        for (k = 0; k < p->nseries && !taken; k++) taken = strcmp(p->series[k].id, id) == 0;
        if (!taken) return;
        n++;
        if (base + 12 < cap)
            snprintf(id + base, cap - base, "-%u", n);
        else
            return;
    }
}

/* A series of the last panel; samples expected: decides the decimation. */
static series *add_series(plot *p, const char *label, const char *suffix, const char *id_prefix,
                          uint64_t samples)
{
    series *s;
    char tail[8];
    if (p->nseries == p->series_cap) {
        size_t cap = p->series_cap ? p->series_cap * 2u : 16u;
        s = realloc(p->series, cap * sizeof *s);
        if (s == NULL) {
            cli_file_error(p->path, 0, "out of memory");
            return NULL;
        }
        p->series = s;
        p->series_cap = cap;
    }
    s = &p->series[p->nseries];
    memset(s, 0, sizeof *s);
    s->label = label;
    s->suffix = suffix;
    s->panel = p->npanels - 1u;
    s->col = -1;
    s->decimate = samples > 2u * AREA_WIDTH;
    svg_name(s->id, sizeof s->id, id_prefix, label);
    svg_name(tail, sizeof tail, suffix[0] ? "-" : "", suffix + (suffix[0] == ' '));
    if (strlen(s->id) + strlen(tail) < sizeof s->id) strcat(s->id, tail);
    unique_id(p, s->id, sizeof s->id);
    p->nseries++;
    p->panels[s->panel].count++;
    return s;
}

static int rate_ok(double rate)
{
    return rate > 0.0 && isfinite(rate);
}

/* Channels of one unit share a panel, in the order of their first channel. */
static int add_analog(plot *p, const cli_selection *sel)
{
    const double *phys = c3d_analog_physical(p->file);
    uint32_t spf = p->info.samples_per_frame, nch = p->info.analog_channels;
    uint64_t s_lo = p->row_lo * spf, s_end = p->row_end * spf;
    size_t k, j;

    if (sel->count == 0) return CLI_OK;
    if (phys == NULL && s_end > s_lo) return cli_file_error(p->path, 0, "no analog data");
    if (!rate_ok(p->info.analog_rate))
        return cli_file_error(p->path, cli_param_offset(p->file, "ANALOG:RATE"),
                              "cannot plot analog data: the analog rate is not positive");
    for (k = 0; k < sel->count; k++) {
        const char *unit = c3d_analog_unit(p->file, sel->index[k]);
        char ylabel[160];
        size_t panel_index;
        int seen = 0;
        for (j = 0; j < k && !seen; j++)
            seen = strcmp(c3d_analog_unit(p->file, sel->index[j]), unit) == 0;
        if (seen) continue;
        snprintf(ylabel, sizeof ylabel, "Analog (%s)", unit[0] ? unit : "no unit");
        if (add_panel(p, ylabel, &panel_index) != CLI_OK) return CLI_FAIL;
        for (j = k; j < sel->count; j++) {
            uint32_t ch = sel->index[j];
            uint64_t smp;
            series *s;
            if (strcmp(c3d_analog_unit(p->file, ch), unit) != 0) continue;
            s = add_series(p, c3d_analog_label(p->file, ch), "", "analog-", s_end - s_lo);
            if (s == NULL) return CLI_FAIL;
            for (smp = s_lo; smp < s_end; smp++)
                series_add(p, s, p->origin + (double)smp / p->info.analog_rate,
                           phys[smp * nch + ch]);
            series_done(s);
        }
    }
    return CLI_OK;
}

static int add_plate(plot *p, size_t plate, const c3d_force_options *o, c3d_force_sample *buf)
{
    static const char *const names[3] = {" Fx", " Fy", " Fz"};
    uint32_t spf = p->info.samples_per_frame;
    uint64_t s_lo = p->row_lo * spf, s_end = p->row_end * spf, at;
    char ylabel[160], prefix[32];
    size_t panel_index, first;
    int c;

    snprintf(ylabel, sizeof ylabel, "Plate %zu force (N)", plate + 1u);
    snprintf(prefix, sizeof prefix, "plate%zu", plate + 1u);
    if (add_panel(p, ylabel, &panel_index) != CLI_OK) return CLI_FAIL;
    first = p->nseries;
    for (c = 0; c < 3; c++)
        if (add_series(p, "", names[c], prefix, s_end - s_lo) == NULL) return CLI_FAIL;
    for (at = s_lo; at < s_end; at += FORCE_CHUNK) {
        uint64_t n = s_end - at < FORCE_CHUNK ? s_end - at : FORCE_CHUNK, i;
        c3d_error err;
        c3d_status st;
        memset(&err, 0, sizeof err);
        st = c3d_plate_forces(p->file, plate, o, at, n, buf, &err);
        if (st != C3D_OK) return cli_status_error(p->path, err.offset, "", st, &err);
        for (i = 0; i < n; i++)
            for (c = 0; c < 3; c++)
                series_add(p, &p->series[first + (size_t)c],
                           p->origin + (double)(at + i) / p->info.analog_rate, buf[i].force[c]);
    }
    for (c = 0; c < 3; c++) series_done(&p->series[first + (size_t)c]);
    return CLI_OK;
}

static int add_forces(plot *p, const cli_zero *zero)
{
    size_t count = c3d_plate_count(p->file), k;
    c3d_force_sample *buf;
    c3d_force_options base;
    cli_plate_set set;
    int rc;

    if (count == 0)
        return cli_file_error(p->path, cli_param_offset(p->file, "FORCE_PLATFORM:USED"),
                              "--forces: the file has no force plates");
    if (!rate_ok(p->info.analog_rate))
        return cli_file_error(p->path, cli_param_offset(p->file, "ANALOG:RATE"),
                              "cannot plot forces: the analog rate is not positive");
    memset(&base, 0, sizeof base);
    base.size = sizeof base;
    if (cli_plate_set_open(&set, p->path, p->file, &base, zero, NULL) != CLI_OK) return CLI_FAIL;
    buf = malloc(FORCE_CHUNK * sizeof *buf);
    rc = buf == NULL ? cli_file_error(p->path, 0, "out of memory") : CLI_OK;
    for (k = 0; k < set.count && rc == CLI_OK; k++)
        rc = add_plate(p, set.index[k], &set.options[k], buf);
    free(buf);
    cli_plate_set_free(&set);
    return rc;
}

static int add_points(plot *p, const cli_selection *sel)
{
    static const char *const axes[3] = {" X", " Y", " Z"};
    const float *xyz = c3d_points(p->file);
    const char *units = c3d_kind_units(p->file, C3D_KIND_MARKER);
    uint32_t np = p->info.points;
    size_t k;

    if (sel->count == 0) return CLI_OK;
    if (xyz == NULL && p->row_end > p->row_lo) return cli_file_error(p->path, 0, "no point data");
    for (k = 0; k < sel->count; k++) {
        uint32_t pt = sel->index[k];
        const char *label = c3d_point_label(p->file, pt);
        char ylabel[160];
        size_t panel_index, first = p->nseries;
        uint64_t row;
        int c;
        snprintf(ylabel, sizeof ylabel, "%s (%s)", label, units[0] ? units : "no unit");
        if (add_panel(p, ylabel, &panel_index) != CLI_OK) return CLI_FAIL;
        for (c = 0; c < 3; c++)
            if (add_series(p, label, axes[c], "point-", p->row_end - p->row_lo) == NULL)
                return CLI_FAIL;
        for (row = p->row_lo; row < p->row_end; row++)
            for (c = 0; c < 3; c++)
                series_add(p, &p->series[first + (size_t)c],
                           p->origin + (double)row / p->info.point_rate,
                           (double)xyz[(row * np + pt) * 3u + (unsigned)c]);
        for (c = 0; c < 3; c++) series_done(&p->series[first + (size_t)c]);
    }
    return CLI_OK;
}

/* ---- layout ---------------------------------------------------------------- */

/* y axis of a panel: nice 1-2-5 ticks around its finite values. */
static void panel_axis(plot *p, panel *pn)
{
    double lo = 0.0, hi = 0.0;
    size_t k;
    int any = 0;
    for (k = pn->first; k < pn->first + pn->count; k++) {
        const series *s = &p->series[k];
        if (s->nfinite == 0) continue;
        if (!any || s->vmin < lo) lo = s->vmin;
        if (!any || s->vmax > hi) hi = s->vmax;
        any = 1;
    }
    if (!any) {
        lo = 0.0;
        hi = 1.0;
    } else if (!(hi - lo > fabs(hi) * 1e-12)) {
        double pad = lo == 0.0 ? 1.0 : fabs(lo) * 0.05; /* a flat line mid-panel */
        lo -= pad;
        hi += pad;
    }
    if (!isfinite(hi - lo)) { /* beyond what the 1-2-5 ticks can span */
        pn->lo = lo;
        pn->hi = hi;
        pn->step = 0.0;
        return;
    }
    pn->step = svg_nice_step(hi - lo, 5);
    pn->lo = floor(lo / pn->step) * pn->step;
    pn->hi = ceil(hi / pn->step) * pn->step;
    if (!(pn->hi > pn->lo)) pn->hi = pn->lo + pn->step;
}

static void layout(plot *p)
{
    size_t k;
    int top = TITLE_HEIGHT;
    for (k = 0; k < p->npanels; k++) {
        panel *pn = &p->panels[k];
        int legend = (int)(pn->count * LEGEND_STEP) + 16;
        panel_axis(p, pn);
        pn->top = top;
        pn->height = legend > PANEL_HEIGHT ? legend : PANEL_HEIGHT;
        top += pn->height + PANEL_GAP;
    }
}

static double x_pixel(const plot *p, double t)
{
    return AREA_LEFT + (t - p->t0) / (p->t1 - p->t0) * AREA_WIDTH;
}

static double y_pixel(const panel *pn, double v)
{
    /* hi - lo may overflow for extreme ranges: two halves instead */
    double span = pn->hi / 2.0 - pn->lo / 2.0;
    return pn->top + (pn->hi / 2.0 - v / 2.0) / span * pn->height;
}

/* ---- SVG ------------------------------------------------------------------- */

static void write_y_ticks(FILE *out, const panel *pn)
{
    char label[64];
    double first, last, k;
    if (!(pn->step > 0.0)) return;
    first = ceil(pn->lo / pn->step - 1e-9);
    last = floor(pn->hi / pn->step + 1e-9);
    fputs("<g class=\"yticks\" font-size=\"11\" text-anchor=\"end\">\n", out);
    for (k = first; k <= last && k - first < 50; k += 1.0) {
        double v = k * pn->step, y = y_pixel(pn, v);
        svg_tick_label(label, sizeof label, v, pn->step);
        fputs("<line x1=\"", out);
        svg_coord(out, AREA_LEFT - 5);
        fputs("\" x2=\"", out);
        svg_coord(out, AREA_LEFT + AREA_WIDTH);
        fputs("\" y1=\"", out);
        svg_coord(out, y);
        fputs("\" y2=\"", out);
        svg_coord(out, y);
        fprintf(out, "\" stroke=\"#dddddd\"/><text class=\"ytick\" x=\"%d\" y=\"", AREA_LEFT - 8);
        svg_coord(out, y + 4.0);
        fputs("\">", out);
        svg_text(out, label);
        fputs("</text>\n", out);
    }
    fputs("</g>\n", out);
}

static void write_x_ticks(FILE *out, const plot *p, const panel *pn)
{
    char label[64];
    double step = svg_nice_step(p->t1 - p->t0, 8), first, last, k;
    int bottom = pn->top + pn->height;
    first = ceil(p->t0 / step - 1e-9);
    last = floor(p->t1 / step + 1e-9);
    fputs("<g class=\"xticks\" font-size=\"11\" text-anchor=\"middle\">\n", out);
    for (k = first; k <= last && k - first < 50; k += 1.0) {
        double t = k * step, x = x_pixel(p, t);
        svg_tick_label(label, sizeof label, t, step);
        fputs("<line x1=\"", out);
        svg_coord(out, x);
        fputs("\" x2=\"", out);
        svg_coord(out, x);
        fprintf(out,
                "\" y1=\"%d\" y2=\"%d\" stroke=\"#444444\"/>"
                "<text class=\"xtick\" x=\"",
                bottom, bottom + 5);
        svg_coord(out, x);
        fprintf(out, "\" y=\"%d\">", bottom + 18);
        svg_text(out, label);
        fputs("</text>\n", out);
    }
    fputs("</g>\n", out);
    fprintf(out,
            "<text class=\"xlabel\" x=\"%d\" y=\"%d\" text-anchor=\"middle\">"
            "Time (s)</text>\n",
            AREA_LEFT + AREA_WIDTH / 2, bottom + 36);
}

static void write_path(FILE *out, const plot *p, const panel *pn, const series *s,
                       const char *colour)
{
    size_t i;
    fprintf(out,
            "<path class=\"series\" id=\"%s\" fill=\"none\" stroke=\"%s\" "
            "stroke-width=\"1.2\" stroke-linejoin=\"round\" "
            "stroke-linecap=\"round\" d=\"",
            s->id, colour);
    for (i = 0; i < s->nvx; i++) {
        const vertex *v = &s->vx[i];
        if (i > 0) fputc(' ', out);
        fputs(v->move ? "M" : "L", out);
        svg_coord(out, x_pixel(p, v->t));
        fputc(' ', out);
        svg_coord(out, y_pixel(pn, v->v));
        /* a lone valid sample between gaps: a dot (round cap) */
        if (v->move && (i + 1 == s->nvx || s->vx[i + 1].move)) fputs(" h0", out);
    }
    fputs("\"><title>", out);
    svg_text(out, s->label);
    svg_text(out, s->label[0] ? s->suffix : s->suffix + 1);
    fputs("</title></path>\n", out);
}

static void write_legend(FILE *out, const panel *pn, const series *s, size_t k, const char *colour)
{
    int y = pn->top + 14 + (int)k * LEGEND_STEP;
    fprintf(out,
            "<g class=\"legend-entry\"><line x1=\"%d\" x2=\"%d\" y1=\"%d\" "
            "y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"/><text class=\"legend\" "
            "x=\"%d\" y=\"%d\">",
            LEGEND_LEFT, LEGEND_LEFT + 18, y - 4, y - 4, colour, LEGEND_LEFT + 24, y);
    svg_text(out, s->label);
    svg_text(out, s->label[0] ? s->suffix : s->suffix + 1);
    fputs("</text></g>\n", out);
}

static void write_panel(FILE *out, const plot *p, size_t index)
{
    const panel *pn = &p->panels[index];
    int mid = pn->top + pn->height / 2;
    size_t k;

    /* data-* give the data-to-pixel mapping to readers of the file */
    fprintf(out,
            "<g class=\"panel\" id=\"panel-%zu\" data-t0=\"%.17g\" "
            "data-t1=\"%.17g\" data-y0=\"%.17g\" data-y1=\"%.17g\" "
            "data-left=\"%d\" data-top=\"%d\" data-width=\"%d\" "
            "data-height=\"%d\">\n",
            index + 1u, p->t0, p->t1, pn->lo, pn->hi, AREA_LEFT, pn->top, AREA_WIDTH, pn->height);
    write_y_ticks(out, pn);
    fprintf(out,
            "<rect class=\"frame\" x=\"%d\" y=\"%d\" width=\"%d\" "
            "height=\"%d\" fill=\"none\" stroke=\"#444444\"/>\n",
            AREA_LEFT, pn->top, AREA_WIDTH, pn->height);
    write_x_ticks(out, p, pn);
    fprintf(out,
            "<text class=\"ylabel\" x=\"%d\" y=\"%d\" text-anchor=\"middle\" "
            "transform=\"rotate(-90 %d %d)\">",
            20, mid, 20, mid);
    svg_text(out, pn->ylabel);
    fputs("</text>\n", out);
    for (k = 0; k < pn->count; k++) {
        const series *s = &p->series[pn->first + k];
        const char *colour = palette[k % NCOLOURS];
        write_path(out, p, pn, s, colour);
        write_legend(out, pn, s, k, colour);
    }
    for (k = 0; k < pn->count && p->series[pn->first + k].nfinite == 0; k++)
        ;
    if (k == pn->count)
        fprintf(out,
                "<text class=\"note\" x=\"%d\" y=\"%d\" text-anchor=\"middle\" "
                "fill=\"#888888\">no valid samples</text>\n",
                AREA_LEFT + AREA_WIDTH / 2, mid);
    fputs("</g>\n", out);
}

static void write_svg(FILE *out, const plot *p)
{
    const panel *last = &p->panels[p->npanels - 1u];
    int height = last->top + last->height + PANEL_GAP;
    size_t k;

    fprintf(out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
            "width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
            "font-family=\"sans-serif\" font-size=\"12\">\n",
            IMAGE_WIDTH, height, IMAGE_WIDTH, height);
    fputs("<title>", out);
    svg_text(out, p->path);
    fputs("</title>\n", out);
    fprintf(out, "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", IMAGE_WIDTH, height);
    fprintf(out, "<text class=\"title\" x=\"%d\" y=\"24\" font-size=\"14\">", AREA_LEFT);
    svg_text(out, p->path);
    fprintf(out, ", frames %" PRIu64 " to %" PRIu64 "</text>\n", p->info.first_frame + p->row_lo,
            p->info.first_frame + p->row_end - 1u);
    for (k = 0; k < p->npanels; k++) write_panel(out, p, k);
    fputs("</svg>\n", out);
}

/* ---- the command ----------------------------------------------------------- */

/* The values of a repeatable list option joined with commas (NULL when the
 * option was not given); *failed on out of memory. */
static char *joined_values(const cli_parsed *args, const char *name, int *failed)
{
    size_t n = cli_count(args, name), k, len = 0;
    char *s;
    if (n == 0) return NULL;
    for (k = 0; k < n; k++) len += strlen(cli_value_at(args, name, k)) + 1u;
    s = malloc(len);
    if (s == NULL) {
        *failed = 1;
        return NULL;
    }
    s[0] = '\0';
    for (k = 0; k < n; k++) {
        if (k > 0) strcat(s, ",");
        strcat(s, cli_value_at(args, name, k));
    }
    return s;
}

/* Rows [row_lo, row_end) of the frames [lo, hi] the file holds. */
static void frame_rows(plot *p, uint64_t lo, uint64_t hi)
{
    uint32_t first = p->info.first_frame;
    p->row_lo = lo > first ? lo - first : 0;
    p->row_end = p->info.frames;
    if (hi < first)
        p->row_end = 0;
    else if (hi - first < p->row_end) /* hi may be UINT64_MAX: no +1 first */
        p->row_end = hi - first + 1u;
    if (p->row_lo > p->row_end) p->row_lo = p->row_end;
}

/* Time axis: from the first selected frame to the last sample drawn. */
static void time_axis(plot *p, int analog)
{
    double end = p->origin + (double)(p->row_end - 1u) / p->info.point_rate;
    p->t0 = p->origin + (double)p->row_lo / p->info.point_rate;
    if (analog && rate_ok(p->info.analog_rate) && p->info.samples_per_frame > 0) {
        double a =
            p->origin + (double)(p->row_end * p->info.samples_per_frame - 1u) / p->info.analog_rate;
        if (a > end) end = a;
    }
    p->t1 = end > p->t0 ? end : p->t0 + 1.0 / p->info.point_rate;
}

typedef struct plot_request {
    cli_selection channels, points;
    int forces;
    cli_zero zero; /* --zero, for --forces */
} plot_request;

static int select_items(const cli_parsed *args, plot *p, plot_request *rq)
{
    int failed = 0, rc = CLI_OK;
    char *analog = joined_values(args, "--analog", &failed);
    char *points = joined_values(args, "--points", &failed);
    const c3d_file *f = p->file;

    rq->forces = cli_value(args, "--forces") != NULL;
    if (failed) rc = cli_file_error(p->path, 0, "out of memory");
    if (rc == CLI_OK && analog != NULL)
        rc = cli_select(f, p->path, analog, p->info.analog_channels, "channel", c3d_analog_index,
                        "ANALOG:LABELS", &rq->channels);
    if (rc == CLI_OK && points != NULL)
        rc = cli_select(f, p->path, points, p->info.points, "point", c3d_point_index,
                        "POINT:LABELS", &rq->points);
    if (rc == CLI_OK && analog == NULL && points == NULL && !rq->forces) {
        /* the default: a glance at the first few channels, else points */
        char first_channels[] = "1,2,3,4", first_points[] = "1,2,3";
        uint32_t n;
        if (p->info.analog_channels > 0) {
            n = p->info.analog_channels < DEFAULT_CHANNELS ? p->info.analog_channels
                                                           : DEFAULT_CHANNELS;
            first_channels[2u * n - 1u] = '\0';
            rc = cli_select(f, p->path, first_channels, p->info.analog_channels, "channel",
                            c3d_analog_index, "ANALOG:LABELS", &rq->channels);
        } else if (p->info.points > 0) {
            n = p->info.points < DEFAULT_POINTS ? p->info.points : DEFAULT_POINTS;
            first_points[2u * n - 1u] = '\0';
            rc = cli_select(f, p->path, first_points, p->info.points, "point", c3d_point_index,
                            "POINT:LABELS", &rq->points);
        } else {
            rc = cli_file_error(p->path, 0,
                                "nothing to plot: the file has no analog channels or points");
        }
    }
    free(analog);
    free(points);
    return rc;
}

static int build(plot *p, const plot_request *rq)
{
    int rc = add_analog(p, &rq->channels);
    size_t k;
    if (rc == CLI_OK && rq->forces) rc = add_forces(p, &rq->zero);
    if (rc == CLI_OK) rc = add_points(p, &rq->points);
    for (k = 0; rc == CLI_OK && k < p->nseries; k++)
        if (p->series[k].failed) rc = cli_file_error(p->path, 0, "out of memory");
    return rc;
}

static void write_svg_of(FILE *out, const void *p)
{
    write_svg(out, p);
}

/* OUT.png: PNG (plot_png.c); any other name: SVG. */
static int write_output(const plot *p, const char *out_path, unsigned flags)
{
    cli_output o;
    if (plot_is_png(out_path)) return plot_png_write(p->path, out_path, flags, write_svg_of, p);
    if (cli_output_open(&o, out_path, flags) != CLI_OK) return CLI_FAIL;
    write_svg(o.fp, p);
    return cli_output_commit(&o);
}

static void plot_free(plot *p)
{
    size_t k;
    for (k = 0; k < p->nseries; k++) free(p->series[k].vx);
    free(p->series);
    free(p->panels);
}

static int run_plot(const cli_parsed *args, FILE *out)
{
    const char *out_path = cli_value(args, "-o");
    const char *frames = cli_value(args, "--frames");
    uint64_t lo = 0, hi = UINT64_MAX;
    c3d_file *file = NULL;
    plot_request rq;
    plot p;
    int rc;

    (void)out;
    if (out_path == NULL || out_path[0] == '\0') return cli_usage_error("plot needs -o OUT.svg");
    if (frames != NULL && cli_parse_frames(frames, &lo, &hi) != 0)
        return cli_usage_error("--frames wants A:B with A <= B, not '%s'", frames);
    memset(&p, 0, sizeof p);
    memset(&rq, 0, sizeof rq);
    if (cli_value(args, "--zero") != NULL && cli_value(args, "--forces") == NULL)
        return cli_usage_error("--zero is for --forces");
    if (cli_parse_zero(cli_value(args, "--zero"), &rq.zero) != CLI_OK) return CLI_USAGE;
    p.path = args->positional[0];
    if (progress_open(&args->reading, p.path, 0, "plot", cli_value(args, "--quiet") != NULL,
                      PROGRESS_MIN_BYTES, &file) != CLI_OK)
        return CLI_FAIL;
    p.file = file;
    if (c3d_file_info(file, &p.info) != C3D_OK) {
        c3d_close(file);
        return cli_file_error(p.path, 0, "cannot read the file summary");
    }
    rc = select_items(args, &p, &rq);
    if (rc == CLI_OK && !rate_ok(p.info.point_rate))
        rc = cli_file_error(p.path, cli_param_offset(file, "POINT:RATE"),
                            "cannot plot: the frame rate is not positive");
    if (rc == CLI_OK) {
        p.origin = cli_time_origin(&args->reading, file);
        frame_rows(&p, lo, hi);
        if (p.row_end <= p.row_lo)
            rc = cli_no_frame(p.path, cli_value(args, "--frames"), "frame", p.info.first_frame,
                              p.info.frames);
    }
    if (rc == CLI_OK) {
        time_axis(&p, rq.channels.count > 0 || rq.forces);
        rc = build(&p, &rq);
    }
    if (rc == CLI_OK) {
        layout(&p);
        rc = write_output(&p, out_path, cli_save_flags(args));
    }
    plot_free(&p);
    cli_selection_free(&rq.channels);
    cli_selection_free(&rq.points);
    c3d_close(file);
    return rc;
}

const cli_command cmd_plot = {"plot",
                              "time series of channels, forces and points as an SVG image",
                              plot_help,
                              plot_options,
                              sizeof plot_options / sizeof plot_options[0],
                              1,
                              1,
                              run_plot};
