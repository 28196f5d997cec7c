/* c3dtool view: one self-contained HTML file showing a trial in a browser
 * (the viewer of viewer/, built by make viewer: its script, the library in
 * WebAssembly and the trial's bytes, all inside the page). */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, fork, fileno */
#include "cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef C3D_VIEWER_BUILD_DIR
#define C3D_VIEWER_BUILD_DIR ""
#endif
#ifndef C3D_VIEWER_SHARE_DIR
#define C3D_VIEWER_SHARE_DIR ""
#endif

static const char view_help[] =
    "Usage: c3dtool view FILE [-o OUT.html] [--break-links]\n"
    "\n"
    "Write one self-contained HTML page showing FILE: markers in 3D, force\n"
    "plates with the ground reaction, events, charts, parameters and the\n"
    "library's diagnostics, read by libc3d compiled to WebAssembly.  The\n"
    "page holds the viewer and the trial's bytes and makes no network\n"
    "request: mail it to a colleague, open it offline.  It also opens other\n"
    "C3D files (file picker, drag and drop), read in the browser, never\n"
    "uploaded.  #frame=N at the end of its address shows frame N.\n"
    "Without -o the page goes to a temporary file whose path is printed, and\n"
    "is opened with the desktop's browser (xdg-open) when there is a\n"
    "display ($DISPLAY or $WAYLAND_DISPLAY; C3D_NO_BROWSER=1: never).\n"
    "\n"
    "The viewer is built by `make viewer` (emscripten, node and npm); view\n"
    "takes its page from $C3D_VIEWER_DIR/index.html when that variable is\n"
    "set, else from the first of: the index.html of the viewer/ folder in\n"
    "c3dtool's build tree, the installed one (PREFIX/share/libc3d/viewer).\n"
    "See docs/viewer.md.\n"
    "\n"
    "  -o OUT.html    the page to write ('-' for standard output).\n"
    "  --break-links  replace OUT even when it has other hard links.\n";

static const cli_option view_options[] = {{"-o", 1}, CLI_OUT_OPTIONS};

/* The marker in index.html after which the trial's name and bytes go
 * (viewer/src/index.html). */
static const char trial_marker[] =
    "<script id=\"c3d-trial\" type=\"application/x-c3d-base64\" data-name=\"";

typedef struct bytes {
    unsigned char *data;
    size_t size;
} bytes;

/* The whole of a regular file; 0 on success (errno set otherwise). */
static int read_whole(const char *path, bytes *out)
{
    FILE *fp = fopen(path, "rb");
    struct stat st;
    out->data = NULL;
    out->size = 0;
    if (fp == NULL) return -1;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        errno = EINVAL;
        return -1;
    }
    out->size = (size_t)st.st_size;
    out->data = malloc(out->size ? out->size : 1);
    if (out->data == NULL || fread(out->data, 1, out->size, fp) != out->size) {
        free(out->data);
        out->data = NULL;
        fclose(fp);
        if (errno == 0) errno = EIO;
        return -1;
    }
    fclose(fp);
    return 0;
}

static int is_file(const char *path)
{
    struct stat st;
    return path[0] != '\0' && stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The viewer page (see view_help) in buf; NULL when there is none.
 * $C3D_VIEWER_DIR, when set, is the only place looked at. */
static const char *find_page(char *buf, size_t cap, const char *chosen)
{
    const char *dirs[2] = {C3D_VIEWER_BUILD_DIR, C3D_VIEWER_SHARE_DIR};
    size_t k;
    if (chosen != NULL) {
        int n = snprintf(buf, cap, "%s/index.html", chosen);
        return n > 0 && (size_t)n < cap && is_file(buf) ? buf : NULL;
    }
    for (k = 0; k < 2; k++) {
        int n;
        if (dirs[k][0] == '\0') continue;
        n = snprintf(buf, cap, "%s/index.html", dirs[k]);
        if (n > 0 && (size_t)n < cap && is_file(buf)) return buf;
    }
    return NULL;
}

static void put_base64(FILE *out, const unsigned char *p, size_t n)
{
    static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char line[77];
    size_t i = 0, k = 0;
    while (i < n) {
        uint32_t v = (uint32_t)p[i] << 16;
        size_t left = n - i;
        if (left > 1) v |= (uint32_t)p[i + 1] << 8;
        if (left > 2) v |= p[i + 2];
        line[k++] = digits[(v >> 18) & 63];
        line[k++] = digits[(v >> 12) & 63];
        line[k++] = left > 1 ? digits[(v >> 6) & 63] : '=';
        line[k++] = left > 2 ? digits[v & 63] : '=';
        i += left > 2 ? 3 : left;
        if (k == 76 || i >= n) {
            line[k++] = '\n';
            fwrite(line, 1, k, out);
            k = 0;
        }
    }
}

/* The file's name as an HTML attribute value (the page shows it). */
static void put_attribute(FILE *out, const char *path)
{
    const char *name = strrchr(path, '/');
    const unsigned char *s = (const unsigned char *)(name ? name + 1 : path);
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", out); break;
        case '"': fputs("&quot;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        default: fputc(*s, out);
        }
    }
}

