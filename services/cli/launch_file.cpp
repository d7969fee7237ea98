#include "services/cli/launch_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "common/config/document.hpp"

namespace shipauto::cli {

namespace fs = std::filesystem;

namespace {

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string self_exe_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return exe.parent_path().string();
}

std::vector<std::string> path_dirs() {
  std::vector<std::string> out;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return out;
  std::string all(path);
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = all.find(':', start);
    std::string dir = all.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    out.push_back(dir.empty() ? "." : dir);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return out;
}

std::string absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return abs.lexically_normal().string();
}

struct Lookup {
  std::string path;     // absolute, when found
  std::string problem;  // otherwise
};

// Finds the program of `executable:`. With a '/': relative to the launch file. A bare name:
// the search dirs, the directory of the running binary, then PATH.
Lookup find_executable(const std::string& executable, const std::string& abs_file,
                       const std::vector<std::string>& search_dirs) {
  if (executable.find('/') != std::string::npos) {
    const std::string path = config::resolve_relative_to(abs_file, executable);
    std::error_code ec;
    if (!fs::exists(path, ec)) return {"", "no such file: " + path};
    if (fs::is_directory(path, ec)) return {"", "is a directory: " + path};
    if (!is_executable_file(path)) return {"", "not executable (no x permission): " + path};
    return {path, ""};
  }
  std::vector<std::string> dirs;
  dirs.reserve(search_dirs.size() + 1);
  for (const auto& d : search_dirs) dirs.push_back(absolute_normal(d));
  const std::string self = self_exe_dir();
  if (!self.empty()) dirs.push_back(self);
  const std::size_t named = dirs.size();
  for (const auto& d : path_dirs()) dirs.push_back(d);
  for (const auto& d : dirs) {
    const std::string candidate = (fs::path(d) / executable).string();
    if (is_executable_file(candidate)) return {absolute_normal(candidate), ""};
  }
  std::string where;
  for (std::size_t i = 0; i < named; ++i) where += (i > 0 ? ", " : "") + dirs[i];
  return {"", "program '" + executable + "' not found (looked in " + (where.empty() ? "" : where + " and ") +
                  "on PATH); give a path with '/' relative to the launch file, or install it"};
}

}  // namespace

std::vector<std::string> LaunchProcess::argv() const {
  std::vector<std::string> out{executable};
  if (!config.empty()) {
    out.emplace_back("--config");
    out.push_back(config);
  }
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

LaunchFile load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs) {
  config::Document doc = config::Document::load(file);
  const std::string abs_file = absolute_normal(file);
  LaunchFile out;
  out.file = file;
  out.directory = fs::path(abs_file).parent_path().string();

  config::Section root = doc.root();
  const bool has_launch = root.has("launch");
  if (!has_launch && doc.issues().empty()) {
    root.error("launch", "required section missing (launch: name, stop_timeout_s, output_dir, processes)");
  }
  config::Section launch = root.section("launch");
  out.name = launch.string("name", fs::path(file).stem().string());
  if (launch.has("name") && out.name.empty()) launch.error("name", "must not be empty");
  out.stop_timeout_s = launch.number("stop_timeout_s", 5.0, config::Range::non_negative(), "s");
  const std::string output_dir = launch.string("output_dir", "");
  if (!output_dir.empty()) out.output_dir = config::resolve_relative_to(abs_file, output_dir);

  const std::size_t issues_before = doc.issues().size();
  const bool has_processes = launch.has("processes");
  std::vector<config::Section> processes = launch.sections("processes");
  if (has_launch && !has_processes) {
    launch.error("processes", "required: the list of processes to start (name, executable, config, ...)");
  } else if (has_processes && processes.empty() && doc.issues().size() == issues_before) {
    launch.error("processes", "no processes: give at least one (name, executable, ...)");
  }

  std::map<std::string, std::string> seen;  // name -> path of the process that has it
  for (auto& s : processes) {
    LaunchProcess p;
    p.name = s.required_string("name");
    if (s.has("name")) {
      if (p.name.empty()) {
        s.error("name", "must not be empty");
      } else {
        const auto [it, inserted] = seen.emplace(p.name, s.path());
        if (!inserted) s.error("name", "duplicate process name '" + p.name + "' (already used by " + it->second + ")");
      }
    }
    const std::string executable = s.required_string("executable");
    if (s.has("executable")) {
      if (executable.empty()) {
        s.error("executable", "must not be empty");
      } else {
        Lookup found = find_executable(executable, abs_file, search_dirs);
        if (found.path.empty()) s.error("executable", found.problem);
        p.executable = found.path;
      }
    }
    const std::string cfg = s.string("config", "");
    if (!cfg.empty()) {
      p.config = config::resolve_relative_to(abs_file, cfg);
      std::error_code ec;
      if (!fs::exists(p.config, ec))
        s.error("config", "config file not found: " + p.config);
      else if (fs::is_directory(p.config, ec))
        s.error("config", "is a directory, not a config file: " + p.config);
    }
    p.args = s.strings("args", {});
    p.start_delay_s = s.number("start_delay_s", 0.0, config::Range::non_negative(), "s");
    p.required = s.boolean("required", true);
    out.processes.push_back(std::move(p));
  }
  doc.finish();
  return out;
}

std::vector<std::string> check_launch_file(const std::string& file, const std::vector<std::string>& search_dirs) {
  try {
    static_cast<void>(load_launch_file(file, search_dirs));
  } catch (const config::ConfigError& e) {
    std::vector<std::string> out;
    for (const auto& issue : e.issues()) out.push_back(issue.to_string());
    return out;
  } catch (const std::exception& e) {
    return {file + ": " + e.what()};
  }
  return {};
}

}  // namespace shipauto::cli
