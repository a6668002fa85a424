// /api/recordings: start, stop, list and delete recordings of the cameras and the loop's
// decisions (the contract's "Recordings"); the writing itself is record::Recorder's.
#include <cmath>
#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

json limitsJson(const RecordingsConfig& c) {
  return {{"max_seconds", c.max_seconds},
          {"max_bytes", c.max_bytes},
          {"max_total_bytes", c.max_total_bytes}};
}

json listJson(const record::Recorder& recorder) {
  json recordings = json::array();
  std::int64_t total = 0;
  for (const auto& info : recorder.list()) {
    recordings.push_back(record::toJson(info));
    total += info.bytes;
  }
  const auto current = recorder.current();
  const auto last = recorder.lastFinished();
  return {{"recordings", recordings},
          {"current", current ? record::toJson(*current) : json(nullptr)},
          {"last_finished", last ? record::toJson(*last) : json(nullptr)},
          {"dir", recorder.catalog().dir()},
          {"total_bytes", total},
          {"limits", limitsJson(recorder.config())}};
}

// The optional body of POST: lower limits for this one recording.
bool readStartBody(const httplib::Request& req, httplib::Response& res,
                   const RecordingsConfig& limits, record::StartRequest& request) {
  if (req.body.empty()) return true;
  const auto body = parseObjectBody(req, res);
  if (!body) return false;
  for (const auto& [key, value] : body->items()) {
    if (key == "max_seconds") {
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() <= 0 ||
          value.get<double>() > limits.max_seconds) {
        sendError(res, 400, "bad value",
                  "max_seconds: " + jsonText(value) + " is not a number in (0, " +
                      jsonText(limits.max_seconds) + "] (recordings.max_seconds)");
        return false;
      }
      request.max_seconds = value.get<double>();
    } else if (key == "max_bytes") {
      if (!value.is_number_integer() || value.get<long long>() <= 0 ||
          value.get<long long>() > limits.max_bytes) {
        sendError(res, 400, "bad value",
                  "max_bytes: " + jsonText(value) + " is not an integer in 1.." +
                      std::to_string(limits.max_bytes) + " (recordings.max_bytes)");
        return false;
      }
      request.max_bytes = value.get<std::int64_t>();
    } else {
      sendError(res, 400, "bad value", key + ": unknown key (max_seconds and max_bytes are)");
      return false;
    }
  }
  return true;
}

void handleStart(const httplib::Request& req, httplib::Response& res, Services& services) {
  record::StartRequest request;
  if (!readStartBody(req, res, services.recorder.config(), request)) return;
  request.config = services.config.get();
  request.config.control.mode = services.loop.status().mode;
  const record::StartOutcome outcome = services.recorder.start(request);
  switch (outcome.code) {
    case record::StartOutcome::Code::Started:
      res.set_header("Location", "/api/recordings/" + outcome.info.id);
      sendJson(res, record::toJson(outcome.info), 201);
      return;
    case record::StartOutcome::Code::Busy:
      sendError(res, 409, "a recording is running",
                outcome.detail + "; DELETE /api/recordings/current stops it");
      return;
    case record::StartOutcome::Code::Full:
      sendError(res, 507, "recordings.max_total_bytes reached", outcome.detail);
      return;
    case record::StartOutcome::Code::Failed:
      sendError(res, 500, "cannot record", outcome.detail);
      return;
  }
}

void handleStop(httplib::Response& res, Services& services) {
  const auto info = services.recorder.stop();
  if (!info) {
    sendError(res, 404, "no recording is running", "POST /api/recordings starts one");
    return;
  }
  sendJson(res, record::toJson(*info));
}

void handleGetOne(const httplib::Request& req, httplib::Response& res, Services& services) {
  const std::string id = req.matches[1];
  if (id == "current") {
    const auto current = services.recorder.current();
    if (current)
      sendJson(res, record::toJson(*current));
    else
      sendError(res, 404, "no recording is running", "POST /api/recordings starts one");
    return;
  }
  for (const auto& info : services.recorder.list()) {
    if (info.id == id) {
      sendJson(res, record::toJson(info));
      return;
    }
  }
  sendError(res, 404, "no such recording",
            "no recording \"" + id + "\" in " + services.recorder.catalog().dir());
}

void handleDelete(const httplib::Request& req, httplib::Response& res, Services& services) {
  const std::string id = req.matches[1];
  if (id == "current") {
    handleStop(res, services);
    return;
  }
  const auto current = services.recorder.current();
  if (current && current->id == id) {
    sendError(res, 409, "the recording is running",
              "DELETE /api/recordings/current stops it first");
    return;
  }
  std::string why;
  switch (services.recorder.catalog().remove(id, why)) {
    case record::RecordingCatalog::Removal::Removed:
      sendJson(res, {{"deleted", id}});
      return;
    case record::RecordingCatalog::Removal::NotFound:
      sendError(res, 404, "no such recording",
                "no recording \"" + id + "\" in " + services.recorder.catalog().dir());
      return;
    case record::RecordingCatalog::Removal::Failed:
      sendError(res, 500, "cannot delete", why);
      return;
  }
}

}  // namespace

void registerRecordingRoutes(Router& router, Services& services) {
  router.add(Method::Get, "/api/recordings",
             doc::operation("Every recording with its size and length, the running one, the limits",
                            "recordings"),
             [&](const httplib::Request&, httplib::Response& res) {
               sendJson(res, listJson(services.recorder));
             });

  json start_op =
      doc::operation("Start recording both cameras and the loop's decisions", "recordings");
  doc::withBody(start_op, doc::objectSchema({{"max_seconds", doc::numberSchema()},
                                             {"max_bytes", {{"type", "integer"}}}}));
  start_op["requestBody"]["required"] = false;  // no body: the configured limits
  start_op["responses"].erase("200");
  start_op["responses"]["201"] = {{"description", "started: id and folder (absolute)"}};
  doc::withError(start_op, 409, "a recording is running");
  doc::withError(start_op, 507, "the recordings folder is at recordings.max_total_bytes");
  router.add(Method::Post, "/api/recordings", start_op,
             [&](const httplib::Request& req, httplib::Response& res) {
               handleStart(req, res, services);
             });

  json stop_op = doc::operation("Stop the running recording", "recordings");
  doc::withError(stop_op, 404, "no recording is running");
  router.add(Method::Delete, "/api/recordings/current", stop_op,
             [&](const httplib::Request&, httplib::Response& res) { handleStop(res, services); });

  json one_op = doc::operation("One recording (current: the running one)", "recordings");
  doc::withParameter(one_op, "id", "path",
                     {{"type", "string"}, {"examples", json::array({"current"})}},
                     "the recording's id", true);
  doc::withError(one_op, 404, "no such recording");
  router.add(Method::Get, "/api/recordings/{id}", one_op,
             [&](const httplib::Request& req, httplib::Response& res) {
               handleGetOne(req, res, services);
             });

  json delete_op = doc::operation("Delete a finished recording's folder", "recordings");
  doc::withParameter(delete_op, "id", "path",
                     {{"type", "string"}, {"examples", json::array({"current"})}},
                     "the recording's id", true);
  doc::withError(delete_op, 404, "no such recording");
  doc::withError(delete_op, 409, "the recording is running");
  router.add(Method::Delete, "/api/recordings/{id}", delete_op,
             [&](const httplib::Request& req, httplib::Response& res) {
               handleDelete(req, res, services);
             });
}

}  // namespace vergence::api
