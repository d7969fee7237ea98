// shipauto-sensor-bridge against a real gpsd 3.22 run by gpsfake (gpsd-clients) on two
// ptys (the GNSS receiver's log and the AIS transponder's, tests/data/nmea/crossing_*.nmea),
// plus the gyro's $HEHDT/$HEROT on the UDP input (gpsd 3.22 drops the HE talker). Every
// expected value comes from the sentences themselves: positions are projected with Vincenty's
// inverse on WGS-84 (tests/support/geodesic_oracle), not with the bridge's plane. The tests
// wait on conditions (samples received, status lines logged), never for a fixed time.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/net/udp.hpp"
#include "common/nmea/ais.hpp"
#include "common/nmea/messages.hpp"
#include "common/nmea/sentence.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/OwnShipStateQualityPubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/TargetInfoPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"
#include "tests/support/geodesic_oracle.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
namespace fdds = dds::fdds;
constexpr double kOriginLat = 54.0, kOriginLon = 10.0;
constexpr double kKnot = 1852.0 / 3600.0;
const std::string kData = SHIPAUTO_TEST_DATA_DIR "/nmea/";
const std::string kPositionStale = "required, not valid); stale or missing: position (gpsd ";

// The oracle's plane point: geodesic distance and azimuth from the origin as polar coordinates.
std::pair<double, double> oracle_xy(double lat, double lon) {
  double s = 0, az = 0;
  EXPECT_TRUE(vincenty_inverse(kOriginLat, kOriginLon, lat, lon, s, az));
  return {s * std::sin(az * M_PI / 180), s * std::cos(az * M_PI / 180)};
}

std::vector<std::string> lines_of(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The own-ship positions of the GNSS log (its RMC sentences), in the oracle's plane.
std::vector<std::pair<double, double>> log_own_positions(const std::string& file) {
  std::vector<std::pair<double, double>> out;
  for (const auto& l : lines_of(file)) {
    auto m = nmea::parse_line(l);
    if (m.ok() && std::holds_alternative<nmea::Rmc>(m.value())) {
      const auto& r = std::get<nmea::Rmc>(m.value());
      out.push_back(oracle_xy(r.lat_deg, r.lon_deg));
    }
  }
  return out;
}

// The AIS positions of the AIS log per MMSI (VDM only; VDO is own ship), in the oracle's plane.
std::map<std::string, std::vector<std::pair<double, double>>> log_targets(const std::string& file) {
  std::map<std::string, std::vector<std::pair<double, double>>> out;
  nmea::ais::Assembler assembler;
  for (const auto& l : lines_of(file)) {
    auto m = nmea::parse_line(l);
    if (!m.ok() || !std::holds_alternative<nmea::Vdm>(m.value())) continue;
    const auto& v = std::get<nmea::Vdm>(m.value());
    if (v.own_ship) continue;
    auto whole = assembler.add(v);
    if (!whole.ok() || !whole.value()) continue;
    auto r = nmea::ais::decode_payload(whole.value()->payload, whole.value()->fill_bits);
    if (!r.ok() || !std::holds_alternative<nmea::ais::Position>(r.value())) continue;
    const auto& p = std::get<nmea::ais::Position>(r.value());
    out[std::to_string(p.mmsi)].push_back(oracle_xy(*p.lat_deg, *p.lon_deg));
  }
  return out;
}

double nearest_m(const std::vector<std::pair<double, double>>& points, double x, double y) {
  double best = 1e300;
  for (const auto& [px, py] : points) best = std::min(best, std::hypot(px - x, py - y));
  return best;
}

int free_tcp_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  close(fd);
  if (!ok) throw std::runtime_error("no free TCP port on 127.0.0.1");
  return ntohs(a.sin_port);
}

// gpsfake (and the gpsd it starts) in a process group of their own: SIGTERM does not stop
// gpsfake 3.22 and leaves its gpsd running, so they are killed as a group.
class GpsFake : public ProcessGroup {
 public:
  GpsFake(std::vector<std::string> args, const std::string& log_file)
      : ProcessGroup(with_gpsfake(std::move(args)), log_file) {}

 private:
  static std::vector<std::string> with_gpsfake(std::vector<std::string> args) {
    args.insert(args.begin(), "/usr/bin/gpsfake");
    return args;
  }
};

// The gyro: $HEHDT and $HEROT every 50 ms, alternately as plain datagrams and in the
// IEC 61162-450 form with tag blocks.
class Gyro {
 public:
  Gyro(int port, double heading_deg, double rot_dpm) : thread_([=] { run(port, heading_deg, rot_dpm); }) {}
  ~Gyro() {
    stop_ = true;
    thread_.join();
  }
  long sent() const { return sent_.load(); }

 private:
  void run(int port, double heading, double rot) {
    const int fd = net::open_udp_sender("gyro", 0);
    char h[16], r[16];
    std::snprintf(h, sizeof h, "%.1f", heading);
    std::snprintf(r, sizeof r, "%.1f", rot);
    const std::string hdt = nmea::encode_sentence("HEHDT", {h, "T"});
    const std::string rotl = nmea::encode_sentence("HEROT", {r, "A"});
    for (long n = 0; !stop_; ++n) {
      std::string d;
      if (n % 2 == 0) {
        d = hdt + rotl;
      } else {
        d = std::string(nmea::kUdPbCHeader) + nmea::encode_tag_block({{'s', "HE0001"}, {'n', std::to_string(n)}}) +
            hdt + nmea::encode_tag_block({{'s', "HE0001"}}) + rotl;
      }
      net::send_udp(fd, "127.0.0.1", port, d);
      ++sent_;
      std::this_thread::sleep_for(50ms);  // the gyro's own rate, not a synchronisation
    }
    close(fd);
  }
  std::atomic<bool> stop_{false};
  std::atomic<long> sent_{0};
  std::thread thread_;
};

void send_udp(int port, const std::string& datagram) {
  const int fd = net::open_udp_sender("test", 0);
  net::send_udp(fd, "127.0.0.1", port, datagram);
  close(fd);
}

// The count of `reason` in the bridge's last status line (-1 before any status line).
long last_reject_count(const std::string& log, const std::string& reason) {
  const auto at = log.rfind("status: ");
  if (at == std::string::npos) return -1;
  const std::string line = log.substr(at, log.find('\n', at) - at);
  std::smatch m;
  if (std::regex_search(line, m, std::regex("rejects [^|]*\\b" + reason + " ([0-9]+)"))) return std::stol(m[1]);
  return 0;
}

