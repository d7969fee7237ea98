#include "services/cli/gnuplot.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace shipauto::cli {

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

Result<bool> run_gnuplot(const std::string& script_path, const std::string& script) {
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) return Error{"cannot write " + script_path};
  }
  const auto dir = std::filesystem::absolute(script_path).parent_path().string();
  const std::string command = "cd " + shell_quote(dir) + " && gnuplot " +
                              shell_quote(std::filesystem::path(script_path).filename().string()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return Error{"cannot run gnuplot"};
  std::string output;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  if (status != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
      return Error{"gnuplot not found (install the Debian package gnuplot-nox)"};
    }
    return Error{"gnuplot failed on " + script_path + ": " + output};
  }
  return true;
}

}  // namespace shipauto::cli
