// RunProcess: a program started without a shell, its arguments passed as
// they are, its output and exit status forwarded.
#include "cli/python_runner.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <sstream>

namespace dribble {
namespace {

TEST(PythonRunner, PassesEveryArgumentVerbatimWithoutAShell) {
  // A shell would expand $HOME, split "a b" and run the "; echo" part.
  std::ostringstream out, err;
  const ProcessResult r =
      RunProcess({"/bin/echo", "a b", "$HOME", "; echo injected", "*"}, out, err);
  ASSERT_TRUE(r.exited());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(out.str(), "a b $HOME ; echo injected *\n");
  EXPECT_EQ(err.str(), "");
}

TEST(PythonRunner, ForwardsTheExitStatusAndBothStreamsSeparately) {
  std::ostringstream out, err;
  const ProcessResult r = RunProcess(
      {PythonInterpreter(), "-c",
       "import sys; sys.stdout.write('to out'); sys.stderr.write('to err'); sys.exit(7)"},
      out, err);
  ASSERT_TRUE(r.exited());
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_EQ(out.str(), "to out");
  EXPECT_EQ(err.str(), "to err");
}

TEST(PythonRunner, ReadsLargeOutputOnBothStreamsWithoutDeadlock) {
  // Far more than a pipe buffer (64 KiB) on each stream at once.
  std::ostringstream out, err;
  const ProcessResult r =
      RunProcess({PythonInterpreter(), "-c",
                  "import sys; sys.stderr.write('e' * 300000); sys.stdout.write('o' * 300000)"},
                 out, err);
  ASSERT_TRUE(r.exited());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(out.str().size(), 300000u);
  EXPECT_EQ(err.str().size(), 300000u);
}

TEST(PythonRunner, ReportsAProgramThatCannotStartAndOneEndedByASignal) {
  std::ostringstream out, err;
  const ProcessResult missing = RunProcess({"/nonexistent/program"}, out, err);
  EXPECT_FALSE(missing.started);
  EXPECT_EQ(missing.spawn_error, ENOENT);
  const ProcessResult killed = RunProcess(
      {PythonInterpreter(), "-c", "import os, signal; os.kill(os.getpid(), signal.SIGTERM)"}, out,
      err);
  ASSERT_TRUE(killed.started);
  EXPECT_FALSE(killed.exited());
  EXPECT_EQ(killed.signal, SIGTERM);
}

TEST(PythonRunner, InterpreterIsDebiansUnlessDribblePythonIsSet) {
  const char* old = std::getenv("DRIBBLE_PYTHON");
  const std::string saved = old ? old : "";
  unsetenv("DRIBBLE_PYTHON");
  EXPECT_EQ(PythonInterpreter(), "/usr/bin/python3");
  setenv("DRIBBLE_PYTHON", "/opt/python/bin/python3", 1);
  EXPECT_EQ(PythonInterpreter(), "/opt/python/bin/python3");
  setenv("DRIBBLE_PYTHON", "", 1);
  EXPECT_EQ(PythonInterpreter(), "/usr/bin/python3");
  if (old)
    setenv("DRIBBLE_PYTHON", saved.c_str(), 1);
  else
    unsetenv("DRIBBLE_PYTHON");
}

}  // namespace
}  // namespace dribble
