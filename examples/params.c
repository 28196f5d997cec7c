/* params.c: groups and parameters in file order, lookups by name, typed
 * values.  Usage: params FILE (the example file of mkexample). */
#include <c3d.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "params: FAILED: %s\n", what);
        exit(1);
    }
}

/* One line per record, like `c3dtool params`. */
static void print_record(const c3d_group *g, const c3d_param *p)
{
    if (g != NULL) {
        printf("%s (group %d, \"%s\", byte %llu%s)\n", c3d_group_name(g), c3d_group_id(g),
               c3d_group_description(g), (unsigned long long)c3d_group_offset(g),
               c3d_group_locked(g) ? ", locked" : "");
        return;
    }
    printf("  %s:%s type %d dims", c3d_param_group_name(p), c3d_param_name(p),
           (int)c3d_param_type(p));
    for (int d = 0; d < c3d_param_ndims(p); d++) printf(" %d", c3d_param_dim(p, d));
    printf(", %zu bytes, group id %d%s =", c3d_param_data_size(p), c3d_param_group_id(p),
           c3d_param_locked(p) ? ", locked" : "");
    for (size_t i = 0; i < c3d_param_elements(p) && i < 4; i++) {
        double v;
        if (c3d_param_type(p) == C3D_TYPE_CHAR)
            printf(" \"%s\"", c3d_param_string(p, i));
        else if (c3d_param_double(p, i, &v) == C3D_OK)
            printf(" %g", v);
    }
    printf("%s\n", c3d_param_description(p)[0] != '\0' ? " (described)" : "");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: params FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    for (size_t i = 0; i < c3d_record_count(f); i++) {
        const c3d_group *g;
        const c3d_param *p;
        require(c3d_record_at(f, i, &g, &p) == C3D_OK, "record");
        print_record(g, p);
    }
    /* The example file: 5 groups, 28 parameters (tests/support/EXAMPLE.md). */
    require(c3d_group_count(f) == 5 && c3d_param_count(f) == 28 && c3d_record_count(f) == 33,
            "counts");
    const char *groups[] = {"POINT", "ANALOG", "FORCE_PLATFORM", "EVENT", "MANUFACTURER"};
    for (size_t i = 0; i < 5; i++) {
        const c3d_group *g = c3d_group_at(f, i);
        require(strcmp(c3d_group_name(g), groups[i]) == 0 && c3d_group_id(g) == (int)i + 1,
                "group order");
    }
    require(c3d_find_group(f, "analog") == c3d_group_at(f, 1), "group lookup");
    require(strcmp(c3d_param_name(c3d_param_at(f, 0)), "USED") == 0, "first parameter");

    /* Numbers: POINT:RATE is a float, ANALOG:OFFSET int16 values. */
    const c3d_param *rate = c3d_find_param(f, "point:rate");
    double hz;
    require(rate != NULL && c3d_param_double(rate, 0, &hz) == C3D_OK && hz == 100.0, "POINT:RATE");
    const c3d_param *offset = c3d_find_param(f, "ANALOG:OFFSET");
    int32_t off1;
    uint32_t used;
    require(c3d_param_type(offset) == C3D_TYPE_INT16 && c3d_param_elements(offset) == 2 &&
                c3d_param_int(offset, 1, &off1) == C3D_OK && off1 == 2048,
            "ANALOG:OFFSET");
    require(c3d_param_uint(c3d_find_param(f, "POINT:USED"), 0, &used) == C3D_OK && used == 3,
            "POINT:USED");
    double scales[4];
    require(c3d_param_doubles(c3d_find_param(f, "ANALOG:SCALE"), scales, 4) == C3D_OK,
            "ANALOG:SCALE");
    require(scales[0] == 2.0 && scales[1] == (double)0.001f, "ANALOG:SCALE values");
    const int16_t *raw_offsets = c3d_param_data(offset); /* host order */
    require(raw_offsets[0] == 0 && raw_offsets[1] == 2048, "ANALOG:OFFSET data");

    /* Strings: POINT:LABELS is char (4, 3): three strings of four bytes. */
    const c3d_param *labels = c3d_find_param(f, "POINT:LABELS");
    require(c3d_param_ndims(labels) == 2 && c3d_param_dim(labels, 0) == 4 &&
                c3d_param_dim(labels, 1) == 3 && c3d_param_data_size(labels) == 12,
            "LABELS dims");
    require(strcmp(c3d_param_string(labels, 2), "LHEE") == 0 && c3d_param_string(labels, 3) == NULL,
            "LABELS strings");
    require(c3d_param_double(labels, 0, &hz) == C3D_ERR_TYPE, "char is not a number");
    require(c3d_find_param(f, "POINT:NOPE") == NULL, "absent parameter");
    c3d_close(f);
    puts("params: ok");
    return 0;
}
