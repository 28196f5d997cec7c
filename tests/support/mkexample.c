/*
 * mkexample OUT [--processor intel|dec|mips] [--storage int|float]
 *
 * Writes the fixed example C3D file described in EXAMPLE.md.
 */
#include "example.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int usage(void)
{
    fputs("usage: mkexample OUT [--processor intel|dec|mips] [--storage int|float]\n", stderr);
    return 2;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    int proc = C3DGEN_INTEL, storage = C3DGEN_INT;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--processor") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            if (strcmp(v, "intel") == 0)
                proc = C3DGEN_INTEL;
            else if (strcmp(v, "dec") == 0)
                proc = C3DGEN_DEC;
            else if (strcmp(v, "mips") == 0)
                proc = C3DGEN_MIPS;
            else
                return usage();
        } else if (strcmp(a, "--storage") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            if (strcmp(v, "int") == 0 || strcmp(v, "integer") == 0)
                storage = C3DGEN_INT;
            else if (strcmp(v, "float") == 0)
                storage = C3DGEN_FLOAT;
            else
                return usage();
        } else if (a[0] == '-' || out != NULL) {
            return usage();
        } else {
            out = a;
        }
    }
    if (out == NULL) return usage();

    c3dgen *g = example_new(proc, storage);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    int rc = c3dgen_write_file(out, bytes, size);
    free(bytes);
    c3dgen_free(g);
    if (rc != 0) {
        fprintf(stderr, "mkexample: cannot write %s\n", out);
        return 1;
    }
    return 0;
}
