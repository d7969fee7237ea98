#pragma once
// UDP for the alerts: a sender to configured unicast or multicast addresses and a
// non-blocking receiver polled by the loop. Errors throw std::runtime_error naming the address.

#include <cstdint>
#include <string>
#include <vector>

#include "services/alerts/config.hpp"

namespace shipauto::alerts {

class UdpSender {
 public:
  UdpSender(const std::vector<UdpEndpoint>& destinations, int multicast_ttl);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  // One datagram to every destination; returns how many sends failed (errno logged by the caller).
  int send(const std::string& datagram, std::string* last_error);

 private:
  int fd_ = -1;
  std::vector<UdpEndpoint> destinations_;
};

class UdpReceiver {
 public:
  explicit UdpReceiver(const UdpEndpoint& listen);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  // The datagrams waiting now (at most `max` of them, each cut to 2048 bytes), without blocking.
  std::vector<std::string> poll(std::size_t max = 256);
  int port() const { return port_; }  // the bound port (the one the OS chose for port 0)

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace shipauto::alerts