long occurrences(const std::string& text, const std::string& what) {
  long n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// An AIS type 1 report of `mmsi` at latitude 95 (neither a latitude nor 91, "not available").
std::string ais_at_latitude_95(std::uint32_t mmsi) {
  nmea::ais::Bits b;
  b.put_unsigned(1, 6);
  b.put_unsigned(0, 2);
  b.put_unsigned(mmsi, 30);
  b.put_unsigned(0, 4);
  b.put_signed(-128, 8);
  b.put_unsigned(100, 10);
  b.put_unsigned(0, 1);
  b.put_signed(10 * 600000, 28);
  b.put_signed(95 * 600000, 27);
  b.put_unsigned(900, 12);
  b.put_unsigned(90, 9);
  b.put_unsigned(0, 31);
  const auto [payload, fill] = b.payload();
  return nmea::encode_sentence("AIVDM", {"1", "1", "", "A", payload, std::to_string(fill)}, '!');
}

// A GNSS log whose fix goes invalid (t = 6: RMC V, GGA quality 0, no position), whose time
// steps back once (t = 3 after t = 9), with a bad checksum, a truncated sentence and binary
// noise in between; and an AIS log with a target at latitude 95 (244000009), one without a
// position (244000008) and a good one (244000001).
void write_bad_logs(const std::string& gnss_file, const std::string& ais_file) {
  auto hms = [](int t) {
    char b[16];
    std::snprintf(b, sizeof b, "1200%02d.00", t);
    return std::string(b);
  };
  auto lat = [](int t) {
    char b[16];
    std::snprintf(b, sizeof b, "5400.%04d", t * 20);
    return std::string(b);
  };
  std::string g;
  for (int t : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 3, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20}) {
    if (t == 6) {
      g += nmea::encode_sentence("GPRMC", {hms(t), "V", "", "", "", "", "", "", "201226", "", "", "N"});
      g += nmea::encode_sentence("GPGGA", {hms(t), "", "", "", "", "0", "00", "", "", "M", "", "M", "", ""});
      continue;
    }
    g += nmea::encode_sentence("GPRMC",
                               {hms(t), "A", lat(t), "N", "01000.0000", "E", "10.0", "45.0", "201226", "", "", "A"});
    if (t == 2) g += "$GPRMC,120002.50,A,5400.0050,N,01000.0000,E,10.0,45.0,201226,,,A*00\r\n";
    if (t == 4) g += "$GPGGA,120004.50,5400.0090,N,0100\r\n";
    if (t == 5) g += std::string("\x01\x02\xff\xfe noise \x80\r\n");
    g += nmea::encode_sentence(
        "GPGGA", {hms(t), lat(t), "N", "01000.0000", "E", "1", "09", "0.9", "12.0", "M", "40.0", "M", "", ""});
  }
  write_file(gnss_file, g);
  std::string a;
  for (int t = 0; t < 20; ++t) {
    nmea::ais::Position p;
    p.type = 1;
    p.mmsi = 244000001;
    p.lat_deg = 54.01;
    p.lon_deg = 10.01;
    p.sog_kn = 5;
    p.cog_deg = 90;
    p.heading_deg = 90;
    p.rot_dpm = 0;
    for (const auto& s : nmea::ais::encode_position_report(p)) a += s;
    nmea::ais::Position n;
    n.type = 1;
    n.mmsi = 244000008;
    n.sog_kn = 5;
    n.cog_deg = 90;
    for (const auto& s : nmea::ais::encode_position_report(n)) a += s;
    a += ais_at_latitude_95(244000009);
  }
  write_file(ais_file, a);
}

class SensorBridge : public ::testing::Test {
 protected:
  // `extra`: more top-level YAML (keys the base file does not have: quantities, programmed_track).
  // `own_extra`: more keys of own_ship ("require: [...]").
  void start(int domain, bool gpsd, const std::string& log_level = "info", int gpsd_port = 0,
             const std::string& extra = "", const std::string& own_extra = "") {
    dir_ = make_temp_dir("sensor-bridge-" + std::to_string(domain));
    gpsd_port_ = gpsd_port > 0 ? gpsd_port : free_tcp_port();
    udp_port_ = free_udp_port();
    std::ostringstream c;
    c << "service: {name: sensor-bridge, log_level: " << log_level << ", status_log_period_s: 0.2}\n"
      << "dds: {domain_id: " << domain << "}\n"
      << "own_ship: {vessel_id: own, draft_m: 4.0, publish_rate_hz: 10" << (own_extra.empty() ? "" : ", ") << own_extra
      << "}\n"
      << "origin: {lat_deg: " << kOriginLat << ", lon_deg: " << kOriginLon << "}\n"
      << "gpsd: {enabled: " << (gpsd ? "true" : "false") << ", port: " << gpsd_port_
      << ", reconnect_min_s: 0.1, reconnect_max_s: 0.5}\n"
      << "nmea_udp: {address: " << udp_address_ << ", port: " << udp_port_ << udp_extra_ << "}\n"
      << "targets: {timeout_s: 3, missing_rate_of_turn: straight}\n"
      << extra;
    write_file(dir_ + "/bridge.yaml", c.str());
    config::DdsSettings dds;
    dds.domain_id = domain;
    participant_ = std::make_unique<dds::Participant>(dds, "sensor-bridge-test");
    config::TopicSettings own;
    own.name = "OwnShipState";
    own.depth = 5;
    config::TopicSettings tgt = own;
    tgt.name = "TargetTrack";
    own_reader_ = std::make_unique<dds::Reader<OwnShipStatePubSubType>>(*participant_, own, nullptr);
    target_reader_ = std::make_unique<dds::Reader<TargetTrackPubSubType>>(*participant_, tgt, nullptr);
    config::TopicSettings track;
    track.name = "ProgrammedTrack";
    track.durability = config::Durability::kTransientLocal;
    track_reader_ = std::make_unique<dds::Reader<ProgrammedTrackPubSubType>>(*participant_, track, nullptr);
    config::TopicSettings quality = own;
    quality.name = "OwnShipStateQuality";
    quality_reader_ = std::make_unique<dds::Reader<OwnShipStateQualityPubSubType>>(*participant_, quality, nullptr);
    config::TopicSettings info = own;
    info.name = "TargetInfo";
    info_reader_ = std::make_unique<dds::Reader<TargetInfoPubSubType>>(*participant_, info, nullptr);
    bridge_ = std::make_unique<Process>(
        std::vector<std::string>{SHIPAUTO_BINARY_DIR "/bin/shipauto-sensor-bridge", "--config", dir_ + "/bridge.yaml"},
        dir_ + "/bridge.log");
    ASSERT_TRUE(eventually([&] { return udp_port_bound(udp_port_) || !bridge_->running(); })) << bridge_->log();
    ASSERT_TRUE(bridge_->running()) << bridge_->log();
  }

