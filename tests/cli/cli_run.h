#pragma once
// Runs the built `epobvh` program (EPOBVH_CLI) as a child process with its stdout and stderr
// captured to files, so the tests see exactly what a user sees: exit status, messages, outputs.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

extern char** environ;

namespace epobvh::test {

// A small scene that keeps every test of the suite fast.
inline const std::string kRoom = "builtin:room?tris=2000";

struct CliResult {
  int status = -1;  // the exit status, or -1 when the program did not exit normally (a crash)
  std::string out, err;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Runs argv_s[0] with the arguments that follow. posix_spawn, not system(): scene specs contain
// '?' and '&', which a shell would interpret.
inline CliResult run_program(const TempDir& dir, std::vector<std::string> argv_s) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  CliResult r;
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << argv[0];
    return r;
  }
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline CliResult run_cli(const TempDir& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv{EPOBVH_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_program(dir, argv);
}

// For the test's failure message: the command's output.
inline std::string describe(const CliResult& r) {
  return "exit " + std::to_string(r.status) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
}

}  // namespace epobvh::test
