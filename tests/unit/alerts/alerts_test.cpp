// The alert core (services/alerts/core/alerts.hpp): which IEC 61162-1 sentences it sends when,
// with times injected; every sentence checked with a checksum computed here.

#include "services/alerts/core/alerts.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

namespace shipauto::alerts {
namespace {

// The fields of a sentence, after checking its framing and checksum independently.
std::vector<std::string> fields_of(const std::string& s) {
  EXPECT_GE(s.size(), 6u);
  EXPECT_LE(s.size(), 82u) << s;
  EXPECT_EQ(s.substr(s.size() - 2), "\r\n") << s;
  EXPECT_EQ(s[0], '$') << s;
  const auto star = s.find('*');
  EXPECT_NE(star, std::string::npos) << s;
  unsigned x = 0;
  for (std::size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(s[i]);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", x);
  EXPECT_EQ(s.substr(star + 1, 2), hex) << s;
  std::vector<std::string> out;
  std::stringstream body(s.substr(1, star - 1));
  std::string f;
  while (std::getline(body, f, ',')) out.push_back(f);
  if (!s.empty() && s[star - 1] == ',') out.push_back("");
  return out;
}

nmea::Sentence sentence(const std::string& line) {
  auto p = nmea::parse_sentence(line);
  EXPECT_TRUE(p.ok()) << line;
  return p.value();
}

std::string with_checksum(const std::string& body) {
  unsigned x = 0;
  for (char c : body) x ^= static_cast<unsigned char>(c);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", x);
  return "$" + body + "*" + hex + "\r\n";
}

AlertSettings settings(Format f = Format::kAlr) {
  AlertSettings s;
  s.format = f;
  s.repeat_s = 30;
  s.monitor_grace_s = 10;
  return s;
}

constexpr std::int64_t kUtc = (12 * 3600 + 34 * 60 + 56) * 1000LL + 780;  // 12:34:56.78

TEST(Alerts, UtcTimeField) {
  EXPECT_EQ(utc_hhmmss(kUtc), "123456.78");
  EXPECT_EQ(utc_hhmmss(0), "000000.00");
  EXPECT_EQ(utc_hhmmss(86400000LL * 20000 + 5 * 60000 + 9990), "000509.99");
}

TEST(Alerts, FieldTextDropsReservedCharacters) {
  EXPECT_EQ(field_text("a,b*c$d!e\\f^g~h\r\n", 40), "a b c d e f g h");
  EXPECT_EQ(field_text("0123456789", 4), "0123");
  EXPECT_EQ(field_text("\xc3\xa9t\xc3\xa9", 10), "??t??");
}

TEST(Alerts, ARaisedLevelIsSentAtOnceAndRepeatedUntilAcknowledged) {
  AlertManager m(settings(), 0);
  m.set_monitor_alive(true, 0, kUtc);
  EXPECT_TRUE(m.due(0).empty());
  m.set_level(Level::kNormal, "", 1, kUtc);
  EXPECT_TRUE(m.due(1).empty()) << "NORMAL raises nothing";
  m.set_level(Level::kWarning, "IS Code criterion not met", 2, kUtc);
  auto out = m.due(2);
  ASSERT_EQ(out.size(), 1u);
  auto f = fields_of(out[0]);
  ASSERT_EQ(f.size(), 6u) << out[0];
  EXPECT_EQ(f[0], "IIALR");
  EXPECT_EQ(f[1], "123456.78");
  EXPECT_EQ(f[2], "001");
  EXPECT_EQ(f[3], "A") << "threshold exceeded";
  EXPECT_EQ(f[4], "V") << "not acknowledged";
  EXPECT_EQ(f[5], "STABILITY WARNING: IS Code criterion not met");
  // The same level again (every status sample) sends nothing new; a new reason is carried by
  // the next repetition.
  m.set_level(Level::kWarning, "IS Code criterion not met", 3, kUtc);
  EXPECT_TRUE(m.due(3).empty());
  m.set_level(Level::kWarning, "area 0-30 deg below 0.055", 4, kUtc);
  EXPECT_TRUE(m.due(4).empty());
  EXPECT_TRUE(m.due(31.9).empty());
  out = m.due(32);
  ASSERT_EQ(out.size(), 1u) << "repeated after repeat_s";
  EXPECT_EQ(fields_of(out[0])[4], "V");
  EXPECT_EQ(fields_of(out[0])[5], "STABILITY WARNING: area 0-30 deg below 0.055");
  EXPECT_EQ(fields_of(out[0])[1], "123456.78") << "the time of the condition change, not of the repeat";
  EXPECT_EQ(*m.next_due(), 62);

  // ACK with the alarm number: sent once as acknowledged, then never repeated.
  EXPECT_NE(m.on_sentence(sentence(with_checksum("INACK,001")), 40, kUtc + 38000).find("acknowledged"),
            std::string::npos);
  out = m.due(40);
  ASSERT_EQ(out.size(), 1u);
  f = fields_of(out[0]);
  EXPECT_EQ(f[3], "A");
  EXPECT_EQ(f[4], "A");
  EXPECT_FALSE(m.next_due().has_value());
  EXPECT_TRUE(m.due(1000).empty());
  EXPECT_EQ(m.counters().acks, 1u);
}

TEST(Alerts, ARiseInPriorityNeedsANewAcknowledgementAFallDoesNot) {
  AlertManager m(settings(), 0);
  m.set_monitor_alive(true, 0, kUtc);
  m.set_level(Level::kCaution, "stale input", 1, kUtc);
  (void)m.due(1);
  (void)m.on_sentence(sentence(with_checksum("INACK,001")), 2, kUtc);
  (void)m.due(2);
  m.set_level(Level::kAlarm, "GM <= 0", 3, kUtc);
  auto out = m.due(3);
  ASSERT_EQ(out.size(), 1u);
  auto f = fields_of(out[0]);
  EXPECT_EQ(f[4], "V");
  EXPECT_EQ(f[5], "STABILITY ALARM: GM <= 0");
  EXPECT_EQ(*m.next_due(), 33);
  (void)m.on_sentence(sentence(with_checksum("INACK,001")), 4, kUtc);
  (void)m.due(4);
  m.set_level(Level::kCaution, "stale input", 5, kUtc);
  out = m.due(5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[4], "A") << "a fall keeps the acknowledgement";
  EXPECT_FALSE(m.next_due().has_value());
  // Back to NORMAL: one "not exceeded" sentence.
  m.set_level(Level::kNormal, "", 6, kUtc);
  out = m.due(6);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[3], "V");
  EXPECT_TRUE(m.due(100).empty());
}

TEST(Alerts, AckForAnotherOrAnInactiveAlarmIsCountedAndIgnored) {
  AlertManager m(settings(), 0);
  m.set_monitor_alive(true, 0, kUtc);
  EXPECT_NE(m.on_sentence(sentence(with_checksum("INACK,001")), 1, kUtc).find("ignored"), std::string::npos);
  m.set_level(Level::kCaution, "x", 1, kUtc);
  (void)m.due(1);
  (void)m.on_sentence(sentence(with_checksum("INACK,007")), 2, kUtc);
  (void)m.on_sentence(sentence(with_checksum("INACK,")), 2, kUtc);
  (void)m.on_sentence(sentence(with_checksum("INACK,abc")), 2, kUtc);
  EXPECT_EQ(m.counters().acks_unknown, 4u);
  EXPECT_EQ(m.counters().acks, 0u);
  (void)m.on_sentence(sentence(with_checksum("GPRMC,,V,,,,,,,,,,N")), 2, kUtc);
  EXPECT_EQ(m.counters().inputs_ignored, 1u);
  EXPECT_EQ(*m.next_due(), 31) << "still repeating";
}

TEST(Alerts, TheMonitorLostThroughLivelinessOrNeverSeen) {
  AlertManager m(settings(), 100);
  m.tick(109.9, kUtc);
  EXPECT_TRUE(m.due(109.9).empty());
  m.tick(110, kUtc);
  auto out = m.due(110);
  ASSERT_EQ(out.size(), 1u);
  auto f = fields_of(out[0]);
  EXPECT_EQ(f[2], "002");
  EXPECT_EQ(f[3], "A");
  EXPECT_NE(f[5].find("none since start"), std::string::npos) << f[5];
  m.set_monitor_alive(true, 111, kUtc);
  out = m.due(111);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[3], "V") << "rectified";
  m.set_monitor_alive(false, 120, kUtc);
  out = m.due(120);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[2], "002");
  EXPECT_EQ(fields_of(out[0])[3], "A");
  EXPECT_NE(fields_of(out[0])[5].find("LOST"), std::string::npos);
}

