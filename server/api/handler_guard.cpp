// Exception barriers for everything that runs on an HTTP thread.
#include "vergence/api/handler_guard.hpp"

#include <exception>

#include "vergence/api/http_json.hpp"
#include "vergence/log/log.hpp"

namespace vergence::api {

std::string currentExceptionText() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

void reportFailure(RequestCounters* counters, const std::string& context, const std::string& what) {
  // Logging and counting must not throw in turn (they run inside catch blocks on HTTP threads).
  try {
    const std::string text = log::scrub(context + ": " + what);
    log::error("http", text);
    if (counters != nullptr) counters->handlerFailed(text);
  } catch (...) {
    if (counters != nullptr) counters->handlerFailed("(the failure could not be described)");
  }
}

bool runGuarded(RequestCounters* counters, const std::string& context, const std::function<void()>& fn) {
  try {
    fn();
    return true;
  } catch (...) {
    reportFailure(counters, context, currentExceptionText());
    return false;
  }
}

httplib::Server::Handler guardHandler(std::string context, httplib::Server::Handler handler,
                                      RequestCounters* counters) {
  return [context = std::move(context), handler = std::move(handler), counters](const httplib::Request& req,
                                                                                 httplib::Response& res) {
    try {
      handler(req, res);
    } catch (...) {
      const std::string what = currentExceptionText();
      reportFailure(counters, context + " (" + req.path + ")", what);
      try {
        res.headers.clear();
        res.body.clear();
        sendError(res, 500, "internal error", log::scrub(context + " failed: " + what));
      } catch (...) {
        res.status = 500;
        res.body = R"({"error": "internal error", "detail": "the error answer could not be made"})";
      }
    }
  };
}

httplib::ContentProviderWithoutLength guardProvider(std::string context,
                                                    httplib::ContentProviderWithoutLength provider,
                                                    RequestCounters& counters) {
  return [context = std::move(context), provider = std::move(provider), &counters](std::size_t offset,
                                                                                    httplib::DataSink& sink) {
    try {
      return provider(offset, sink);
    } catch (...) {
      reportFailure(&counters, context, currentExceptionText());
      return false;  // ends this client's stream; the server goes on
    }
  };
}

}  // namespace vergence::api
