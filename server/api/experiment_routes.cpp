// /api/experiments: the seed's depth experiment run by the server beside the live loop, its
// progress and results so far, the operator's Next on real hardware, and the SVG figures.
#include <cmath>
#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/experiment/protocol.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

std::optional<int> wholeNumber(const json& body, const std::string& key, int min, int max,
                               httplib::Response& res) {
  const json& v = body.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) ||
      v.get<double>() != std::floor(v.get<double>()) || v.get<double>() < min ||
      v.get<double>() > max) {
    sendError(
        res, 400, "bad value",
        key + " must be a whole number from " + std::to_string(min) + " to " + std::to_string(max));
    return std::nullopt;
  }
  return v.get<int>();
}

std::optional<std::vector<double>> distances(const json& body, const std::string& key,
                                             double scale_to_mm, httplib::Response& res) {
  const json& v = body.at(key);
  if (!v.is_array()) {
    sendError(res, 400, "bad value", key + " must be an array of numbers");
    return std::nullopt;
  }
  std::vector<double> mm;
  for (const json& item : v) {
    if (!item.is_number() || !std::isfinite(item.get<double>())) {
      sendError(res, 400, "bad value", key + " must be an array of finite numbers");
      return std::nullopt;
    }
    mm.push_back(item.get<double>() * scale_to_mm);
  }
  if (std::string why = experiment::distancesProblem(mm); !why.empty()) {
    sendError(res, 400, "bad value", key + ": " + why);
    return std::nullopt;
  }
  return mm;
}

// The options as the body gives them (no body: the seed's protocol in geometric mode).
std::optional<experiment::DepthExperimentOptions> readOptions(const httplib::Request& req,
                                                              httplib::Response& res) {
  experiment::DepthExperimentOptions options;
  if (req.body.empty()) return options;
  const auto body = parseObjectBody(req, res);
  if (!body) return std::nullopt;
  for (const auto& [key, value] : body->items()) {
    if (key == "protocol") {
      if (value != "depth") {
        sendError(res, 400, "bad value", "protocol must be \"depth\"");
        return std::nullopt;
      }
    } else if (key == "mode") {
      if (!value.is_string()) {
        sendError(res, 400, "bad value", "mode must be a string");
        return std::nullopt;
      }
      options.mode = value.get<std::string>();
    } else if (key == "samples") {
      const auto n = wholeNumber(*body, key, 1, 50, res);
      if (!n) return std::nullopt;
      options.samples = *n;
    } else if (key == "distances_cm" || key == "distances_mm") {
      if (body->contains("distances_cm") && body->contains("distances_mm")) {
        sendError(res, 400, "bad value", "give distances_cm or distances_mm, not both");
        return std::nullopt;
      }
      const auto list = distances(*body, key, key == "distances_cm" ? 10.0 : 1.0, res);
      if (!list) return std::nullopt;
      options.distances_mm = *list;
    } else if (key == "max_frames") {
      const auto n = wholeNumber(*body, key, 1, 100000, res);
      if (!n) return std::nullopt;
      options.limits.max_frames = *n;
    } else if (key == "read_frames") {
      const auto n = wholeNumber(*body, key, 0, 100, res);
      if (!n) return std::nullopt;
      options.limits.read_frames = *n;
    } else {
      sendError(res, 400, "unknown key",
                "\"" + key +
                    "\" is not an experiment option (protocol, mode, samples, "
                    "distances_cm, distances_mm, max_frames, read_frames)");
      return std::nullopt;
    }
  }
  return options;
}

int statusFor(experiment::ExperimentAnswer::Code code) {
  switch (code) {
    case experiment::ExperimentAnswer::Code::Ok:
      return 200;
    case experiment::ExperimentAnswer::Code::BadRequest:
      return 400;
    case experiment::ExperimentAnswer::Code::NotFound:
      return 404;
    case experiment::ExperimentAnswer::Code::Conflict:
      return 409;
  }
  return 500;
}

