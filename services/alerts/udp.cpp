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

std::string where(const UdpEndpoint& e) { return e.address + ":" + std::to_string(e.port); }

}  // namespace

UdpSender::UdpSender(const std::vector<UdpEndpoint>& destinations, int multicast_ttl) : destinations_(destinations) {
  for (const auto& d : destinations_)
    if (!net::is_ipv4(d.address)) throw std::runtime_error("not an IPv4 address: " + d.address);
  fd_ = net::open_udp_sender("output", multicast_ttl);
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpSender::send(const std::string& datagram, std::string* last_error) {
  int failed = 0;
  for (const auto& d : destinations_) {
    if (!net::send_udp(fd_, d.address, d.port, datagram, MSG_DONTWAIT)) {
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
