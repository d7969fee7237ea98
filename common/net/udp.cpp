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

int open_udp_sender(const std::string& what, int multicast_ttl, const std::string& interface) {
  in_addr via{};
  if (::inet_pton(AF_INET, interface.c_str(), &via) != 1)
    throw std::runtime_error(what + ": '" + interface + "' is not an interface's IPv4 address");
  if (multicast_ttl < 0 || multicast_ttl > 255)
    throw std::runtime_error(what + ": multicast TTL " + std::to_string(multicast_ttl) + " is not in [0, 255]");
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(what + ": cannot create a UDP socket: " + std::strerror(errno));
  const unsigned char ttl = static_cast<unsigned char>(multicast_ttl);
  const unsigned char loop = 1;
  if (::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0 ||
      ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0 ||
      ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_IF, &via, sizeof via) != 0) {
    const std::string error = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error(what + ": cannot send multicast on interface " + interface + ": " + error);
  }
  return fd;
}

bool send_udp(int fd, const std::string& address, int port, const std::string& datagram, int flags) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &to.sin_addr) != 1) {
    errno = EINVAL;
    return false;
  }
  return ::sendto(fd, datagram.data(), datagram.size(), flags, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(datagram.size());
}

}  // namespace shipauto::net
