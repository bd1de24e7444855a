// Command-line parsing for Pronk's tools. CLI11 exits a parse error with its own codes (104–109);
// every tool here promises exit code 2 for bad arguments, and 0 for --help.
#pragma once

#include <CLI/CLI.hpp>

#define PRONK_CLI_PARSE(app, argc, argv)       \
  try {                                        \
    (app).parse((argc), (argv));               \
  } catch (const CLI::ParseError& cli_error) { \
    return (app).exit(cli_error) == 0 ? 0 : 2; \
  }