  std::unique_ptr<GpsFake> gpsfake(bool once, const std::string& name,
                                   const std::string& gnss = kData + "crossing_gnss.nmea",
                                   const std::string& ais = kData + "crossing_ais.nmea") {
    std::vector<std::string> args;
    if (once) args.push_back("-1");
    for (const char* a : {"-q", "-c", "0.05", "-P"}) args.push_back(a);
    args.push_back(std::to_string(gpsd_port_));
    args.push_back(gnss);
    args.push_back(ais);
    return std::make_unique<GpsFake>(args, dir_ + "/" + name + ".log");
  }

  void poll() {
    own_reader_->take([&](const OwnShipState& s, const auto&) { own_.push_back(s); });
    track_reader_->take([&](const ProgrammedTrack& t, const auto&) { tracks_.push_back(t); });
    quality_reader_->take([&](const OwnShipStateQuality& q, const auto&) { qualities_.push_back(q); });
    info_reader_->take([&](const TargetInfo& t, const auto&) { infos_[t.target_id()] = t; },
                       [&](const fdds::SampleInfo& info) {
                         if (info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) ++infos_disposed_;
                       });
    target_reader_->take(
        [&](const TargetTrack& t, const fdds::SampleInfo& info) {
          targets_.push_back(t);
          handles_[info.instance_handle] = t.target_id();
        },
        [&](const fdds::SampleInfo& info) {
          if (info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) {
            const auto it = handles_.find(info.instance_handle);
            if (it != handles_.end()) disposed_.insert(it->second);
          }
        });
  }

  // The bridge's log after the first occurrence of `marker` ("" before it is logged).
  std::string log_after(const std::string& marker) const {
    const std::string log = bridge_->log();
    const auto at = log.find(marker);
    return at == std::string::npos ? std::string() : log.substr(at);
  }

  void TearDown() override {
    if (bridge_ && bridge_->running()) {
      const auto rc = bridge_->terminate(10s);
      EXPECT_EQ(rc, std::optional<int>(0)) << bridge_->log();
    }
  }

  std::string dir_;
  std::string udp_address_ = "127.0.0.1", udp_extra_;  // set before start() for another UDP input
  int gpsd_port_ = 0, udp_port_ = 0;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<OwnShipStatePubSubType>> own_reader_;
  std::unique_ptr<dds::Reader<TargetTrackPubSubType>> target_reader_;
  std::unique_ptr<dds::Reader<ProgrammedTrackPubSubType>> track_reader_;
  std::unique_ptr<dds::Reader<OwnShipStateQualityPubSubType>> quality_reader_;
  std::unique_ptr<dds::Reader<TargetInfoPubSubType>> info_reader_;
  std::vector<ProgrammedTrack> tracks_;
  std::vector<OwnShipStateQuality> qualities_;
  std::map<std::string, TargetInfo> infos_;
  int infos_disposed_ = 0;
  std::unique_ptr<Process> bridge_;
  std::vector<OwnShipState> own_;
  std::vector<TargetTrack> targets_;
  std::map<fdds::InstanceHandle_t, std::string> handles_;
  std::set<std::string> disposed_;
};

// The strict form (every value required): every OwnShipState has all its values from the log.
TEST_F(SensorBridge, OwnShipAndTargetsFromGpsdAndTheGyroOnUdp) {
  start(80, true, "info", 0, "", "require: [position, course, speed, heading, rate_of_turn, heel]");
  Gyro gyro(udp_port_, 47.3, -3.0);
  // Looping logs (gpsd may miss the first lines of a pty while it sniffs it): until own ship
  // has been published and both targets heard; then gpsd goes away (killed with gpsfake) and
  // both targets must be disposed and own ship's position named stale.
  auto fake = gpsfake(false, "gpsfake");
  auto heard = [&] {
    std::set<std::string> ids;
    for (const auto& t : targets_) ids.insert(t.target_id());
    return ids.size();
  };
  ASSERT_TRUE(eventually(
      [&] {
        poll();
        return own_.size() >= 20 && heard() >= 2 &&
               bridge_->log().find("own ship MMSI 211000001 (from !AIVDO)") != std::string::npos;
      },
      120s))
      << own_.size() << " own-ship samples, " << targets_.size() << " target samples\n"
      << bridge_->log();
  const std::size_t mark = bridge_->log().size();
  fake->kill_group();
  ASSERT_TRUE(eventually([&] {
    poll();
    return disposed_.size() >= 2;
  })) << bridge_->log();
  ASSERT_TRUE(eventually([&] { return bridge_->log().substr(mark).find(kPositionStale) != std::string::npos; }))
      << bridge_->log();
  poll();

  const auto own_log = log_own_positions(kData + "crossing_gnss.nmea");
  ASSERT_EQ(own_log.size(), 60u);
  double worst = 0;
  for (const auto& s : own_) {
    EXPECT_EQ(s.vessel_id(), "own");
    worst = std::max(worst, nearest_m(own_log, s.x_m(), s.y_m()));
    EXPECT_DOUBLE_EQ(s.heading_deg(), 47.3);              // the gyro on UDP, before gpsd
    EXPECT_NEAR(s.rate_of_turn_dps(), -3.0 / 60, 1e-12);  // deg/min -> deg/s, to port
    EXPECT_NEAR(s.course_deg(), 45.0, 1e-6);
    EXPECT_NEAR(s.speed_mps(), 10.0 * kKnot, 1e-3);  // gpsd rounds to mm/s
    EXPECT_DOUBLE_EQ(s.draft_m(), 4.0);
    // Heel from XDR ROLL / PASHR roll of some cycle t of the log: 5 sin(2 pi t / 12).
    double heel_err = 1e9;
    for (int t = 0; t < 60; ++t)
      heel_err = std::min(heel_err, std::abs(s.heel_deg() - 5 * std::sin(2 * M_PI * t / 12)));
    EXPECT_LT(heel_err, 0.051) << s.heel_deg();
  }
  std::cout << own_.size() << " OwnShipState samples, worst position error " << worst << " m" << std::endl;
  EXPECT_LT(worst, 1.0);

  const auto target_log = log_targets(kData + "crossing_ais.nmea");
  std::set<std::string> ids;
  double worst_target = 0;
  for (const auto& t : targets_) {
    ids.insert(t.target_id());
    ASSERT_TRUE(target_log.count(t.target_id())) << t.target_id();
    worst_target = std::max(worst_target, nearest_m(target_log.at(t.target_id()), t.x_m(), t.y_m()));
    const bool a = t.target_id() == "244000001";
    EXPECT_NEAR(t.course_deg(), a ? 270.0 : 180.0, 1e-9);
    EXPECT_NEAR(t.speed_mps(), (a ? 12.0 : 8.0) * kKnot, 1e-9);
    EXPECT_DOUBLE_EQ(t.rate_of_turn_dps(), 0.0);  // A sends 0; B (class B) none: "straight"
  }
  std::cout << targets_.size() << " TargetTrack samples, worst position error " << worst_target << " m" << std::endl;
  EXPECT_EQ(ids, (std::set<std::string>{"244000001", "244000002"}));  // never own ship's 211000001 (!AIVDO)
  EXPECT_EQ(disposed_, ids);
  EXPECT_LT(worst_target, 1.0);
}

