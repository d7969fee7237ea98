// DDS Security over real Fast DDS: certificates made by deploy/security/make-certs.sh, the
// shipped simulator and monitor secured, and participants that must get nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "tests/integration/process.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;

// Security settings of `service` in a make-certs.sh tree.
config::SecuritySettings identity(const std::string& certs, const std::string& service) {
  config::SecuritySettings s;
  s.enabled = true;
  s.identity_ca = certs + "/ca/ca_cert.pem";
  s.permissions_ca = certs + "/ca/ca_cert.pem";
  s.governance = certs + "/governance.p7s";
  s.cert = certs + "/localhost/" + service + "/cert.pem";
  s.key = certs + "/localhost/" + service + "/key.pem";
  s.permissions = certs + "/localhost/" + service + "/permissions.p7s";
  return s;
}

std::string security_yaml(const config::SecuritySettings& s) {
  return "  security: {enabled: true, identity_ca: " + s.identity_ca + ", permissions_ca: " + s.permissions_ca +
         ", governance: " + s.governance + ", cert: " + s.cert + ", key: " + s.key + ", permissions: " + s.permissions +
         "}\n";
}

config::TopicSettings topic(const std::string& name, bool transient_local) {
  config::TopicSettings t;
  t.name = name;
  t.depth = 5;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  return t;
}

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    domain_ = 185 + static_cast<int>(std::hash<std::string>{}(name) % 10);  // 185..194
    dir_ = make_temp_dir("security-" + name);
    certs_ = dir_ + "/certs";
    const std::string script = SHIPAUTO_SOURCE_DIR "/deploy/security/make-certs.sh";
    ASSERT_EQ(std::system((script + " " + certs_ + " localhost > " + dir_ + "/certs.log 2>&1").c_str()), 0)
        << read_file(dir_ + "/certs.log");
  }

  // The shipped config of `file` on this test's domain, secured with `service`'s identity.
  std::string secured_config(const std::string& file, const std::string& service,
                             const config::SecuritySettings* override_identity = nullptr) {
    std::string text = read_file(std::string(SHIPAUTO_SOURCE_DIR "/config/") + file);
    EXPECT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain_))) << file;
    const auto id = override_identity ? *override_identity : identity(certs_, service);
    EXPECT_TRUE(replace_all(text, "  discovery_server: \"\"\n", "  discovery_server: \"\"\n" + security_yaml(id)));
    const std::string path = dir_ + "/" + file;
    write_file(path, text);
    return path;
  }

  std::unique_ptr<Process> start(const std::string& binary, const std::string& config, const std::string& log) {
    return std::make_unique<Process>(std::vector<std::string>{SHIPAUTO_BINARY_DIR "/bin/" + binary, "--config", config},
                                     dir_ + "/" + log);
  }

  config::DdsSettings dds(const config::SecuritySettings* security) const {
    config::DdsSettings d;
    d.domain_id = domain_;
    if (security) d.security = *security;
    return d;
  }

  int domain_ = 0;
  std::string dir_, certs_;
};

