// The dashboard's files from the web root; names are checked so nothing outside it is served.
#pragma once

#include <string>

#include <httplib.h>

namespace vergence::api {

// Answers the file, or 404 JSON when it is not there.
void serveWebFile(httplib::Response& res, const std::string& web_root, const std::string& name);
// The web folder to serve: the configured one, else the source tree's, else the installed one.
std::string findWebRoot(const std::string& configured);

}  // namespace vergence::api
