#include "app/cli/cli.hpp"

namespace ovicut::cli {
int run(int, char**) { return 3; }
}  // namespace ovicut::cli
