// FolderLock: one process at a time claims an output folder, and the claim
// ends with its holder, a SIGKILL included.
#include "demix/io/folder_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../test_folder.hpp"
#include "demix/core/error.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

class FolderLockTest : public test::FolderTest {
 protected:
  /// The exit code of a RunError from claiming the folder, or 0 if it was claimed.
  int claim_code(std::string* message = nullptr) const {
    try {
      FolderLock l(dir_, "a test");
      return 0;
    } catch (const RunError& e) {
      if (message) *message = e.what();
      return e.exit_code();
    }
  }
};

TEST_F(FolderLockTest, ASecondClaimIsRefusedWithExitCode2UntilTheFirstEnds) {
  {
    const FolderLock first(dir_, "a test");
    ASSERT_TRUE(first.held());
    std::string message;
    EXPECT_EQ(claim_code(&message), kExitBadInput);
    EXPECT_NE(message.find(dir_.string()), std::string::npos) << message;
    EXPECT_NE(message.find("another demix process is working in this folder (a test)"),
              std::string::npos)
        << message;
  }
  EXPECT_EQ(claim_code(), 0);
  EXPECT_TRUE(fs::is_empty(dir_)) << "the claim wrote into the folder";
}

TEST_F(FolderLockTest, AMovedClaimIsStillHeld) {
  FolderLock moved;
  EXPECT_FALSE(moved.held());
  {
    FolderLock first(dir_, "a test");
    moved = std::move(first);
    EXPECT_FALSE(first.held());  // NOLINT(bugprone-use-after-move): what a move leaves
  }
  EXPECT_TRUE(moved.held());
  EXPECT_EQ(claim_code(), kExitBadInput);
  moved = FolderLock();
  EXPECT_EQ(claim_code(), 0);
}

TEST_F(FolderLockTest, AFolderThatCannotBeOpenedIsAnError) {
  try {
    FolderLock l((dir_ / "missing").string(), "a test");
    FAIL() << "a missing folder was claimed";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the folder"), std::string::npos) << e.what();
  }
}

// Another process holds the claim (as a run beside this one would), then is
// killed: the claim goes with it, so that a resume after a SIGKILL proceeds.
TEST_F(FolderLockTest, AClaimOfAnotherProcessEndsWhenItIsKilled) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      const FolderLock l(dir_, "the child");
      const char c = 'x';
      if (::write(ready[1], &c, 1) != 1) ::_exit(1);
      for (;;)
        ::pause();
    } catch (...) {
      ::_exit(1);
    }
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(claim_code(), kExitBadInput);
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_EQ(claim_code(), 0);
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace
}  // namespace demix
