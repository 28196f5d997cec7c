/* c3dtool synth: a realistic synthetic trial, written through the library's
 * writer API (c3d_new, c3d_add_point, c3d_add_analog, c3d_set_frame_count,
 * c3d_set_point_data, c3d_set_analog_raw, c3d_save_path). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char synth_help[] =
    "Usage: c3dtool synth OUT [--points P] [--frames F] [--analog C]\n"
    "                         [--samples S] [--storage int|float]\n"
    "                         [--processor intel|dec|mips] [--seed N]\n"
    "                         [--rate HZ]\n"
    "\n"
    "Write to OUT a synthetic trial made through the library's writer:\n"
    "P markers (default 50) on a body that sways and steps in place, each\n"
    "hidden now and then for a run of frames (invalid points), with\n"
    "residuals and camera masks; C analog channels (default 16) sampled S\n"
    "times per frame (default 10): force-plate, EMG and slow channels,\n"
    "stored as 16-bit ADC counts (+-10 V) with per-channel SCALE (volts or\n"
    "newtons per count) and ANALOG:BITS 16.  F frames (default 1000) at\n"
    "HZ (default 100).  Storage float by default, processor intel.\n"
    "The same options and seed (default 1) give the same file.\n";

static const cli_option synth_options[] = {{"--points", 1},  {"--frames", 1},  {"--analog", 1},
                                           {"--samples", 1}, {"--storage", 1}, {"--processor", 1},
                                           {"--seed", 1},    {"--rate", 1}};

/* splitmix64: a small, seedable, portable generator. */
typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_next(rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double rng_unit(rng *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* Roughly normal, mean 0, standard deviation 1 (sum of four uniforms). */
static double rng_normal(rng *r)
{
    double s = rng_unit(r) + rng_unit(r) + rng_unit(r) + rng_unit(r);
    return (s - 2.0) * 1.7320508075688772;
}

typedef struct marker {
    double base[3]; /* mm */
    double amp1[3], amp2[3];
    double ph1[3], ph2[3]; /* as cos/sin pairs below */
    double c1[3], s1[3], c2[3], s2[3];
    int hidden; /* frames left in the current gap */
    uint8_t cameras;
} marker;

enum channel_kind { CH_FORCE, CH_MOMENT, CH_EMG, CH_SLOW };

typedef struct channel {
    enum channel_kind kind;
    double gain;   /* physical units per volt */
    double offset; /* counts */
    double scale;  /* physical units per count */
    double level;  /* physical amplitude */
    double phase;
} channel;

static int parse_count(const cli_parsed *args, const char *name, uint64_t def, uint64_t max,
                       uint64_t *out)
{
    const char *v = cli_value(args, name);
    if (v == NULL) {
        *out = def;
        return CLI_OK;
    }
    if (cli_parse_u64(v, strlen(v), out) != 0 || *out > max)
        return cli_usage_error("%s wants an integer from 0 to %llu, not '%s'", name,
                               (unsigned long long)max, v);
    return CLI_OK;
}

typedef struct synth_opts {
    uint64_t points, frames, channels, samples, seed;
    double rate;
    c3d_processor processor;
    c3d_storage storage;
} synth_opts;

static int parse_opts(const cli_parsed *args, synth_opts *o)
{
    const char *v;
    if (parse_count(args, "--points", 50, 65535, &o->points) != CLI_OK ||
        parse_count(args, "--frames", 1000, 0xFFFFFFFEu, &o->frames) != CLI_OK ||
        parse_count(args, "--analog", 16, 65535, &o->channels) != CLI_OK ||
        parse_count(args, "--samples", 10, 65535, &o->samples) != CLI_OK ||
        parse_count(args, "--seed", 1, UINT64_MAX, &o->seed) != CLI_OK)
        return CLI_USAGE;
    if (o->channels > 0 && o->samples == 0)
        return cli_usage_error("--samples must be at least 1 with analog channels");
    o->rate = 100.0;
    v = cli_value(args, "--rate");
    if (v != NULL) {
        int integer;
        if (cli_parse_number(v, strlen(v), &o->rate, &integer) != 0 || !(o->rate > 0) ||
            o->rate > 1e6)
            return cli_usage_error("--rate wants a positive number, not '%s'", v);
    }
    v = cli_value(args, "--storage");
    o->storage = C3D_STORAGE_FLOAT;
    if (v != NULL && cli_parse_storage(v, &o->storage) != CLI_OK) return CLI_USAGE;
    v = cli_value(args, "--processor");
    if (v == NULL || strcmp(v, "intel") == 0)
        o->processor = C3D_PROC_INTEL;
    else if (strcmp(v, "dec") == 0)
        o->processor = C3D_PROC_DEC;
    else if (strcmp(v, "mips") == 0)
        o->processor = C3D_PROC_MIPS;
    else
        return cli_usage_error("--processor must be intel, dec or mips, not '%s'", v);
    return CLI_OK;
}

static void init_marker(marker *m, rng *r)
{
    int k;
    /* a body about 1.8 m tall standing in a 2 m x 2 m area */
    m->base[0] = (rng_unit(r) - 0.5) * 1600.0;
    m->base[1] = (rng_unit(r) - 0.5) * 1600.0;
    m->base[2] = 50.0 + rng_unit(r) * 1750.0;
    for (k = 0; k < 3; k++) {
        double p1 = rng_unit(r) * 6.283185307179586;
        double p2 = rng_unit(r) * 6.283185307179586;
        m->amp1[k] = (k == 2 ? 20.0 : 150.0) * rng_unit(r);
        m->amp2[k] = (k == 2 ? 40.0 : 30.0) * rng_unit(r);
        m->c1[k] = cos(p1);
        m->s1[k] = sin(p1);
        m->c2[k] = cos(p2);
        m->s2[k] = sin(p2);
    }
    m->hidden = 0;
    m->cameras = (uint8_t)(rng_next(r) & 0x7F);
}

static void init_channel(channel *c, size_t i, rng *r)
{
    const double volts_per_count = 10.0 / 32768.0; /* 16-bit ADC, +-10 V */
    static const double force_gain[] = {500.0, 500.0, 1000.0};
    c->kind = i % 8 < 3 ? CH_FORCE : i % 8 < 6 ? CH_MOMENT : i % 8 == 6 ? CH_EMG : CH_SLOW;
    switch (c->kind) {
    case CH_FORCE:
        c->gain = force_gain[i % 8];          /* N per volt */
        c->level = i % 8 == 2 ? 800.0 : 60.0; /* Fz carries the weight */
        break;
    case CH_MOMENT:
        c->gain = 200.0; /* N m per volt */
        c->level = 40.0;
        break;
    case CH_EMG:
        c->gain = 1.0; /* volts */
        c->level = 0.5;
        break;
    default:
        c->gain = 1.0;
        c->level = 2.0;
        break;
    }
    c->scale = c->gain * volts_per_count;
    c->offset = (double)((int)(rng_next(r) % 9u) - 4); /* ADC zero, counts */
    c->phase = rng_unit(r) * 6.283185307179586;
}

/* One analog sample in counts at time t (s). */
static float channel_counts(const channel *c, double t, double cycle, rng *r)
{
    double v, stance = sin(6.283185307179586 * cycle * t + c->phase);
    switch (c->kind) {
    case CH_FORCE:
    case CH_MOMENT:
        /* loaded during the stance half of the cycle */
        v = stance > 0 ? c->level * stance * (1.0 + 0.2 * sin(12.566370614359172 * cycle * t))
                       : 0.0;
        v += 0.002 * c->level * rng_normal(r);
        break;
    case CH_EMG: v = c->level * (stance > 0.3 ? 1.0 : 0.05) * rng_normal(r) * 0.3; break;
    default: v = c->level * sin(0.6283185307179586 * t + c->phase); break;
    }
    double counts = floor(v / c->scale + c->offset + 0.5 + rng_normal(r) * 0.7);
    if (counts > 32767.0) counts = 32767.0;
    if (counts < -32768.0) counts = -32768.0;
    return (float)counts;
}

typedef struct synth_bufs {
    float *xyz, *residual, *raw;
    uint8_t *cameras;
    marker *markers;
    channel *channels;
} synth_bufs;

static void free_bufs(synth_bufs *b)
{
    free(b->xyz);
    free(b->residual);
    free(b->raw);
    free(b->cameras);
    free(b->markers);
    free(b->channels);
}

#define SYNTH_BLOCK 1024u

/* Fills frames [first, first + n) of the markers into the block buffers. */
static void fill_points(const synth_opts *o, synth_bufs *b, rng *r, uint64_t first, size_t n,
                        double cycle)
{
    size_t fr, p;
    int k;
    for (fr = 0; fr < n; fr++) {
        double t = (double)(first + fr) / o->rate;
        double w1 = 6.283185307179586 * cycle * t, w2 = 2.0 * w1;
        double sw1 = sin(w1), cw1 = cos(w1), sw2 = sin(w2), cw2 = cos(w2);
        for (p = 0; p < o->points; p++) {
            marker *m = &b->markers[p];
            size_t i = fr * o->points + p;
            if (m->hidden > 0) {
                m->hidden--;
            } else if (rng_unit(r) < 0.002) {
                m->hidden = 1 + (int)(rng_unit(r) * 60.0); /* an occlusion */
            }
            if (m->hidden > 0) {
                b->xyz[3 * i] = b->xyz[3 * i + 1] = b->xyz[3 * i + 2] = NAN;
                b->residual[i] = -1.0f;
                b->cameras[i] = 0;
                continue;
            }
            for (k = 0; k < 3; k++) {
                /* sin(w + phase) = sin w cos phase + cos w sin phase */
                double v = m->base[k] + m->amp1[k] * (sw1 * m->c1[k] + cw1 * m->s1[k]) +
                           m->amp2[k] * (sw2 * m->c2[k] + cw2 * m->s2[k]) + 0.3 * rng_normal(r);
                b->xyz[3 * i + (size_t)k] = (float)v;
            }
            b->residual[i] = (float)(0.4 + 1.6 * rng_unit(r));
            if (rng_unit(r) < 0.01)
                m->cameras = (uint8_t)((m->cameras ^ (1u << (rng_next(r) % 7u))) & 0x7F);
            b->cameras[i] = m->cameras ? m->cameras : 1u;
        }
    }
}

static void fill_analog(const synth_opts *o, synth_bufs *b, rng *r, uint64_t first_sample, size_t n,
                        double cycle)
{
    size_t s, c;
    double analog_rate = o->rate * (double)o->samples;
    for (s = 0; s < n; s++) {
        double t = (double)(first_sample + s) / analog_rate;
        for (c = 0; c < o->channels; c++)
            b->raw[s * o->channels + c] = channel_counts(&b->channels[c], t, cycle, r);
    }
}

static int synth_fail(const char *path, c3d_status st, const char *what, c3d_file *f, synth_bufs *b)
{
    c3d_close(f);
    free_bufs(b);
    return cli_file_error(path, 0, "cannot %s: %s", what, c3d_strerror(st));
}

static int run_synth(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    synth_opts o;
    synth_bufs b;
    c3d_new_options no;
    c3d_save_options so;
    c3d_file *f = NULL;
    c3d_status st;
    c3d_error err;
    rng r;
    size_t i;
    uint64_t fr;
    char label[32];
    double cycle;
    int rc = parse_opts(args, &o);

    (void)out;
    if (rc != CLI_OK) return rc;
    memset(&b, 0, sizeof b);
    r.s = o.seed;
    cycle = 0.9 + 0.2 * rng_unit(&r); /* Hz: one step cycle */
    memset(&no, 0, sizeof no);
    no.size = sizeof no;
    no.processor = o.processor;
    no.storage = o.storage;
    no.point_rate = o.rate;
    no.samples_per_frame = o.channels ? (uint32_t)o.samples : 1u;
    no.gen_scale = 1.0;
    st = c3d_new(&f, &no, &err);
    if (st != C3D_OK) return synth_fail(path, st, "create the file", NULL, &b);
    b.markers = calloc(o.points ? o.points : 1u, sizeof *b.markers);
    b.channels = calloc(o.channels ? o.channels : 1u, sizeof *b.channels);
    b.xyz = malloc((size_t)SYNTH_BLOCK * (o.points ? o.points : 1u) * 3u * sizeof(float));
    b.residual = malloc((size_t)SYNTH_BLOCK * (o.points ? o.points : 1u) * sizeof(float));
    b.cameras = malloc((size_t)SYNTH_BLOCK * (o.points ? o.points : 1u));
    b.raw = malloc((size_t)SYNTH_BLOCK * (o.samples ? o.samples : 1u) *
                   (o.channels ? o.channels : 1u) * sizeof(float));
    if (!b.markers || !b.channels || !b.xyz || !b.residual || !b.cameras || !b.raw)
        return synth_fail(path, C3D_ERR_NOMEM, "allocate", f, &b);
    for (i = 0; i < o.points; i++) {
        snprintf(label, sizeof label, "M%03zu", i + 1u);
        init_marker(&b.markers[i], &r);
        st = c3d_add_point(f, label, "synthetic marker", NULL);
        if (st != C3D_OK) return synth_fail(path, st, "add a point", f, &b);
    }
    for (i = 0; i < o.channels; i++) {
        static const char *const names[] = {"FX", "FY", "FZ", "MX", "MY", "MZ", "EMG", "AUX"};
        static const char *const units[] = {"N", "N", "N", "Nm", "Nm", "Nm", "V", "V"};
        init_channel(&b.channels[i], i, &r);
        snprintf(label, sizeof label, "%s%zu", names[i % 8], i / 8u + 1u);
        st = c3d_add_analog(f, label, "synthetic channel", units[i % 8], b.channels[i].offset,
                            b.channels[i].scale, NULL);
        if (st != C3D_OK) return synth_fail(path, st, "add a channel", f, &b);
    }
    if (o.channels) {
        double bits = 16.0;
        st = c3d_set_param_numbers(f, "ANALOG:BITS", C3D_TYPE_INT16, &bits, 1);
        if (st != C3D_OK) return synth_fail(path, st, "set ANALOG:BITS", f, &b);
    }
    st = c3d_set_frame_count(f, (uint32_t)o.frames);
    if (st != C3D_OK) return synth_fail(path, st, "set the frame count", f, &b);
    for (fr = 0; fr < o.frames; fr += SYNTH_BLOCK) {
        size_t n = o.frames - fr < SYNTH_BLOCK ? (size_t)(o.frames - fr) : SYNTH_BLOCK;
        if (o.points) {
            fill_points(&o, &b, &r, fr, n, cycle);
            st = c3d_set_point_data(f, (uint32_t)fr, (uint32_t)n, NULL, 0, b.xyz, b.residual,
                                    b.cameras);
            if (st != C3D_OK) return synth_fail(path, st, "set the point data", f, &b);
        }
        if (o.channels) {
            fill_analog(&o, &b, &r, fr * o.samples, n * o.samples, cycle);
            st = c3d_set_analog_raw(f, fr * o.samples, n * o.samples, NULL, 0, b.raw);
            if (st != C3D_OK) return synth_fail(path, st, "set the analog samples", f, &b);
        }
    }
    memset(&so, 0, sizeof so);
    so.size = sizeof so;
    so.processor = o.processor;
    so.storage = o.storage;
    rc = cli_save(f, path, &so);
    c3d_close(f);
    free_bufs(&b);
    return rc;
}

const cli_command cmd_synth = {"synth",
                               "write a realistic synthetic trial (benchmarks, examples)",
                               synth_help,
                               synth_options,
                               sizeof synth_options / sizeof synth_options[0],
                               1,
                               1,
                               run_synth,
                               1};
