#pragma once
// IPv4 UDP receivers shared by the services that take NMEA / IEC 61162-450 datagrams
// (shipauto-sensor-bridge's input, shipauto-alerts' ACK/ACN input).

#include <string>

namespace shipauto::net {

// An IPv4 address literal (a.b.c.d).
bool is_ipv4(const std::string& address);
// An IPv4 multicast group (224.0.0.0 to 239.255.255.255).
bool is_ipv4_multicast(const std::string& address);

struct UdpSocket {
  int fd = -1;
  int port = 0;  // the bound port (the one the OS chose when asked for 0)
};

// A UDP socket, close-on-exec and non-blocking, bound to address:port. A multicast group is
// joined on the interface with the address `interface` ("0.0.0.0": the kernel's choice) and
// bound with SO_REUSEADDR, since a group is shared by every listener of the network; a unicast
// address is bound without it, so that a second process on the port is an error at start and
// not a silent split of the datagrams. Throws std::runtime_error naming `what`, the address
// and the reason. The caller closes fd.
UdpSocket bind_udp_receiver(const std::string& what, const std::string& address, int port,
                            const std::string& interface = "0.0.0.0");

}  // namespace shipauto::net
