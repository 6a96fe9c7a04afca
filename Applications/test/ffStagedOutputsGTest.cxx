#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffInputError.h"
#include "ffTemporaryFiles.h"

#include "ffInputErrorMessage.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::Contains;
using foldfree::testing::FilesIn;
using foldfree::testing::InputErrorMessage;
using foldfree::testing::ReadText;

void
WriteText(const std::string & path, const std::string & text)
{
  std::ofstream(path, std::ios::binary) << text;
}
} // namespace

// A set of outputs is replaced whole or not at all: a file that was never written stops the commit before anything
// is replaced, and --force replacements leave no backup behind.
TEST(StagedOutputs, ReplacesTheSetOrNothing)
{
  const auto directory = foldfree::testing::TestOutputDirectory("StagedOutputs.SetOrNothing");
  const std::string a = (directory / "a.txt").string();
  const std::string b = (directory / "b.txt").string();
  WriteText(a, "old a");
  {
    foldfree::StagedOutputs staged;
    WriteText(staged.Stage(a), "new a");
    staged.Stage(b); // never written
    const std::string message = InputErrorMessage([&] { staged.Commit(); });
    EXPECT_TRUE(Contains(message, b)) << message;
    EXPECT_TRUE(Contains(message, "no output was replaced")) << message;
  }
  EXPECT_EQ(ReadText(a), "old a");
  EXPECT_EQ(FilesIn(directory), std::vector<std::string>{ "a.txt" });
  {
    foldfree::StagedOutputs staged;
    WriteText(staged.Stage(a), "new a");
    WriteText(staged.Stage(b), "new b");
    staged.Commit();
  }
  EXPECT_EQ(ReadText(a), "new a");
  EXPECT_EQ(ReadText(b), "new b");
  EXPECT_EQ(FilesIn(directory), (std::vector<std::string>{ "a.txt", "b.txt" }));
}

// Two runs writing the same new output: the one that finishes second does not replace the first one's file.
TEST(StagedOutputs, AnOutputThatAppearedMeanwhileIsNotReplaced)
{
  const auto directory = foldfree::testing::TestOutputDirectory("StagedOutputs.Appeared");
  const std::string path = (directory / "out.txt").string();
  {
    foldfree::StagedOutputs staged;
    WriteText(staged.Stage(path), "this run");
    WriteText(path, "the other run");
    const std::string message = InputErrorMessage([&] { staged.Commit(); });
    EXPECT_TRUE(Contains(message, path)) << message;
    EXPECT_TRUE(Contains(message, "appeared")) << message;
  }
  EXPECT_EQ(ReadText(path), "the other run");
  EXPECT_EQ(FilesIn(directory), std::vector<std::string>{ "out.txt" });
}

// SIGTERM or SIGINT in the middle of a run: the process ends as the signal says, and its temporary files are gone
// (destructors do not run on a signal).
TEST(StagedOutputs, ASignalRemovesTheTemporaryFiles)
{
  for (const int signal : { SIGTERM, SIGINT, SIGHUP })
  {
    const auto directory = foldfree::testing::TestOutputDirectory("StagedOutputs.Signal" + std::to_string(signal));
    const std::string staged = (directory / "image.nii.gz").string();
    const std::string report = (directory / "report.json").string();
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0)
    {
      foldfree::RemoveTemporaryFilesOnSignal();
      foldfree::StagedOutputs outputs;
      WriteText(outputs.Stage(staged), "partial image");
      foldfree::AtomicOutputFile file(report);
      file.Stream() << "{\"partial\": true";
      file.Stream().flush();
      std::raise(signal);
      _exit(3); // not reached
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), signal);
    EXPECT_EQ(FilesIn(directory), std::vector<std::string>{}) << signal;
  }
}

// Two runs writing the same output (--force or not) both exited 0 and the last rename won: the second is refused
// while the first runs. The other run is simulated by a lock that names a live process that is not this one.
TEST(OutputLocks, ASecondRunOnTheSameOutputIsRefusedNamingTheFirst)
{
  const auto folder = foldfree::testing::TestOutputDirectory("OutputLocks.Refused");
  const std::string output = (folder / "out.nii.gz").string();
  const std::string lock = (folder / ".foldfree-lock-out.nii.gz").string();
  const std::string other = std::to_string(::getppid());
  WriteText(lock, other + "\n");
  const std::string message = InputErrorMessage([&] { foldfree::CheckDistinctPaths({}, { output }); });
  EXPECT_TRUE(Contains(message, "'" + output + "' is being written by another foldfree run (process " + other))
    << message;
  foldfree::StagedOutputs staged;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { staged.Stage(output); }), "another foldfree run"));
  EXPECT_EQ(ReadText(lock), other + "\n"); // the other run's lock is left alone
}

TEST(OutputLocks, AreHeldForTheRunAndALockOfAKilledRunIsTakenOver)
{
  const auto folder = foldfree::testing::TestOutputDirectory("OutputLocks.Held");
  const std::string output = (folder / "out.vtp").string();
  const std::string lock = (folder / ".foldfree-lock-out.vtp").string();
  const pid_t child = ::fork();
  if (child == 0)
  {
    ::_exit(0);
  }
  ::waitpid(child, nullptr, 0);
  WriteText(lock, std::to_string(child) + "\n"); // a run that was killed before it could remove its lock
  {
    const foldfree::OutputLockScope scope;
    foldfree::CheckDistinctPaths({}, { output, "" });
    EXPECT_EQ(ReadText(lock), std::to_string(::getpid()) + "\n");
    // Staging and committing under the run's own lock works and leaves the lock to the scope.
    foldfree::StagedOutputs staged;
    WriteText(staged.Stage(output), "surface");
    staged.Commit();
    EXPECT_TRUE(fs::exists(lock));
  }
  EXPECT_FALSE(fs::exists(lock));
  EXPECT_EQ(FilesIn(folder), (std::vector<std::string>{ "out.vtp" }));
}