// Each value with its source and age (OwnShipStateQuality); a value with no source is NaN in
// OwnShipState and marked missing, one whose source went quiet marked stale; AIS static data
// (TargetInfo); a route of three waypoints from the YAML whose active leg moves on.
TEST_F(SensorBridge, MarksMissingAndStaleValuesAndCarriesAisStaticDataAndAYamlRoute) {
  // Heel from a UDP motion sensor that never sends (the gyro below sends HDT and ROT only),
  // pitch from gpsd's XDR/PASHR. The route: from south-west of the log's start, to a point
  // about 95 m along own ship's course (45 deg, 5.1 m/s), then east.
  start(88, true, "info", 0,
        "quantities:\n"
        "  heel: {sources: [udp], max_age_s: 1}\n"
        "  pitch: {sources: [gpsd], max_age_s: 2}\n"
        "programmed_track:\n"
        "  source: yaml\n"
        "  arrival_radius_m: 30\n"
        "  waypoints:\n"
        "    - {id: W1, lat_deg: 53.999, lon_deg: 9.9983}\n"
        "    - {id: W2, lat_deg: 54.0006, lon_deg: 10.001}\n"
        "    - {id: W3, lat_deg: 54.0006, lon_deg: 10.03}\n");
  auto gyro = std::make_unique<Gyro>(udp_port_, 47.3, -3.0);
  auto fake = gpsfake(false, "gpsfake");
  const auto quality_named = [&](auto pred) {
    for (const auto& q : qualities_)
      if (pred(q)) return true;
    return false;
  };
  const auto partial = [](const OwnShipStateQuality& q) {
    return q.state_published() && q.position().status() == VALUE_VALID && q.heading().status() == VALUE_VALID &&
           q.heel().status() == VALUE_MISSING && q.pitch().status() == VALUE_VALID;
  };
  ASSERT_TRUE(eventually(
      [&] {
        poll();
        return own_.size() >= 10 && quality_named(partial) && infos_.count("244000001") &&
               !infos_["244000001"].name().empty() && infos_.count("244000002") &&
               !infos_["244000002"].name().empty() && bridge_->log().find("leg W2 -> W3") != std::string::npos;
      },
      120s))
      << own_.size() << " own-ship samples, " << qualities_.size() << " quality samples, " << infos_.size()
      << " target infos\n"
      << bridge_->log();

  // OwnShipState: heel NaN (no default), the rest from the sentences.
  for (const auto& s : own_) {
    EXPECT_TRUE(std::isnan(s.heel_deg())) << s.heel_deg();
    EXPECT_DOUBLE_EQ(s.heading_deg(), 47.3);
    EXPECT_NEAR(s.course_deg(), 45.0, 1e-6);
  }
  // The log's pitch: XDR "A,<pitch>,D,PITCH" and PASHR's fifth field.
  std::vector<double> log_pitch;
  for (const auto& l : lines_of(kData + "crossing_gnss.nmea")) {
    std::smatch m;
    if (std::regex_search(l, m, std::regex("A,(-?[0-9.]+),D,PITCH"))) log_pitch.push_back(std::stod(m[1]));
    if (std::regex_search(l, m, std::regex("^\\$PASHR,[^,]*,[^,]*,[^,]*,[^,]*,(-?[0-9.]+),")))
      log_pitch.push_back(std::stod(m[1]));
  }
  ASSERT_GT(log_pitch.size(), 60u);
  int matched = 0;
  for (const auto& q : qualities_) {
    if (!partial(q)) continue;
    EXPECT_EQ(q.vessel_id(), "own");
    EXPECT_EQ(q.position().source(), "gpsd");
    EXPECT_GE(q.position().age_s(), 0.0);
    EXPECT_LE(q.position().age_s(), 2.0);
    EXPECT_EQ(q.heading().source(), "udp");
    EXPECT_LE(q.heading().age_s(), 1.0);
    EXPECT_EQ(q.rate_of_turn().source(), "udp");
    EXPECT_EQ(q.heel().source(), "");
    EXPECT_EQ(q.heel().age_s(), -1.0);  // never received
    EXPECT_EQ(q.pitch().source(), "gpsd");
    double pitch_err = 1e9;  // the pitch of some line of the log
    for (double p : log_pitch) pitch_err = std::min(pitch_err, std::abs(q.pitch_deg() - p));
    EXPECT_LT(pitch_err, 1e-9) << q.pitch_deg();
    EXPECT_NE(q.stale().find("heel (udp never)"), std::string::npos) << q.stale();
    // The stamp is the OwnShipState's it describes.
    for (const auto& s : own_) matched += s.stamp_ns() == q.stamp_ns();
  }
  EXPECT_GT(matched, 0) << "no OwnShipStateQuality stamp is an OwnShipState's";

  // TargetInfo from messages 5 (class A) and 18/24 (class B, zero dimensions: not available).
  const TargetInfo& a = infos_["244000001"];
  EXPECT_EQ(a.mmsi(), 244000001u);
  EXPECT_EQ(a.ais_class(), "A");
  EXPECT_EQ(a.name(), "CROSSING A");
  EXPECT_EQ(a.call_sign(), "DA1234");
  EXPECT_EQ(a.destination(), "KIEL");
  EXPECT_EQ(a.ship_type(), 70);
  EXPECT_DOUBLE_EQ(a.length_m(), 100.0);  // 80 to the bow + 20 to the stern
  EXPECT_DOUBLE_EQ(a.beam_m(), 13.0);
  EXPECT_DOUBLE_EQ(a.draught_m(), 5.5);
  EXPECT_DOUBLE_EQ(a.heading_deg(), 270.0);
  EXPECT_DOUBLE_EQ(a.rate_of_turn_dps(), 0.0);
  EXPECT_EQ(a.nav_status(), 0);
  EXPECT_TRUE(a.track_published());
  EXPECT_GE(a.static_age_s(), 0.0);
  EXPECT_GE(a.position_age_s(), 0.0);
  const TargetInfo& b = infos_["244000002"];
  EXPECT_EQ(b.ais_class(), "B");
  EXPECT_EQ(b.name(), "CROSSING B");
  EXPECT_EQ(b.call_sign(), "DB5678");
  EXPECT_EQ(b.nav_status(), -1);
  EXPECT_TRUE(std::isnan(b.length_m()));
  EXPECT_TRUE(std::isnan(b.rate_of_turn_dps()));  // class B sends none
  EXPECT_DOUBLE_EQ(b.heading_deg(), 180.0);
  EXPECT_NE(b.missing().find("dimensions not available"), std::string::npos) << b.missing();
  EXPECT_NE(b.missing().find("rate of turn"), std::string::npos) << b.missing();

  // The route: first W1 -> W2 (course about 45 deg), then W2 -> W3 (east).
  ASSERT_TRUE(eventually([&] {
    poll();
    return !tracks_.empty() && std::abs(tracks_.back().course_deg() - 90.0) < 1.0;
  })) << bridge_->log();
  EXPECT_GT(tracks_.front().course_deg(), 20.0);
  EXPECT_LT(tracks_.front().course_deg(), 60.0);
  EXPECT_NE(bridge_->log().find("leg W1 -> W2"), std::string::npos);

  // The gyro goes quiet: heading and rate of turn stale (udp, older than 1 s), OwnShipState
  // still published (neither is required) with both NaN.
  gyro.reset();
  qualities_.clear();
  own_.clear();
  ASSERT_TRUE(eventually([&] {
    poll();
    return quality_named([](const OwnShipStateQuality& q) {
             return q.state_published() && q.heading().status() == VALUE_STALE && q.heading().source() == "udp" &&
                    q.heading().age_s() > 1.0 && q.rate_of_turn().status() == VALUE_STALE;
           }) &&
           !own_.empty() && std::isnan(own_.back().heading_deg()) && std::isnan(own_.back().rate_of_turn_dps());
  })) << bridge_->log();
  EXPECT_NE(bridge_->log().find("OwnShipState published with NaN for the stale or missing: heading (udp "),
            std::string::npos)
      << bridge_->log();

  // gpsd goes: the targets' TargetInfo instances are disposed with their TargetTrack.
  fake->kill_group();
  ASSERT_TRUE(eventually([&] {
    poll();
    return infos_disposed_ >= 2;
  })) << bridge_->log();
}

