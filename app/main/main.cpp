#include "app/cli/cli.hpp"

int main(int argc, char** argv) { return ovicut::cli::run(argc, argv); }
