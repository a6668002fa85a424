// The broker and the test client (see mqtt_test_support.hpp).
#include "api/mqtt_test_support.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace vergence::testing {
namespace {

constexpr const char* kMosquitto = "/usr/sbin/mosquitto";

int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof address;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), size) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) != 0) {
    ::close(fd);
    throw std::runtime_error("no free loopback port");
  }
  ::close(fd);
  return ntohs(address.sin_port);
}

bool accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

bool eventually(const std::function<bool()>& predicate, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

MosquittoBroker::MosquittoBroker(const std::string& extra) : port_(freeLoopbackPort()) {
  if (::access(kMosquitto, X_OK) != 0) {
    throw std::runtime_error(std::string(kMosquitto) +
                             " missing (Debian package mosquitto; scripts/install-deps.sh)");
  }
  folder_ = (std::filesystem::temp_directory_path() /
             ("vergence-mosquitto-" + std::to_string(::getpid()) + "-" + std::to_string(port_)))
                .string();
  std::filesystem::create_directories(folder_);
  std::ofstream(folder_ + "/mosquitto.conf")
      << "listener " << port_ << " 127.0.0.1\n"
      << "persistence false\n"
      << "log_dest stderr\n"
      << "log_type all\n"
      << (extra.find("allow_anonymous") == std::string::npos ? "allow_anonymous true\n" : "")
      << extra << "\n";
  start();
}

MosquittoBroker::~MosquittoBroker() {
  stop();
  std::error_code ignored;
  std::filesystem::remove_all(folder_, ignored);
}

void MosquittoBroker::start() {
  if (pid_ > 0) return;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log_path = folder_ + "/mosquitto.log";
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const std::string conf = folder_ + "/mosquitto.conf";
  char* argv[] = {const_cast<char*>(kMosquitto), const_cast<char*>("-c"),
                  const_cast<char*>(conf.c_str()), nullptr};
  const int rc = posix_spawn(&pid_, kMosquitto, &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start mosquitto");
  }
  if (!eventually([&] { return accepts(port_); }, std::chrono::seconds(20))) {
    throw std::runtime_error("mosquitto does not accept connections on " + std::to_string(port_) +
                             ":\n" + log());
  }
}

void MosquittoBroker::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
}

std::string MosquittoBroker::log() const {
  std::ifstream in(folder_ + "/mosquitto.log");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TestMqttClient::TestMqttClient(int port, std::vector<std::string> patterns)
    : patterns_(std::move(patterns)) {
  mosquitto_lib_init();
  handle_ = mosquitto_new(nullptr, true, this);
  if (handle_ == nullptr) throw std::runtime_error("mosquitto_new failed");
  mosquitto_connect_callback_set(handle_, &TestMqttClient::onConnect);
  mosquitto_message_callback_set(handle_, &TestMqttClient::onMessage);
  mosquitto_reconnect_delay_set(handle_, 1, 1, false);
  if (mosquitto_connect_async(handle_, "127.0.0.1", port, 30) != MOSQ_ERR_SUCCESS ||
      mosquitto_loop_start(handle_) != MOSQ_ERR_SUCCESS) {
    throw std::runtime_error("the test client cannot connect");
  }
}

TestMqttClient::~TestMqttClient() {
  mosquitto_disconnect(handle_);
  mosquitto_loop_stop(handle_, false);
  mosquitto_destroy(handle_);
}

void TestMqttClient::onConnect(mosquitto* handle, void* self, int code) {
  if (code != 0) return;
  for (const auto& pattern : static_cast<TestMqttClient*>(self)->patterns_) {
    mosquitto_subscribe(handle, nullptr, pattern.c_str(), 1);
  }
}

void TestMqttClient::onMessage(mosquitto*, void* self, const mosquitto_message* message) {
  auto* client = static_cast<TestMqttClient*>(self);
  ReceivedMessage received{
      message->topic,
      message->payloadlen > 0
          ? std::string(static_cast<const char*>(message->payload), message->payloadlen)
          : std::string(),
      message->retain};
  std::lock_guard lock(client->mutex_);
  client->messages_.push_back(std::move(received));
  client->arrived_.notify_all();
}

void TestMqttClient::publish(const std::string& topic, const std::string& payload, bool retain) {
  // Before the first connection the library queues nothing: wait for it (bounded).
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (mosquitto_publish(handle_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                          payload.data(), 1, retain) == MOSQ_ERR_SUCCESS) {
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("the test client cannot publish on " + topic);
}

std::optional<ReceivedMessage> TestMqttClient::waitFor(
    const std::string& topic, const std::function<bool(const ReceivedMessage&)>& predicate,
    std::chrono::seconds timeout, std::size_t from) {
  std::unique_lock lock(mutex_);
  std::size_t seen = 0;
  std::size_t next = 0;
  std::optional<ReceivedMessage> found;
  arrived_.wait_for(lock, timeout, [&] {
    for (; next < messages_.size(); ++next) {
      if (messages_[next].topic != topic) continue;
      if (seen++ < from) continue;
      if (predicate(messages_[next])) {
        found = messages_[next];
        return true;
      }
    }
    return false;
  });
  return found;
}

std::size_t TestMqttClient::count(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& m : messages_) n += m.topic == topic ? 1 : 0;
  return n;
}

std::optional<ReceivedMessage> TestMqttClient::last(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  for (auto it = messages_.rbegin(); it != messages_.rend(); ++it) {
    if (it->topic == topic) return *it;
  }
  return std::nullopt;
}

std::vector<ReceivedMessage> TestMqttClient::all() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

}  // namespace vergence::testing
