#include "services/cli/nmea_send.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "common/nmea/sentence.hpp"
#include "common/runtime/exit_codes.hpp"

namespace shipauto::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

}  // namespace

int nmea_send_command(const NmeaSendOptions& o) {
  const char* me = "shipauto nmea send: ";
  const auto colon = o.udp.rfind(':');
  sockaddr_in to{};
  to.sin_family = AF_INET;
  long port = 0;
  if (colon != std::string::npos) {
    char* end = nullptr;
    port = std::strtol(o.udp.c_str() + colon + 1, &end, 10);
    if (*end != '\0') port = 0;
  }
  if (colon == std::string::npos || inet_pton(AF_INET, o.udp.substr(0, colon).c_str(), &to.sin_addr) != 1 || port < 1 ||
      port > 65535) {
    std::cerr << me << "--udp " << o.udp << ": expected IPV4-ADDRESS:PORT, e.g. 127.0.0.1:10110" << std::endl;
    return runtime::kExitBadConfig;
  }
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (!(o.rate > 0 && o.rate <= 1e6)) {
    std::cerr << me << "--rate " << o.rate << ": must be in (0, 1e6] sentences/s" << std::endl;
    return runtime::kExitBadConfig;
  }
  if (o.count < 0) {
    std::cerr << me << "--count " << o.count << ": must be >= 0" << std::endl;
    return runtime::kExitBadConfig;
  }
  std::ifstream in(o.file, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string l; in && std::getline(in, l);) {
    while (!l.empty() && l.back() == '\r') l.pop_back();
    if (!l.empty()) lines.push_back(l + "\r\n");
  }
  if (!in.eof() || lines.empty()) {
    std::cerr << me << o.file << ": " << (in.eof() ? "no line to send" : "cannot read (no such file, a directory?)")
              << std::endl;
    return runtime::kExitBadConfig;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    std::cerr << me << "socket: " << std::strerror(errno) << std::endl;
    return runtime::kExitRuntimeFailure;
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate));
  auto next = Clock::now();
  long long sent = 0, failed = 0;
  for (std::size_t i = 0; !g_stop; ++i) {
    if (i == lines.size()) {
      if (!o.loop) break;
      i = 0;
    }
    if (o.count > 0 && sent + failed >= o.count) break;
    std::string d = lines[i];
    if (o.iec_450) {
      d = std::string(nmea::kUdPbCHeader) +
          nmea::encode_tag_block({{'s', "SA0001"}, {'c', std::to_string(std::time(nullptr))}}) + d;
    }
    const bool ok = sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
                    static_cast<ssize_t>(d.size());
    ok ? ++sent : ++failed;
    next += period;
    std::this_thread::sleep_until(next);  // the pace of the feed
  }
  close(fd);
  std::cerr << me << sent << " datagrams sent to " << o.udp << (failed ? ", " + std::to_string(failed) + " failed" : "")
            << std::endl;
  return failed > 0 && sent == 0 ? runtime::kExitRuntimeFailure : runtime::kExitOk;
}

void add_nmea_send_command(CLI::App& nmea, Action& action) {
  auto o = std::make_shared<NmeaSendOptions>();
  auto* send = nmea.add_subcommand("send", "send an NMEA log's lines as UDP datagrams at a steady rate");
  send->add_option("file", o->file, "NMEA log, one sentence a line")->required();
  send->add_option("--udp", o->udp, "destination IPV4-ADDRESS:PORT")->required();
  send->add_option("--rate", o->rate, "sentences per second (default 10)");
  send->add_flag("--loop", o->loop, "start again at the end of the file");
  send->add_flag("--iec-450", o->iec_450, "IEC 61162-450 datagrams (UdPbC header, tag block)");
  send->add_option("--count", o->count, "stop after this many sentences");
  send->callback([&action, o] { action = [o] { return nmea_send_command(*o); }; });
}

}  // namespace shipauto::cli
