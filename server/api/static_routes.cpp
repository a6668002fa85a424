// Static dashboard files (index.html, app.js, style.css), read per request so edits show at once.
#include "vergence/build_paths.hpp"
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/static_files.hpp"

namespace vergence::api {
namespace {

std::string mimeType(const std::string& name) {
  const auto ext = std::filesystem::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

}  // namespace

void serveWebFile(httplib::Response& res, const std::string& web_root, const std::string& name) {
  // Only plain names reach here (the route pattern allows no '/'), so no path escapes the root.
  std::ifstream in(std::filesystem::path(web_root) / name, std::ios::binary);
  if (!in) {
    sendError(res, 404, "not found", "/" + name + " is not a dashboard file");
    return;
  }
  std::ostringstream content;
  content << in.rdbuf();
  res.set_header("Cache-Control", "no-cache");
  res.set_content(content.str(), mimeType(name));
}

std::string findWebRoot(const std::string& configured) {
  if (!configured.empty()) return configured;
  for (const char* candidate : {VERGENCE_SOURCE_WEB_DIR, VERGENCE_INSTALLED_WEB_DIR}) {
    if (std::filesystem::exists(std::filesystem::path(candidate) / "index.html")) return candidate;
  }
  return VERGENCE_SOURCE_WEB_DIR;
}

void registerStaticRoutes(Router& router, Services& services) {
  nlohmann::json op = doc::operation("A dashboard file (app.js, style.css, index.html)", "dashboard", "text/plain");
  doc::withParameter(op, "file", "path", {{"type", "string"}, {"enum", {"index.html", "app.js", "style.css", "experiments.js"}}},
                     "file name");
  doc::withError(op, 404, "no such file");
  router.add(Method::Get, "/{file}", op,
             [&](const httplib::Request& req, httplib::Response& res) {
               serveWebFile(res, services.web_root, req.matches[1]);
             },
             RouteOptions().withPattern(R"(/([A-Za-z0-9_-]+\.(?:html|js|css|svg|png|ico)))").tokenInQuery().loginPage());
}

}  // namespace vergence::api
