// One experiment at a time beside the live loop, its progress and results for the API.
#include "vergence/experiment/experiment_manager.hpp"

#include <chrono>
#include <condition_variable>
#include <ctime>
#include <iostream>

#include "vergence/experiment/depth_figures.hpp"
#include "vergence/experiment/depth_report.hpp"
#include "vergence/experiment/depth_summary.hpp"
#include "vergence/experiment/loop_observer.hpp"
#include "vergence/experiment/target_placer.hpp"

namespace vergence::experiment {

namespace {

using nlohmann::json;

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

ExperimentAnswer answer(ExperimentAnswer::Code code, std::string error, std::string detail) {
  return {code, std::move(error), std::move(detail), nullptr};
}

ExperimentAnswer notFound(const std::string& id) {
  return answer(ExperimentAnswer::Code::NotFound, "no such experiment",
                "no experiment \"" + id + "\"; GET /api/experiments lists them");
}

json optionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

}  // namespace

struct ExperimentManager::Record {
  std::string id;
  DepthExperimentOptions options;
  Config config;                  // as the loop ran when it started (runtime baseline and FoV)
  std::string label;              // the simulated profile, or "hardware"
  std::string state = "running";  // running | stopping | done | stopped | failed
  DepthProgress progress;
  DepthExperimentResult result;  // the trials so far, then how it ended
  std::string started_at;
  std::string previous_mode;
  std::shared_ptr<OperatorPlacer> operator_placer;  // real hardware only
  std::condition_variable finished;
};

ExperimentManager::ExperimentManager(loop::ControlLoop& loop, rig::Rig& rig, const Config& config)
    : loop_(loop), rig_(rig), config_(config) {}

ExperimentManager::~ExperimentManager() {
  shutdown();
}

void ExperimentManager::shutdown() {
  std::lock_guard worker_lock(worker_mutex_);
  if (worker_.joinable()) {
    worker_.request_stop();
    worker_.join();
  }
}

std::shared_ptr<ExperimentManager::Record> ExperimentManager::find(const std::string& id) const {
  for (const auto& r : records_) {
    if (r->id == id) return r;
  }
  return nullptr;
}

ExperimentAnswer ExperimentManager::start(const DepthExperimentOptions& options) {
  if (std::string why = optionsProblem(options); !why.empty()) {
    return answer(ExperimentAnswer::Code::BadRequest, "bad experiment option", why);
  }
  auto record = std::make_shared<Record>();
  std::lock_guard worker_lock(worker_mutex_);
  {
    std::lock_guard lock(mutex_);
    if (running_) {
      return answer(ExperimentAnswer::Code::Conflict, "an experiment is running",
                    "experiment " + running_->id + " runs; DELETE /api/experiments/" +
                        running_->id + " stops it");
    }
    record->id = std::to_string(next_id_++);
    record->options = options;
    record->config = config_;
    const loop::RuntimeParameters now = loop_.runtimeParameters();
    record->config.rig.baseline_mm = now.baseline_mm;
    record->config.cameras.hfov_deg = now.hfov_deg;
    record->previous_mode = loop_.status().mode;
    record->started_at = utcNow();
    record->progress.trials_total =
        options.distances_mm.size() * static_cast<std::size_t>(options.samples);
    record->progress.phase = "starting";
    record->result.options = options;
    if (rig::SimulationControl* sim = rig_.simulation()) {
      record->label = sim->simulationState().profile;
    } else {
      record->label = "hardware";
      record->operator_placer = std::make_shared<OperatorPlacer>();
    }
    records_.push_back(record);
    while (records_.size() > kKept) records_.pop_front();
    running_ = record;
  }
  if (worker_.joinable()) worker_.join();  // the previous one has finished its record already
  worker_ = std::jthread([this, record](std::stop_token stop) { run(stop, record); });
  std::lock_guard lock(mutex_);
  return {ExperimentAnswer::Code::Ok, {}, {}, describeLocked(*record)};
}

void ExperimentManager::run(std::stop_token stop, std::shared_ptr<Record> record) {
  DepthExperimentResult result;
  try {
    LiveObserver observer(loop_);
    std::stop_callback wake(stop, [&observer] { observer.close(); });
    std::unique_ptr<TargetPlacer> simulated;
    TargetPlacer* placer = record->operator_placer.get();
    if (rig::SimulationControl* sim = rig_.simulation()) {
      simulated = std::make_unique<SimulatedPlacer>(*sim);
      placer = simulated.get();
    }
    Bench bench{loop_, observer, *placer, rig_.clock()};
    DepthCallbacks callbacks;
    callbacks.progress = [&](const DepthProgress& p) {
      std::lock_guard lock(mutex_);
      record->progress = p;
    };
    callbacks.trial = [&](const DepthTrial& t) {
      std::lock_guard lock(mutex_);
      record->result.trials.push_back(t);
    };
    result = runDepthExperiment(bench, record->options, stop, callbacks);
  } catch (const std::exception& e) {
    // Nothing may reach std::terminate from a worker; the experiment ends with the reason.
    std::cerr << "vergence: experiment " << record->id << " failed: " << e.what() << std::endl;
    result.options = record->options;
    result.error = std::string("internal error: ") + e.what();
  }
  // Back to the mode the head had, unless someone chose another meanwhile.
  if (loop_.status().mode == record->options.mode) loop_.setMode(record->previous_mode);
  std::lock_guard lock(mutex_);
  if (result.trials.empty()) result.trials = record->result.trials;
  record->result = std::move(result);
  record->state = record->result.complete ? "done" : (stop.stop_requested() ? "stopped" : "failed");
  if (running_ == record) running_.reset();
  record->finished.notify_all();
}

json ExperimentManager::describeLocked(const Record& r) const {
  const DepthSummary summary = summarise(r.result, r.config, r.label);
  json trials = json::array();
  for (const DepthTrial& t : r.result.trials) trials.push_back(trialJson(t));
  const DepthProgress& p = r.progress;
  std::optional<std::string> prompt;
  if (r.operator_placer) prompt = r.operator_placer->prompt();
  const std::string base = "/api/experiments/" + r.id;
  return {
      {"id", r.id},
      {"protocol", "depth"},
      {"state", r.state},
      {"started_at", r.started_at},
      {"label", r.label},
      {"options",
       {{"mode", r.options.mode},
        {"distances_mm", r.options.distances_mm},
        {"samples", r.options.samples},
        {"max_frames", r.options.limits.max_frames},
        {"read_frames", r.options.limits.read_frames}}},
      {"progress",
       {{"trials_done", p.trials_done},
        {"trials_total", p.trials_total},
        {"fraction", p.trials_total
                         ? static_cast<double>(p.trials_done) / static_cast<double>(p.trials_total)
                         : 0.0},
        {"sample", p.sample + 1},
        {"distance_mm", p.distance_mm},
        {"phase", r.state == "running" ? (prompt ? "waiting for the operator" : p.phase) : r.state},
        {"elapsed_s", p.elapsed_s},
        {"eta_s", optionalJson(p.eta_s)}}},
      {"prompt", prompt ? json(*prompt) : json(nullptr)},
      {"error", r.result.error.empty() ? json(nullptr) : json(r.result.error)},
      {"summary", summaryJson(summary)},
      {"table", depthTable(summary)},
      {"trials", trials},
      {"figures",
       {{"figure_4_2", base + "/figure_4_2.svg"}, {"figure_5_1", base + "/figure_5_1.svg"}}}};
}

ExperimentAnswer ExperimentManager::describe(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto record = find(id);
  if (!record) return notFound(id);
  return {ExperimentAnswer::Code::Ok, {}, {}, describeLocked(*record)};
}

json ExperimentManager::list() const {
  std::lock_guard lock(mutex_);
  json items = json::array();
  for (const auto& r : records_) {
    const DepthSummary summary = summarise(r->result, r->config, r->label);
    items.push_back(
        {{"id", r->id},
         {"protocol", "depth"},
         {"state", r->state},
         {"mode", r->options.mode},
         {"label", r->label},
         {"started_at", r->started_at},
         {"trials_done", r->result.trials.size()},
         {"trials_total", r->progress.trials_total},
         {"equation_5_1_cm", summary.readings + summary.failures > 0 ? json(summary.equation_5_1_cm)
                                                                     : json(nullptr)}});
  }
  return {{"experiments", items}, {"running", running_ ? json(running_->id) : json(nullptr)}};
}

ExperimentAnswer ExperimentManager::remove(const std::string& id) {
  std::unique_lock lock(mutex_);
  const auto record = find(id);
  if (!record) return notFound(id);
  if (record == running_) {
    record->state = "stopping";
    lock.unlock();
    {
      std::lock_guard worker_lock(worker_mutex_);  // start() has handed the record its thread
      worker_.request_stop();
    }
    lock.lock();
    record->finished.wait(lock, [&] { return running_ != record; });
    return {ExperimentAnswer::Code::Ok, {}, {}, describeLocked(*record)};
  }
  json body = describeLocked(*record);
  std::erase(records_, record);
  body["state"] = "deleted";
  return {ExperimentAnswer::Code::Ok, {}, {}, body};
}

ExperimentAnswer ExperimentManager::next(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto record = find(id);
  if (!record) return notFound(id);
  if (record != running_ || !record->operator_placer || !record->operator_placer->confirm()) {
    return answer(ExperimentAnswer::Code::Conflict, "nothing to confirm",
                  record->operator_placer
                      ? "the experiment is not waiting for the operator"
                      : "on the simulated rig the server places the target itself");
  }
  return {ExperimentAnswer::Code::Ok, {}, {}, describeLocked(*record)};
}

std::optional<std::string> ExperimentManager::figure(const std::string& id,
                                                     const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto record = find(id);
  if (!record) return std::nullopt;
  const DepthSummary summary = summarise(record->result, record->config, record->label);
  if (name == "figure_4_2") return meanErrorFigureSvg(summary);
  if (name == "figure_5_1") return accuracyFigureSvg({summary});
  return std::nullopt;
}

}  // namespace vergence::experiment
