// runtime::UniqueFd: one owner per descriptor, closed exactly once.
#include "common/runtime/unique_fd.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

namespace shipauto::runtime {
namespace {

bool is_open(int fd) { return ::fcntl(fd, F_GETFD) != -1 || errno != EBADF; }

int open_devnull() { return ::open("/dev/null", O_RDONLY | O_CLOEXEC); }

TEST(UniqueFd, EmptyByDefault) {
  UniqueFd fd;
  EXPECT_FALSE(fd.valid());
  EXPECT_FALSE(fd);
  EXPECT_EQ(fd.get(), -1);
  fd.reset();  // nothing to close
  EXPECT_EQ(fd.get(), -1);
}

TEST(UniqueFd, ClosesInItsDestructor) {
  int raw = -1;
  {
    UniqueFd fd(open_devnull());
    raw = fd.get();
    ASSERT_GE(raw, 0);
    EXPECT_TRUE(fd);
    EXPECT_TRUE(is_open(raw));
  }
  EXPECT_FALSE(is_open(raw));
}

TEST(UniqueFd, MoveHandsOverOwnership) {
  UniqueFd a(open_devnull());
  const int raw = a.get();
  ASSERT_GE(raw, 0);
  UniqueFd b(std::move(a));
  EXPECT_EQ(a.get(), -1);  // NOLINT(bugprone-use-after-move): moved-from is empty by contract
  EXPECT_EQ(b.get(), raw);
  EXPECT_TRUE(is_open(raw));

  UniqueFd c(open_devnull());
  const int other = c.get();
  c = std::move(b);  // c's own descriptor is closed, b's taken over
  EXPECT_FALSE(is_open(other));
  EXPECT_EQ(c.get(), raw);
  EXPECT_EQ(b.get(), -1);  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(is_open(raw));

  auto& self = c;
  c = std::move(self);  // self-move keeps it
  EXPECT_EQ(c.get(), raw);
  EXPECT_TRUE(is_open(raw));
}

TEST(UniqueFd, ReleaseGivesUpOwnershipWithoutClosing) {
  int raw = -1;
  {
    UniqueFd fd(open_devnull());
    raw = fd.release();
    EXPECT_EQ(fd.get(), -1);
  }
  ASSERT_GE(raw, 0);
  EXPECT_TRUE(is_open(raw));
  ::close(raw);
}

TEST(UniqueFd, ResetClosesTheOldDescriptor) {
  UniqueFd fd(open_devnull());
  const int first = fd.get();
  const int second = open_devnull();
  ASSERT_GE(second, 0);
  fd.reset(second);
  EXPECT_FALSE(is_open(first));
  EXPECT_EQ(fd.get(), second);
  fd.reset(second);  // the same one again: kept, not closed
  EXPECT_TRUE(is_open(second));
  fd.reset();
  EXPECT_FALSE(is_open(second));
}

TEST(UniqueFd, MakePipeOwnsBothEnds) {
  int r = -1;
  int w = -1;
  {
    UniqueFd read_end, write_end;
    ASSERT_TRUE(make_pipe(read_end, write_end, O_CLOEXEC));
    r = read_end.get();
    w = write_end.get();
    ASSERT_EQ(::write(w, "x", 1), 1);
    char c = 0;
    ASSERT_EQ(::read(r, &c, 1), 1);
    EXPECT_EQ(c, 'x');
    EXPECT_NE(::fcntl(r, F_GETFD) & FD_CLOEXEC, 0);
  }
  EXPECT_FALSE(is_open(r));
  EXPECT_FALSE(is_open(w));
}

}  // namespace
}  // namespace shipauto::runtime