// A heel nobody sends reaches the stability monitor as NaN: it drops the sample, counted, and
// its StabilityStatus names OwnShipState.heel_deg as the stale input; the planner's values
// (position, course, speed) still go out. GNSS and gyro on UDP only (no gpsd).
TEST_F(SensorBridge, AMissingHeelIsNamedByTheStabilityMonitor) {
  start(87, false, "info", 0,
        "topics: {own_ship_state: {deadline_ms: 500}}\n"  // what the monitor requests
        "quantities:\n  position: {sources: [udp]}\n  course: {sources: [udp]}\n  speed: {sources: [udp]}\n"
        "  heel: {sources: [udp], max_age_s: 1}\n");
  std::string monitor_yaml = read_file(SHIPAUTO_SOURCE_DIR "/config/stability_monitor.yaml");
  ASSERT_TRUE(replace_all(monitor_yaml, "domain_id: 42", "domain_id: 87"));
  write_file(dir_ + "/monitor.yaml", monitor_yaml);
  Process monitor({SHIPAUTO_BINARY_DIR "/bin/shipauto-stability-monitor", "--config", dir_ + "/monitor.yaml"},
                  dir_ + "/monitor.log");
  config::TopicSettings status;
  status.name = "StabilityStatus";
  status.durability = config::Durability::kTransientLocal;
  status.depth = 1;
  dds::Reader<StabilityStatusPubSubType> status_reader(*participant_, status, nullptr);
  std::string feed;
  for (const auto& l : lines_of(kData + "crossing_gnss.nmea"))
    if (l.rfind("$GPRMC", 0) == 0) feed += l + "\n";
  write_file(dir_ + "/rmc.nmea", feed);
  Process sender({SHIPAUTO_BINARY_DIR "/bin/shipauto", "nmea", "send", dir_ + "/rmc.nmea", "--udp",
                  "127.0.0.1:" + std::to_string(udp_port_), "--rate", "10", "--loop"},
                 dir_ + "/send.log");
  Gyro gyro(udp_port_, 47.3, -3.0);
  std::string reason;
  ASSERT_TRUE(eventually(
      [&] {
        poll();
        status_reader.take([&](const StabilityStatus& s, const auto&) {
          if (!s.inputs_fresh()) reason = s.reason();
        });
        return !own_.empty() && reason.find("OwnShipState.heel_deg not finite") != std::string::npos;
      },
      60s))
      << "last reason: " << reason << "\n--- monitor ---\n"
      << monitor.log() << "\n--- bridge ---\n"
      << bridge_->log();
  EXPECT_TRUE(std::isnan(own_.back().heel_deg()));
  EXPECT_TRUE(std::isfinite(own_.back().x_m()) && std::isfinite(own_.back().course_deg()));
  EXPECT_NE(monitor.log().find("dropped sample: OwnShipState.heel_deg not finite"), std::string::npos) << monitor.log();
  std::cout << "StabilityStatus reason: " << reason << std::endl;
  EXPECT_EQ(monitor.terminate(30s), std::optional<int>(0)) << monitor.log();
}

