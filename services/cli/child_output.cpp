#include "services/cli/child_output.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <utility>

namespace shipauto::cli {

void write_line_to_stdout(const std::string& line) {
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

ChildOutput::ChildOutput(std::string name, LineSink sink) : name_(std::move(name)), sink_(std::move(sink)) {}

void ChildOutput::attach(runtime::UniqueFd fd) { fd_ = std::move(fd); }

void ChildOutput::emit_line(const char* data, std::size_t size) {
  if (size > 0 && data[size - 1] == '\r') --size;
  std::string line;
  line.reserve(name_.size() + size + 4);
  line += '[';
  line += name_;
  line += "] ";
  line.append(data, size);
  line += '\n';
  sink_(line);
}

void ChildOutput::emit_lines(bool eof) {
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = buffer_.find('\n', start);
    if (nl == std::string::npos) break;
    emit_line(buffer_.data() + start, nl - start);
    start = nl + 1;
  }
  buffer_.erase(0, start);
  while (buffer_.size() >= kMaxLine) {
    emit_line(buffer_.data(), kMaxLine);
    buffer_.erase(0, kMaxLine);
  }
  if (eof && !buffer_.empty()) {
    emit_line(buffer_.data(), buffer_.size());
    buffer_.clear();
  }
}

bool ChildOutput::read_once() {
  if (!fd_.valid()) return false;
  char chunk[16384];
  while (true) {
    const ssize_t n = ::read(fd_.get(), chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      emit_lines(false);
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    // End of the stream (or a read error, which ends it just the same).
    finish();
    return false;
  }
}

void ChildOutput::read_available() {
  for (int i = 0; i < 64 && fd_.valid(); ++i) {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return;
    if (!read_once()) return;
  }
}

void ChildOutput::finish() {
  emit_lines(true);
  fd_.reset();
}

}  // namespace shipauto::cli
