#include "services/sensor_bridge/inputs.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gps.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "common/net/udp.hpp"
#include "common/nmea/sentence.hpp"

namespace shipauto::sensor_bridge {

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void InputQueue::push(Input in) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(std::move(in));
  }
  wake_();
}

std::vector<Input> InputQueue::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Input> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
  queue_.clear();
  return out;
}

namespace {

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

std::optional<std::string> text(const char* s) {
  std::string t(s);
  while (!t.empty() && (t.back() == ' ' || t.back() == '@')) t.pop_back();
  if (t.empty()) return std::nullopt;
  return t;
}

// gpsd's unscaled AIS values -> shipauto's (not available -> nullopt).
template <typename T>
void fill_motion(nmea::ais::Position& p, const T& m) {
  if (m.speed != AIS_SPEED_NOT_AVAILABLE) p.sog_kn = m.speed / 10.0;
  if (m.lon != AIS_LON_NOT_AVAILABLE) p.lon_deg = m.lon / AIS_LATLON_DIV;
  if (m.lat != AIS_LAT_NOT_AVAILABLE) p.lat_deg = m.lat / AIS_LATLON_DIV;
  if (m.course != AIS_COURSE_NOT_AVAILABLE) p.cog_deg = m.course / 10.0;
  if (m.heading != AIS_HEADING_NOT_AVAILABLE) p.heading_deg = static_cast<int>(m.heading);
}

AisInput from_gpsd(const struct ais_t& a) {
  using nmea::ais::Position;
  using nmea::ais::StaticData;
  const int type = static_cast<int>(a.type);
  if (type == 1 || type == 2 || type == 3) {
    Position p;
    p.type = type;
    p.mmsi = a.mmsi;
    p.nav_status = static_cast<int>(a.type1.status);
    fill_motion(p, a.type1);
    const int turn = a.type1.turn;
    if (turn != AIS_TURN_NOT_AVAILABLE && std::abs(turn) < 127) {
      p.rot_dpm = std::copysign(std::pow(std::abs(turn) / 4.733, 2.0), turn);
    }
    return {p};
  }
  if (type == 18 || type == 19) {
    Position p;
    p.type = type;
    p.mmsi = a.mmsi;
    if (type == 18) {
      fill_motion(p, a.type18);
    } else {
      fill_motion(p, a.type19);
      p.name = text(a.type19.shipname);
    }
    return {p};
  }
  if (type == 5) {
    StaticData s;
    s.type = 5;
    s.mmsi = a.mmsi;
    s.name = text(a.type5.shipname);
    s.callsign = text(a.type5.callsign);
    s.destination = text(a.type5.destination);
    s.ship_type = static_cast<int>(a.type5.shiptype);
    s.to_bow_m = static_cast<int>(a.type5.to_bow);
    s.to_stern_m = static_cast<int>(a.type5.to_stern);
    s.to_port_m = static_cast<int>(a.type5.to_port);
    s.to_starboard_m = static_cast<int>(a.type5.to_starboard);
    s.draught_m = a.type5.draught / 10.0;  // libgps keeps AIS's decimetres
    return {s};
  }
  if (type == 24) {
    StaticData s;
    s.type = 24;
    s.mmsi = a.mmsi;
    s.name = text(a.type24.shipname);
    s.callsign = text(a.type24.callsign);
    if (a.type24.part != a.type24.part_a) {  // part B: type and dimensions (or a mothership's MMSI)
      s.ship_type = static_cast<int>(a.type24.shiptype);
      if (!(a.mmsi >= 980000000u && a.mmsi <= 989999999u)) {  // 98xxxxxxx: an auxiliary craft
        s.to_bow_m = static_cast<int>(a.type24.dim.to_bow);
        s.to_stern_m = static_cast<int>(a.type24.dim.to_stern);
        s.to_port_m = static_cast<int>(a.type24.dim.to_port);
        s.to_starboard_m = static_cast<int>(a.type24.dim.to_starboard);
      }
    }
    return {s};
  }
  return {nmea::ais::Other{type, a.mmsi}};
}

}  // namespace

// Whether gpsd's port answers within `limit_s`, looking at `stop` every 200 ms: libgps's
// gps_open() connects blocking, and a host that drops SYNs would hold this thread (and a
// SIGTERM) for the kernel's connect timeout, minutes. Only then is gps_open() called.
static bool port_answers(const std::string& host, const std::string& port, const std::atomic<bool>& stop,
                         double limit_s, std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &res);
  if (rc != 0) {
    error = std::string("cannot resolve ") + host + ": " + gai_strerror(rc);
    return false;
  }
  bool ok = false;
  error = "no answer within " + std::to_string(static_cast<int>(limit_s)) + " s";
  const int fd = ::socket(res->ai_family, res->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, res->ai_protocol);
  if (fd >= 0) {
    if (::connect(fd, res->ai_addr, res->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
      while (!stop && std::chrono::steady_clock::now() < until) {
        pollfd p{fd, POLLOUT, 0};
        if (::poll(&p, 1, 200) > 0) {
          int err = 0;
          socklen_t len = sizeof err;
          ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
          ok = err == 0;
          if (!ok) error = std::strerror(err);
          break;
        }
      }
    } else {
      error = std::strerror(errno);
    }
    ::close(fd);
  }
  freeaddrinfo(res);
  return ok;
}

