#pragma once
// The bridge alert management (BAM) sentences beside ALF (docs/ALERTS.md): HBT heartbeat, ALC
// cyclic alert list and ARC alert command refused, as pure functions of their contents (the
// AlertManager decides when). Each result has its checksum and CR LF; none exceeds 82
// characters.

#include <cstdint>
#include <string>
#include <vector>

namespace shipauto::alerts {

// `$--HBT,interval,A|V,seq`: the configured heartbeat interval in s, the equipment status
// (true: A normal, false: V system fail) and the sequential sequence identifier 0..9.
std::string hbt_sentence(const std::string& talker, double interval_s, bool equipment_ok, int sequence);

// One alert of the cyclic list: which alert, and at which revision.
struct AlcEntry {
  std::string manufacturer;  // mnemonic code, three characters (or empty)
  int alert_id = 0;
  int instance = 1;
  int revision = 1;
};

// `$--ALC,total,number,seq,n,(mfr,id,inst,rev)*n`: the list as one message of as many
// sentences as it takes (01..99), each at most 82 characters, an entry never split; the
// sequential message identifier `sequence` (00..99) is the same in all of them. An empty
// list is one sentence with 0 entries. Throws std::invalid_argument when the list needs more
// than 99 sentences or an entry does not fit in a sentence on its own.
std::vector<std::string> alc_sentences(const std::string& talker, int sequence, const std::vector<AlcEntry>& entries);

// `$--ARC,hhmmss.ss,mfr,id,inst,c`: the alert command `command` (A, Q, O or S) for this
// alert is refused; the time is when it was refused (UTC, ms since the epoch).
std::string arc_sentence(const std::string& talker, std::int64_t utc_ms, const std::string& manufacturer, int alert_id,
                         int instance, char command);

// A number as a decimal field without trailing zeros (60 -> "60", 0.5 -> "0.5"), at most
// three decimals.
std::string decimal_field(double value);

}  // namespace shipauto::alerts
