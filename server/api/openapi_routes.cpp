// /api/openapi.json: the OpenAPI 3.1 description, made from the routes as registered, so a
// route cannot exist without being documented (a test checks the converse: each one answers).
#include "vergence/build_paths.hpp"
#include <cctype>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

std::string lower(const char* method) {
  std::string name(method);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

// Who may call the route (the access rules of CONTRACT.md), in the operation itself.
json withAccess(json op, const Route& route) {
  op["x-access"] = accessName(route.access);
  if (route.access == Access::Open) return op;
  // A change needs the token whenever one is set; viewing only with http.protect_viewing.
  op["security"] = route.access == Access::Change ? json::array({{{"bearer", json::array()}}})
                                                  : json::array({json::object(), {{"bearer", json::array()}}});
  if (route.token_in_query) op["security"].push_back({{"query_token", json::array()}});
  doc::withError(op, 401, "the access token is needed and was not given");
  doc::withError(op, 403, "wrong token, a foreign Origin (changes) or an unknown Host");
  if (route.access == Access::Change) {
    doc::withError(op, 415, "a body that is not application/json");
    doc::withError(op, 429, "too many changes (Retry-After says when to try again)");
  }
  return op;
}

json document(const std::vector<Route>& routes) {
  json paths = json::object();
  for (const Route& route : routes) paths[route.path][lower(methodName(route.method))] = withAccess(route.operation, route);
  for (auto& [path, item] : paths.items()) {
    for (auto& [method, op] : item.items()) {
      std::string id = method + path;
      for (char& c : id) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      op["operationId"] = id;
      if (!op["responses"].contains("405")) doc::withError(op, 405, "method not allowed (Allow lists the others)");
    }
  }
  return {{"openapi", "3.1.0"},
          {"info", {{"title", "vergence server"}, {"version", VERGENCE_VERSION},
                    {"description", "Active stereo camera head: status, control, configuration, streams."}}},
          {"paths", paths},
          {"components",
           {{"schemas",
             {{"Error", doc::objectSchema({{"error", {{"type", "string"}}}, {"detail", {{"type", "string"}}}},
                                          {"error", "detail"})}}},
            {"securitySchemes",
             {{"bearer", {{"type", "http"}, {"scheme", "bearer"}, {"description", "http.token"}}},
              {"query_token", {{"type", "apiKey"}, {"in", "query"}, {"name", "token"}}}}}}}};
}

}  // namespace

void registerOpenApiRoutes(Router& router) {
  // Built on demand from the router, which outlives the server and gains no routes once running.
  const Router* source = &router;
  router.add(Method::Get, "/api/openapi.json", doc::operation("This document", "meta"),
             [source](const httplib::Request&, httplib::Response& res) { sendJson(res, document(source->routes())); });
}

}  // namespace vergence::api
