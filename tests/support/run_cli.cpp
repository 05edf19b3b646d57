// RunCli (test_util.h): compiled into the test executables that use the CLI (st_add_test in
// tests/CMakeLists.txt), which also link st_cli, so that the others need neither.
#include <sstream>

#include "cli.h"
#include "support/test_util.h"

namespace st::test {

CliResult RunCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliResult r;
  r.code = st::cli::Main(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace st::test