void reply(const experiment::ExperimentAnswer& answer, httplib::Response& res,
           int ok_status = 200) {
  if (answer.isOk()) {
    sendJson(res, answer.body, ok_status);
  } else {
    sendError(res, statusFor(answer.code), answer.error, answer.detail);
  }
}

json idParameter(json op) {
  doc::withParameter(op, "id", "path", {{"type", "string"}, {"examples", {"1"}}},
                     "the experiment's id");
  doc::withError(op, 404, "no such experiment");
  return op;
}

}  // namespace

void registerExperimentRoutes(Router& router, Services& services) {
  experiment::ExperimentManager& experiments = services.experiments;

  router.add(
      Method::Get, "/api/experiments",
      doc::operation("Experiments: the running one and the last few", "experiments"),
      [&](const httplib::Request&, httplib::Response& res) { sendJson(res, experiments.list()); });

  json start =
      doc::operation("Start the seed's depth experiment beside the live loop (options in the body)",
                     "experiments");
  doc::withBody(start, doc::objectSchema(
                           {{"protocol", {{"type", "string"}, {"enum", {"depth"}}}},
                            {"mode", {{"type", "string"}}},
                            {"samples", {{"type", "integer"}, {"minimum", 1}, {"maximum", 50}}},
                            {"distances_cm", {{"type", "array"}, {"items", doc::numberSchema()}}},
                            {"distances_mm", {{"type", "array"}, {"items", doc::numberSchema()}}},
                            {"max_frames", {{"type", "integer"}, {"minimum", 1}}},
                            {"read_frames", {{"type", "integer"}, {"minimum", 0}}}}));
  start["responses"]["201"] = start["responses"]["200"];
  start["responses"].erase("200");
  doc::withError(start, 400, "a bad option, named");
  doc::withError(start, 409, "an experiment is running");
  router.add(Method::Post, "/api/experiments", start,
             [&](const httplib::Request& req, httplib::Response& res) {
               const auto options = readOptions(req, res);
               if (!options) return;
               reply(experiments.start(*options), res, 201);
             });

  router.add(Method::Get, "/api/experiments/{id}",
             idParameter(doc::operation(
                 "An experiment: progress, the operator's prompt, results so far", "experiments")),
             [&](const httplib::Request& req, httplib::Response& res) {
               reply(experiments.describe(req.matches[1]), res);
             });

  router.add(Method::Delete, "/api/experiments/{id}",
             idParameter(doc::operation("Stop a running experiment (or forget a finished one)",
                                        "experiments")),
             [&](const httplib::Request& req, httplib::Response& res) {
               reply(experiments.remove(req.matches[1]), res);
             });

  json next = idParameter(doc::operation(
      "Real hardware: the operator has placed the target as prompted", "experiments"));
  doc::withError(next, 409, "the experiment is not waiting for the operator");
  router.add(Method::Post, "/api/experiments/{id}/next", next,
             [&](const httplib::Request& req, httplib::Response& res) {
               reply(experiments.next(req.matches[1]), res);
             });

  json figure =
      idParameter(doc::operation("An experiment's figure as SVG (the seed's figures 4.2 and 5.1)",
                                 "experiments", "image/svg+xml"));
  doc::withParameter(figure, "figure", "path",
                     {{"type", "string"}, {"enum", {"figure_4_2", "figure_5_1"}}}, "which figure");
  router.add(
      Method::Get, "/api/experiments/{id}/{figure}.svg", figure,
      [&](const httplib::Request& req, httplib::Response& res) {
        const auto svg = experiments.figure(req.matches[1], req.matches[2]);
        if (!svg) {
          sendError(res, 404, "no such figure",
                    "figure_4_2.svg or figure_5_1.svg of an experiment GET /api/experiments lists");
          return;
        }
        res.set_header("Cache-Control", "no-cache");
        res.set_content(*svg, "image/svg+xml");
      },
      RouteOptions().tokenInQuery());  // shown in an <img>, which sends no Authorization
}

}  // namespace vergence::api
