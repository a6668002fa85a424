// Status and the commands a person or a script gives the head: mode, recenter, jog, look, fixate.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/look_request.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/status_documents.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

// Answers with the status after a command, or with the command's error.
void answerWithStatus(const loop::CommandResult& result, const Services& services, httplib::Response& res) {
  if (answerCommand(result, res)) sendJson(res, statusJson(services));
}

void handleMode(const httplib::Request& req, httplib::Response& res, Services& services) {
  const auto body = parseObjectBody(req, res);
  if (!body) return;
  const auto it = body->find("mode");
  const auto modes = loop::ControlLoop::modes();
  std::string valid;
  for (const auto& m : modes) valid += (valid.empty() ? "" : ", ") + m;
  if (it == body->end() || !it->is_string()) {
    sendError(res, 400, "bad value", "mode must be one of " + valid);
    return;
  }
  if (std::find(modes.begin(), modes.end(), it->get<std::string>()) == modes.end()) {
    sendError(res, 400, "bad value", "mode \"" + it->get<std::string>() + "\" is not one of " + valid);
    return;
  }
  answerWithStatus(services.loop.setMode(it->get<std::string>()), services, res);
}

void handleJog(const httplib::Request& req, httplib::Response& res, Services& services) {
  const auto body = parseObjectBody(req, res);
  if (!body) return;
  const auto it = body->find("joint");
  const auto joint = it != body->end() && it->is_string() ? jointFromName(it->get<std::string>()) : std::nullopt;
  if (!joint) {
    sendError(res, 400, "bad value", "joint must be one of pan, tilt, left, right");
    return;
  }
  const auto delta = requireNumber(*body, "delta_deg", res);
  if (!delta) return;
  answerWithStatus(services.loop.jog(*joint, *delta), services, res);
}

void handleLook(const httplib::Request& req, httplib::Response& res, Services& services) {
  const auto body = parseObjectBody(req, res);
  if (!body) return;
  const auto request = parseLookRequest(*body);
  if (const auto* error = std::get_if<std::string>(&request)) {
    sendError(res, 400, "bad value", *error);
    return;
  }
  answerWithStatus(applyLook(services.loop, std::get<LookRequest>(request)), services, res);
}

json pointSchema() {
  return doc::objectSchema({{"x", doc::numberSchema()}, {"y", doc::numberSchema()}, {"z", doc::numberSchema()}},
                           {"x", "y", "z"});
}

}  // namespace

void registerControlRoutes(Router& router, Services& services) {
  router.add(Method::Get, "/api/status", doc::operation("The loop's state (contract)", "control"),
             [&](const httplib::Request&, httplib::Response& res) { sendJson(res, statusJson(services)); });

  json mode_op = doc::operation("Switch the control mode", "control");
  doc::withBody(mode_op, doc::objectSchema({{"mode", {{"type", "string"}, {"enum", loop::ControlLoop::modes()}}}}, {"mode"}));
  router.add(Method::Put, "/api/mode", mode_op,
             [&](const httplib::Request& req, httplib::Response& res) { handleMode(req, res, services); });

  router.add(Method::Post, "/api/recenter", doc::operation("All joints to neutral", "control"),
             [&](const httplib::Request&, httplib::Response& res) {
               answerWithStatus(services.loop.recenter(), services, res);
             });

  json jog_op = doc::operation("Move one joint by an angle (manual mode)", "control");
  doc::withBody(jog_op, doc::objectSchema({{"joint", {{"type", "string"}, {"enum", {"pan", "tilt", "left", "right"}}}},
                                           {"delta_deg", doc::numberSchema()}},
                                          {"joint", "delta_deg"}));
  doc::withError(jog_op, 409, "not in manual mode");
  router.add(Method::Post, "/api/jog", jog_op,
             [&](const httplib::Request& req, httplib::Response& res) { handleJog(req, res, services); });

  json look_op = doc::operation("Look at a 3D point (head frame, mm) or at a pixel of one eye (manual mode)", "control");
  doc::withBody(look_op, {{"oneOf",
                           {doc::objectSchema({{"point_mm", pointSchema()}}, {"point_mm"}),
                            doc::objectSchema({{"eye", {{"type", "string"}, {"enum", {"left", "right"}}}},
                                               {"pixel", doc::objectSchema({{"x", doc::numberSchema()}, {"y", doc::numberSchema()}}, {"x", "y"})},
                                               {"depth_mm", doc::numberSchema()}},
                                              {"eye", "pixel"})}}});
  doc::withError(look_op, 409, "not in manual mode");
  router.add(Method::Post, "/api/look", look_op,
             [&](const httplib::Request& req, httplib::Response& res) { handleLook(req, res, services); });

  json fixate_op = doc::operation("One geometric fixation on the face in view (the seed's space key)", "control");
  doc::withError(fixate_op, 409, "refused in this mode");
  doc::withError(fixate_op, 503, "no face to fixate");
  router.add(Method::Post, "/api/fixate", fixate_op,
             [&](const httplib::Request&, httplib::Response& res) {
               answerWithStatus(services.loop.fixate(), services, res);
             });

  router.add(Method::Get, "/api/depth", doc::operation("Recent depth readings for the plot", "control"),
             [&](const httplib::Request&, httplib::Response& res) {
               json samples = json::array();
               for (const auto& sample : services.loop.depthHistory()) samples.push_back(loop::toJson(sample));
               sendJson(res, {{"samples", samples}});
             });
}

}  // namespace vergence::api