static void write_page(FILE *out, const bytes *page, size_t split, const char *path,
                       const bytes *trial)
{
    fwrite(page->data, 1, split, out);
    put_attribute(out, path);
    fputs("\">\n", out);
    put_base64(out, trial->data, trial->size);
    /* skip the template's own `">` after the empty name */
    fwrite(page->data + split + 2, 1, page->size - split - 2, out);
}

/* Offset just after the trial marker, or 0 when the page lacks it. */
static size_t marker_end(const bytes *page)
{
    size_t m = sizeof trial_marker - 1, i;
    for (i = 0; i + m + 2 <= page->size; i++) {
        if (memcmp(page->data + i, trial_marker, m) == 0)
            return memcmp(page->data + i + m, "\">", 2) == 0 ? i + m : 0;
    }
    return 0;
}

/* A temporary page when -o is not given: NAME.html in a new folder of
 * $TMPDIR (or /tmp); its path in buf. */
static int temp_page(char *buf, size_t cap, const char *path, FILE **fp)
{
    const char *dir = getenv("TMPDIR");
    const char *name = strrchr(path, '/');
    size_t len;
    int n;
    if (dir == NULL || dir[0] == '\0') dir = "/tmp";
    n = snprintf(buf, cap, "%s/c3dtool-view-XXXXXX", dir);
    if (n < 0 || (size_t)n >= cap || mkdtemp(buf) == NULL) return -1;
    len = strlen(buf);
    n = snprintf(buf + len, cap - len, "/%s.html", name ? name + 1 : path);
    if (n < 0 || (size_t)n >= cap - len) {
        rmdir(buf);
        errno = ENAMETOOLONG;
        return -1;
    }
    *fp = fopen(buf, "wbx");
    if (*fp == NULL) {
        buf[len] = '\0';
        rmdir(buf);
        return -1;
    }
    return 0;
}

static void open_in_browser(const char *path)
{
    const char *never = getenv("C3D_NO_BROWSER");
    pid_t pid;
    if (never != NULL && strcmp(never, "1") == 0) return;
    if (getenv("DISPLAY") == NULL && getenv("WAYLAND_DISPLAY") == NULL) return;
    pid = fork();
    if (pid == 0) {
        /* the browser outlives c3dtool: its output is not ours */
        if (freopen("/dev/null", "w", stdout) == NULL || freopen("/dev/null", "w", stderr) == NULL)
            _exit(127);
        execlp("xdg-open", "xdg-open", path, (char *)NULL);
        _exit(127);
    }
}

static int write_to_temp(const bytes *page, size_t split, const char *path, const bytes *trial,
                         FILE *out)
{
    char tmp[4096];
    FILE *fp = NULL;
    if (temp_page(tmp, sizeof tmp, path, &fp) != 0)
        return cli_error(path, "cannot create a temporary page: %s", strerror(errno));
    write_page(fp, page, split, path, trial);
    if (ferror(fp) | fclose(fp)) {
        unlink(tmp);
        return cli_error(path, "cannot write %s", tmp);
    }
    fprintf(out, "%s\n", tmp);
    fflush(out);
    open_in_browser(tmp);
    return CLI_OK;
}

static int run_view(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *out_path = cli_value(args, "-o");
    char where[4096];
    const char *chosen = getenv("C3D_VIEWER_DIR");
    const char *page_path;
    bytes page, trial;
    c3d_file *file = NULL;
    size_t split;
    int rc;

    if (out_path != NULL && out_path[0] == '\0') return cli_usage_error("-o needs a file name");
    if (chosen != NULL && chosen[0] == '\0') chosen = NULL;
    page_path = find_page(where, sizeof where, chosen);
    if (page_path == NULL && chosen != NULL)
        return cli_error(path,
                         "no viewer page %s/index.html (C3D_VIEWER_DIR): `make viewer` "
                         "builds it in BUILD/viewer",
                         chosen);
    if (page_path == NULL)
        return cli_error(path, "the viewer is not built: run `make viewer` in the libc3d "
                               "source tree (needs emscripten, nodejs and npm; docs/viewer.md), "
                               "or set C3D_VIEWER_DIR to a folder holding its index.html");
    /* the library must read it: the page would show nothing otherwise */
    if (cli_open(&args->reading, path, C3D_OPEN_PARAMS_ONLY, &file) != CLI_OK) return CLI_FAIL;
    c3d_close(file);
    if (read_whole(page_path, &page) != 0)
        return cli_error(page_path, "cannot read the viewer page: %s", strerror(errno));
    split = marker_end(&page);
    if (split == 0) {
        free(page.data);
        return cli_error(page_path,
                         "not a viewer page (no trial marker): rebuild with make viewer");
    }
    if (read_whole(path, &trial) != 0) {
        rc = cli_error(path, "cannot read: %s", strerror(errno));
    } else if (out_path == NULL) {
        rc = write_to_temp(&page, split, path, &trial, out);
    } else {
        cli_output o;
        rc = cli_output_open(&o, out_path, cli_save_flags(args));
        if (rc == CLI_OK) {
            write_page(o.fp, &page, split, path, &trial);
            rc = cli_output_commit(&o);
        }
    }
    free(trial.data);
    free(page.data);
    return rc;
}

const cli_command cmd_view = {"view",
                              "the trial in a browser: one self-contained HTML page (3D, charts)",
                              view_help,
                              view_options,
                              sizeof view_options / sizeof view_options[0],
                              1,
                              1,
                              run_view};
