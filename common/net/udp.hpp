#pragma once
// IPv4 UDP receivers and senders shared by the services that take or send NMEA /
// IEC 61162-450 datagrams (shipauto-sensor-bridge's input, shipauto-alerts' ACK/ACN input and
// its alert output).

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

// A UDP socket for sending, close-on-exec. Datagrams to a multicast group go out with
// `multicast_ttl` hops (0: they never leave this computer) on the interface with the address
// `interface` ("0.0.0.0": the kernel's choice), and are looped back to this computer's own
// listeners. Throws std::runtime_error naming `what` and the reason. The caller closes the fd.
int open_udp_sender(const std::string& what, int multicast_ttl, const std::string& interface = "0.0.0.0");

// One datagram from `fd` to address:port (an IPv4 literal); `flags` as for sendto (e.g.
// MSG_DONTWAIT). False, with errno set, when the whole datagram was not sent.
bool send_udp(int fd, const std::string& address, int port, const std::string& datagram, int flags = 0);

}  // namespace shipauto::net
