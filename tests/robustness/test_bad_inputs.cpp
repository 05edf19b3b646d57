// The bad-input corpus (issue 11; docs/robustness.md "Bad input"): every file of
// tests/data/bad/ is fed to the real binary by the command that reads its format, as listed
// in tests/robustness/bad_inputs.txt, under a 2 GiB address-space limit and a 30 s hang
// guard. Each must give the listed exit code (2: bad input), a message on stderr naming the
// file and containing the listed text, nothing on stdout, and leave nothing behind in the
// working directory where the outputs (-o, --drc, --report and their temporary files)
// would go.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli.h"
#include "robustness/limited_run.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct Case {
  int line = 0;
  int code = 2;
  std::string file;               // relative to tests/data
  std::vector<std::string> args;  // with {in}, {out}, {good}
  std::string message;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// Lines: `code | file | command | message`, '#' starts a comment.
// Format problems go to *errors (checked by a test: this runs at registration time too).
std::vector<Case> LoadManifest(std::vector<std::string>* errors = nullptr) {
  std::ifstream in(fs::path(STEREOTOON_SOURCE_DIR) / "tests" / "robustness" / "bad_inputs.txt");
  std::vector<Case> cases;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t bar = line.find(" | ", start);
      if (bar == std::string::npos) break;
      f.push_back(Trim(line.substr(start, bar - start)));
      start = bar + 3;
    }
    f.push_back(Trim(line.substr(start)));
    if (f.size() != 4) {
      if (errors) errors->push_back("bad_inputs.txt:" + std::to_string(n) + ": expected 4 fields");
      continue;
    }
    Case c;
    c.line = n;
    c.code = std::atoi(f[0].c_str());
    c.file = f[1];
    std::istringstream ws(f[2]);
    for (std::string w; ws >> w;) c.args.push_back(w);
    c.message = f[3];
    cases.push_back(c);
  }
  return cases;
}

std::string Substitute(std::string a, const std::string& key, const std::string& value) {
  for (std::size_t p; (p = a.find(key)) != std::string::npos;) a.replace(p, key.size(), value);
  return a;
}

TEST(BadInputs, ManifestCoversEveryBadFileAndEveryFormat) {
  std::vector<std::string> errors;
  const std::vector<Case> cases = LoadManifest(&errors);
  EXPECT_TRUE(errors.empty()) << ::testing::PrintToString(errors);
  std::set<std::string> listed;
  std::map<std::string, int> per_ext;
  for (const Case& c : cases) {
    listed.insert(c.file);
    EXPECT_TRUE(fs::exists(test::DataPath(c.file)))
        << "bad_inputs.txt:" << c.line << ": " << c.file;
  }
  for (const auto& e : fs::directory_iterator(test::DataPath("bad"))) {
    const std::string rel = "bad/" + e.path().filename().string();
    EXPECT_TRUE(listed.count(rel)) << rel << " is not in tests/robustness/bad_inputs.txt";
    ++per_ext[e.path().extension().string()];
  }
  EXPECT_GE(cases.size(), 40u);
  for (const char* ext : {".obj", ".ply", ".off", ".stl", ".json", ".glb", ".drc"})
    EXPECT_GE(per_ext[ext], 4) << "too few bad " << ext << " files";
}

class BadInput : public ::testing::TestWithParam<Case> {};

// False in development builds that leave the command out (STEREOTOON_SKIP_COMMANDS, e.g.
// the sanitizer build of scripts/sanitize-tests.sh).
bool CommandBuilt(const std::string& name) {
  for (const cli::CommandSpec& s : cli::Registry())
    if (s.name == name) return true;
  return false;
}

TEST_P(BadInput, RefusedWithExit2AMessageAndNoOutput) {
  const Case& c = GetParam();
  ASSERT_FALSE(c.args.empty());
  if (!CommandBuilt(c.args[0])) GTEST_SKIP() << c.args[0] << " is not in this build";
  const fs::path work = test::MakeTempDir("bad_input");
  const std::string in = test::DataPath(c.file).string();
  std::vector<std::string> args;
  for (const std::string& a : c.args)
    args.push_back(Substitute(Substitute(Substitute(a, "{in}", in), "{out}", work.string()),
                              "{good}", test::DataPath("good").string()));
  test::LimitedRunOptions o;
  o.cwd = work;
  const test::LimitedRunResult r = test::RunLimited(args, o);
  std::string cmd;
  for (const auto& a : args) cmd += " " + a;
  SCOPED_TRACE("bad_inputs.txt:" + std::to_string(c.line) + ": stereotoon" + cmd);
  ASSERT_FALSE(r.timed_out) << "killed after " << o.timeout.count() << " ms (hang guard)";
  EXPECT_EQ(r.code, c.code) << r.err;
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(in), std::string::npos) << "the message does not name the file:\n" << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << "expected \"" << c.message << "\" in:\n"
                                                      << r.err;
  EXPECT_EQ(r.out, "") << "stdout must stay empty on failure";
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(work)) left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << "left behind: " << ::testing::PrintToString(left);
  fs::remove_all(work);
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = fs::path(info.param.file).filename().string() + "_" +
                  (info.param.args.empty() ? "" : info.param.args[0]);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n + "_L" + std::to_string(info.param.line);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(LoadManifest()), CaseName);

}  // namespace
}  // namespace st
