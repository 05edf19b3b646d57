#include "cli.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "core/atomic_file.h"
#include "core/parallel.h"
#include "mesh/read_mesh.h"
#include "stereotoon/version.h"

namespace st::cli {

void Io::Info(const std::string& s) const {
  if (verbosity >= 1) err << s << "\n";
}
void Io::Verbose(const std::string& s) const {
  if (verbosity >= 2) err << s << "\n";
}
void Io::Warn(const std::string& s) const {
  if (verbosity >= 1) err << "warning: " << s << "\n";
}
int Io::Fail(const Status& s) const {
  err << "error: " << s.message() << "\n";
  return s.exit_code();
}

std::vector<CommandSpec>& Registry() {
  static std::vector<CommandSpec> r;
  return r;
}

Registrar::Registrar(std::string name, std::string help, int order, Setup setup) {
  Registry().push_back({std::move(name), std::move(help), order, std::move(setup)});
}

void AddCommonOptions(CLI::App& sub, CommonOptions& common, bool computes) {
  if (computes) {
    sub.add_option("--threads", common.threads,
                   "worker threads (0 = the cores other processes leave idle); results are "
                   "identical for any count")
        ->check(CLI::Range(0, 1024));
  }
  // Every command reads untrusted files (issue 11, docs/robustness.md "Limits").
  sub.add_option("--max-triangles", common.max_triangles,
                 "input budget: refuse files declaring more triangles (or more than 3x as many "
                 "vertices) before allocating; default 200000000 triangles, 100000000 vertices")
      ->check(CLI::PositiveNumber);
  sub.add_flag("-v,--verbose", common.verbose, "more diagnostics on stderr");
  sub.add_flag("-q,--quiet", common.quiet, "no diagnostics on stderr except errors");
}

bool ParseVec3(const std::string& s, double v[3]) {
  std::stringstream ss(s);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n >= 3) return false;
    try {
      size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v[n])) return false;
    } catch (...) {
      return false;
    }
    ++n;
  }
  return n == 3;
}

Status ParseSize(const std::string& option, const std::string& text, int* w, int* h) {
  int a = 0, b = 0;
  char x = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &tail) != 3 || (x != 'x' && x != 'X') ||
      a < 16 || b < 16 || a > 8192 || b > 8192)
    return {Code::kUsage, option + " '" + text + "': expected WxH with 16 <= W, H <= 8192"};
  *w = a;
  *h = b;
  return Status::Ok();
}

std::string SerializeOptions(const CLI::App& sub, const std::vector<std::string>& ignore) {
  std::vector<std::string> lines;
  for (const CLI::Option* o : sub.get_options()) {
    if (o->get_positional() || o->get_lnames().empty()) continue;
    const std::string& name = o->get_lnames().front();
    if (name == "help" || name == "version" ||
        std::find(ignore.begin(), ignore.end(), name) != ignore.end())
      continue;
    std::string line = "--" + name + "=";
    if (o->count() == 0) {
      line += "default:" + o->get_default_str();
    } else {
      for (const std::string& r : o->results()) line += r + '\x1f';
    }
    lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

int Main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"stereotoon: toon shading that reads in depth on stereoscopic displays"};
  app.name("stereotoon");
  app.set_version_flag("--version", std::string("stereotoon ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto specs = Registry();
  std::stable_sort(specs.begin(), specs.end(),
                   [](const CommandSpec& a, const CommandSpec& b) { return a.order < b.order; });
  CommonOptions common;
  std::map<CLI::App*, Action> actions;
  for (const CommandSpec& spec : specs) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.help);
    sub->set_version_flag("--version", std::string("stereotoon ") + kVersion);
    actions[sub] = spec.setup(*sub, common);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    // Subcommand --help arrives here as a "success" parse error.
    if (e.get_exit_code() == 0) {
      for (auto* sub : app.get_subcommands()) {
        out << sub->help();
        return 0;
      }
      out << app.help();
      return 0;
    }
    err << "error: " << e.what() << "\n";
    err << "Run 'stereotoon --help' (or 'stereotoon <command> --help') for usage.\n";
    return static_cast<int>(Code::kUsage);
  }

  if (common.verbose && common.quiet) {
    err << "error: -v and -q contradict each other: choose one\n";
    return static_cast<int>(Code::kUsage);
  }
  IgnoreFileSizeSignal();  // a full quota is an error (exit 4), not death by SIGXFSZ
  Io io{out, err, common.quiet ? 0 : (common.verbose ? 2 : 1),
        static_cast<bool>(::isatty(STDERR_FILENO)) && &err == &std::cerr};
  SetThreadCount(common.threads);
  // Which count ran (the default one follows the load: lib/core/parallel.h); the Bake budget's
  // threads-under-load row reads this line to tell the two configurations apart.
  io.Verbose(
      "threads: " + std::to_string(ThreadCount()) +
      (common.threads > 0 ? " (--threads)" : " (default: the cores no other process is using)"));
  // The input budget for this command only: tests call Main repeatedly in one process.
  struct BudgetScope {
    explicit BudgetScope(std::uint64_t n) {
      SetDefaultReadBudget(n > 0 ? BudgetForTriangles(n) : ReadBudget{});
    }
    ~BudgetScope() { SetDefaultReadBudget(ReadBudget{}); }
  } budget_scope(common.max_triangles);
  for (auto* sub : app.get_subcommands()) {
    auto it = actions.find(sub);
    if (it != actions.end() && it->second) {
      try {
        return it->second(io);
      } catch (const std::bad_alloc&) {
        err << "error: out of memory: the input is too large for this machine\n";
        return static_cast<int>(Code::kProcessing);
      } catch (const std::exception& e) {
        err << "error: internal failure: " << e.what() << " (please report this)\n";
        return static_cast<int>(Code::kProcessing);
      }
    }
  }
  return static_cast<int>(Code::kUsage);
}

int Main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<const char*> argv;
  argv.push_back("stereotoon");
  for (const auto& a : args) argv.push_back(a.c_str());
  return Main(static_cast<int>(argv.size()), argv.data(), out, err);
}

}  // namespace st::cli
