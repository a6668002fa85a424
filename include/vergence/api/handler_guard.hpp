// Nothing thrown on an HTTP thread may reach std::terminate (which skips the shutdown and
// leaves the servos where they were): handlers, content providers and the server's hooks run
// through these, which log the failure with its context, count it, and answer 500 JSON.
#pragma once

#include <functional>
#include <string>

#include <httplib.h>

#include "vergence/api/request_counters.hpp"

namespace vergence::api {

// The exception being handled, as text ("unknown exception" for a non-std one). Call only
// inside a catch block.
std::string currentExceptionText();

// Logs "http: <context>: <what>" and counts it (counters may be null).
void reportFailure(RequestCounters* counters, const std::string& context, const std::string& what);

// Runs `fn`; an exception is reported and false returned.
bool runGuarded(RequestCounters* counters, const std::string& context, const std::function<void()>& fn);

// A handler that answers 500 JSON {"error": "internal error", ...} when `handler` throws.
httplib::Server::Handler guardHandler(std::string context, httplib::Server::Handler handler,
                                      RequestCounters* counters);

// A long-lived answer's content provider (MJPEG, SSE) that ends the stream instead of throwing:
// httplib calls providers outside its own exception guard.
httplib::ContentProviderWithoutLength guardProvider(std::string context,
                                                    httplib::ContentProviderWithoutLength provider,
                                                    RequestCounters& counters);

}  // namespace vergence::api
