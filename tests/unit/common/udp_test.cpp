// common/net/udp: address checks and the receiver's binding rules (real sockets on loopback).
#include "common/net/udp.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace shipauto::net {
namespace {

TEST(Udp, Ipv4AndMulticastAddresses) {
  EXPECT_TRUE(is_ipv4("127.0.0.1"));
  EXPECT_TRUE(is_ipv4("0.0.0.0"));
  EXPECT_FALSE(is_ipv4("localhost"));
  EXPECT_FALSE(is_ipv4("300.1.1.1"));
  EXPECT_FALSE(is_ipv4("::1"));
  EXPECT_TRUE(is_ipv4_multicast("239.192.0.1"));
  EXPECT_TRUE(is_ipv4_multicast("224.0.0.0"));
  EXPECT_FALSE(is_ipv4_multicast("223.255.255.255"));
  EXPECT_FALSE(is_ipv4_multicast("240.0.0.1"));
  EXPECT_FALSE(is_ipv4_multicast("not an address"));
}

TEST(Udp, AUnicastPortIsOneProcesssAMulticastGroupIsShared) {
  const UdpSocket a = bind_udp_receiver("test", "127.0.0.1", 0);
  ASSERT_GE(a.fd, 0);
  EXPECT_GT(a.port, 0);
  try {
    (void)bind_udp_receiver("second", "127.0.0.1", a.port);
    FAIL() << "a second unicast receiver on the same port was bound";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("second: cannot bind 127.0.0.1:" + std::to_string(a.port)), std::string::npos)
        << e.what();
  }
  ::close(a.fd);

  // Two receivers of one group and port (on loopback) both get a datagram sent to the group.
  const UdpSocket m1 = bind_udp_receiver("m1", "239.192.0.77", 0, "127.0.0.1");
  const UdpSocket m2 = bind_udp_receiver("m2", "239.192.0.77", m1.port, "127.0.0.1");
  const int tx = open_udp_sender("tx", 0, "127.0.0.1");  // TTL 0: never leaves this computer
  ASSERT_TRUE(send_udp(tx, "239.192.0.77", m1.port, "x")) << std::strerror(errno);
  for (int fd : {m1.fd, m2.fd}) {
    pollfd p{fd, POLLIN, 0};
    EXPECT_EQ(::poll(&p, 1, 10000), 1);  // a generous bound: it arrives at once
    char c = 0;
    EXPECT_EQ(::recv(fd, &c, 1, 0), 1);
  }
  ::close(tx);
  ::close(m1.fd);
  ::close(m2.fd);
}

TEST(Udp, BadAddressesAreNamed) {
  EXPECT_THROW(
      {
        try {
          (void)bind_udp_receiver("nmea_udp", "localhost", 0);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "nmea_udp: 'localhost' is not an IPv4 address");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_THROW((void)bind_udp_receiver("x", "239.192.0.1", 0, "eth0"), std::runtime_error);  // a name, not an address
  try {
    (void)open_udp_sender("output", 1, "eth0");
    FAIL() << "a sender on interface 'eth0' was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "output: 'eth0' is not an interface's IPv4 address");
  }
  EXPECT_THROW((void)open_udp_sender("output", 256), std::runtime_error);
  const int tx = open_udp_sender("tx", 0);
  errno = 0;
  EXPECT_FALSE(send_udp(tx, "localhost", 10110, "x"));  // not sent anywhere, and said so
  EXPECT_EQ(errno, EINVAL);
  ::close(tx);
}

}  // namespace
}  // namespace shipauto::net
