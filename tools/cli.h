#pragma once
// The command line: one executable, one subcommand per file `tools/cmd_<name>.cpp`.
// Each file registers itself (a static Registrar) with a setup function that adds its
// options to a CLI11 subcommand and returns the action to run. The action fills a
// settings struct and calls a pure `Run<Name>(settings, io)` that tests call too.
// Exit codes (docs/cli.md): 0 ok, 1 bad command line, 2 bad input, 3 processing failed,
// 4 output not written, 5 verify out of bounds.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/status.h"

namespace st::cli {

// Where a command talks: results on `out`, diagnostics on `err`.
struct Io {
  std::ostream& out;
  std::ostream& err;
  int verbosity = 1;  // 0 with -q, 1 normal, 2 with -v
  bool err_is_tty = false;

  void Info(const std::string& s) const;     // shown unless -q
  void Verbose(const std::string& s) const;  // shown with -v
  void Warn(const std::string& s) const;     // shown unless -q, prefixed "warning: "
  // Prints "error: <message>" and returns the status' exit code.
  int Fail(const Status& s) const;
};

// Options every computing command has.
struct CommonOptions {
  int threads = 0;  // 0: all cores
  bool verbose = false;
  bool quiet = false;
  // --max-triangles: the input budget (mesh/read_mesh.h ReadBudget); 0 = the default.
  std::uint64_t max_triangles = 0;
};

using Action = std::function<int(const Io&)>;
using Setup = std::function<Action(CLI::App& sub, CommonOptions& common)>;

struct CommandSpec {
  std::string name;
  std::string help;
  int order;  // position in --help
  Setup setup;
};

std::vector<CommandSpec>& Registry();

struct Registrar {
  Registrar(std::string name, std::string help, int order, Setup setup);
};

// Adds --threads (computing commands), --max-triangles, -v, -q to a subcommand.
void AddCommonOptions(CLI::App& sub, CommonOptions& common, bool computes = true);

// The whole program: parses argv and runs the chosen command. `out`/`err` stand in for
// stdout/stderr so that tests run commands in-process.
int Main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int Main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Parses "x,y,z" (for --eye, --light); false on anything else.
bool ParseVec3(const std::string& s, double v[3]);

// The one image-size syntax of every command: "WxH" (or "WXH") with 16 <= W, H <= 8192.
// A usage error naming `option` otherwise.
Status ParseSize(const std::string& option, const std::string& text, int* w, int* h);

// The serialized settings of a parsed subcommand: one line "--name=value" per option (the
// values as given, or the default), except positionals, --help, --version and the long names
// in `ignore`. An option added to a command is part of it unless it is listed in `ignore`, so
// a cache keyed on it can only miss too often, never serve a stale result.
std::string SerializeOptions(const CLI::App& sub, const std::vector<std::string>& ignore);

}  // namespace st::cli
