#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "common/nmea/ais.hpp"
#include "services/sensor_bridge/config.hpp"
#include "services/sensor_bridge/core/own_ship.hpp"

namespace shipauto::sensor_bridge {

// A gpsd TPV report; absent values stay empty (gpsd leaves them out).
struct TpvInput {
  int mode = 0;                         // 0 unknown, 1 no fix, 2 2D, 3 3D
  std::optional<std::int64_t> time_ns;  // GNSS time, UTC
  std::optional<double> lat_deg, lon_deg, track_deg, speed_mps;
};
// An AIS report decoded by gpsd (unscaled values mapped to shipauto's AIS types).
struct AisInput {
  std::variant<nmea::ais::Position, nmea::ais::StaticData, nmea::ais::Other> report;
};
// A raw sentence: passed on by gpsd (WATCH nmea) or received on the UDP input.
struct LineInput {
  std::string line;
};
// gpsd connection state changes (for counters and the status line).
struct ConnectionInput {
  bool connected = false;
  std::string detail;
};
using InputEvent = std::variant<TpvInput, AisInput, LineInput, ConnectionInput>;

struct Input {
  Source source;
  std::int64_t received_ns;  // monotonic
  InputEvent event;
};

// Hand-off from the input threads to the loop thread; bounded, dropping the oldest beyond
// `capacity` (counted), so a stalled loop cannot grow memory without limit.
class InputQueue {
 public:
  explicit InputQueue(std::size_t capacity, std::function<void()> wake) : capacity_(capacity), wake_(std::move(wake)) {}
  void push(Input in);
  std::vector<Input> take();
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  std::size_t capacity_;
  std::function<void()> wake_;
  std::mutex mutex_;
  std::deque<Input> queue_;
  std::atomic<std::uint64_t> dropped_{0};
};

std::int64_t monotonic_ns();

// A stop request an input thread can sleep on (its reconnect back-off): wait() returns at
// once, true, when stop is requested.
class StopFlag {
 public:
  void request() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
  }
  bool requested() const { return stop_.load(); }
  const std::atomic<bool>& flag() const { return stop_; }
  bool wait(double seconds) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_.load(); });
  }

 private:
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
};

// A thread that keeps a gpsd connection (libgps, WATCH json + nmea), reconnecting with
// back-off (reconnect_min_s doubling up to reconnect_max_s); never blocks the loop.
class GpsdClient {
 public:
  GpsdClient(const GpsdSettings& settings, InputQueue& queue);
  ~GpsdClient();
  GpsdClient(const GpsdClient&) = delete;
  GpsdClient& operator=(const GpsdClient&) = delete;
  bool connected() const { return connected_.load(); }
  std::uint64_t connects() const { return connects_.load(); }

 private:
  void run();
  GpsdSettings settings_;
  InputQueue& queue_;
  StopFlag stop_;
  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> connects_{0};
  std::thread thread_;
};

// A thread reading datagrams of NMEA sentences (plain, or IEC 61162-450 "UdPbC\0") on a UDP
// port. The socket is bound in the constructor (throws std::runtime_error when it cannot be).
class UdpInput {
 public:
  UdpInput(const UdpSettings& settings, InputQueue& queue);
  ~UdpInput();
  UdpInput(const UdpInput&) = delete;
  UdpInput& operator=(const UdpInput&) = delete;
  std::uint64_t datagrams() const { return datagrams_.load(); }
  std::uint64_t datagrams_450() const { return datagrams_450_.load(); }
  int port() const { return port_; }

 private:
  void run();
  InputQueue& queue_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> datagrams_{0}, datagrams_450_{0};
  std::thread thread_;
};

// A thread reading NMEA lines from a byte stream: a serial device (raw 8N1 at the configured
// rate) or a TCP server it connects to. It reopens the device or reconnects with back-off
// (reconnect_min_s doubling up to reconnect_max_s) when the stream ends or fails, and never
// blocks the loop. A line longer than 4096 bytes without a line end is cut there and passed on,
// to be rejected as too long by the framing.
class StreamInput {
 public:
  StreamInput(const SerialSettings& serial, InputQueue& queue);
  StreamInput(const TcpSettings& tcp, InputQueue& queue);
  ~StreamInput();
  StreamInput(const StreamInput&) = delete;
  StreamInput& operator=(const StreamInput&) = delete;
  bool connected() const { return connected_.load(); }
  std::uint64_t connects() const { return connects_.load(); }
  std::uint64_t losses() const { return losses_.load(); }
  std::uint64_t bytes() const { return bytes_.load(); }
  Source source() const { return source_; }
  const std::string& name() const { return name_; }  // "serial /dev/ttyUSB0", "tcp 10.0.0.5:10110"

 private:
  int open_stream(std::string& error);  // the fd, or -1 with `error` set
  void run();
  Source source_;
  std::string name_;
  SerialSettings serial_;
  TcpSettings tcp_;
  double reconnect_min_s_, reconnect_max_s_;
  InputQueue& queue_;
  StopFlag stop_;
  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> connects_{0}, losses_{0}, bytes_{0};
  std::thread thread_;
};

}  // namespace shipauto::sensor_bridge