// The direct stream inputs: the gyro's HDT and a motion sensor's XDR roll (set up positive to
// port, so negated) on a serial device (a pseudo-terminal here, set to 38400 8N1 by the
// bridge), the GNSS RMC from a TCP server the bridge connects to; the TCP server closes the
// connection and the bridge connects again.
TEST_F(SensorBridge, SerialAndTcpInputsFeedTheirQuantitiesAndReconnect) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0) << std::strerror(errno);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string pts = ::ptsname(master);
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  const int server = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(server, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(server, 4), 0);
  socklen_t len = sizeof a;
  ::getsockname(server, reinterpret_cast<sockaddr*>(&a), &len);
  const int tcp_port = ntohs(a.sin_port);
  start(89, false, "info", 0,
        "nmea_serial: {device: " + pts + ", baud: 38400, reconnect_min_s: 0.1, reconnect_max_s: 0.5}\n" +
            "nmea_tcp: {host: 127.0.0.1, port: " + std::to_string(tcp_port) +
            ", reconnect_min_s: 0.1, reconnect_max_s: 0.5}\n"
            "quantities:\n  position: {sources: [tcp]}\n  course: {sources: [tcp]}\n  speed: {sources: [tcp]}\n"
            "  heading: {sources: [serial]}\n  rate_of_turn: {sources: []}\n"
            "  heel: {sources: [serial], negate: [serial]}\n  pitch: {sources: [serial]}\n");
  int client = -1, accepted = 0, t = 0;
  const auto feed = [&] {  // one second of each sensor per call: never waits
    if (client < 0) {
      client = ::accept4(server, nullptr, nullptr, SOCK_CLOEXEC);
      if (client >= 0) ++accepted;
    }
    char hms[16];
    std::snprintf(hms, sizeof hms, "12%02d%02d.00", (t / 60) % 60, t % 60);
    ++t;
    const std::string rmc = nmea::encode_sentence(
        "GPRMC", {hms, "A", "5400.0000", "N", "01000.0000", "E", "10.0", "45.0", "201226", "", "", "A"});
    if (client >= 0) (void)::send(client, rmc.data(), rmc.size(), MSG_NOSIGNAL);
    const std::string serial = nmea::encode_sentence("HEHDT", {"123.4", "T"}) +
                               nmea::encode_sentence("IIXDR", {"A", "3.0", "D", "ROLL", "A", "-1.5", "D", "PITCH"});
    (void)::write(master, serial.data(), serial.size());
  };
  const auto quality_ok = [&] {
    for (const auto& q : qualities_) {
      if (q.state_published() && q.position().source() == "tcp" && q.heading().source() == "serial" &&
          q.heel().source() == "serial" && q.heel().status() == VALUE_VALID &&
          q.rate_of_turn().status() == VALUE_NOT_USED)
        return true;
    }
    return false;
  };
  ASSERT_TRUE(eventually([&] {
    feed();
    poll();
    return !own_.empty() && quality_ok();
  })) << bridge_->log();
  const OwnShipState s = own_.back();
  EXPECT_DOUBLE_EQ(s.heading_deg(), 123.4);
  EXPECT_DOUBLE_EQ(s.heel_deg(), -3.0);  // positive to port on that sensor: negated
  EXPECT_NEAR(s.x_m(), 0.0, 1e-6);
  EXPECT_NEAR(s.speed_mps(), 10.0 * kKnot, 1e-9);
  EXPECT_TRUE(std::isnan(s.rate_of_turn_dps()));  // not used: NaN, never 0
  bool pitch = false;
  for (const auto& q : qualities_) pitch = pitch || q.pitch_deg() == -1.5;
  EXPECT_TRUE(pitch);
  EXPECT_NE(bridge_->log().find("reading NMEA from serial " + pts), std::string::npos) << bridge_->log();

  // The TCP server drops the connection: the bridge says so and connects again.
  ::close(client);
  client = -1;
  ASSERT_TRUE(eventually([&] {
    feed();
    return accepted >= 2 && occurrences(bridge_->log(), "reading NMEA from tcp 127.0.0.1:") >= 2;
  })) << bridge_->log();
  EXPECT_NE(bridge_->log().find("tcp 127.0.0.1:" + std::to_string(tcp_port) + " lost (the peer closed the connection)"),
            std::string::npos)
      << bridge_->log();
  ASSERT_TRUE(eventually([&] {
    feed();
    return bridge_->log().find("tcp 127.0.0.1:" + std::to_string(tcp_port) + " open (2 opened, 1 lost") !=
           std::string::npos;
  })) << bridge_->log();
  if (client >= 0) ::close(client);
  ::close(server);
  ::close(master);
}

// IEC 61162-450: the UDP input joins a multicast group (on the loopback interface here, the
// datagrams sent with TTL 0 so they never leave this computer) and reads the UdPbC datagrams
// of the gyro sent to the group.
TEST_F(SensorBridge, JoinsAnIec61162_450MulticastGroup) {
  udp_address_ = "239.192.0.64";
  udp_extra_ = ", interface: 127.0.0.1";
  start(79, false);  // heading: udp first (the default); no fix is sent, the quality goes out anyway
  const int fd = net::open_udp_sender("gyro", 0, "127.0.0.1");  // TTL 0: never leaves this computer
  const std::string datagram = std::string(nmea::kUdPbCHeader) + nmea::encode_tag_block({{'s', "HE0001"}, {'n', "1"}}) +
                               nmea::encode_sentence("HEHDT", {"211.5", "T"});
  ASSERT_TRUE(eventually([&] {
    net::send_udp(fd, "239.192.0.64", udp_port_, datagram);
    poll();
    for (const auto& q : qualities_)
      if (q.heading().status() == VALUE_VALID && q.heading().source() == "udp") return true;
    return false;
  })) << bridge_->log();
  ::close(fd);
  EXPECT_NE(bridge_->log().find("NMEA UDP input on 239.192.0.64:" + std::to_string(udp_port_) +
                                " (multicast, interface 127.0.0.1)"),
            std::string::npos)
      << bridge_->log();
  EXPECT_TRUE(eventually([&] {  // counted as IEC 61162-450 datagrams in the status line
    return std::regex_search(bridge_->log(), std::regex("udp [1-9][0-9]* datagrams \\([1-9][0-9]* IEC 61162-450\\)"));
  })) << bridge_->log();
}

TEST_F(SensorBridge, ReconnectsAfterGpsdIsKilledAndRestarted) {
  start(81, true);
  Gyro gyro(udp_port_, 47.3, -3.0);
  auto fake = gpsfake(false, "gpsfake-1");
  ASSERT_TRUE(eventually([&] {
    poll();
    return own_.size() >= 5;
  })) << bridge_->log();
  const std::size_t mark = bridge_->log().size();
  fake->kill_group();  // gpsd dies with gpsfake
  ASSERT_TRUE(eventually([&] {
    const std::string after = bridge_->log().substr(mark);
    return after.find("gpsd connection lost") != std::string::npos && after.find(kPositionStale) != std::string::npos;
  })) << bridge_->log();
  poll();
  const std::size_t before = own_.size();
  fake = gpsfake(false, "gpsfake-2");  // the same port; the log starts at 12:00:00 again
  ASSERT_TRUE(eventually([&] { return occurrences(bridge_->log(), "connected to gpsd at") == 2; })) << bridge_->log();
  ASSERT_TRUE(eventually([&] {
    poll();
    return own_.size() >= before + 5;
  })) << bridge_->log();
  EXPECT_EQ(occurrences(bridge_->log(), "connected to gpsd at"), 2);
  EXPECT_TRUE(bridge_->running());
}

