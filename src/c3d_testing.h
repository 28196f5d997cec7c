/*
 * Test hooks: not part of the public API or ABI (nothing here is exported
 * from the shared library).  Tests include this header and link the static
 * library.
 */
#ifndef C3D_TESTING_H
#define C3D_TESTING_H

#include "c3d.h"

/* Substitute file-system calls for a save (tests inject failures here); any NULL member uses the operating system's call. */
typedef struct c3d_fs_ops {
    int (*open_temp)(void *ctx, char *path_template); /* mkstemp; returns fd */
    int64_t (*write)(void *ctx, int fd, const void *buf, size_t n);
    int (*fsync)(void *ctx, int fd);
    int (*close)(void *ctx, int fd);
    int (*rename)(void *ctx, const char *from, const char *to);
    int (*unlink)(void *ctx, const char *path);
    void *ctx;
} c3d_fs_ops;

/* c3d_save_path through those calls (fs NULL: the system's). */
c3d_status c3d__save_path_fs(const c3d_file *file, const char *path,
                             const c3d_save_options *options, const c3d_fs_ops *fs, c3d_error *err);

#endif
