// /api/sim: the simulated rig's ground truth and its target; 404 on hardware (no simulation).
#include <cmath>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/config/config_loader.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

json anglesJson(const geometry::HeadAngles& a) {
  return {{"pan", a.pan_deg}, {"tilt", a.tilt_deg}, {"left", a.left_deg}, {"right", a.right_deg}};
}

json simJson(const rig::SimulationState& s) {
  return {{"time_s", s.time_s},
          {"target_mm", {{"x", s.target_mm[0]}, {"y", s.target_mm[1]}, {"z", s.target_mm[2]}}},
          {"true_depth_mm", s.true_depth_mm},
          {"physical_deg", anglesJson(s.physical)},
          {"commanded_deg", anglesJson(s.commanded)},
          {"show", s.show},
          {"orientation_deg", s.orientation_deg},
          {"motion", s.motion},
          {"profile", s.profile}};
}

rig::SimulationControl* simulationOr404(Services& services, httplib::Response& res) {
  rig::SimulationControl* sim = services.rig.simulation();
  if (sim == nullptr) sendError(res, 404, "not simulated", "this rig is real hardware; /api/sim is only on the simulated rig");
  return sim;
}

// The point as {"x", "y", "z"} at the top (the short form), or position_mm as {x, y, z} or
// [x, y, z]; rewritten to the config file's array form.
bool normalisePosition(json& target, httplib::Response& res) {
  if (target.contains("x") || target.contains("y") || target.contains("z")) {
    if (target.contains("position_mm")) {
      sendError(res, 400, "bad value", "give the point as x, y, z or as position_mm, not both");
      return false;
    }
    json point = json::object();
    for (const char* axis : {"x", "y", "z"}) {
      if (target.contains(axis)) point[axis] = target[axis];
      target.erase(axis);
    }
    target["position_mm"] = point;
  }
  if (!target.contains("position_mm")) return true;
  json& p = target["position_mm"];
  if (p.is_object()) {
    json array = json::array();
    for (const char* axis : {"x", "y", "z"}) {
      if (!p.contains(axis)) {
        sendError(res, 400, "bad value", std::string("position_mm.") + axis + " is missing");
        return false;
      }
      array.push_back(p[axis]);
    }
    p = array;
  }
  return true;
}

void handlePutTarget(const httplib::Request& req, httplib::Response& res, Services& services) {
  rig::SimulationControl* sim = simulationOr404(services, res);
  if (sim == nullptr) return;
  auto body = parseObjectBody(req, res);
  if (!body || !normalisePosition(*body, res)) return;
  const rig::SimulationState state = sim->simulationState();
  // Start from where the target is now and what it shows, so a bare {"motion": "circle"}
  // circles around it and {"show": "chessboard"} swaps the face for the board where it is.
  json target = {{"motion", "fixed"},
                 {"position_mm", {state.target_mm[0], state.target_mm[1], state.target_mm[2]}},
                 {"show", state.show},
                 {"orientation_deg", state.orientation_deg}};
  target.merge_patch(*body);
  Config parsed;
  try {
    parsed = configFromJson({{"sim", {{"target", target}}}});
  } catch (const ConfigError& e) {
    sendError(res, 400, "bad value", e.what());
    return;
  }
  // Fixed is a motion like the others here: what the board shows and its turn come with it.
  sim->setTargetMotion(parsed.sim.target);
  sendJson(res, simJson(sim->simulationState()));
}

}  // namespace

void registerSimRoutes(Router& router, Services& services) {
  json get_op = doc::operation("Simulated rig: true target position and depth, physical servo angles", "sim");
  doc::withError(get_op, 404, "not a simulated rig");
  router.add(Method::Get, "/api/sim", get_op, [&](const httplib::Request&, httplib::Response& res) {
    if (rig::SimulationControl* sim = simulationOr404(services, res)) sendJson(res, simJson(sim->simulationState()));
  });

  json put_op = doc::operation("Place the simulated target (held still) or set its motion", "sim");
  doc::withBody(put_op,
                doc::objectSchema({{"x", doc::numberSchema()}, {"y", doc::numberSchema()}, {"z", doc::numberSchema()},
                                   {"position_mm", doc::objectSchema({{"x", doc::numberSchema()}, {"y", doc::numberSchema()}, {"z", doc::numberSchema()}})},
                                   {"motion", {{"type", "string"}, {"enum", {"fixed", "line", "circle", "figure_eight", "random_walk"}}}},
                                   {"speed_mm_s", doc::numberSchema()},
                                   {"width_mm", doc::numberSchema()},
                                   {"height_mm", doc::numberSchema()},
                                   {"show", {{"type", "string"}, {"enum", {"face", "chessboard"}}}},
                                   {"orientation_deg", {{"type", "array"}, {"items", doc::numberSchema()}, {"minItems", 3}, {"maxItems", 3}}}}));
  doc::withError(put_op, 404, "not a simulated rig");
  router.add(Method::Put, "/api/sim/target", put_op,
             [&](const httplib::Request& req, httplib::Response& res) { handlePutTarget(req, res, services); });
}

}  // namespace vergence::api
