#pragma once

// One output stream (stdout or stderr) of a launched process: what it writes is read from a
// non-blocking pipe and passed on as whole lines "[name] text", so that the lines of
// several children never mix within a line.

#include <cstddef>
#include <functional>
#include <string>

#include "common/runtime/unique_fd.hpp"

namespace shipauto::cli {

// Takes one whole line "[name] text\n".
using LineSink = std::function<void(const std::string& line)>;

// Writes the line to stdout and flushes it (the launcher's default sink).
void write_line_to_stdout(const std::string& line);

class ChildOutput {
 public:
  // A line longer than this without a newline is passed on in pieces of this size.
  static constexpr std::size_t kMaxLine = 64 * 1024;

  explicit ChildOutput(std::string name, LineSink sink = write_line_to_stdout);

  // Reads from `fd` (the read end of the child's pipe, non-blocking) from now on.
  void attach(runtime::UniqueFd fd);
  bool open() const { return fd_.valid(); }
  int fd() const { return fd_.get(); }

  // One read() (EINTR retried). False when the stream has ended: then its last, unfinished
  // line is passed on and the fd closed. True when data came or nothing is there yet.
  bool read_once();
  // Reads what is in the pipe now, bounded (so a chatty grandchild cannot hold us).
  void read_available();
  // Passes on what is buffered (a last line without newline) and closes the fd.
  void finish();

 private:
  // Passes on the complete lines of the buffer (and at the end of the stream, the rest).
  void emit_lines(bool eof);
  void emit_line(const char* data, std::size_t size);

  std::string name_;
  LineSink sink_;
  runtime::UniqueFd fd_;
  std::string buffer_;
};

}  // namespace shipauto::cli
