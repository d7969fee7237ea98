#include "services/cli/export_csv.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "common/runtime/exit_codes.hpp"
#include "services/cli/recording_reader.hpp"
#include "services/cli/sample_fields.hpp"

namespace shipauto::cli {

int export_csv_command(const std::string& file, const std::string& dir, std::ostream& out, std::ostream& err) {
  try {
    RecordingReader rec(file);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir, ec)) {
      err << "shipauto export: cannot create the directory " << dir << std::endl;
      return runtime::kExitRuntimeFailure;
    }
    std::map<std::string, int> per_name;
    for (const auto& t : rec.topics()) ++per_name[t.name];
    int result = runtime::kExitOk;
    for (const auto& t : rec.topics()) {
      if (!is_shipauto_type(t.type_name)) {
        out << "skipped " << t.name << ": " << t.type_name << " is not a shipauto type" << std::endl;
        continue;
      }
      // A topic name recorded with two types gets one file per type.
      std::string base = t.name;
      if (per_name[t.name] > 1) base += "." + t.type_name.substr(t.type_name.rfind(':') + 1);
      const auto path = (std::filesystem::path(dir) / (base + ".csv")).string();
      std::ofstream csv(path, std::ios::binary | std::ios::trunc);
      csv << "reception_timestamp_ns,source_timestamp_ns,writer_guid,sequence_number";
      for (const auto& name : field_names(t.type_name)) csv << ',' << name;
      csv << '\n';
      std::int64_t rows = 0, failed = 0;
      rec.for_each_sample({t.id}, [&](const StoredSample& s) {
        auto fields = decode_payload(t.type_name, s.payload);
        if (!fields) {
          ++failed;
          err << "shipauto export: " << t.name << " sample " << s.id << ": " << fields.error() << std::endl;
          return true;
        }
        csv << s.reception_timestamp_ns << ',' << s.source_timestamp_ns << ',' << csv_escape(s.writer_guid) << ','
            << s.sequence_number;
        for (const auto& cell : fields_to_csv_cells(fields.value())) csv << ',' << cell;
        csv << '\n';
        ++rows;
        return true;
      });
      csv.close();
      if (!csv) {
        err << "shipauto export: cannot write " << path << std::endl;
        return runtime::kExitRuntimeFailure;
      }
      out << "wrote " << path << " (" << rows << " row(s)"
          << (failed ? ", " + std::to_string(failed) + " not decodable" : "") << ")" << std::endl;
      if (failed > 0) result = runtime::kExitRuntimeFailure;
    }
    return result;
  } catch (const RecordingError& e) {
    err << "shipauto export: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }
}

void add_export_command(CLI::App& app, Action& action) {
  auto file = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("export", "write a recording's shipauto topics as CSV files, one per topic");
  cmd->add_option("file", *file, "recording (SQLite)")->required();
  cmd->add_option("--csv", *dir, "output directory (created if missing)")->required();
  cmd->callback(
      [&action, file, dir] { action = [file, dir] { return export_csv_command(*file, *dir, std::cout, std::cerr); }; });
}

}  // namespace shipauto::cli
