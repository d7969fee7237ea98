#include "services/alerts/core/alerts.hpp"

#include <algorithm>
#include <cstdio>

namespace shipauto::alerts {

namespace {

std::string three_digits(int n) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03d", n);
  return buf;
}

const char* priority_letter(Level l) {
  switch (l) {
    case Level::kAlarm: return "A";
    case Level::kWarning: return "W";
    default: return "C";
  }
}

std::optional<long> parse_int(const std::string& s) {
  if (s.empty() || s.size() > 9) return std::nullopt;
  long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

// The ALR description field: what fits in 82 characters beside the other fields.
constexpr std::size_t kAlrTextChars = 50;
constexpr std::size_t kAlfTextChars = 16;

// The monitor joins its reasons with "; ", the CAUTION-only ones first (stale inputs, calm
// water for want of a wave estimate): above CAUTION the one that raised the level leads.
std::string leading_reason(Level level, const std::string& reason) {
  if (level <= Level::kCaution) return reason;
  std::string rest = reason;
  for (;;) {
    const bool caution_only = rest.rfind("stale input:", 0) == 0 || rest.rfind("no wave estimate yet", 0) == 0;
    const auto sep = rest.find("; ");
    if (!caution_only || sep == std::string::npos) break;
    rest = rest.substr(sep + 2);
  }
  return rest;
}

}  // namespace

const char* level_name(Level level) {
  switch (level) {
    case Level::kNormal: return "NORMAL";
    case Level::kCaution: return "CAUTION";
    case Level::kWarning: return "WARNING";
    case Level::kAlarm: return "ALARM";
  }
  return "?";
}

std::string utc_hhmmss(std::int64_t utc_ms) {
  const std::int64_t day_ms = 86400000;
  std::int64_t t = ((utc_ms % day_ms) + day_ms) % day_ms;
  const int h = static_cast<int>(t / 3600000);
  t %= 3600000;
  const int m = static_cast<int>(t / 60000);
  t %= 60000;
  const int s = static_cast<int>(t / 1000);
  const int cs = static_cast<int>((t % 1000) / 10);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d%02d%02d.%02d", h, m, s, cs);
  return buf;
}

std::string field_text(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= max_chars) break;
    if (c == '$' || c == '!' || c == '*' || c == '\\' || c == ',' || c == '^' || c == '~' || c < 0x20)
      out += ' ';
    else if (c >= 0x7f)
      out += '?';
    else
      out += static_cast<char>(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

AlertManager::AlertManager(AlertSettings settings, double start_s) : settings_(std::move(settings)), start_s_(start_s) {
  stability_.key = "stability";
  stability_.alarm_number = settings_.stability_alarm_number;
  stability_.alert_id = settings_.stability_alert_id;
  monitor_.key = "monitor_lost";
  monitor_.alarm_number = settings_.monitor_alarm_number;
  monitor_.alert_id = settings_.monitor_alert_id;
  monitor_.priority = Level::kWarning;
  monitor_.short_text = "STAB MON LOST";
}

void AlertManager::change(Alert& a, double now_s, std::int64_t utc_ms) {
  a.revision = a.revision % 99 + 1;
  a.changed_s = now_s;
  a.changed_utc_ms = utc_ms;
  a.next_send_s = now_s;  // at once
}

void AlertManager::set_level(Level level, const std::string& reason, double now_s, std::int64_t utc_ms) {
  Alert& a = stability_;
  if (level == Level::kNormal) {
    if (!a.active) return;
    a.active = false;
    a.rectified_pending = true;
    a.text = field_text("STABILITY NORMAL again", kAlrTextChars);
    change(a, now_s, utc_ms);
    return;
  }
  const std::string lead = leading_reason(level, reason);
  const std::string text =
      field_text(std::string("STABILITY ") + level_name(level) + (lead.empty() ? "" : ": " + lead), kAlrTextChars);
  if (a.active && level == a.priority) {
    a.text = text;  // the repetitions say why now; a new reason alone is not a new alert condition
    return;
  }
  // Raised, or a new priority: a rise needs a new acknowledgement, a fall keeps it.
  if (!a.active || level > a.priority) a.acknowledged = false;
  a.active = true;
  a.rectified_pending = false;
  a.priority = level;
  a.text = text;
  a.short_text = field_text(std::string("STAB ") + level_name(level), kAlfTextChars);
  change(a, now_s, utc_ms);
}

void AlertManager::set_monitor_alive(bool alive, double now_s, std::int64_t utc_ms) {
  monitor_seen_ = monitor_seen_ || alive;
  monitor_alive_ = alive;
  Alert& a = monitor_;
  if (!alive && monitor_seen_ && !a.active) {
    a.active = true;
    a.acknowledged = false;
    a.rectified_pending = false;
    a.text = field_text("STABILITY MONITOR LOST: no live writer", kAlrTextChars);
    change(a, now_s, utc_ms);
  } else if (alive && a.active) {
    a.active = false;
    a.rectified_pending = true;
    a.text = field_text("STABILITY MONITOR back", kAlrTextChars);
    change(a, now_s, utc_ms);
  }
}

void AlertManager::tick(double now_s, std::int64_t utc_ms) {
  Alert& a = monitor_;
  if (!monitor_seen_ && !a.active && now_s - start_s_ >= settings_.monitor_grace_s) {
    a.active = true;
    a.acknowledged = false;
    a.text = field_text("STABILITY MONITOR LOST: none since start", kAlrTextChars);
    change(a, now_s, utc_ms);
  }
}

void AlertManager::acknowledge(Alert& a, double now_s, std::int64_t utc_ms) {
  a.acknowledged = true;
  ++counters_.acks;
  change(a, now_s, utc_ms);
}

std::string AlertManager::on_sentence(const nmea::Sentence& s, double now_s, std::int64_t utc_ms) {
  Alert* alerts[] = {&stability_, &monitor_};
  if (s.formatter == "ACK" && s.talker != "P") {
    const auto number = s.fields.empty() ? std::nullopt : parse_int(s.fields[0]);
    for (Alert* a : alerts) {
      if (number && *number == a->alarm_number && a->active && !a->acknowledged) {
        acknowledge(*a, now_s, utc_ms);
        return "alarm " + three_digits(a->alarm_number) + " (" + a->key + ") acknowledged by " + s.text;
      }
    }
    ++counters_.acks_unknown;
    return "ignored " + s.text + ": no active, unacknowledged alarm with that number";
  }
  if (s.formatter == "ACN" && s.talker != "P") {
    // time, manufacturer, alert identifier, alert instance, command, status flag
    if (s.fields.size() < 5) {
      ++counters_.acks_unknown;
      return "ignored " + s.text + ": too few fields for ACN";
    }
    const auto id = parse_int(s.fields[2]);
    const std::string& mfr = s.fields[1];
    const std::string& command = s.fields[4];
    for (Alert* a : alerts) {
      if (!id || *id != a->alert_id || (!mfr.empty() && mfr != settings_.manufacturer)) continue;
      if (command == "A") {
        if (!a->active || a->acknowledged) break;
        acknowledge(*a, now_s, utc_ms);
        return "alert " + std::to_string(a->alert_id) + " (" + a->key + ") acknowledged by " + s.text;
      }
      ++counters_.commands_other;
      if (command == "Q") {
        if (a->active) a->next_send_s = now_s;
        return "alert " + std::to_string(a->alert_id) + ": repeat requested by " + s.text;
      }
      return "alert " + std::to_string(a->alert_id) + ": command " + command + " not supported (" + s.text + ")";
    }
    ++counters_.acks_unknown;
    return "ignored " + s.text + ": no active, unacknowledged alert with that identifier";
  }
  ++counters_.inputs_ignored;
  return std::string();
}

std::vector<std::string> AlertManager::sentences_of(const Alert& a) {
  std::vector<std::string> out;
  const std::string time = utc_hhmmss(a.changed_utc_ms);
  if (settings_.format != Format::kAlf) {
    out.push_back(nmea::encode_sentence(
        settings_.talker + "ALR",
        {time, three_digits(a.alarm_number), a.active ? "A" : "V", a.acknowledged ? "A" : "V", a.text}));
  }
  if (settings_.format != Format::kAlr) {
    const std::string state = !a.active ? "N" : (a.acknowledged ? "A" : "V");
    out.push_back(nmea::encode_sentence(
        settings_.talker + "ALF",
        {"1", "1", std::to_string(alf_sequence_), time, "B", priority_letter(a.priority), state, settings_.manufacturer,
         std::to_string(a.alert_id), "1", std::to_string(a.revision), "0", a.short_text}));
    alf_sequence_ = (alf_sequence_ + 1) % 10;
  }
  return out;
}

std::vector<std::string> AlertManager::due(double now_s) {
  std::vector<std::string> out;
  for (Alert* a : {&stability_, &monitor_}) {
    if (a->next_send_s < 0 || now_s < a->next_send_s) continue;
    for (std::string& s : sentences_of(*a)) out.push_back(std::move(s));
    if (a->rectified_pending) {
      a->rectified_pending = false;
      a->next_send_s = -1;
    } else if (a->active && !a->acknowledged) {
      a->next_send_s = now_s + settings_.repeat_s;
    } else {
      a->next_send_s = -1;
    }
  }
  counters_.sentences_sent += out.size();
  return out;
}

std::optional<double> AlertManager::next_due() const {
  std::optional<double> t;
  for (const Alert* a : {&stability_, &monitor_})
    if (a->next_send_s >= 0) t = t ? std::min(*t, a->next_send_s) : a->next_send_s;
  return t;
}

}  // namespace shipauto::alerts
