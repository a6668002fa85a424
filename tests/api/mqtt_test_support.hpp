// A real mosquitto broker on a free loopback port (started and stopped by PID), and a test
// client on libmosquitto's own threaded interface that records every message it sees.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct mosquitto;
struct mosquitto_message;

namespace vergence::testing {

class MosquittoBroker {
 public:
  // Picks a free loopback port and starts /usr/sbin/mosquitto on it; `extra` is appended to
  // its configuration (password_file, allow_anonymous false, ...).
  explicit MosquittoBroker(const std::string& extra = "");
  ~MosquittoBroker();
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  void start();  // again on the same port after stop()
  void stop();   // SIGTERM to our PID, then waitpid
  int port() const { return port_; }
  std::string log() const;

 private:
  std::string folder_;
  int port_ = 0;
  pid_t pid_ = -1;
};

struct ReceivedMessage {
  std::string topic;
  std::string payload;
  bool retained = false;
};

class TestMqttClient {
 public:
  // Connects (and reconnects) to the broker, subscribing to `patterns` on every connection.
  TestMqttClient(int port, std::vector<std::string> patterns);
  ~TestMqttClient();
  TestMqttClient(const TestMqttClient&) = delete;
  TestMqttClient& operator=(const TestMqttClient&) = delete;

  void publish(const std::string& topic, const std::string& payload, bool retain = false);
  // The first message on `topic` (in arrival order, from the `from`th on) that satisfies
  // `predicate`, waiting at most `timeout`; nullopt when none came.
  std::optional<ReceivedMessage> waitFor(
      const std::string& topic, const std::function<bool(const ReceivedMessage&)>& predicate,
      std::chrono::seconds timeout = std::chrono::seconds(20), std::size_t from = 0);
  std::size_t count(const std::string& topic) const;
  std::optional<ReceivedMessage> last(const std::string& topic) const;
  std::vector<ReceivedMessage> all() const;  // every message so far, in arrival order

 private:
  static void onConnect(mosquitto*, void* self, int code);
  static void onMessage(mosquitto*, void* self, const mosquitto_message* message);

  std::vector<std::string> patterns_;
  mosquitto* handle_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<ReceivedMessage> messages_;
};

// Polls `predicate` every 50 ms for at most `timeout`.
bool eventually(const std::function<bool()>& predicate,
                std::chrono::seconds timeout = std::chrono::seconds(20));

}  // namespace vergence::testing
