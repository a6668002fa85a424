// /api/calibration: samples of the face at known places, the fit, the parameters in use, and
// going back to the configuration's nominal head (contract, "Calibration").
#include <cmath>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/calibration/calibration_json.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

// {"distance_mm": D} (straight ahead) or {"point_mm": {x, y, z}}; nullopt after answering 400.
std::optional<std::pair<cv::Vec3d, bool>> readPlace(const json& body, httplib::Response& res) {
  const bool distance = body.contains("distance_mm"), point = body.contains("point_mm");
  if (distance == point) {
    sendError(res, 400, "bad body", "give distance_mm (straight ahead) or point_mm {x, y, z}, one of them");
    return std::nullopt;
  }
  for (const auto& [key, value] : body.items()) {
    if (key != "distance_mm" && key != "point_mm" && key != "pan_step_deg") {
      sendError(res, 400, "bad body",
                "unknown key " + key + " (distance_mm or point_mm, optional pan_step_deg)");
      return std::nullopt;
    }
  }
  if (distance) {
    const auto d = requireNumber(body, "distance_mm", res);
    if (!d) return std::nullopt;
    if (*d <= 0) {
      sendError(res, 400, "bad value", "distance_mm must be positive (mm ahead of the head)");
      return std::nullopt;
    }
    return std::pair{cv::Vec3d(0, 0, *d), true};
  }
  const json& p = body.at("point_mm");
  if (!p.is_object()) {
    sendError(res, 400, "bad value", "point_mm must be an object {x, y, z}");
    return std::nullopt;
  }
  cv::Vec3d v;
  for (int i = 0; i < 3; ++i) {
    const std::string axis(1, "xyz"[i]);
    const auto n = requireNumber(p, axis, res);
    if (!n) return std::nullopt;
    v[i] = *n;
  }
  if (v[2] <= 0) {
    sendError(res, 400, "bad value", "point_mm.z must be in front of the head (> 0)");
    return std::nullopt;
  }
  return std::pair{v, false};
}

void handleSample(const httplib::Request& req, httplib::Response& res, Services& services) {
  const auto body = parseObjectBody(req, res);
  if (!body) return;
  const auto place = readPlace(*body, res);
  if (!place) return;
  calibration::SamplerOptions options;
  if (body->contains("pan_step_deg")) {
    const auto step = requireNumber(*body, "pan_step_deg", res);
    if (!step) return;
    if (*step < 0 || *step > 15) {
      sendError(res, 400, "bad value", "pan_step_deg must be 0 (no pan steps) to 15 degrees");
      return;
    }
    options.pan_step_deg = *step;
  }
  try {
    int pan_steps = 0;
    const auto sample =
        services.calibration.addSample(place->first, place->second, options, &pan_steps);
    json answer = calibration::toJson(sample);
    answer["pan_steps"] = pan_steps;
    answer["samples"] = services.calibration.describe()["samples"].size();
    sendJson(res, answer);
  } catch (const calibration::SampleError& e) {
    sendError(res, e.status(), e.error(), e.what());
  } catch (const calibration::Busy& e) {
    sendError(res, 409, "busy", e.what());
  }
}

void handleSolve(const httplib::Request& req, httplib::Response& res, Services& services) {
  calibration::KnownDistanceOptions options;
  if (!req.body.empty()) {
    const auto body = parseObjectBody(req, res);
    if (!body) return;
    for (const auto& [key, value] : body->items()) {
      if (key == "fit_optical_centre" && value.is_boolean()) {
        options.fit_optical_centre = value.get<bool>();
      } else {
        sendError(res, 400, "bad body", "unknown option " + key + " (fit_optical_centre: true | false)");
        return;
      }
    }
  }
  try {
    sendJson(res, services.calibration.solve(options));
  } catch (const calibration::TooFewSamples& e) {
    sendError(res, 409, "too few samples", e.what());
  }
}

}  // namespace

void registerCalibrationRoutes(Router& router, Services& services) {
  json sample_op = doc::operation(
      "The face is at a known place: fixate on it (at most 20 s) and record a sample", "calibration");
  doc::withBody(sample_op,
                {{"oneOf",
                  {doc::objectSchema({{"distance_mm", doc::numberSchema()}}, {"distance_mm"}),
                   doc::objectSchema({{"point_mm", doc::objectSchema({{"x", doc::numberSchema()},
                                                                      {"y", doc::numberSchema()},
                                                                      {"z", doc::numberSchema()}},
                                                                     {"x", "y", "z"})}},
                                     {"point_mm"})}}});
  doc::withError(sample_op, 409, "manual mode, no face in view, or another sample running");
  doc::withError(sample_op, 504, "the head did not converge within 20 s");
  router.add(Method::Post, "/api/calibration/samples", sample_op,
             [&](const httplib::Request& req, httplib::Response& res) { handleSample(req, res, services); });

  json solve_op = doc::operation("Fit the head to the samples, apply and save it", "calibration");
  doc::withError(solve_op, 409, "fewer than two distinct distances");
  router.add(Method::Post, "/api/calibration/solve", solve_op,
             [&](const httplib::Request& req, httplib::Response& res) { handleSolve(req, res, services); });

  json procedure_op = doc::operation(
      "Start a calibration procedure on its own thread: rotation (self-calibration by rotation: "
      "pixels per degree, fx, wiring faults), timing (each camera's latency, reported), "
      "chessboard (each eye's fx fy cx cy k1 k2 from a 9x6 board: held before the cameras, "
      "turned by the simulator, or photos in a folder; body options folder, columns, rows, "
      "square_mm, boards, seconds); its progress and result in GET /api/calibration's job",
      "calibration");
  doc::withParameter(procedure_op, "name", "path",
                     {{"type", "string"}, {"enum", services.calibration.procedures()}},
                     "the procedure");
  doc::withError(procedure_op, 400, "bad options (the message names the option)");
  doc::withError(procedure_op, 404, "no such procedure");
  doc::withError(procedure_op, 409, "a sample or another procedure is running");
  router.add(Method::Post, "/api/calibration/procedures/{name}", procedure_op,
             [&](const httplib::Request& req, httplib::Response& res) {
               // No body is no options; a body must be an object.
               json options = json::object();
               if (!req.body.empty()) {
                 const auto body = parseObjectBody(req, res);
                 if (!body) return;
                 options = *body;
               }
               try {
                 sendJson(res, services.calibration.startProcedure(req.matches[1], options), 202);
               } catch (const std::invalid_argument& e) {
                 sendError(res, 404, "no such procedure", e.what());
               } catch (const calibration::BadProcedureOptions& e) {
                 sendError(res, 400, "bad options", e.what());
               } catch (const calibration::Busy& e) {
                 sendError(res, 409, "busy", e.what());
               }
             });

  router.add(Method::Get, "/api/calibration",
             doc::operation("The parameters in use, the samples, when they were fitted", "calibration"),
             [&](const httplib::Request&, httplib::Response& res) {
               sendJson(res, services.calibration.describe());
             });

  router.add(Method::Delete, "/api/calibration",
             doc::operation("Forget samples and fitted parameters: the configuration's nominal head", "calibration"),
             [&](const httplib::Request&, httplib::Response& res) {
               services.calibration.clear();
               sendJson(res, services.calibration.describe());
             });
}

}  // namespace vergence::api
