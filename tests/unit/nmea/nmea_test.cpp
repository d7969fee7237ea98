#include <gtest/gtest.h>

#include <sstream>

#include "common/nmea/ais.hpp"
#include "common/nmea/check.hpp"
#include "common/nmea/messages.hpp"
#include "common/nmea/sentence.hpp"

namespace shipauto::nmea {
namespace {

template <typename T>
T must(const Parsed<Message>& m) {
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.problem().detail);
  if (!m.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(m.value()));
  return std::get<T>(m.value());
}

Reason reason_of(std::string_view line) {
  auto m = parse_line(line);
  EXPECT_FALSE(m.ok()) << line;
  return m.ok() ? Reason::kUnknown : m.problem().reason;
}

// Published examples (NMEA 0183 references) with their checksums.
TEST(NmeaFraming, KnownChecksumsAndLineEnds) {
  const char* gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
  for (std::string line : {std::string(gga), std::string(gga) + "\r\n", std::string(gga) + "\n"}) {
    auto s = parse_sentence(line);
    ASSERT_TRUE(s.ok()) << s.problem().detail;
    EXPECT_EQ(s.value().talker, "GP");
    EXPECT_EQ(s.value().formatter, "GGA");
    EXPECT_EQ(s.value().fields.size(), 14u);
    EXPECT_EQ(s.value().fields[1], "4807.038");
    EXPECT_EQ(s.value().fields[13], "");
  }
  EXPECT_EQ(checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"), 0x6A);
  auto p = parse_sentence("$PASHR,085335.000,224.19,T,-01.26,+00.83,+00.00,0.101,0.113,0.267,1,0*06");
  ASSERT_TRUE(p.ok()) << p.problem().detail;
  EXPECT_EQ(p.value().talker, "P");
  EXPECT_EQ(p.value().type(), "PASHR");
}

TEST(NmeaFraming, RejectsWithReasons) {
  EXPECT_EQ(reason_of("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48"), Reason::kBadChecksum);
  EXPECT_EQ(reason_of("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4"), Reason::kTruncated);
  EXPECT_EQ(reason_of("$GPGGA,123519,4807.038,N,01131.0"), Reason::kTruncated);
  EXPECT_EQ(reason_of("$GPGGA,123519,4807.038,N,01131.0$GPHDT,274.07,T*03"), Reason::kTruncated);
  EXPECT_EQ(reason_of(std::string("$GPHDT,27\x01"
                                  "4.07,T*03")),
            Reason::kBinaryNoise);
  EXPECT_EQ(reason_of("\xff\xfe\x80garbage"), Reason::kBinaryNoise);
  EXPECT_EQ(reason_of("GPHDT,274.07,T*03"), Reason::kBinaryNoise);
  // 83 characters with CR LF: one over IEC 61162-1's limit.
  std::string body = "GPTXT," + std::string(71, 'A');
  char cs[4];
  std::snprintf(cs, sizeof cs, "%02X", checksum(body));
  const std::string long_line = "$" + body + "*" + cs;
  ASSERT_EQ(long_line.size() + 2, 83u);
  EXPECT_EQ(reason_of(long_line), Reason::kTooLong);
  body.pop_back();
  std::snprintf(cs, sizeof cs, "%02X", checksum(body));
  EXPECT_EQ(reason_of("$" + body + "*" + cs), Reason::kUnknown);  // 82: framed, TXT not decoded
  EXPECT_EQ(reason_of("$GPZDA,201530.00,04,07,2002,00,00*60"), Reason::kUnknown);
}

TEST(NmeaFraming, EncodeRoundTripsAndRefusesReservedCharacters) {
  const std::string s = encode_sentence("HEHDT", {"274.07", "T"});
  EXPECT_EQ(s, "$HEHDT,274.07,T*19\r\n");
  auto m = must<Hdt>(parse_line(s));
  EXPECT_DOUBLE_EQ(m.heading_deg, 274.07);
  EXPECT_THROW(encode_sentence("HEHDT", {"27*4", "T"}), std::invalid_argument);
  EXPECT_THROW(encode_sentence("GPTXT", {std::string(80, 'A')}), std::invalid_argument);
}

TEST(NmeaTagBlock, ParsesAndVerifiesChecksum) {
  const std::string tb = encode_tag_block({{'s', "GP0001"}, {'c', "1700000000"}, {'n', "12"}});
  auto s = parse_sentence(tb + "$HEHDT,274.07,T*19");
  ASSERT_TRUE(s.ok()) << s.problem().detail;
  ASSERT_TRUE(s.value().tag_block.has_value());
  EXPECT_EQ(*s.value().tag_block->source, "GP0001");
  EXPECT_EQ(*s.value().tag_block->unix_time_s, 1700000000);
  EXPECT_EQ(*s.value().tag_block->line_count, 12);
  std::string broken = tb;
  broken[3] = 'Q';  // "s:GQ0001": checksum no longer matches
  EXPECT_EQ(reason_of(broken + "$HEHDT,274.07,T*19"), Reason::kBadTagBlock);
  EXPECT_EQ(reason_of("\\s:GP0001*00$HEHDT,274.07,T*19"), Reason::kBadTagBlock);  // no closing backslash
  // The tag-block example of the AIVDM/AIVDO protocol notes (E. S. Raymond).
  auto pub = parse_sentence(
      "\\g:1-2-73874,n:157036,s:r003669945,c:1241544035*4A\\!AIVDM,1,1,,B,15N4cJ`005Jrek0H@9n`DW5608EP,0*13");
  ASSERT_TRUE(pub.ok()) << pub.problem().detail;
  EXPECT_EQ(*pub.value().tag_block->unix_time_s, 1241544035);
  EXPECT_EQ(*pub.value().tag_block->source, "r003669945");
  EXPECT_EQ(*pub.value().tag_block->group, "1-2-73874");
  EXPECT_EQ(pub.value().type(), "VDM");
}

TEST(NmeaDatagram, Iec61162_450AndPlain) {
  const std::string tb = encode_tag_block({{'s', "HE0001"}});
  std::string d =
      std::string(kUdPbCHeader) + tb + "$HEHDT,274.07,T*19\r\n" + tb + encode_sentence("HEROT", {"-3.2", "A"});
  auto dg = split_datagram(d);
  EXPECT_TRUE(dg.iec_61162_450);
  ASSERT_EQ(dg.lines.size(), 2u);
  auto rot = must<Rot>(parse_line(dg.lines[1]));
  EXPECT_DOUBLE_EQ(rot.rate_dpm, -3.2);
  auto plain = split_datagram("$HEHDT,274.07,T*19\n\n$HEHDT,274.07,T*19");
  EXPECT_FALSE(plain.iec_61162_450);
  EXPECT_EQ(plain.lines.size(), 2u);
}

TEST(NmeaMessages, PositionSentences) {
  auto gga = must<Gga>(parse_line("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"));
  EXPECT_NEAR(gga.lat_deg, 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(gga.lon_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_EQ(gga.quality, 1);
  EXPECT_DOUBLE_EQ(gga.utc_s, 12 * 3600 + 35 * 60 + 19);
  auto rmc = must<Rmc>(parse_line("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A"));
  EXPECT_DOUBLE_EQ(rmc.sog_kn, 22.4);
  EXPECT_DOUBLE_EQ(*rmc.cog_deg, 84.4);
  EXPECT_EQ(*rmc.date_ddmmyy, 230394);
  auto south = must<Rmc>(parse_line(encode_sentence(
      "GPRMC", {"000000.00", "A", "3352.128", "S", "15112.558", "W", "0.0", "", "010125", "", "", "A"})));
  EXPECT_NEAR(south.lat_deg, -(33 + 52.128 / 60), 1e-12);
  EXPECT_NEAR(south.lon_deg, -(151 + 12.558 / 60), 1e-12);
  EXPECT_FALSE(south.cog_deg.has_value());
  auto vtg =
      must<Vtg>(parse_line(encode_sentence("GPVTG", {"054.7", "T", "034.4", "M", "005.5", "N", "010.2", "K", "A"})));
  EXPECT_DOUBLE_EQ(*vtg.cog_true_deg, 54.7);
  EXPECT_DOUBLE_EQ(vtg.sog_kn, 5.5);
}

TEST(NmeaMessages, NotAvailableAndOutOfRange) {
  EXPECT_EQ(reason_of(encode_sentence("GPRMC", {"123519", "V", "", "", "", "", "", "", "230394", "", ""})),
            Reason::kNotAvailable);
  EXPECT_EQ(reason_of(encode_sentence("GPGGA", {"123519", "", "", "", "", "0", "00", "", "", "M", "", "M", "", ""})),
            Reason::kNotAvailable);
  EXPECT_EQ(reason_of(encode_sentence("GPGGA", {"123519", "9107.038", "N", "01131.000", "E", "1", "08", "0.9", "545.4",
                                                "M", "", "M", "", ""})),
            Reason::kOutOfRange);
  EXPECT_EQ(reason_of(encode_sentence("GPGGA", {"123519", "4867.038", "N", "01131.000", "E", "1", "08", "0.9", "545.4",
                                                "M", "", "M", "", ""})),
            Reason::kOutOfRange);  // 67 minutes
  EXPECT_EQ(reason_of(encode_sentence("GPGGA", {"123519", "4807.038", "X", "01131.000", "E", "1", "08", "0.9", "545.4",
                                                "M", "", "M", "", ""})),
            Reason::kBadField);
  EXPECT_EQ(reason_of(encode_sentence("GPGGA", {"253519", "4807.038", "N", "01131.000", "E", "1", "08", "0.9", "545.4",
                                                "M", "", "M", "", ""})),
            Reason::kOutOfRange);  // hour 25
  EXPECT_EQ(reason_of("$GPHDT,374.07,T*02"), Reason::kOutOfRange);
  EXPECT_EQ(reason_of(encode_sentence("HEHDT", {"", "T"})), Reason::kNotAvailable);
  EXPECT_EQ(reason_of(encode_sentence("HEHDT", {"abc", "T"})), Reason::kBadField);
  EXPECT_EQ(reason_of(encode_sentence("HEHDT", {"12.0"})), Reason::kTruncated);
  EXPECT_EQ(reason_of(encode_sentence("HEROT", {"3.5", "V"})), Reason::kNotAvailable);
  EXPECT_EQ(reason_of(encode_sentence("HETHS", {"12.5", "V"})), Reason::kNotAvailable);
  EXPECT_EQ(reason_of(encode_sentence("GPRMC",
                                      {"123519", "A", "4807.038", "N", "01131.000", "E", "-2", "", "230394", "", ""})),
            Reason::kOutOfRange);  // negative speed
}

TEST(NmeaMessages, HeadingRateAttitude) {
  auto ths = must<Ths>(parse_line(encode_sentence("HETHS", {"123.4", "A"})));
  EXPECT_DOUBLE_EQ(ths.heading_deg, 123.4);
  auto rot = must<Rot>(parse_line(encode_sentence("HEROT", {"-12.5", "A"})));
  EXPECT_DOUBLE_EQ(rot.rate_dpm, -12.5);
  auto xdr = must<Xdr>(parse_line(encode_sentence("IIXDR", {"A", "-2.5", "D", "PITCH", "A", "7.3", "D", "ROLL"})));
  EXPECT_DOUBLE_EQ(*xdr.roll_deg, 7.3);
  EXPECT_DOUBLE_EQ(*xdr.pitch_deg, -2.5);
  auto xdr2 = must<Xdr>(parse_line(encode_sentence("HCXDR", {"A", "1.0", "D", "PTCH", "C", "21.5", "C", "TEMP"})));
  EXPECT_DOUBLE_EQ(*xdr2.pitch_deg, 1.0);
  EXPECT_FALSE(xdr2.roll_deg.has_value());
  EXPECT_EQ(xdr2.measurements.size(), 2u);
  EXPECT_EQ(reason_of(encode_sentence("IIXDR", {"A", "7.3", "R", "ROLL"})), Reason::kBadField);  // radians? not per std
  EXPECT_EQ(reason_of(encode_sentence("IIXDR", {"A", "197.3", "D", "ROLL"})), Reason::kOutOfRange);
  EXPECT_EQ(reason_of(encode_sentence("IIXDR", {"A", "7.3", "D"})), Reason::kTruncated);
  auto pashr = must<Pashr>(parse_line("$PASHR,085335.000,224.19,T,-01.26,+00.83,+00.00,0.101,0.113,0.267,1,0*06"));
  EXPECT_DOUBLE_EQ(pashr.roll_deg, -1.26);
  EXPECT_DOUBLE_EQ(pashr.pitch_deg, 0.83);
  EXPECT_DOUBLE_EQ(*pashr.heading_deg, 224.19);
}

TEST(NmeaMessages, RouteSentences) {
  auto rmb = must<Rmb>(parse_line(encode_sentence(
      "GPRMB", {"A", "0.66", "L", "003", "004", "4917.24", "N", "12309.57", "W", "001.3", "052.5", "000.5", "V"})));
  EXPECT_DOUBLE_EQ(rmb.xte_nm, 0.66);
  EXPECT_EQ(rmb.steer, 'L');
  EXPECT_EQ(rmb.destination_id, "004");
  EXPECT_NEAR(rmb.dest_lon_deg, -(123 + 9.57 / 60), 1e-12);
  EXPECT_FALSE(rmb.arrived);
  auto apb = must<Apb>(parse_line(
      encode_sentence("GPAPB", {"A", "A", "0.10", "R", "N", "V", "V", "011", "M", "DEST", "011", "M", "011", "M"})));
  EXPECT_DOUBLE_EQ(apb.xte_nm, 0.10);
  EXPECT_EQ(apb.destination_id, "DEST");
  EXPECT_FALSE(apb.bearing_origin_true);
  auto rte =
      must<Rte>(parse_line(encode_sentence("GPRTE", {"2", "1", "c", "0", "PBRCPK", "PBRTO", "PTELGR", "PPLAND"})));
  EXPECT_EQ(rte.total, 2);
  EXPECT_EQ(rte.waypoints.size(), 4u);
  auto wpl = must<Wpl>(parse_line(encode_sentence("GPWPL", {"4917.16", "N", "12310.64", "W", "003"})));
  EXPECT_NEAR(wpl.lat_deg, 49 + 17.16 / 60, 1e-12);
  EXPECT_EQ(wpl.id, "003");
  EXPECT_EQ(reason_of(encode_sentence("GPRTE", {"1", "2", "c", "0", "A"})), Reason::kOutOfRange);
}

// The worked example of the AIVDM/AIVDO protocol notes (E. S. Raymond, as used by gpsd's tests):
// type 1, MMSI 477553000, moored, at 47.58283 N 122.34583 W, course 51.0, heading 181.
TEST(NmeaAis, DecodesPublishedExample) {
  auto m = parse_line("!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C");
  auto vdm = must<Vdm>(m);
  EXPECT_EQ(vdm.channel, 'B');
  auto r = ais::decode_payload(vdm.payload, vdm.fill_bits);
  ASSERT_TRUE(r.ok()) << r.problem().detail;
  const auto& p = std::get<ais::Position>(r.value());
  EXPECT_EQ(p.type, 1);
  EXPECT_EQ(p.mmsi, 477553000u);
  EXPECT_EQ(p.nav_status, 5);
  EXPECT_NEAR(*p.lat_deg, 47.582833, 1e-5);
  EXPECT_NEAR(*p.lon_deg, -122.345832, 1e-5);
  EXPECT_DOUBLE_EQ(*p.cog_deg, 51.0);
  EXPECT_EQ(*p.heading_deg, 181);
  EXPECT_DOUBLE_EQ(*p.sog_kn, 0.0);
}

TEST(NmeaAis, EncodeDecodeRoundTripAndNotAvailable) {
  for (int type : {1, 18, 19}) {
    ais::Position p;
    p.type = type;
    p.mmsi = 244123456;
    p.lat_deg = 53.123456;
    p.lon_deg = -4.654321;
    p.sog_kn = 12.3;
    p.cog_deg = 271.4;
    p.heading_deg = 270;
    if (type == 19) p.name = "CROSSING B";
    auto lines = ais::encode_position_report(p);
    ASSERT_EQ(lines.size(), 1u);
    auto vdm = must<Vdm>(parse_line(lines[0]));
    auto r = ais::decode_payload(vdm.payload, vdm.fill_bits);
    ASSERT_TRUE(r.ok()) << r.problem().detail;
    const auto& q = std::get<ais::Position>(r.value());
    EXPECT_EQ(q.type, type);
    EXPECT_EQ(q.mmsi, p.mmsi);
    EXPECT_NEAR(*q.lat_deg, *p.lat_deg, 1.0 / 600000);
    EXPECT_NEAR(*q.lon_deg, *p.lon_deg, 1.0 / 600000);
    EXPECT_DOUBLE_EQ(*q.sog_kn, 12.3);
    EXPECT_DOUBLE_EQ(*q.cog_deg, 271.4);
    EXPECT_EQ(*q.heading_deg, 270);
    if (type == 19) {
      EXPECT_EQ(*q.name, "CROSSING B");
    }
  }
  ais::Position na;
  na.type = 1;
  na.mmsi = 1;
  auto lines = ais::encode_position_report(na);
  auto vdm = must<Vdm>(parse_line(lines[0]));
  auto r = ais::decode_payload(vdm.payload, vdm.fill_bits);
  ASSERT_TRUE(r.ok());
  const auto& q = std::get<ais::Position>(r.value());
  EXPECT_FALSE(q.lat_deg || q.lon_deg || q.sog_kn || q.cog_deg || q.heading_deg || q.rot_dpm);
}

TEST(NmeaAis, OutOfRangePositionIsRejected) {
  ais::Bits b;
  b.put_unsigned(1, 6);
  b.put_unsigned(0, 2);
  b.put_unsigned(244000001, 30);
  b.put_unsigned(0, 4);
  b.put_signed(-128, 8);
  b.put_unsigned(100, 10);
  b.put_unsigned(0, 1);
  b.put_signed(10 * 600000, 28);
  b.put_signed(95 * 600000, 27);  // latitude 95: neither a latitude nor "not available" (91)
  b.put_unsigned(100, 12);
  b.put_unsigned(10, 9);
  b.put_unsigned(0, 6 + 2 + 3 + 1 + 19);
  auto [payload, fill] = b.payload();
  auto r = ais::decode_payload(payload, fill);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.problem().reason, Reason::kOutOfRange);
  EXPECT_NE(r.problem().detail.find("244000001"), std::string::npos);
}

TEST(NmeaAis, StaticReportsAcrossTwoFragments) {
  ais::StaticData s;
  s.type = 5;
  s.mmsi = 244123457;
  s.name = "MV EXAMPLE";
  s.callsign = "PD1234";
  s.destination = "ROTTERDAM";
  s.ship_type = 70;
  s.to_bow_m = 80;
  s.to_stern_m = 20;
  s.to_port_m = 6;
  s.to_starboard_m = 7;
  s.draught_m = 4.0;
  auto lines = ais::encode_static_report(s, false, 'B', 3);
  ASSERT_EQ(lines.size(), 2u);
  ais::Assembler assembler;
  auto first = assembler.add(must<Vdm>(parse_line(lines[0])));
  ASSERT_TRUE(first.ok());
  EXPECT_FALSE(first.value().has_value());
  auto second = assembler.add(must<Vdm>(parse_line(lines[1])));
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(second.value().has_value());
  auto r = ais::decode_payload(second.value()->payload, second.value()->fill_bits);
  ASSERT_TRUE(r.ok()) << r.problem().detail;
  const auto& q = std::get<ais::StaticData>(r.value());
  EXPECT_EQ(q.mmsi, s.mmsi);
  EXPECT_EQ(*q.name, "MV EXAMPLE");
  EXPECT_EQ(*q.callsign, "PD1234");
  EXPECT_EQ(*q.destination, "ROTTERDAM");
  EXPECT_EQ(*q.to_bow_m, 80);
  EXPECT_DOUBLE_EQ(*q.draught_m, 4.0);
  // The second fragment alone is a broken sequence.
  ais::Assembler fresh;
  auto orphan = fresh.add(must<Vdm>(parse_line(lines[1])));
  ASSERT_FALSE(orphan.ok());
  EXPECT_EQ(orphan.problem().reason, Reason::kTruncated);
}

TEST(NmeaCheck, CountsPerTypeAndFirstProblemOfEachKind) {
  std::stringstream log;
  log << "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"
      << "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48\r\n"
      << "$HEHDT,274.07,T*19\n"
      << "\n"
      << "$HEHDT,274.07,T*04\n"
      << "!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C\n"
      << "$GPZDA,201530.00,04,07,2002,00,00*60\n";
  auto r = check_stream(log);
  EXPECT_EQ(r.lines, 6);
  EXPECT_EQ(r.decoded, 3);
  EXPECT_EQ(r.by_type["GGA"], 1);
  EXPECT_EQ(r.by_type["HDT"], 1);
  EXPECT_EQ(r.by_type["ZDA"], 1);
  EXPECT_EQ(r.ais_by_message[1], 1);
  EXPECT_EQ(r.rejects[Reason::kBadChecksum], 2);
  EXPECT_EQ(r.rejects[Reason::kUnknown], 1);
  EXPECT_EQ(r.first[Reason::kBadChecksum].line, 2);
  EXPECT_EQ(r.first[Reason::kUnknown].line, 7);
}

}  // namespace
}  // namespace shipauto::nmea