// Bad input on the UDP input, where shipauto sees every byte (gpsd drops bad sentences
// before a client sees them): each kind counted under its reason, and no crash.
TEST_F(SensorBridge, BadInputIsCountedByReason) {
  start(82, false);
  auto rmc = [](const std::string& time, const std::string& status) {
    return nmea::encode_sentence("GPRMC", {time, status, "5400.0000", "N", "01000.0000", "E", "10.0", "45.0", "201226",
                                           "", "", status == "A" ? "A" : "N"});
  };
  std::string good = nmea::encode_sentence("HEHDT", {"47.3", "T"});
  std::string bad_checksum = good;
  bad_checksum[bad_checksum.size() - 3] = bad_checksum[bad_checksum.size() - 3] == '0' ? '1' : '0';
  const std::string truncated = "$HEHDT,47.3,T";
  const std::string too_long = "$GPTXT," + std::string(80, 'A') + "*00\r\n";  // 89 characters
  std::string noise;
  for (int i = 0; i < 256; i += 7) noise += static_cast<char>(i);
  const std::string ais_out_of_range = ais_at_latitude_95(244000009);
  const std::vector<std::string> datagrams = {
      bad_checksum,
      truncated + "\r\n",
      too_long,
      noise,
      nmea::encode_sentence("GPZDA", {"120000.00", "20", "12", "2026", "00", "00"}),
      ais_out_of_range,
      rmc("120010.00", "A"),
      rmc("120005.00", "A"),                                       // time steps back
      rmc("120011.00", "V"),                                       // fix goes invalid
      std::string(nmea::kUdPbCHeader) + "\\s:HE0001*00\\" + good,  // tag block checksum wrong
  };
  for (const auto& d : datagrams) send_udp(udp_port_, d);
  const std::map<std::string, long> expected = {{"bad_checksum", 1},   {"truncated", 1},     {"too_long", 1},
                                                {"binary_noise", 1},   {"unknown", 1},       {"out_of_range", 1},
                                                {"time_step_back", 1}, {"not_available", 1}, {"bad_tag_block", 1}};
  ASSERT_TRUE(eventually([&] {
    const std::string log = bridge_->log();
    for (const auto& [reason, n] : expected) {
      if (last_reject_count(log, reason) != n) return false;
    }
    return true;
  })) << bridge_->log();
  EXPECT_TRUE(bridge_->running());
  poll();
  for (const auto& t : targets_) EXPECT_NE(t.target_id(), "244000009");
}

// Bad input through gpsd: what gpsd passes on is checked by the bridge. gpsd itself drops the
// sentences with a bad checksum, the truncated one and the noise (a client never sees them:
// docs/NMEA.md); a lost fix (TPV mode 1), a time stepping back and an impossible AIS
// position reach the bridge and are counted under their reasons.
TEST_F(SensorBridge, BadInputThroughGpsdIsCountedByReason) {
  start(83, true, "debug");  // every reject's detail logged
  Gyro gyro(udp_port_, 47.3, -3.0);
  write_bad_logs(dir_ + "/bad_gnss.nmea", dir_ + "/bad_ais.nmea");
  // Looping: gpsd may miss the first lines of a pty while it sniffs the device (on a loaded
  // machine, seconds), so the logs repeat until every case has come through.
  auto fake = gpsfake(false, "gpsfake", dir_ + "/bad_gnss.nmea", dir_ + "/bad_ais.nmea");
  ASSERT_TRUE(eventually([&] {
    const std::string log = bridge_->log();
    return last_reject_count(log, "time_step_back") >= 1 && last_reject_count(log, "not_available") >= 2 &&
           last_reject_count(log, "out_of_range") >= 1 && log.find("gpsd TPV mode 1: no fix") != std::string::npos &&
           log.find("244000008: position not available") != std::string::npos &&
           log.find("of MMSI 244000009") != std::string::npos;
  })) << bridge_->log();
  const std::string log = bridge_->log();
  EXPECT_EQ(last_reject_count(log, "bad_checksum"), 0);  // dropped by gpsd
  ASSERT_TRUE(eventually([&] {
    poll();
    return !targets_.empty();
  }));
  for (const auto& t : targets_) EXPECT_EQ(t.target_id(), "244000001");
  EXPECT_TRUE(bridge_->running());
}

// A gpsd port that never answers: a listening socket whose accept queue is full drops every
// further SYN, as an unreachable host does (all on 127.0.0.1). libgps connects blocking; the
// bridge must keep running, say so, and still stop at once on SIGTERM.
TEST_F(SensorBridge, GpsdThatNeverAnswersDoesNotHoldTheStop) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(listen(listener, 0), 0);
  ASSERT_EQ(getsockname(listener, reinterpret_cast<sockaddr*>(&a), &len), 0);
  std::vector<int> fillers;  // connections never accepted, until one no longer completes
  for (int i = 0; i < 16; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    fillers.push_back(fd);
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) continue;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, 500) == 0) break;  // this SYN was dropped: the queue is full
  }
  start(84, true, "info", ntohs(a.sin_port));
  ASSERT_TRUE(eventually([&] { return bridge_->log().find("no answer within 5 s") != std::string::npos; }))
      << bridge_->log();
  std::chrono::milliseconds took{};
  const auto rc = bridge_->terminate(10s, &took);  // without the non-blocking check: minutes
  EXPECT_EQ(rc, std::optional<int>(0)) << bridge_->log();
  std::cout << "stopped " << took.count() << " ms after SIGTERM while connecting" << std::endl;
  for (int fd : fillers) close(fd);
  close(listener);
}

// ProgrammedTrack from a navigator's route sentences on UDP: WPL waypoints, the route over
// two RTE sentences, then the active leg from RMB (origin B, destination C) after APB
// (destination B: its origin is the waypoint before it on the route, A).
TEST_F(SensorBridge, ProgrammedTrackFromRouteSentences) {
  start(85, false);
  const std::string datagram =
      nmea::encode_sentence("GPWPL", {"5400.0000", "N", "01000.0000", "E", "A"}) +
      nmea::encode_sentence("GPWPL", {"5401.8000", "N", "01003.0000", "E", "B"}) +
      nmea::encode_sentence("GPWPL", {"5403.6000", "N", "01003.0000", "E", "C"}) +
      nmea::encode_sentence("GPRTE", {"2", "1", "c", "R1", "A", "B"}) +
      nmea::encode_sentence("GPRTE", {"2", "2", "c", "R1", "C"}) +
      nmea::encode_sentence("GPAPB", {"A", "A", "0.10", "R", "N", "V", "V", "", "T", "B", "", "T", "", "T"});
  send_udp(udp_port_, datagram);
  double s = 0, az = 0;
  ASSERT_TRUE(vincenty_inverse(54.0, 10.0, 54.03, 10.05, s, az));
  ASSERT_TRUE(eventually([&] {
    poll();
    return !tracks_.empty();
  })) << bridge_->log();
  EXPECT_EQ(tracks_.back().vessel_id(), "own");
  EXPECT_NEAR(tracks_.back().course_deg(), az, 0.01);  // A is the plane's origin: the geodesic's azimuth
  const auto [bx, by] = oracle_xy(54.03, 10.05);
  EXPECT_NEAR(tracks_.back().x_m(), bx, 0.01);
  EXPECT_NEAR(tracks_.back().y_m(), by, 0.01);
  send_udp(udp_port_, nmea::encode_sentence("GPRMB", {"A", "0.10", "R", "B", "C", "5403.6000", "N", "01003.0000", "E",
                                                      "1.8", "0.0", "10.0", "V"}));
  const auto [cx, cy] = oracle_xy(54.06, 10.05);
  // B to C along a meridian 0.05 deg east of the origin's: in the plane, 0.04 deg west of north.
  const double course_bc = std::fmod(std::atan2(cx - bx, cy - by) * 180 / M_PI + 360, 360);
  ASSERT_TRUE(eventually([&] {
    poll();
    return std::abs(tracks_.back().course_deg() - course_bc) < 0.01;
  })) << bridge_->log();
  EXPECT_NEAR(tracks_.back().x_m(), cx, 0.01);
  EXPECT_NEAR(tracks_.back().y_m(), cy, 0.01);
}

