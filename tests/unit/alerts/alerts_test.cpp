// The alert core (services/alerts/core/alerts.hpp): which IEC 61162-1 sentences it sends when,
// with times injected; every sentence checked with a checksum computed here.

#include "services/alerts/core/alerts.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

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
  s.alc_period_s = 30;
  s.heartbeat_s = 60;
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

// --- The bridge alert management sentences beside ALF: HBT, ALC, ARC (core/bam.hpp). ---

TEST(Bam, HeartbeatCarriesItsIntervalAndASequenceThatWrapsAfterNine) {
  AlertSettings st = settings(Format::kAlr);  // no ALC in the ALR form: only the HBT
  st.heartbeat_s = 60;
  AlertManager m(st, 100);
  for (int i = 0; i < 23; ++i) {
    const double t = 100 + 60.0 * i;
    if (i > 0) {
      EXPECT_TRUE(m.periodic(t - 0.1).empty()) << "before the period is over, i=" << i;
    }
    const auto out = m.periodic(t);
    ASSERT_EQ(out.size(), 1u) << "i=" << i;
    const auto f = fields_of(out[0]);
    ASSERT_EQ(f.size(), 4u) << out[0];
    EXPECT_EQ(f[0], "IIHBT");
    EXPECT_EQ(f[1], "60") << "the configured interval";
    EXPECT_EQ(f[2], "A") << "normal while running";
    EXPECT_EQ(f[3], std::to_string(i % 10)) << "i=" << i;
  }
  EXPECT_EQ(m.counters().sentences_sent, 23u);
}

TEST(Bam, ALateHeartbeatKeepsThePeriodAndAStallCausesNoBurst) {
  AlertSettings st = settings(Format::kAlr);
  st.heartbeat_s = 60;
  AlertManager m(st, 0);
  EXPECT_EQ(m.periodic(0.1).size(), 1u);
  EXPECT_TRUE(m.periodic(59.9).empty());
  EXPECT_EQ(m.periodic(60).size(), 1u) << "due 60 s after the first was due, not after it was sent";
  // Stalled for five periods: one HBT, then the next a full period later.
  EXPECT_EQ(m.periodic(400).size(), 1u);
  EXPECT_TRUE(m.periodic(400).empty());
  EXPECT_TRUE(m.periodic(459.9).empty());
  const auto out = m.periodic(460);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[3], "3");
}

TEST(Bam, NoHeartbeatWhenItsPeriodIsZero) {
  AlertSettings st = settings(Format::kAlr);
  st.heartbeat_s = 0;
  AlertManager m(st, 0);
  for (double t = 0; t < 1000; t += 7) EXPECT_TRUE(m.periodic(t).empty());
}

TEST(Bam, HeartbeatSentenceFields) {
  EXPECT_EQ(hbt_sentence("II", 0.5, false, 12), with_checksum("IIHBT,0.5,V,2"));
  EXPECT_EQ(hbt_sentence("SA", 999, true, 9), with_checksum("SAHBT,999,A,9"));
  EXPECT_EQ(decimal_field(1.25), "1.25");
  EXPECT_EQ(decimal_field(30), "30");
}

// The ALC fields after the checksum check: total, number, sequence, count, then entries.
struct AlcPart {
  int total = 0, number = 0, sequence = 0, count = 0;
  std::vector<AlcEntry> entries;
};
AlcPart alc_part(const std::string& s) {
  const auto f = fields_of(s);
  AlcPart p;
  EXPECT_GE(f.size(), 5u) << s;
  if (f.size() < 5) return p;
  EXPECT_EQ(f[0], "IIALC") << s;
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(f[static_cast<std::size_t>(i)].size(), 2u) << "two digits: " << s;
  p.total = std::stoi(f[1]);
  p.number = std::stoi(f[2]);
  p.sequence = std::stoi(f[3]);
  p.count = std::stoi(f[4]);
  EXPECT_EQ(f.size(), 5u + 4u * static_cast<std::size_t>(p.count)) << "whole entries only: " << s;
  for (std::size_t i = 5; i + 3 < f.size(); i += 4)
    p.entries.push_back({f[i], std::stoi(f[i + 1]), std::stoi(f[i + 2]), std::stoi(f[i + 3])});
  return p;
}

