/* Opens the example file through the installed library. */
#include <c3d.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: consumer FILE\n");
        return 2;
    }
    if (strcmp(C3D_VERSION_STRING, "1.1.0") != 0)
        fprintf(stderr, "note: version %s\n", C3D_VERSION_STRING);
    c3d_file *f = NULL;
    c3d_error err;
    c3d_status st = c3d_open_path(&f, argv[1], NULL, &err);
    if (st != C3D_OK) {
        fprintf(stderr, "open %s: %s\n", argv[1], c3d_strerror(st));
        return 1;
    }
    c3d_info info;
    int ok = c3d_file_info(f, &info) == C3D_OK && info.points == 3 && info.frames == 10 &&
             info.analog_channels == 2;
    const char *label = c3d_point_label(f, 0);
    ok = ok && label != NULL && strcmp(label, "LASI") == 0;
    printf("consumer: %u points, %u frames, first label %s\n", info.points, info.frames,
           label ? label : "(null)");
    c3d_close(f);
    return ok ? 0 : 1;
}
