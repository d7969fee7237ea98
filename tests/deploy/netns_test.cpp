// Separate computers (issue 7): simulator, wave estimator, stability monitor and recorder
// each run in a network namespace of their own, with their own address on a test subnet
// (veth pairs on a bridge that lives in a namespace of its own), SHM off and UDP bound to
// that address. Once discovery goes by unicast initial peers, once through a Fast DDS
// discovery server on a fifth host; the bridge forwards no multicast, so only the
// configured mechanism can make them meet. The recorder's file must hold every topic of
// the three other hosts. Needs root and iproute2, else skipped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "services/cli/record_info.hpp"
#include "tests/deploy/netns_hosts.hpp"
#include "tests/integration/process.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
const std::string kConfig = SHIPAUTO_SOURCE_DIR "/config";
const std::string kDiscoveryServer = "/usr/bin/fast-discovery-server";
const std::string kPrefix = "shipauto-nt";  // namespace names: shipauto-nt-<pid>-<variant>-<host>
constexpr int kServerPort = 11811;

struct Service {
  const char* host;
  const char* binary;
  const char* config;
};

// Started in this order (the recorder first so it is there from the start), stopped in reverse.
const Service kServices[] = {
    {"recorder", "shipauto-recorder", "recorder.yaml"},
    {"monitor", "shipauto-stability-monitor", "stability_monitor.yaml"},
    {"estimator", "shipauto-wave-estimator", "wave_estimator.yaml"},
    {"simulator", "shipauto-simulator", "simulator.yaml"},
};

// Topic -> the host whose service writes it.
const std::map<std::string, std::string> kTopics = {
    {"OwnShipState", "simulator"},    {"WaveElevation", "simulator"}, {"TargetTrack", "simulator"},
    {"ProgrammedTrack", "simulator"}, {"WaveEstimate", "estimator"},  {"StabilityStatus", "monitor"},
};

std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "]";
}

// Replaces the top-level `dds:` section of a shipped configuration file.
bool replace_dds_section(std::string& text, const std::string& dds) {
  const auto begin = text.find("\ndds:\n");
  if (begin == std::string::npos) return false;
  auto end = begin + 6;
  while (end < text.size() && (text[end] == ' ' || text[end] == '#' || text[end] == '\n')) {
    end = text.find('\n', end);
    end = end == std::string::npos ? text.size() : end + 1;
  }
  text.replace(begin + 1, end - begin - 1, dds);
  return true;
}

class SeparateHosts : public ::testing::Test {
 protected:
  enum class Discovery { kInitialPeers, kServer };

  void TearDown() override {
    // Processes first (SIGKILL if still running), then namespaces, veths and the bridge.
    services_.clear();
    server_.reset();
    if (subnet_) {
      subnet_->remove();
      EXPECT_TRUE(subnet_->leftovers().empty()) << "namespaces left behind";
      subnet_.reset();
    }
  }

  void make_hosts(const std::string& tag, std::vector<std::string> hosts) {
    if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root (running as euid " << geteuid() << ")";
    if (netns::ip_binary().empty()) GTEST_SKIP() << "iproute2 (ip) is not installed";
    const int stale = netns::Subnet::remove_stale(kPrefix);
    if (stale > 0) std::cout << "removed " << stale << " namespaces of an earlier crashed run\n";
    subnet_ = std::make_unique<netns::Subnet>(kPrefix, tag);
    bool unavailable = false;
    const std::string err = subnet_->create(hosts, /*block_multicast=*/true, &unavailable);
    if (!err.empty() && unavailable) GTEST_SKIP() << "network namespaces are not available here: " << err;
    ASSERT_EQ(err, "") << "making the hosts failed";
  }

  void run_variant(const std::string& tag, int domain, Discovery discovery) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> hosts;
    for (const auto& s : kServices) hosts.push_back(s.host);
    if (discovery == Discovery::kServer) {
      if (access(kDiscoveryServer.c_str(), X_OK) != 0) GTEST_SKIP() << kDiscoveryServer << " is not installed";
      hosts.push_back("discovery");
    }
    ASSERT_NO_FATAL_FAILURE(make_hosts(tag, hosts));
    if (IsSkipped()) return;
    const std::string dir = make_temp_dir("netns-" + tag);

    std::string server_address;
    if (discovery == Discovery::kServer) {
      server_address = subnet_->host("discovery").address;
      server_ = std::make_unique<Process>(
          subnet_->exec_argv("discovery",
                             {kDiscoveryServer, "-i", "0", "-l", server_address, "-p", std::to_string(kServerPort)}),
          dir + "/discovery-server.log");
      const auto server_limit = std::chrono::steady_clock::now() + 60s;  // only a stuck test
      while (server_->log().find("Server is running") == std::string::npos &&
             std::chrono::steady_clock::now() < server_limit) {
        ASSERT_TRUE(server_->running()) << server_->log();
        std::this_thread::sleep_for(50ms);  // a look at its log every 50 ms
      }
      ASSERT_NE(server_->log().find("Server is running"), std::string::npos) << server_->log();
    }

