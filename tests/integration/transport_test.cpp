// The `dds:` section really configures the participant: a simulator and a subscriber in
// the test find each other with UDP only and unicast initial peers, with SHM only, and
// through a Fast DDS discovery server, each on its own domain.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;

config::DdsSettings settings(int domain, bool udp, bool shm, std::vector<std::string> interfaces,
                             std::vector<std::string> peers, std::string server) {
  config::DdsSettings s;
  s.domain_id = domain;
  s.udp = udp;
  s.shm = shm;
  s.interfaces = std::move(interfaces);
  s.initial_peers = std::move(peers);
  s.discovery_server = std::move(server);
  return s;
}

// Runs the shipped simulator with `dds_yaml` instead of its dds: section and waits for an
// OwnShipState sample in a participant built from `observer`.
void expect_samples_cross(const std::string& name, const std::string& dds_yaml, const config::DdsSettings& observer) {
  const std::string dir = make_temp_dir("transport-" + name);
  std::string text = read_file(SHIPAUTO_SOURCE_DIR "/config/simulator.yaml");
  const auto begin = text.find("dds:\n");
  const auto end = text.find("topics:\n");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  text.replace(begin, end - begin, dds_yaml);
  write_file(dir + "/simulator.yaml", text);

  dds::Participant participant(observer, "transport-test");
  config::TopicSettings topic;
  topic.name = "OwnShipState";
  topic.depth = 5;
  Counter arrived;  // bumped by the reader's listener: the test wakes when samples come
  dds::Reader<OwnShipStatePubSubType> reader(participant, topic, [&arrived] { arrived.add(); });
  Process sim({SHIPAUTO_BINARY_DIR "/bin/shipauto-simulator", "--config", dir + "/simulator.yaml"}, dir + "/sim.log");
  int received = 0;
  const bool crossed = eventually([&] {
    reader.take([&](const OwnShipState& s, const auto&) { received += s.vessel_id() == "own" ? 1 : 0; });
    return received >= 5 || !sim.running();
  });
  EXPECT_TRUE(crossed && received >= 5) << name << ": " << received << " samples\n" << sim.log();
  EXPECT_EQ(sim.terminate(60s), 0) << sim.log();
}

TEST(Transports, UdpOnlyWithUnicastInitialPeers) {
  expect_samples_cross("udp-peers",
                       "dds:\n  domain_id: 111\n  transports: {udp: true, shm: false, interfaces: [127.0.0.1], "
                       "initial_peers: [127.0.0.1]}\n",
                       settings(111, true, false, {"127.0.0.1"}, {"127.0.0.1"}, ""));
}

TEST(Transports, SharedMemoryOnly) {
  expect_samples_cross("shm", "dds:\n  domain_id: 112\n  transports: {udp: false, shm: true}\n",
                       settings(112, false, true, {}, {}, ""));
}

TEST(Transports, ThroughADiscoveryServer) {
  const std::string dir = make_temp_dir("discovery-server");
  // A port the OS says is free; should another process take it before the server binds it,
  // the server exits and the test tries another.
  std::unique_ptr<Process> server;
  int port = 0;
  for (int attempt = 0; attempt < 5 && !server; ++attempt) {
    port = free_udp_port();
    server = std::make_unique<Process>(std::vector<std::string>{"/usr/bin/fast-discovery-server", "-i", "0", "-l",
                                                                "127.0.0.1", "-p", std::to_string(port)},
                                       dir + "/server.log");
    ASSERT_TRUE(eventually([&] { return udp_port_bound(port) || !server->running(); })) << server->log();
    if (!server->running()) server.reset();
  }
  ASSERT_TRUE(server) << "no discovery server could bind a free port";
  const std::string address = "127.0.0.1:" + std::to_string(port);
  expect_samples_cross("discovery-server",
                       "dds:\n  domain_id: 113\n  transports: {udp: true, shm: false}\n"
                       "  discovery_server: \"" +
                           address + "\"\n",
                       settings(113, true, false, {}, {}, address));
  server->terminate(60s);
}

}  // namespace
}  // namespace shipauto::test
