#pragma once
// The ovicut command line (spec interfaces.md): parses argv, dispatches to the
// subcommand, and turns every failure into one line on standard error and a
// non-zero exit status (docs/cli.md lists the codes).
namespace ovicut::cli {
int run(int argc, char** argv);
}  // namespace ovicut::cli
