#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "services/cli/command.hpp"

namespace shipauto::cli {

struct NmeaSendOptions {
  std::string file;
  std::string udp;       // "a.b.c.d:port"
  double rate = 10.0;    // sentences per second
  bool loop = false;     // from the start again at the end
  bool iec_450 = false;  // each sentence as an IEC 61162-450 datagram with a tag block
  long long count = 0;   // stop after this many sentences (0: the file once, or forever with --loop)
};

// `shipauto nmea send FILE --udp HOST:PORT [--rate N] [--loop] [--iec-450] [--count N]`:
// sends the lines of an NMEA log as UDP datagrams, one line each, at a steady rate (to feed
// shipauto-sensor-bridge's nmea_udp input, or gpsd's udp:// source, from a log).
int nmea_send_command(const NmeaSendOptions& options);
void add_nmea_send_command(CLI::App& nmea, Action& action);

}  // namespace shipauto::cli
