// Experiments beside the live loop, for the API: at most one runs, on its own thread, watching
// the loop's statuses through a subscription (it never steps the loop, which runs on the loop's
// own thread). On the simulated rig the target is placed by the simulation; on real hardware
// the experiment waits before each placement for the operator's Next. Finished ones are kept
// (the newest few) with their results.
//
// Threads: start/stop/next/describe/list/figure are called from HTTP threads; the worker
// updates its record under the manager's mutex; nothing holds that mutex across a wait.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "vergence/config/config.hpp"
#include "vergence/experiment/depth_experiment.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::experiment {

struct ExperimentAnswer {
  enum class Code { Ok, BadRequest, NotFound, Conflict };
  Code code = Code::Ok;
  std::string error;
  std::string detail;
  nlohmann::json body;  // the experiment's description when Ok
  bool isOk() const { return code == Code::Ok; }
};

class ExperimentManager {
 public:
  // Finished experiments kept for GET.
  static constexpr std::size_t kKept = 20;

  ExperimentManager(loop::ControlLoop& loop, rig::Rig& rig, const Config& config);
  ~ExperimentManager();
  ExperimentManager(const ExperimentManager&) = delete;
  ExperimentManager& operator=(const ExperimentManager&) = delete;

  // Conflict while one runs, BadRequest naming the option; Ok with its description (201).
  ExperimentAnswer start(const DepthExperimentOptions& options);
  ExperimentAnswer describe(const std::string& id) const;
  nlohmann::json list() const;
  // Stops a running experiment (waits for its thread, a frame or so) or forgets a finished one.
  ExperimentAnswer remove(const std::string& id);
  // The operator has placed the target (hardware): Conflict when nothing was asked.
  ExperimentAnswer next(const std::string& id);
  // figure_4_2 or figure_5_1 as SVG; nullopt for an unknown id or name.
  std::optional<std::string> figure(const std::string& id, const std::string& name) const;
  // Stops whatever runs; the server calls it before it stops the loop.
  void shutdown();

 private:
  struct Record;
  void run(std::stop_token stop, std::shared_ptr<Record> record);
  nlohmann::json describeLocked(const Record& record) const;
  std::shared_ptr<Record> find(const std::string& id) const;

  loop::ControlLoop& loop_;
  rig::Rig& rig_;
  Config config_;

  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<Record>> records_;  // newest last
  std::shared_ptr<Record> running_;
  std::uint64_t next_id_ = 1;
  std::mutex worker_mutex_;  // taken before mutex_ when both are needed; guards worker_
  std::jthread worker_;      // last: it uses everything above
};

}  // namespace vergence::experiment
