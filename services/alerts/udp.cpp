#include "services/alerts/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "common/net/udp.hpp"

namespace shipauto::alerts {

namespace {

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  if (::inet_pton(AF_INET, e.address.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("not an IPv4 address: " + e.address);
  return a;
}

std::string where(const UdpEndpoint& e) { return e.address + ":" + std::to_string(e.port); }

}  // namespace

UdpSender::UdpSender(const std::vector<UdpEndpoint>& destinations, int multicast_ttl) : destinations_(destinations) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot create a UDP socket: ") + std::strerror(errno));
  const unsigned char ttl = static_cast<unsigned char>(multicast_ttl);
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  const unsigned char loop = 1;  // listeners on this computer get the group's datagrams too
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  for (const auto& d : destinations_) (void)to_sockaddr(d);
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpSender::send(const std::string& datagram, std::string* last_error) {
  int failed = 0;
  for (const auto& d : destinations_) {
    const sockaddr_in a = to_sockaddr(d);
    if (::sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a), sizeof a) <
        0) {
      ++failed;
      if (last_error) *last_error = where(d) + ": " + std::strerror(errno);
    }
  }
  return failed;
}

UdpReceiver::UdpReceiver(const UdpEndpoint& listen) {
  const net::UdpSocket socket = net::bind_udp_receiver("input.listen", listen.address, listen.port);
  fd_ = socket.fd;
  port_ = socket.port;
}

UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<std::string> UdpReceiver::poll(std::size_t max) {
  std::vector<std::string> out;
  char buf[2048];
  while (out.size() < max) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) break;
    out.emplace_back(buf, static_cast<std::size_t>(std::min<ssize_t>(n, static_cast<ssize_t>(sizeof buf))));
  }
  return out;
}

}  // namespace shipauto::alerts
