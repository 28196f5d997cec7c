/* c3dtool: inspect, export and edit C3D files.  main(), dispatch, help. */
#include "cli.h"
#include "export.h"

#include <errno.h>
#include <string.h>

static const cli_command *const commands[] = {
    &cmd_info,   &cmd_params,    &cmd_get,     &cmd_points, &cmd_analog, &cmd_events,
    &cmd_forces, &cmd_rotations, &cmd_convert, &cmd_set,    &cmd_cut,    &cmd_rename,
    &cmd_scale,  &cmd_audit,     &cmd_diff,    &cmd_export, &cmd_plot,   &cmd_view,
    &cmd_fill,   &cmd_filter,    &cmd_index,   &cmd_query,  &cmd_synth,  &cmd_bench};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void print_main_help(FILE *out)
{
    size_t i;
    fputs("Usage: c3dtool COMMAND FILE [OPTIONS]\n"
          "       c3dtool COMMAND --help\n"
          "       c3dtool --help | --version\n"
          "\n"
          "Inspect, export and edit C3D motion-capture files.\n"
          "\n"
          "Commands:\n",
          out);
    for (i = 0; i < NCOMMANDS; i++)
        fprintf(out, "  %-9s %s\n", commands[i]->name, commands[i]->summary);
    fputs("\n"
          "Tables are CSV with a header row; a number is printed in the\n"
          "shortest form that reads back to the same float (0.03).\n"
          "convert, set, cut, rename, scale and events --add/--remove write\n"
          "a C3D file through the library's atomic save (a temporary file\n"
          "renamed over the target) and print nothing on success, except the\n"
          "precision notes of scale --keep-physical and convert --accept-loss\n"
          "on stderr.\n"
          "On error c3dtool prints one line on stderr,\n"
          "  c3dtool: FILE: message (offset N)\n"
          "(without the offset where no byte of FILE is concerned) and exits\n"
          "with status 1 (usage errors: status 2).  A file the library had to\n"
          "repair gives one warning line on stderr,\n"
          "  c3dtool: FILE: warning: N repairs: ... (c3dtool info FILE lists them)\n"
          "and the command goes on (--no-warnings: no line; --strict: an error).\n"
          "See c3dtool(1).\n",
          out);
}

/* COMMAND --help: its own text, then the reading options it also takes. */
static void print_command_help(const cli_command *command, FILE *out)
{
    fputs(command->help, out);
    if (!command->no_input) fputs(cli_reading_help, out);
}

static const cli_command *find_command(const char *name)
{
    size_t i;
    for (i = 0; i < NCOMMANDS; i++)
        if (strcmp(commands[i]->name, name) == 0) return commands[i];
    return NULL;
}

/* Flushes stdout and turns a failed write into the error contract. */
static int finish_output(int rc)
{
    if ((fflush(stdout) != 0 || ferror(stdout)) && rc == CLI_OK) {
        int e = errno;
        cli_file_error("<stdout>", 0, "write error: %s", e ? strerror(e) : "unknown error");
        return CLI_FAIL;
    }
    return rc;
}

int main(int argc, char **argv)
{
    const cli_command *command;
    cli_parsed args;
    int help = 0, rc;

    if (argc < 2) return cli_usage_error("missing command (try 'c3dtool --help')");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        if (argc > 2 && strcmp(argv[1], "help") == 0) {
            command = find_command(argv[2]);
            if (command == NULL) return cli_usage_error("unknown command '%s'", argv[2]);
            print_command_help(command, stdout);
            return finish_output(CLI_OK);
        }
        print_main_help(stdout);
        return finish_output(CLI_OK);
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("c3dtool %s\n", C3D_VERSION_STRING);
        return finish_output(CLI_OK);
    }
    command = find_command(argv[1]);
    if (command == NULL) {
        if (argv[1][0] == '-')
            return cli_usage_error("unknown option '%s' (try 'c3dtool --help')", argv[1]);
        return cli_usage_error("unknown command '%s' (try 'c3dtool --help')", argv[1]);
    }
    rc = cli_parse(command, argc, argv, 2, &args, &help);
    if (rc != CLI_OK) return rc;
    if (help) {
        cli_parsed_free(&args);
        print_command_help(command, stdout);
        return finish_output(CLI_OK);
    }
    rc = command->run(&args, stdout);
    cli_parsed_free(&args);
    return finish_output(rc);
}
