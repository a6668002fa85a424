// Recording what the loop saw and decided: a FrameSink the loop publishes every stereo frame
// to. publish() (loop thread) only copies the frame's handles into a bounded queue, or counts
// a drop when the queue is full: the loop never waits on the disk. A writer thread of its own
// takes them off, encodes the frames whose source gave no JPEG (once, TurboJPEG), appends them
// (RecordingWriter) and stops the recording at its time, size or disk limit. start(), stop(),
// current() and list() may be called from any thread (the HTTP workers).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/record/recording_catalog.hpp"
#include "vergence/record/recording_info.hpp"
#include "vergence/record/recording_writer.hpp"

namespace vergence::record {

struct StartRequest {
  Config config;                          // in use now: goes into session.json (secrets taken out)
  std::optional<double> max_seconds;      // lower than recordings.max_seconds, for this one
  std::optional<std::int64_t> max_bytes;  // lower than recordings.max_bytes, for this one
};

struct StartOutcome {
  enum class Code { Started, Busy, Full, Failed };
  Code code = Code::Started;
  RecordingInfo info;  // the new recording (Started) or the running one (Busy)
  std::string detail;  // why not
};

class Recorder final : public loop::FrameSink {
 public:
  // The calibration in use for session.json; null when there is none. The hook for the
  // calibration area: Application sets it (today: the configuration's camera calibration).
  using CalibrationSource = std::function<nlohmann::json()>;

  // Room kept for session.json's summary, so a recording never ends above its max_bytes.
  static constexpr std::int64_t kSummaryReserveBytes = 1024;

  Recorder(const RecordingsConfig& config, std::string dir, int width, int height);
  ~Recorder() override;  // a running recording ends ("server stopped")
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void publish(const rig::StereoFrame& frame, const loop::Annotations& annotations) override;

  StartOutcome start(const StartRequest& request);
  // Ends the running recording after writing what is queued; nullopt when none runs.
  std::optional<RecordingInfo> stop(const std::string& reason = "stopped");
  std::optional<RecordingInfo> current() const;
  // The last recording that ended, with why (also when it stopped itself at a limit).
  std::optional<RecordingInfo> lastFinished() const;
  // Every recording in the folder, the running one with its live numbers.
  std::vector<RecordingInfo> list() const;
  const RecordingCatalog& catalog() const { return catalog_; }
  const RecordingsConfig& config() const { return config_; }
  void setCalibrationSource(CalibrationSource source);

 private:
  struct Item {
    rig::StereoFrame frame;
    loop::Annotations annotations;
  };
  struct Session;

  void run(std::stop_token stop);
  void write(Session& session, const Item& item);
  // Writer thread: ends the session (summary into session.json) and records why.
  void finish(std::unique_lock<std::mutex>& lock, const std::string& reason);
  RecordingInfo liveInfo(const Session& session) const;

  RecordingsConfig config_;
  RecordingCatalog catalog_;
  int width_, height_;

  mutable std::mutex mutex_;
  std::condition_variable_any wake_;      // items queued, a stop asked
  std::condition_variable_any finished_;  // the session ended
  std::deque<Item> queue_;
  std::unique_ptr<Session> session_;
  std::optional<std::string> stop_reason_;  // asked by stop()
  std::optional<RecordingInfo> last_;
  CalibrationSource calibration_;
  std::atomic<bool> active_{false};
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::record