// The AIS encoder (common/nmea, used to write the logs) against gpsd's own decoder: every
// report of the scenario's AIS log decodes in gpsdecode to the values common/nmea reads back.
TEST(SensorBridgeData, EncodedAisDecodesTheSameInGpsdecode) {
  const std::string dir = make_temp_dir("gpsdecode");
  const std::string out = dir + "/decoded.json";
  ASSERT_EQ(std::system(("/usr/bin/gpsdecode < " + kData + "crossing_ais.nmea > " + out).c_str()), 0);
  std::vector<nmea::ais::Position> ours;
  nmea::ais::Assembler assembler;
  for (const auto& l : lines_of(kData + "crossing_ais.nmea")) {
    auto m = nmea::parse_line(l);
    ASSERT_TRUE(m.ok()) << l;
    auto whole = assembler.add(std::get<nmea::Vdm>(m.value()));
    ASSERT_TRUE(whole.ok());
    if (!whole.value()) continue;
    auto r = nmea::ais::decode_payload(whole.value()->payload, whole.value()->fill_bits);
    ASSERT_TRUE(r.ok());
    if (const auto* p = std::get_if<nmea::ais::Position>(&r.value())) ours.push_back(*p);
  }
  std::size_t i = 0, names = 0;
  for (const auto& line : lines_of(out)) {
    std::smatch m;
    auto number = [&](const char* key) {
      EXPECT_TRUE(std::regex_search(line, m, std::regex(std::string("\"") + key + "\":(-?[0-9.]+)"))) << key << line;
      return std::stod(m[1]);
    };
    const int type = static_cast<int>(number("type"));
    if (type == 5 || type == 24) {
      names += line.find("\"shipname\":\"CROSSING ") != std::string::npos;
      continue;
    }
    ASSERT_LT(i, ours.size());
    const auto& p = ours[i++];
    EXPECT_EQ(type, p.type);
    EXPECT_EQ(static_cast<std::uint32_t>(number("mmsi")), p.mmsi);
    EXPECT_NEAR(number("lat"), *p.lat_deg, 1e-6);  // gpsdecode prints 6 decimals
    EXPECT_NEAR(number("lon"), *p.lon_deg, 1e-6);
    EXPECT_NEAR(number("speed"), *p.sog_kn, 1e-9);
    EXPECT_NEAR(number("course"), *p.cog_deg, 1e-9);
    EXPECT_EQ(static_cast<int>(number("heading")), *p.heading_deg);
  }
  EXPECT_EQ(i, ours.size());
  EXPECT_EQ(i, 126u);     // 60 type 1 + 60 type 18 targets, 6 own-ship VDO
  EXPECT_EQ(names, 12u);  // 6 type 5, 6 type 24 (gpsdecode joins parts A and B into one report)
}

// `shipauto nmea check --json` on the scenario's logs and on a log with one problem of each
// kind: counts per type and per reason, the first problem's line.
TEST(SensorBridgeData, NmeaCheckCountsTypesAndReasons) {
  const std::string dir = make_temp_dir("nmea-check");
  auto run = [&](const std::string& file) {
    const std::string out = dir + "/out.json";
    const int rc = std::system((SHIPAUTO_BINARY_DIR "/bin/shipauto nmea check --json " + file + " > " + out).c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 0) << file;
    std::string text = read_file(out);
    text.erase(std::remove_if(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\n'; }), text.end());
    return text;
  };
  const std::string gnss = run(kData + "crossing_gnss.nmea");
  for (const char* t : {"\"GGA\":60", "\"RMC\":60", "\"XDR\":60", "\"PASHR\":60", "\"rejected\":0"}) {
    EXPECT_NE(gnss.find(t), std::string::npos) << t << " in " << gnss;
  }
  const std::string ais = run(kData + "crossing_ais.nmea");
  for (const char* t : {"\"VDM\":144", "\"VDO\":6", "\"1\":66", "\"5\":6", "\"18\":60", "\"24\":12"}) {
    EXPECT_NE(ais.find(t), std::string::npos) << t << " in " << ais;
  }
  std::string bad = nmea::encode_sentence("HEHDT", {"47.3", "T"});
  bad += "$HEHDT,47.3,T*00\r\n";                                                         // line 2: bad checksum
  bad += "$HEHDT,47.3,T\r\n";                                                            // line 3: truncated
  bad += "$GPTXT," + std::string(80, 'A') + "*00\r\n";                                   // line 4: too long
  bad += std::string("\x01\x02\xff\r\n");                                                // line 5: binary noise
  bad += nmea::encode_sentence("HEHDT", {"400.0", "T"});                                 // line 6: out of range
  bad += nmea::encode_sentence("HEROT", {"1.0", "V"});                                   // line 7: not available
  bad += nmea::encode_sentence("GPZDA", {"120000.00", "20", "12", "2026", "00", "00"});  // line 8: unknown
  write_file(dir + "/bad.nmea", bad);
  const std::string r = run(dir + "/bad.nmea");
  for (const char* t :
       {"\"bad_checksum\":{\"count\":1,\"first_line\":2", "\"truncated\":{\"count\":1,\"first_line\":3",
        "\"too_long\":{\"count\":1,\"first_line\":4", "\"binary_noise\":{\"count\":1,\"first_line\":5",
        "\"out_of_range\":{\"count\":1,\"first_line\":6", "\"not_available\":{\"count\":1,\"first_line\":7",
        "\"unknown\":{\"count\":1,\"first_line\":8", "\"decoded\":1"}) {
    EXPECT_NE(r.find(t), std::string::npos) << t << " in " << r;
  }
}

}  // namespace
}  // namespace shipauto::test
