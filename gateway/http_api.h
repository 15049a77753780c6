// The HTTP routes of docs/api.md on a cpp-httplib server (the same routes serve the HTTPS and
// the loopback HTTP listener). Handlers translate: parse and check, call the Registry, publish
// its Outbox through the Publisher, answer. Failed Status values become HTTP errors here, once.
#pragma once

#include <functional>
#include <string>

#include <httplib.h>

#include "gateway/event_hub.h"
#include "gateway/registry.h"

namespace bionic::gateway {

// Puts an Outbox on DDS. For readings it waits (up to a bound) for the matched readers'
// acknowledgments before returning; the journal already made them safe.
class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual Status Publish(const Outbox& outbox) = 0;
};

struct HttpApiOptions {
  std::string webapp_dir;  // static files; nothing outside it is served
  // A `heartbeat` event on an idle stream this often: the pages call the link lost after 2.5
  // intervals without one.
  int heartbeat_ms = 5000;
  size_t max_body_bytes = 16 * 1024;
};

void RegisterRoutes(httplib::Server& server, Registry& registry, EventHub& hub,
                    Publisher& publisher, const HttpApiOptions& options);

// The HTTP status for a Status (docs/api.md, "Errors").
int HttpStatusFor(const Status& status);

// Shared by the route files: an Error body with the status's code (410 for an ended session),
// a message as JSON, and who the caller is for a session with at least `role`
// (admin > agent > join).
void SendError(httplib::Response& res, const Status& status);
void SendJson(httplib::Response& res, const google::protobuf::Message& message, int code = 200);
StatusOr<Caller> Require(Registry& registry, const httplib::Request& req,
                         const std::string& session_id, Role role);
// Maps a URL path to a file under `root`, or NotFound: "..", encoded or not, backslashes and
// NUL never leave the root, and "/" or a directory means its index.html. Hidden files and the web
// app's development files (node_modules, test, package*.json, README.md) are not served.
StatusOr<std::string> StaticFilePath(const std::string& root, const std::string& url_path);

}  // namespace bionic::gateway
