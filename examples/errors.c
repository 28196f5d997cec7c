/* errors.c: status codes and messages, where a failed open stopped, the
 * diagnostics of what a lenient open tolerated, and strict opens.
 * Usage: errors FILE (the example file of mkexample). */
#include <c3d.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "errors: FAILED: %s\n", what);
        exit(1);
    }
}

static void print_diagnostics(const c3d_file *f)
{
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        c3d_diagnostic_at(f, i, &d);
        printf("  %s at byte %llu: %s\n", c3d_diagnostic_name(d.code), (unsigned long long)d.offset,
               d.message);
    }
}

/* Does f report a diagnostic with this code? */
static int has_diagnostic(const c3d_file *f, c3d_diagnostic_code code)
{
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK && d.code == code) return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: errors FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    /* Every status has a message; a failed open says what, where and why. */
    for (int code = 0; code < C3D_STATUS_COUNT; code++)
        require(c3d_strerror((c3d_status)code)[0] != '\0', "message");
    c3d_status st = c3d_open_path(&f, "no/such/file.c3d", NULL, &err);
    printf("missing file: %s: %s\n", c3d_strerror(st), err.message);
    require(st == C3D_ERR_IO && err.code == st && f == NULL, "missing file");

    FILE *in = fopen(argv[1], "rb");
    require(in != NULL, "fopen");
    static unsigned char bytes[1 << 16];
    size_t size = fread(bytes, 1, sizeof bytes, in);
    fclose(in);
    require(c3d_open_memory(&f, bytes, size, NULL, &err) == C3D_OK, "open");
    require(c3d_diagnostic_count(f) == 0, "the example file is clean");
    c3d_close(f);

    /* Byte 1 of a C3D file is 0x50. */
    bytes[1] = 0x51;
    st = c3d_open_memory(&f, bytes, size, NULL, &err);
    printf("bad key: %s at byte %llu\n", err.message, (unsigned long long)err.offset);
    require(st == C3D_ERR_NOT_C3D && err.offset == 1, "not a C3D file");
    bytes[1] = 0x50;
    /* The file ends inside the 512-byte header. */
    st = c3d_open_memory(&f, bytes, 300, NULL, &err);
    printf("300 bytes: %s (%s)\n", err.message, c3d_strerror(st));
    require(st == C3D_ERR_TRUNCATED, "truncated");

    /* The header's point count (word 2, bytes 2-3, Intel order) says 5 while
     * POINT:USED says 3: the parameters win, with a diagnostic. */
    bytes[2] = 5;
    require(c3d_open_memory(&f, bytes, size, NULL, &err) == C3D_OK, "lenient open");
    c3d_info info;
    c3d_file_info(f, &info);
    printf("header point count 5:\n");
    print_diagnostics(f);
    require(info.points == 3 && has_diagnostic(f, C3D_DIAG_HEADER_MISMATCH), "mismatch");
    c3d_close(f);
    /* A strict open refuses what the lenient one reported. */
    c3d_open_options strict = C3D_OPEN_OPTIONS_INIT;
    strict.flags = C3D_OPEN_STRICT;
    st = c3d_open_memory(&f, bytes, size, &strict, &err);
    printf("strict: %s: %s\n", c3d_strerror(st), err.message);
    require(st != C3D_OK && f == NULL, "strict refuses");

    /* Edits report bad arguments through their status. */
    bytes[2] = 3;
    require(c3d_open_memory(&f, bytes, size, NULL, &err) == C3D_OK, "open");
    require(c3d_set_point_label(f, 7, "X") == C3D_ERR_RANGE &&
                c3d_set_param_string(f, "POINT:LABELS", NULL) == C3D_ERR_INVALID_ARG &&
                c3d_remove_param(f, "POINT:NOPE") == C3D_ERR_NOT_FOUND,
            "edit errors");
    /* A blank label is generated ("POINT2", 1-based) and reported. */
    const char *labels[3] = {"LASI", "", "LHEE"};
    require(c3d_set_param_strings(f, "POINT:LABELS", labels, 3) == C3D_OK, "blank label");
    void *saved;
    size_t saved_size;
    require(c3d_save_memory(f, NULL, &saved, &saved_size, &err) == C3D_OK, "save");
    c3d_file *g;
    require(c3d_open_memory(&g, saved, saved_size, NULL, &err) == C3D_OK, "reopen");
    printf("blank label:\n");
    print_diagnostics(g);
    require(strcmp(c3d_point_label(g, 1), "POINT2") == 0 &&
                has_diagnostic(g, C3D_DIAG_LABEL_GENERATED),
            "generated label");
    require(strcmp(c3d_diagnostic_name(C3D_DIAG_LABEL_GENERATED), "LABEL_GENERATED") == 0, "name");
    c3d_close(g);
    c3d_free(saved);
    c3d_close(f);
    puts("errors: ok");
    return 0;
}