TEST(Alerts, AlfFormAndAcnAcknowledgement) {
  AlertManager m(settings(Format::kBoth), 0);
  m.set_monitor_alive(true, 0, kUtc);
  m.set_level(Level::kAlarm, "GM <= 0", 1, kUtc);
  auto out = m.due(1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(fields_of(out[0])[0], "IIALR");
  auto f = fields_of(out[1]);
  ASSERT_EQ(f.size(), 14u) << out[1];
  EXPECT_EQ(f[0], "IIALF");
  EXPECT_EQ(f[1], "1");
  EXPECT_EQ(f[2], "1");
  EXPECT_EQ(f[3], "0");  // sequential message identifier
  EXPECT_EQ(f[4], "123456.78");
  EXPECT_EQ(f[5], "B");
  EXPECT_EQ(f[6], "A");  // priority: alarm
  EXPECT_EQ(f[7], "V");  // active, unacknowledged
  EXPECT_EQ(f[8], "SHA");
  EXPECT_EQ(f[9], "3001");
  EXPECT_EQ(f[10], "1");
  EXPECT_EQ(f[11], "1");  // revision
  EXPECT_EQ(f[12], "0");
  EXPECT_EQ(f[13], "STAB ALARM");
  // ACN for another manufacturer's alert: not ours.
  (void)m.on_sentence(sentence(with_checksum("INACN,123500.00,XYZ,3001,1,A,C")), 2, kUtc);
  EXPECT_EQ(m.counters().acks, 0u);
  // Q: repeat now.
  (void)m.on_sentence(sentence(with_checksum("INACN,123500.00,SHA,3001,1,Q,C")), 3, kUtc);
  EXPECT_EQ(m.due(3).size(), 2u);
  EXPECT_NE(m.on_sentence(sentence(with_checksum("INACN,123500.00,SHA,3001,1,A,C")), 4, kUtc).find("acknowledged"),
            std::string::npos);
  out = m.due(4);
  ASSERT_EQ(out.size(), 2u);
  f = fields_of(out[1]);
  EXPECT_EQ(f[7], "A");
  EXPECT_EQ(f[11], "2") << "revision counted up on the change";
  EXPECT_EQ(f[3], "2") << "the sequential identifier runs on";
  EXPECT_FALSE(m.next_due().has_value());
}

TEST(Alerts, AboveCautionTheReasonThatRaisedTheLevelLeads) {
  AlertManager m(settings(), 0);
  m.set_monitor_alive(true, 0, kUtc);
  m.set_level(Level::kAlarm,
              "stale input: WaveEstimate (never received); no wave estimate yet: assessed in calm water; negative "
              "initial stability: GM0 -0.28 m",
              1, kUtc);
  EXPECT_EQ(fields_of(m.due(1).at(0))[5], "STABILITY ALARM: negative initial stability: GM0 -");
  m.set_level(Level::kCaution, "stale input: WaveEstimate (never received); normal", 2, kUtc);
  EXPECT_EQ(fields_of(m.due(2).at(0))[5], "STABILITY CAUTION: stale input: WaveEstimate (neve");
}

TEST(Alerts, ALongReasonStillMakesAValidSentence) {
  AlertManager m(settings(Format::kBoth), 0);
  m.set_monitor_alive(true, 0, kUtc);
  m.set_level(Level::kCaution, std::string(500, 'x') + ",*$!\\", 1, kUtc);
  for (const auto& s : m.due(1)) (void)fields_of(s);
}

}  // namespace
}  // namespace shipauto::alerts