    for (const auto& s : kServices) {
      const auto& me = subnet_->host(s.host);
      std::vector<std::string> peers;
      if (discovery == Discovery::kInitialPeers) {
        for (const auto& other : kServices) {
          if (std::string(other.host) != s.host) peers.push_back(subnet_->host(other.host).address);
        }
      }
      const std::string dds =
          "dds:\n  domain_id: " + std::to_string(domain) + "\n  transports: {udp: true, shm: false, interfaces: [" +
          me.address + "], initial_peers: " + yaml_list(peers) + "}\n  discovery_server: \"" +
          (server_address.empty() ? "" : server_address + ":" + std::to_string(kServerPort)) + "\"\n";
      std::string text = read_file(kConfig + "/" + s.config);
      ASSERT_TRUE(replace_dds_section(text, dds)) << s.config;
      if (std::string(s.host) == "recorder") {
        ASSERT_TRUE(replace_all(text, "file: ../demo-output/recording.db", "file: recording.db"));
      }
      write_file(dir + "/" + s.config, text);
    }
    for (const auto& s : kServices) {
      services_.push_back(std::make_unique<Process>(
          subnet_->exec_argv(s.host, {kBin + "/" + s.binary, "--config", dir + "/" + s.config}),
          dir + "/" + s.host + ".log"));
    }

    // Until the recorder has stored a sample of every topic (it flushes every 200 ms).
    const std::string file = dir + "/recording.db";
    const auto deadline = std::chrono::steady_clock::now() + 60s;  // only a stuck test
    size_t seen = 0;
    while (std::chrono::steady_clock::now() < deadline && seen < kTopics.size()) {
      std::this_thread::sleep_for(250ms);
      for (size_t i = 0; i < services_.size(); ++i) {
        ASSERT_TRUE(services_[i]->running()) << kServices[i].host << " ended\n" << services_[i]->log();
      }
      if (access(file.c_str(), R_OK) != 0) continue;
      auto info = cli::read_recording_info(file);
      if (!info.ok()) continue;
      seen = 0;
      for (const auto& t : info.value().topics) seen += kTopics.count(t.name) && t.count > 0 ? 1 : 0;
    }
    const auto crossed = std::chrono::steady_clock::now() - t0;

    // SIGTERM: the writers first, the recorder last; every service exits 0.
    for (size_t i = services_.size(); i-- > 0;) {
      const auto rc = services_[i]->terminate(60s);
      ASSERT_TRUE(rc.has_value()) << kServices[i].host << " did not stop\n" << services_[i]->log();
      EXPECT_EQ(*rc, 0) << kServices[i].host << "\n" << services_[i]->log();
    }
    if (server_) server_->terminate(60s);

    auto info = cli::read_recording_info(file);
    ASSERT_TRUE(info.ok()) << info.error() << "\n" << services_[0]->log();
    std::map<std::string, cli::TopicInfo> recorded;
    for (const auto& t : info.value().topics) recorded[t.name] = t;
    std::cout << tag << ": " << seen << " of " << kTopics.size() << " topics recorded after "
              << std::chrono::duration_cast<std::chrono::milliseconds>(crossed).count() << " ms\n";
    for (const auto& [topic, writer_host] : kTopics) {
      ASSERT_EQ(recorded.count(topic), 1u) << topic << " missing from the recording";
      const auto& t = recorded[topic];
      std::cout << "  " << topic << " (from " << writer_host << " " << subnet_->host(writer_host).address
                << "): " << t.count << " samples, " << t.writers << " writer(s), " << t.gaps << " gaps\n";
      EXPECT_GT(t.count, 0) << topic << " (written on the " << writer_host << " host) did not reach the recorder";
      EXPECT_EQ(t.type, "shipauto::" + topic);
      EXPECT_EQ(t.writers, 1) << topic;
      EXPECT_EQ(t.gaps, 0) << topic;
    }
    // Sanity of the setup: DDS traffic went over eth0 of every host, not over its lo.
    for (const auto& s : kServices) {
      const auto eth = subnet_->counters(s.host, "eth0");
      const auto lo = subnet_->counters(s.host, "lo");
      std::cout << "  " << s.host << ": eth0 rx " << eth.rx_packets << " tx " << eth.tx_packets << " packets, lo "
                << lo.tx_packets << " packets\n";
      EXPECT_GT(eth.rx_packets, 0u) << s.host;
      EXPECT_GT(eth.tx_packets, 0u) << s.host;
      EXPECT_EQ(lo.tx_packets, 0u) << s.host << " sent over its loopback";
    }
    std::cout << tag << ": "
              << std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count()
              << " ms in all\n";
  }

  std::unique_ptr<netns::Subnet> subnet_;
  std::unique_ptr<Process> server_;
  std::vector<std::unique_ptr<Process>> services_;
};

TEST_F(SeparateHosts, EveryTopicCrossesWithUnicastInitialPeers) { run_variant("peers", 141, Discovery::kInitialPeers); }

TEST_F(SeparateHosts, EveryTopicCrossesThroughADiscoveryServer) { run_variant("server", 142, Discovery::kServer); }

}  // namespace
}  // namespace shipauto::test