TEST(Bam, AnAlertListIsSplitIntoSentencesOfAtMost82CharactersNeverWithinAnEntry) {
  for (int n : {1, 2, 3, 4, 5, 7, 11, 40, 150}) {
    std::vector<AlcEntry> in;
    for (int i = 0; i < n; ++i)  // identifiers and revisions of different widths
      in.push_back({i % 3 == 0 ? "" : "SHA", i % 2 ? 3001 + i : 9000000 + i, 1 + i % 7 * 1000, 1 + i % 99});
    const auto out = alc_sentences("II", 42, in);
    std::vector<AlcEntry> back;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const AlcPart p = alc_part(out[k]);
      EXPECT_EQ(p.total, static_cast<int>(out.size())) << out[k];
      EXPECT_EQ(p.number, static_cast<int>(k + 1)) << out[k];
      EXPECT_EQ(p.sequence, 42) << "one message identifier for all its sentences";
      EXPECT_GE(p.count, 1) << out[k];
      back.insert(back.end(), p.entries.begin(), p.entries.end());
      // Full: the next entry would not have fitted (82 characters counted here).
      if (k + 1 < out.size()) {
        const AlcEntry& next = in[back.size()];
        const std::size_t grown = out[k].size() + 4 + next.manufacturer.size() + std::to_string(next.alert_id).size() +
                                  std::to_string(next.instance).size() + std::to_string(next.revision).size() +
                                  (std::to_string(p.count + 1).size() - std::to_string(p.count).size());
        EXPECT_GT(grown, 82u) << "sentence " << k + 1 << " of " << n << " entries could hold one more";
      }
    }
    ASSERT_EQ(back.size(), in.size()) << n;
    for (std::size_t i = 0; i < in.size(); ++i) {
      EXPECT_EQ(back[i].manufacturer, in[i].manufacturer);
      EXPECT_EQ(back[i].alert_id, in[i].alert_id);
      EXPECT_EQ(back[i].instance, in[i].instance);
      EXPECT_EQ(back[i].revision, in[i].revision);
    }
    if (n == 40) std::cout << "ALC of 40 entries: " << out.size() << " sentences\n";
  }
  // Entries of our alerts' width (",SHA,3001,1,99", 14 characters) after the 22 of the rest:
  // four fit in 82 characters (78), five do not (92).
  const AlcEntry ours{"SHA", 3001, 1, 99};
  EXPECT_EQ(alc_sentences("II", 0, std::vector<AlcEntry>(4, ours)).size(), 1u);
  EXPECT_EQ(alc_sentences("II", 0, std::vector<AlcEntry>(4, ours)).at(0).size(), 78u);
  EXPECT_EQ(alc_sentences("II", 0, std::vector<AlcEntry>(5, ours)).size(), 2u);
}

TEST(Bam, AnAlertListOfMoreThan99SentencesIsRefused) {
  const AlcEntry ours{"SHA", 3001, 1, 99};  // four to a sentence
  EXPECT_THROW((void)alc_sentences("II", 0, std::vector<AlcEntry>(99 * 4 + 1, ours)), std::invalid_argument);
  EXPECT_EQ(alc_sentences("II", 0, std::vector<AlcEntry>(99 * 4, ours)).size(), 99u);
}

TEST(Bam, TheCyclicListIsEmptyWithoutActiveAlertsAndListsActiveOnes) {
  AlertSettings st = settings(Format::kAlf);
  st.heartbeat_s = 0;
  st.alc_period_s = 30;
  AlertManager m(st, 0);
  m.set_monitor_alive(true, 0, kUtc);
  auto out = m.periodic(0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], with_checksum("IIALC,01,01,00,0")) << "empty list: 0 entries";
  EXPECT_TRUE(m.periodic(29.9).empty());

  m.set_level(Level::kWarning, "x", 10, kUtc);
  (void)m.due(10);
  out = m.periodic(30);
  ASSERT_EQ(out.size(), 1u);
  AlcPart p = alc_part(out[0]);
  EXPECT_EQ(p.sequence, 1);
  ASSERT_EQ(p.count, 1);
  EXPECT_EQ(p.entries[0].manufacturer, "SHA");
  EXPECT_EQ(p.entries[0].alert_id, 3001);
  EXPECT_EQ(p.entries[0].instance, 1);
  EXPECT_EQ(p.entries[0].revision, 1);

  // Acknowledged: still listed, at its new revision; the monitor lost beside it.
  (void)m.on_sentence(sentence(with_checksum("INACN,,SHA,3001,1,A,C")), 40, kUtc);
  m.set_monitor_alive(false, 41, kUtc);
  (void)m.due(41);
  p = alc_part(m.periodic(60).at(0));
  ASSERT_EQ(p.count, 2);
  EXPECT_EQ(p.entries[0].alert_id, 3001);
  EXPECT_EQ(p.entries[0].revision, 2);
  EXPECT_EQ(p.entries[1].alert_id, 3002);
  EXPECT_EQ(p.entries[1].revision, 1);

  // Rectified: gone from the list.
  m.set_level(Level::kNormal, "", 70, kUtc);
  m.set_monitor_alive(true, 70, kUtc);
  (void)m.due(70);
  EXPECT_EQ(alc_part(m.periodic(90).at(0)).count, 0);
  // The message identifier runs 00..99 and wraps.
  int last = 0;
  for (int i = 4; i <= 120; ++i) {
    last = alc_part(m.periodic(30.0 * i).at(0)).sequence;
    EXPECT_EQ(last, i % 100);
  }
  EXPECT_EQ(last, 20);
}

