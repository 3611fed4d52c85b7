#pragma once
// The fixture of the tests that run the built `crumple` binary: each test gets a temporary folder
// (also its XDG config and data folders, so nothing touches the user's), every run is under
// `timeout`, so a hang fails the test instead of blocking CI, and sound goes to OpenAL's null device.
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace crumple::cli {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int status = -1;  // exit status; 124 when timeout killed it
  std::string out, err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'') q.append("'\\''");  // close, escaped quote, reopen
    else q.push_back(c);
  }
  q.push_back('\'');
  return q;
}

class Cli : public ::testing::Test {
 public:
  // The shell command of a run of the game with `args`, its XDG folders in the test's folder,
  // under `timeout`; stdout and stderr go to dir/stdout and dir/stderr.
  std::string command(const std::vector<std::string>& args) const {
    // (Appended piecewise: "literal" + std::string trips a false -Wrestrict in GCC 12.)
    std::string command = "env ";
    command += env;
    command += " XDG_CONFIG_HOME=";
    command += quoted((dir / "config").string());
    command += " XDG_DATA_HOME=";
    command += quoted((dir / "data").string());
    command += " timeout 60 ";
    command += quoted(CRUMPLE_EXE);
    for (const std::string& a : args) {
      command += ' ';
      command += quoted(a);
    }
    command += " >";
    command += quoted((dir / "stdout").string());
    command += " 2>";
    command += quoted((dir / "stderr").string());
    return command;
  }

 protected:
  Outcome run(const std::vector<std::string>& args) const {
    const std::string command = this->command(args);
    const int raw = std::system(command.c_str());
    Outcome r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir / "stdout");
    r.err = slurp(dir / "stderr");
    return r;
  }

  // A headless run that must succeed and write its report; returns the report.
  json report(std::vector<std::string> args, const std::string& name = "r.json") const {
    const fs::path path = dir / name;
    args.insert(args.end(), {"--headless", "--report", path.string()});
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(path));
    if (!fs::exists(path)) return json::object();
    return json::parse(slurp(path));
  }

  // A bad value: exit status 2, exactly one line on stderr naming `what`, no report written.
  void expectRefused(std::vector<std::string> args, const std::string& what) const {
    const fs::path path = dir / "refused.json";
    args.insert(args.end(), {"--headless", "--frames", "10", "--report", path.string()});
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << "stderr should name " << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(path)) << "a refused run must not write a report";
  }

  testing_support::TempDir temp{"crumple-cli"};
  const fs::path& dir = temp.path();
  // Variables for the runs: OpenAL's null device plays to nowhere, so no run warns of missing sound.
  std::string env = "ALSOFT_DRIVERS=null";
};

}  // namespace crumple::cli