TEST_F(Security, SecuredServicesExchangeDataAndOutsidersGetNothing) {
  auto sim = start("shipauto-simulator", secured_config("simulator.yaml", "simulator"), "simulator.log");
  auto mon =
      start("shipauto-stability-monitor", secured_config("stability_monitor.yaml", "stability-monitor"), "monitor.log");
  // A bridge display with the operator identity (read-only on every topic).
  const auto operator_id = identity(certs_, "operator");
  dds::Participant op(dds(&operator_id), "operator");
  dds::Reader<OwnShipStatePubSubType> op_own(op, topic("OwnShipState", false), nullptr);
  dds::Reader<StabilityStatusPubSubType> op_status(op, topic("StabilityStatus", true), nullptr);
  // Without credentials.
  dds::Participant plain(dds(nullptr), "intruder-plain");
  dds::Reader<OwnShipStatePubSubType> plain_own(plain, topic("OwnShipState", false), nullptr);
  dds::Writer<OwnShipStatePubSubType> plain_writer(plain, topic("OwnShipState", false));
  // With a certificate of another CA (valid in itself).
  const std::string other = dir_ + "/other-ca";
  ASSERT_EQ(std::system((std::string(SHIPAUTO_SOURCE_DIR "/deploy/security/make-certs.sh ") + other +
                         " localhost > /dev/null 2>&1")
                            .c_str()),
            0);
  // (its own permissions let the operator identity read and the simulator identity write)
  const auto foreign_reader_id = identity(other, "operator");
  const auto foreign_writer_id = identity(other, "simulator");
  dds::Participant foreign_r(dds(&foreign_reader_id), "intruder-foreign-ca-reader");
  dds::Participant foreign_w(dds(&foreign_writer_id), "intruder-foreign-ca-writer");
  dds::Reader<OwnShipStatePubSubType> foreign_own(foreign_r, topic("OwnShipState", false), nullptr);
  dds::Writer<OwnShipStatePubSubType> foreign_writer(foreign_w, topic("OwnShipState", false));

  // The intruders try to inject a heel of 42 deg while everyone listens.
  OwnShipState fake;
  fake.vessel_id("own");
  fake.heel_deg(42.0);
  fake.draft_m(4.0);
  fake.speed_mps(7.5);
  int operator_samples = 0, plain_samples = 0, foreign_samples = 0;
  bool status_seen = false, injected_seen = false;
  const auto end = std::chrono::steady_clock::now() + 8s;
  while (std::chrono::steady_clock::now() < end) {
    fake.stamp_ns(utc_now_ns());
    plain_writer.write(fake);
    foreign_writer.write(fake);
    op_own.take([&](const OwnShipState& s, const auto&) {
      ++operator_samples;
      injected_seen = injected_seen || s.heel_deg() == 42.0;
    });
    plain_own.take([&](const OwnShipState& s, const auto&) { plain_samples += s.heel_deg() != 42.0; });
    foreign_own.take([&](const OwnShipState& s, const auto&) { foreign_samples += s.heel_deg() != 42.0; });
    op_status.take([&](const StabilityStatus& s, const auto&) {
      if (s.heel_deg() != 0.0) status_seen = true;
      injected_seen = injected_seen || s.heel_deg() == 42.0;
    });
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_GT(operator_samples, 20) << sim->log();
  EXPECT_TRUE(status_seen) << "the secured monitor used the secured simulator's OwnShipState\n" << mon->log();
  EXPECT_EQ(plain_samples, 0) << "a participant without credentials received data";
  EXPECT_EQ(foreign_samples, 0) << "a participant of another CA received data";
  EXPECT_FALSE(injected_seen) << "an outsider's OwnShipState reached the secured domain";
  EXPECT_EQ(sim->terminate(60s), 0);
  EXPECT_EQ(mon->terminate(60s), 0);
  // The refusal of the foreign-CA participant is visible in the services' logs.
  EXPECT_NE(mon->log().find("DDS Security: refused participant"), std::string::npos) << mon->log();
}

TEST_F(Security, TamperedPermissionsRefuseToStartWithExitTwo) {
  auto id = identity(certs_, "stability-monitor");
  std::string permissions = read_file(id.permissions);
  ASSERT_TRUE(replace_all(permissions, "<topic>StabilityStatus</topic>", "<topic>OwnShipState</topic>"));
  id.permissions = dir_ + "/tampered.p7s";
  write_file(id.permissions, permissions);
  auto mon = start("shipauto-stability-monitor", secured_config("stability_monitor.yaml", "", &id), "monitor.log");
  EXPECT_EQ(mon->wait(60s), 2) << mon->log();
  EXPECT_NE(mon->log().find("DDS Security refused the configured files"), std::string::npos) << mon->log();
}

TEST_F(Security, MissingSecurityFileIsAConfigurationError) {
  auto id = identity(certs_, "stability-monitor");
  id.key = dir_ + "/no-such-key.pem";
  const std::string config = secured_config("stability_monitor.yaml", "", &id);
  Process check({SHIPAUTO_BINARY_DIR "/bin/shipauto-stability-monitor", "--config", config, "--validate-config"},
                dir_ + "/validate.log");
  EXPECT_EQ(check.wait(60s), 2);
  EXPECT_NE(check.log().find("dds.security.key: cannot read " + id.key), std::string::npos) << check.log();
}

}  // namespace
}  // namespace shipauto::test
