/* open.c: the three ways to open a file, its summary, header-only opens and
 * a caller's allocator.  Usage: open FILE (the example file of mkexample). */
#include <c3d.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Stops the program when a result is not the expected one. */
static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "open: FAILED: %s\n", what);
        exit(1);
    }
}

/* An allocator that counts the blocks it has handed out. */
static void *count_malloc(void *ctx, size_t size)
{
    void *p = malloc(size);
    if (p != NULL) ++*(long *)ctx;
    return p;
}

static void *count_realloc(void *ctx, void *ptr, size_t size)
{
    void *p = realloc(ptr, size);
    if (p != NULL && ptr == NULL) ++*(long *)ctx;
    return p;
}

static void count_free(void *ctx, void *ptr)
{
    if (ptr != NULL) --*(long *)ctx;
    free(ptr);
}

/* c3d_io callbacks over a stdio stream. */
static int64_t stdio_read(void *ctx, void *buf, size_t n)
{
    size_t got = fread(buf, 1, n, (FILE *)ctx);
    return ferror((FILE *)ctx) ? -1 : (int64_t)got;
}

static int stdio_seek(void *ctx, uint64_t offset)
{
    return offset > (uint64_t)LONG_MAX ? -1 : fseek((FILE *)ctx, (long)offset, SEEK_SET);
}

static int64_t stdio_size(void *ctx)
{
    FILE *fp = ctx;
    if (fseek(fp, 0, SEEK_END) != 0) return -1;
    long end = ftell(fp);
    return end < 0 ? -1 : (int64_t)end;
}

static int same_points(const c3d_file *a, const c3d_file *b)
{
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    size_t n = (size_t)ia.frames * ia.points * 3;
    return ia.frames == ib.frames && ia.points == ib.points &&
           memcmp(c3d_points(a), c3d_points(b), n * sizeof(float)) == 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: open FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s (offset %llu)\n", argv[1], err.message,
                (unsigned long long)err.offset);
        return 1;
    }
    c3d_info info;
    c3d_file_info(f, &info);
    const c3d_header *h = c3d_file_header(f);
    printf("%u frames (%u..%u) at %g Hz, %u points, %u channels at %g Hz\n", info.frames,
           info.first_frame, info.last_frame, info.point_rate, info.points, info.analog_channels,
           info.analog_rate);
    printf("processor %d, %s storage, header key 0x%02X, %llu bytes\n", (int)info.processor,
           info.storage == C3D_STORAGE_INT ? "integer" : "float", h->key,
           (unsigned long long)info.file_size);
    require(info.frames == 10 && info.first_frame == 1 && info.last_frame == 10 &&
                info.points == 3 && info.analog_channels == 2 && info.samples_per_frame == 4 &&
                info.point_rate == 100 && info.analog_rate == 400 && info.events == 3,
            "summary");
    require(h->key == 0x50 && h->first_frame == 1 && h->last_frame == 10, "header");

    /* The same bytes through callbacks and from memory: the same arrays. */
    FILE *fp = fopen(argv[1], "rb");
    require(fp != NULL, "fopen");
    c3d_io io = {stdio_read, stdio_seek, stdio_size, fp};
    c3d_file *g;
    require(c3d_open_io(&g, &io, NULL, &err) == C3D_OK && same_points(f, g), "io door");
    c3d_close(g);
    size_t size = (size_t)info.file_size;
    unsigned char *bytes = malloc(size);
    require(bytes != NULL && fseek(fp, 0, SEEK_SET) == 0 && fread(bytes, 1, size, fp) == size,
            "read the file");
    fclose(fp);
    require(c3d_open_memory(&g, bytes, size, NULL, &err) == C3D_OK, "memory door");
    free(bytes); /* the handle does not keep the buffer */
    require(same_points(f, g), "memory door points");
    c3d_close(g);

    /* Header and parameters only, every block through our allocator. */
    long blocks = 0;
    c3d_allocator counting = {count_malloc, count_realloc, count_free, &blocks};
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.allocator = &counting;
    o.flags = C3D_OPEN_PARAMS_ONLY;
    require(c3d_open_path(&g, argv[1], &o, &err) == C3D_OK, "params-only open");
    c3d_info pinfo;
    c3d_file_info(g, &pinfo);
    require(pinfo.points == 3 && pinfo.frames_declared == 10, "params-only summary");
    require(c3d_points(g) == NULL && c3d_analog_physical(g) == NULL, "no data arrays");
    require(blocks > 0, "the allocator was used");
    c3d_close(g);
    require(blocks == 0, "every block given back");

    /* Two decoding threads: bit-identical arrays. */
    o.allocator = NULL;
    o.flags = 0;
    o.threads = 2;
    require(c3d_open_path(&g, argv[1], &o, &err) == C3D_OK && same_points(f, g), "threads");
    c3d_close(g);
    c3d_close(f);
    puts("open: ok");
    return 0;
}