GpsdClient::GpsdClient(const GpsdSettings& settings, InputQueue& queue)
    : settings_(settings), queue_(queue), thread_([this] { run(); }) {}

GpsdClient::~GpsdClient() {
  stop_.request();
  thread_.join();
}

void GpsdClient::run() {
  const std::string port = std::to_string(settings_.port);
  double backoff = settings_.reconnect_min_s;
  std::string last_error;
  while (!stop_.requested()) {
    struct gps_data_t data;
    std::memset(&data, 0, sizeof data);
    std::string why;
    const bool answers = port_answers(settings_.host, port, stop_.flag(), 5.0, why);
    if (stop_.requested()) break;
    if (!answers || gps_open(settings_.host.c_str(), port.c_str(), &data) != 0) {
      const std::string error = std::string("cannot connect to gpsd at ") + settings_.host + ":" + port + ": " +
                                (answers ? std::string(gps_errstr(errno)) : why);
      if (error != last_error)
        spdlog::warn("{}; retrying every {}..{} s", error, settings_.reconnect_min_s, settings_.reconnect_max_s);
      last_error = error;
      if (stop_.wait(backoff)) break;
      backoff = std::min(backoff * 2.0, settings_.reconnect_max_s);
      continue;
    }
    gps_stream(&data, WATCH_ENABLE | WATCH_JSON | WATCH_NMEA, nullptr);
    connected_ = true;
    ++connects_;
    last_error.clear();
    spdlog::info("connected to gpsd at {}:{}", settings_.host, port);
    queue_.push(Input{Source::kGpsd, monotonic_ns(), ConnectionInput{true, settings_.host + ":" + port}});
    bool good = false;  // a report arrived on this connection: the back-off starts again from its minimum
    std::string reason = "closed";
    while (!stop_.requested()) {
      if (!gps_waiting(&data, 200000)) continue;
      char buf[8192];  // one JSON report or sentence (gpsd caps its responses at 4096 bytes)
      buf[0] = '\0';
      data.set = 0;
      const int n = gps_read(&data, buf, sizeof buf - 1);
      if (n < 0) {
        reason = "gpsd closed the connection or the read failed";
        break;
      }
      if (n == 0) continue;
      buf[sizeof buf - 1] = '\0';
      const std::int64_t now = monotonic_ns();
      good = true;
      std::string line(buf);
      while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
      if (line.empty()) continue;
      if (line[0] == '$' || line[0] == '!') {
        queue_.push(Input{Source::kGpsd, now, LineInput{line}});
      } else if (line.rfind("{\"class\":\"TPV\"", 0) == 0) {
        TpvInput t;
        t.mode = data.fix.mode;
        if (data.set & TIME_SET) {
          t.time_ns = static_cast<std::int64_t>(data.fix.time.tv_sec) * 1000000000LL + data.fix.time.tv_nsec;
        }
        if (data.set & LATLON_SET) {
          t.lat_deg = finite(data.fix.latitude);
          t.lon_deg = finite(data.fix.longitude);
        }
        if (data.set & TRACK_SET) t.track_deg = finite(data.fix.track);
        if (data.set & SPEED_SET) t.speed_mps = finite(data.fix.speed);
        queue_.push(Input{Source::kGpsd, now, t});
      } else if (line.rfind("{\"class\":\"AIS\"", 0) == 0 && (data.set & AIS_SET)) {
        queue_.push(Input{Source::kGpsd, now, from_gpsd(data.ais)});
      }
    }
    gps_close(&data);
    connected_ = false;
    if (stop_.requested()) break;
    spdlog::warn("gpsd connection lost ({}); reconnecting", reason);
    queue_.push(Input{Source::kGpsd, monotonic_ns(), ConnectionInput{false, reason}});
    if (good) backoff = settings_.reconnect_min_s;
    if (stop_.wait(backoff)) break;
    backoff = std::min(backoff * 2.0, settings_.reconnect_max_s);
  }
}

UdpInput::UdpInput(const UdpSettings& settings, InputQueue& queue) : queue_(queue) {
  const net::UdpSocket socket = net::bind_udp_receiver("nmea_udp", settings.address, settings.port, settings.interface);
  fd_ = socket.fd;
  port_ = socket.port;
  thread_ = std::thread([this] { run(); });
}

UdpInput::~UdpInput() {
  stop_ = true;
  thread_.join();
  ::close(fd_);
}

void UdpInput::run() {
  std::vector<char> buf(65536);
  while (!stop_) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
    if (n <= 0) continue;
    const std::int64_t now = monotonic_ns();
    ++datagrams_;
    const auto d = nmea::split_datagram(std::string_view(buf.data(), static_cast<std::size_t>(n)));
    if (d.iec_61162_450) ++datagrams_450_;
    for (const std::string& line : d.lines) queue_.push(Input{Source::kUdp, now, LineInput{line}});
  }
}

