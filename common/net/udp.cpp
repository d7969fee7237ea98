#include "common/net/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace shipauto::net {

bool is_ipv4(const std::string& address) {
  in_addr a{};
  return ::inet_pton(AF_INET, address.c_str(), &a) == 1;
}

bool is_ipv4_multicast(const std::string& address) {
  in_addr a{};
  return ::inet_pton(AF_INET, address.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 28) == 0xe;
}

UdpSocket bind_udp_receiver(const std::string& what, const std::string& address, int port,
                            const std::string& interface) {
  const std::string where = address + ":" + std::to_string(port);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &addr.sin_addr) != 1) {
    throw std::runtime_error(what + ": '" + address + "' is not an IPv4 address");
  }
  UdpSocket s;
  s.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (s.fd < 0) throw std::runtime_error(what + ": cannot create a UDP socket: " + std::strerror(errno));
  const auto fail = [&](const std::string& doing) {
    const std::string error = std::strerror(errno);
    ::close(s.fd);
    throw std::runtime_error(what + ": cannot " + doing + ": " + error);
  };
  if (is_ipv4_multicast(address)) {
    const int one = 1;
    ::setsockopt(s.fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ip_mreq m{};
    m.imr_multiaddr = addr.sin_addr;
    if (::inet_pton(AF_INET, interface.c_str(), &m.imr_interface) != 1) {
      errno = EINVAL;
      fail("join multicast group " + address + ": '" + interface + "' is not an interface's IPv4 address");
    }
    if (::setsockopt(s.fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
      fail("join multicast group " + address + " on interface " + interface);
    }
  }
  if (::bind(s.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) fail("bind " + where);
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  s.port = ::getsockname(s.fd, reinterpret_cast<sockaddr*>(&bound), &len) == 0 ? ntohs(bound.sin_port) : port;
  return s;
}

}  // namespace shipauto::net