TEST(Bam, NoCyclicListInTheAlrForm) {
  AlertSettings st = settings(Format::kAlr);
  st.heartbeat_s = 0;
  AlertManager m(st, 0);
  m.set_level(Level::kAlarm, "x", 0, kUtc);
  (void)m.due(0);
  for (double t = 0; t < 200; t += 5) EXPECT_TRUE(m.periodic(t).empty());
}

TEST(Bam, TheAlfIsSentOnChangesAndOnRequestNotRepeated) {
  for (Format f : {Format::kAlf, Format::kBoth}) {
    AlertManager m(settings(f), 0);
    m.set_monitor_alive(true, 0, kUtc);
    m.set_level(Level::kCaution, "x", 1, kUtc);
    auto out = m.due(1);
    ASSERT_EQ(out.size(), f == Format::kAlf ? 1u : 2u);
    EXPECT_EQ(fields_of(out.back())[0], "IIALF");
    // repeat_s later: the ALR again (both), no ALF.
    out = m.due(31);
    if (f == Format::kAlf) {
      EXPECT_TRUE(out.empty());
      EXPECT_FALSE(m.next_due().has_value());
    } else {
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(fields_of(out[0])[0], "IIALR");
    }
    // Q: the ALF once more, same revision (no change), the sequence identifier on.
    (void)m.on_sentence(sentence(with_checksum("INACN,,SHA,3001,1,Q,C")), 40, kUtc);
    out = m.due(40);
    ASSERT_FALSE(out.empty());
    const auto alf = fields_of(out.back());
    EXPECT_EQ(alf[0], "IIALF");
    EXPECT_EQ(alf[3], "1");
    EXPECT_EQ(alf[7], "V");
    EXPECT_EQ(alf[11], "1");
    EXPECT_EQ(m.counters().repeats, 1u);
    EXPECT_TRUE(m.due(45).empty());
  }
}

TEST(Bam, RefusedAlertCommandsAreAnsweredWithArc) {
  AlertManager m(settings(Format::kAlf), 0);
  m.set_monitor_alive(true, 0, kUtc);
  // A for an alert that is not active.
  EXPECT_NE(m.on_sentence(sentence(with_checksum("INACN,,SHA,3001,1,A,C")), 1, kUtc).find("refused"),
            std::string::npos);
  auto out = m.due(1);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], with_checksum("IIARC,123456.78,SHA,3001,1,A"));
  // Q for an inactive alert: nothing to repeat.
  (void)m.on_sentence(sentence(with_checksum("INACN,,,3002,,Q,C")), 2, kUtc + 1000);
  EXPECT_EQ(m.due(2), std::vector<std::string>{with_checksum("IIARC,123457.78,SHA,3002,1,Q")});

  m.set_level(Level::kWarning, "x", 3, kUtc);
  (void)m.due(3);
  // S and O: not supported, whatever the state.
  (void)m.on_sentence(sentence(with_checksum("INACN,123500.00,SHA,3001,1,S,C")), 4, kUtc + 2000);
  (void)m.on_sentence(sentence(with_checksum("INACN,123500.00,SHA,3001,1,O,C")), 4, kUtc + 2000);
  out = m.due(4);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(fields_of(out[0]), (std::vector<std::string>{"IIARC", "123458.78", "SHA", "3001", "1", "S"}));
  EXPECT_EQ(fields_of(out[1])[5], "O");
  EXPECT_FALSE(m.stability().acknowledged) << "silence acknowledges nothing";
  // A while active-unacknowledged: done, no ARC; a second A: refused.
  (void)m.on_sentence(sentence(with_checksum("INACN,,SHA,3001,1,A,C")), 5, kUtc);
  out = m.due(5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[0], "IIALF");
  (void)m.on_sentence(sentence(with_checksum("INACN,,SHA,3001,1,A,C")), 6, kUtc);
  out = m.due(6);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(fields_of(out[0])[0], "IIARC");
  EXPECT_EQ(fields_of(out[0])[5], "A");
  EXPECT_EQ(m.counters().refused, 5u);
  EXPECT_EQ(m.counters().acks, 1u);

  // Not ours (another manufacturer, an unknown identifier or instance), or an unknown
  // command: no ARC, counted.
  for (const char* body : {"INACN,,XYZ,3001,1,S,C", "INACN,,SHA,4711,1,S,C", "INACN,,SHA,3001,2,S,C",
                           "INACN,,SHA,3001,1,X,C", "INACN,,SHA,3001"}) {
    (void)m.on_sentence(sentence(with_checksum(body)), 7, kUtc);
    EXPECT_TRUE(m.due(7).empty()) << body;
  }
  EXPECT_EQ(m.counters().acks_unknown, 5u);
  EXPECT_EQ(m.counters().refused, 5u);
}

TEST(Alerts, ALongReasonStillMakesAValidSentence) {
  AlertManager m(settings(Format::kBoth), 0);
  m.set_monitor_alive(true, 0, kUtc);
  m.set_level(Level::kCaution, std::string(500, 'x') + ",*$!\\", 1, kUtc);
  for (const auto& s : m.due(1)) (void)fields_of(s);
}

}  // namespace
}  // namespace shipauto::alerts
