#pragma once

// A file descriptor with one owner: closed by the destructor (or reset), handed on by move,
// given up with release(). -1 is "none".

#include <unistd.h>

#include <utility>

namespace shipauto::runtime {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }

  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  explicit operator bool() const { return valid(); }

  // The descriptor, no longer owned (the caller closes it).
  [[nodiscard]] int release() { return std::exchange(fd_, -1); }

  // Closes the current descriptor (if any) and owns `fd` instead. close() is not retried on
  // EINTR: on Linux the descriptor is gone either way.
  void reset(int fd = -1) {
    const int old = std::exchange(fd_, fd);
    if (old >= 0 && old != fd) ::close(old);
  }

 private:
  int fd_ = -1;
};

// pipe2(flags) into two owned ends; false (errno set, both left unchanged) when it fails.
[[nodiscard]] inline bool make_pipe(UniqueFd& read_end, UniqueFd& write_end, int flags) {
  int fds[2] = {-1, -1};
  if (::pipe2(fds, flags) != 0) return false;
  read_end.reset(fds[0]);
  write_end.reset(fds[1]);
  return true;
}

}  // namespace shipauto::runtime