namespace {

speed_t termios_speed(int baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    default: return B921600;  // the config admits only the rates above
  }
}

// A TCP connection to host:port within `limit_s` (non-blocking connect, looking at `stop`).
int connect_tcp(const std::string& host, int port, const std::atomic<bool>& stop, double limit_s, std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &list); rc != 0) {
    error = std::string("cannot resolve: ") + gai_strerror(rc);
    return -1;
  }
  int fd = -1;
  for (addrinfo* a = list; a != nullptr && fd < 0 && !stop; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0 && errno != EINPROGRESS) {
      error = std::strerror(errno);
      ::close(fd), fd = -1;
      continue;
    }
    bool done = false;
    for (double waited = 0; !done && !stop && waited < limit_s; waited += 0.2) {
      pollfd p{fd, POLLOUT, 0};
      done = ::poll(&p, 1, 200) > 0;
    }
    int so_error = done ? 0 : ETIMEDOUT;
    socklen_t len = sizeof so_error;
    if (done) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &len);
    if (so_error != 0) {
      error = std::strerror(so_error);
      ::close(fd), fd = -1;
    }
  }
  ::freeaddrinfo(list);
  return fd;
}

}  // namespace

StreamInput::StreamInput(const SerialSettings& serial, InputQueue& queue)
    : source_(Source::kSerial),
      name_("serial " + serial.device),
      serial_(serial),
      reconnect_min_s_(serial.reconnect_min_s),
      reconnect_max_s_(serial.reconnect_max_s),
      queue_(queue) {
  thread_ = std::thread([this] { run(); });
}

StreamInput::StreamInput(const TcpSettings& tcp, InputQueue& queue)
    : source_(Source::kTcp),
      name_("tcp " + tcp.host + ":" + std::to_string(tcp.port)),
      tcp_(tcp),
      reconnect_min_s_(tcp.reconnect_min_s),
      reconnect_max_s_(tcp.reconnect_max_s),
      queue_(queue) {
  thread_ = std::thread([this] { run(); });
}

StreamInput::~StreamInput() {
  stop_.request();
  thread_.join();
}

int StreamInput::open_stream(std::string& error) {
  if (source_ == Source::kTcp) return connect_tcp(tcp_.host, tcp_.port, stop_.flag(), 5.0, error);
  const int fd = ::open(serial_.device.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = std::strerror(errno);
    return -1;
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    error = std::string("not a serial device (tcgetattr: ") + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  ::cfmakeraw(&t);  // 8 data bits, no parity, no echo, no line editing
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  ::cfsetispeed(&t, termios_speed(serial_.baud));
  ::cfsetospeed(&t, termios_speed(serial_.baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    error = std::string("cannot set ") + std::to_string(serial_.baud) + " 8N1: " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

void StreamInput::run() {
  constexpr std::size_t kMaxLine = 4096;
  double backoff = reconnect_min_s_;
  std::string last_error;
  while (!stop_.requested()) {
    std::string error;
    const int fd = open_stream(error);
    if (stop_.requested()) {
      if (fd >= 0) ::close(fd);
      break;
    }
    if (fd < 0) {
      if (error != last_error)
        spdlog::warn("cannot open {}: {}; retrying every {}..{} s", name_, error, reconnect_min_s_, reconnect_max_s_);
      last_error = error;
      if (stop_.wait(backoff)) break;
      backoff = std::min(backoff * 2.0, reconnect_max_s_);
      continue;
    }
    connected_ = true;
    ++connects_;
    last_error.clear();
    spdlog::info("reading NMEA from {}", name_);
    bool good = false;
    std::string reason = source_ == Source::kTcp ? "the peer closed the connection" : "end of the device";
    std::string line;
    char buf[4096];
    while (!stop_.requested()) {
      pollfd p{fd, POLLIN, 0};
      const int r = ::poll(&p, 1, 200);
      if (r == 0) continue;
      if (r < 0 && errno == EINTR) continue;
      const ssize_t n = r > 0 ? ::read(fd, buf, sizeof buf) : -1;
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n <= 0) {
        if (n < 0) reason = std::strerror(errno);
        break;
      }
      good = true;
      bytes_ += static_cast<std::uint64_t>(n);
      const std::int64_t now = monotonic_ns();
      for (ssize_t i = 0; i < n; ++i) {
        const char c = buf[i];
        if (c == '\n' || line.size() >= kMaxLine) {
          if (!line.empty() && line.back() == '\r') line.pop_back();
          if (!line.empty()) queue_.push(Input{source_, now, LineInput{line}});
          line.clear();
          if (c == '\n') continue;
        }
        line += c;
      }
    }
    ::close(fd);
    connected_ = false;
    if (stop_.requested()) break;
    ++losses_;
    spdlog::warn("{} lost ({}); reopening", name_, reason);
    if (good) backoff = reconnect_min_s_;
    if (stop_.wait(backoff)) break;
    backoff = std::min(backoff * 2.0, reconnect_max_s_);
  }
}

}  // namespace shipauto::sensor_bridge
