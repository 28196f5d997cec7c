/* c3dtool index and query when c3dtool was built without SQLite: the
 * commands are listed and say how to get them. */
#include "cli.h"

static const char no_sqlite[] =
    "c3dtool was built without SQLite: index and query are not available "
    "(apt-get install libsqlite3-dev, then make)";

static const char index_help[] =
    "Usage: c3dtool index DIR... -o CATALOGUE.sqlite [--full] [--jobs N] [--quiet]\n"
    "\n"
    "Not available: this c3dtool was built without SQLite.\n";
static const char query_help[] = "Usage: c3dtool query CATALOGUE \"SQL\" [--list]\n"
                                 "\n"
                                 "Not available: this c3dtool was built without SQLite.\n";

static const cli_option index_options[] = {{"-o", 1}, {"--full", 0}, {"--jobs", 1}, {"--quiet", 0}};
static const cli_option query_options[] = {{"--list", 0}};

static int run_missing(const cli_parsed *args, FILE *out)
{
    (void)args, (void)out;
    return cli_error(args->positional[0], "%s", no_sqlite);
}

const cli_command cmd_index = {"index",
                               "catalogue folders of C3D files in an SQLite database",
                               index_help,
                               index_options,
                               sizeof index_options / sizeof index_options[0],
                               1,
                               CLI_UNLIMITED,
                               run_missing};
const cli_command cmd_query = {"query",
                               "run SQL over a catalogue made by index",
                               query_help,
                               query_options,
                               sizeof query_options / sizeof query_options[0],
                               2,
                               2,
                               run_missing};
