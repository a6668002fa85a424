// The recorder: bounded hand-over from the loop, one writer thread (see recorder.hpp).
#include "vergence/record/recorder.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "vergence/hub/jpeg_encoder.hpp"
#include "vergence/record/session_document.hpp"

namespace vergence::record {

namespace {

using Steady = std::chrono::steady_clock;

double secondsSince(Steady::time_point start) {
  return std::chrono::duration<double>(Steady::now() - start).count();
}

std::optional<rig::RecordedFace> recordedFace(const std::optional<loop::FaceBox>& face) {
  if (!face) return std::nullopt;
  return rig::RecordedFace{face->box, face->centre, face->tracked};
}

rig::RecordedFrame recordedFrame(const rig::StereoFrame& frame, const loop::Annotations& a) {
  rig::RecordedFrame f;
  f.frame = a.frame;
  f.eyes[0].t_s = frame.left.timestamp_s;
  f.eyes[0].sequence = frame.left.sequence;
  f.eyes[1].t_s = frame.right.timestamp_s;
  f.eyes[1].sequence = frame.right.sequence;
  f.eyes[0].timestamp_source = frame.left.timestamp_source;
  f.eyes[0].timing_uncertainty_s = frame.left.timing_uncertainty_s;
  f.eyes[1].timestamp_source = frame.right.timestamp_source;
  f.eyes[1].timing_uncertainty_s = frame.right.timing_uncertainty_s;
  f.mode = a.mode;
  f.processed = a.processed;
  f.converged = a.converged;
  f.targets_qus = a.targets_qus;
  f.predicted_deg = a.predicted_deg;
  f.faces = {recordedFace(a.faces[0]), recordedFace(a.faces[1])};
  f.depth_mm = a.depth_mm;
  f.depth_sigma_mm = a.depth_sigma_mm;
  return f;
}

}  // namespace

struct Recorder::Session {
  std::unique_ptr<RecordingWriter> writer;
  std::string id;
  std::string started_utc;
  double max_seconds = 0;
  std::int64_t max_bytes = 0;     // for the whole folder, this recording
  std::int64_t data_limit = 0;    // for the data files, from both limits
  std::int64_t others_bytes = 0;  // the other recordings at the start (disk limit)
  bool total_binds = false;       // the disk limit is tighter than max_bytes
  Steady::time_point started = Steady::now();
  std::uint64_t dropped = 0;  // guarded by the recorder's mutex
  std::int64_t session_bytes = 0;
  // Copied under the lock after each frame, for current() and list().
  std::int64_t bytes = 0;
  std::uint64_t frames = 0;
  double seconds = 0;
};

Recorder::Recorder(const RecordingsConfig& config, std::string dir, int width, int height)
    : config_(config), catalog_(dir), width_(width), height_(height) {
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

Recorder::~Recorder() {
  stop("server stopped");
  thread_.request_stop();
  wake_.notify_all();
}

void Recorder::setCalibrationSource(CalibrationSource source) {
  std::lock_guard lock(mutex_);
  calibration_ = std::move(source);
}

void Recorder::publish(const rig::StereoFrame& frame, const loop::Annotations& annotations) {
  if (!active_.load(std::memory_order_acquire)) return;
  {
    std::lock_guard lock(mutex_);
    if (!session_ || stop_reason_ || !active_.load(std::memory_order_relaxed)) return;
    if (queue_.size() >= static_cast<std::size_t>(config_.queue_frames)) {
      ++session_->dropped;
      return;
    }
    queue_.push_back({frame, annotations});
  }
  wake_.notify_one();
}

RecordingInfo Recorder::liveInfo(const Session& s) const {
  RecordingInfo info;
  info.id = s.id;
  info.folder = s.writer->folder();
  info.bytes = s.bytes + s.session_bytes;
  info.frames = s.frames;
  info.seconds = s.seconds;
  info.dropped = s.dropped;
  info.recording = true;
  info.elapsed_s = secondsSince(s.started);
  info.started_utc = s.started_utc;
  return info;
}

StartOutcome Recorder::start(const StartRequest& request) {
  std::unique_lock lock(mutex_);
  if (session_)
    return {StartOutcome::Code::Busy, liveInfo(*session_),
            "a recording is running: " + session_->id};
  auto session = std::make_unique<Session>();
  session->max_seconds =
      std::min(request.max_seconds.value_or(config_.max_seconds), config_.max_seconds);
  session->max_bytes = std::min(request.max_bytes.value_or(config_.max_bytes), config_.max_bytes);
  session->others_bytes = catalog_.totalBytes();
  const std::int64_t room = config_.max_total_bytes - session->others_bytes;
  // Less room than a second of frames would take is no room.
  if (room < 64 * 1024) {
    return {StartOutcome::Code::Full,
            {},
            "the recordings in " + catalog_.dir() + " take " +
                std::to_string(session->others_bytes) + " bytes of recordings.max_total_bytes " +
                std::to_string(config_.max_total_bytes) +
                "; delete some (DELETE /api/recordings/{id})"};
  }
  session->total_binds = room < session->max_bytes;
  session->id = catalog_.newId();
  session->started_utc = utcNowIso();
  SessionStart start{session->id,
                     session->started_utc,
                     width_,
                     height_,
                     calibration_ ? calibration_() : nlohmann::json(nullptr),
                     session->max_seconds,
                     session->max_bytes};
  const std::string folder = (std::filesystem::path(catalog_.dir()) / session->id).string();
  try {
    session->writer =
        std::make_unique<RecordingWriter>(folder, sessionDocument(request.config, start));
  } catch (const std::exception& e) {
    return {StartOutcome::Code::Failed, {}, e.what()};
  }
  std::error_code ec;
  session->session_bytes = static_cast<std::int64_t>(
      std::filesystem::file_size(std::filesystem::path(folder) / rig::kSessionFile, ec));
  session->data_limit =
      std::min(session->max_bytes, room) - session->session_bytes - kSummaryReserveBytes;
  session_ = std::move(session);
  stop_reason_.reset();
  queue_.clear();
  active_.store(true, std::memory_order_release);
  return {StartOutcome::Code::Started, liveInfo(*session_), {}};
}

std::optional<RecordingInfo> Recorder::stop(const std::string& reason) {
  std::unique_lock lock(mutex_);
  if (!session_) return std::nullopt;
  const std::string id = session_->id;
  if (!stop_reason_) stop_reason_ = reason;
  wake_.notify_all();
  // The writer thread writes what is queued (bounded) and ends the session.
  finished_.wait(lock, [&] { return !session_ || session_->id != id; });
  if (!last_ || last_->id != id) return std::nullopt;
  return last_;
}

std::optional<RecordingInfo> Recorder::current() const {
  std::lock_guard lock(mutex_);
  if (!session_) return std::nullopt;
  return liveInfo(*session_);
}

std::optional<RecordingInfo> Recorder::lastFinished() const {
  std::lock_guard lock(mutex_);
  return last_;
}

std::vector<RecordingInfo> Recorder::list() const {
  std::vector<RecordingInfo> recordings = catalog_.list();
  const auto live = current();
  if (live) {
    auto it = std::find_if(recordings.begin(), recordings.end(),
                           [&](const RecordingInfo& r) { return r.id == live->id; });
    if (it != recordings.end()) {
      *it = *live;
      it->bytes = std::max(it->bytes, live->bytes);
    } else {
      recordings.push_back(*live);
    }
  }
  return recordings;
}

void Recorder::write(Session& session, const Item& item) {
  const rig::StereoFrame& frame = item.frame;
  std::array<std::shared_ptr<const std::vector<std::uint8_t>>, 2> jpegs{frame.left.encoded,
                                                                        frame.right.encoded};
  for (int eye = 0; eye < 2; ++eye) {
    if (jpegs[eye]) continue;
    const cv::Mat& image = eye == 0 ? frame.left.image : frame.right.image;
    jpegs[eye] = std::make_shared<const std::vector<std::uint8_t>>(
        hub::JpegEncoder::forThisThread().encode(image, config_.jpeg_quality));
  }
  rig::RecordedFrame recorded = recordedFrame(frame, item.annotations);
  RecordingWriter& writer = *session.writer;
  if (writer.frames() > 0 && recorded.timeS() - writer.firstTimeS() > session.max_seconds) {
    throw std::length_error("max_seconds");
  }
  if (!writer.append(*jpegs[0], *jpegs[1], std::move(recorded), session.data_limit)) {
    throw std::length_error(session.total_binds ? "max_total_bytes" : "max_bytes");
  }
}

void Recorder::finish(std::unique_lock<std::mutex>& lock, const std::string& reason) {
  // The session stays in place (start() answers busy, publish() refuses) until its files are
  // closed; only this thread ever removes it.
  active_.store(false, std::memory_order_release);
  queue_.clear();
  Session& session = *session_;
  const SessionSummary summary{session.writer->frames(),
                               session.writer->seconds(),
                               session.writer->bytes(),
                               session.dropped,
                               reason,
                               utcNowIso()};
  lock.unlock();
  std::string stopped_because = reason;
  try {
    session.writer->finish(toJson(summary));
  } catch (const std::exception& e) {
    stopped_because = reason + "; the summary was not written: " + e.what();
    std::cerr << "vergence-server: recording " << session.id << ": " << e.what() << std::endl;
  }
  RecordingInfo info = RecordingCatalog::describe(session.writer->folder());
  info.stopped_because = stopped_because;
  info.dropped = summary.dropped;
  lock.lock();
  session_.reset();
  stop_reason_.reset();
  last_ = info;
  finished_.notify_all();
}

void Recorder::run(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    wake_.wait(lock, stop, [&] { return !queue_.empty() || stop_reason_.has_value(); });
    if (!session_) continue;
    std::optional<std::string> ended;
    while (!queue_.empty() && !ended) {
      Item item = std::move(queue_.front());
      queue_.pop_front();
      Session& session = *session_;
      lock.unlock();
      try {
        write(session, item);
      } catch (const std::length_error& limit) {
        ended = limit.what();
      } catch (const std::exception& e) {
        ended = std::string("write error: ") + e.what();
      }
      lock.lock();
      session.bytes = session.writer->bytes();
      session.frames = session.writer->frames();
      session.seconds = session.writer->seconds();
    }
    if (!ended && stop_reason_) ended = *stop_reason_;
    if (ended) finish(lock, *ended);
  }
}

}  // namespace vergence::record
