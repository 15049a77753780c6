// The HTTP routes of docs/api.md on a cpp-httplib server (the same routes serve the HTTPS and
// the loopback HTTP listener). Handlers translate: parse and check, call the Registry, publish
// its Outbox through the Publisher, answer. Failed Status values become HTTP errors here, once.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <httplib.h>

#include "gateway/api_views.h"
#include "gateway/connection_guard.h"
#include "gateway/event_hub.h"
#include "gateway/json_check.h"
#include "gateway/registry.h"
#include "gateway/routes.h"
#include "gateway/stream_counter.h"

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
  size_t max_headers = 100;  // header lines in one request (431 beyond)
  // The listener these routes serve: the loopback one checks Host (DNS rebinding) and serves
  // the laptop's admin; the HTTPS one adds Strict-Transport-Security.
  bool loopback_listener = false;
  bool https = false;
  int port = 0;
  // Event streams held open at once, in total and per agent (an agent token) or per session
  // for dashboards (join or admin). Each holds a connection thread (connection_guard.h).
  // Shared by both listeners; made with the defaults (512 in total, 4 per agent, 32 dashboard
  // streams per session, 192 per session in all) when not given.
  std::shared_ptr<StreamCounter> streams;
  // Requests per second from one address other than 127.0.0.1 (burst), and failed
  // authentications per second (burst) before that address gets 429.
  double ip_rate_per_s = 50.0;
  double ip_rate_burst = 200.0;
  double auth_failures_per_s = 0.5;
  double auth_failure_burst = 20.0;
  // map.png: the picture's longer side at most this many pixels (scale is capped to fit).
  int max_map_png_side_px = 2048;
  ConnectionGuard* guard = nullptr;  // the listener's connection guard (its phases and stats)
  // Every listener's guard, for /healthz.
  std::vector<const ConnectionGuard*> all_guards;

  // Whether the options can be used; otherwise false, with "HttpApiOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

// The Content-Security-Policy every page and answer carries: only the gateway's own scripts,
// styles, images (plus data:/blob: images the map view draws), fetches and event streams; no
// plugins, no framing, no foreign form targets.
extern const char kContentSecurityPolicy[];

// Returns the routes registered, in httplib's order (the web app's catch-all last).
std::vector<Route> RegisterRoutes(httplib::Server& server, Registry& registry, EventHub& hub,
                                  Publisher& publisher, const HttpApiOptions& options);

// The HTTP status for a Status (docs/api.md, "Errors").
int HttpStatusFor(const Status& status);

// Shared by the route files: an Error body with the status's code (410 for an ended session),
// a message as JSON, and who the caller is for a session with at least `role`
// (admin > agent > join).
void SendError(httplib::Response& res, const Status& status);
// The caller's token (Authorization: Bearer, or `?token=` on GET), and whether it calls on the
// laptop's own listener (plain HTTP from loopback).
std::string TokenOf(const httplib::Request& req);
bool Loopback(const httplib::Request& req);
void SendJson(httplib::Response& res, const google::protobuf::Message& message, int code = 200);
StatusOr<Caller> Require(Registry& registry, const httplib::Request& req,
                         const std::string& session_id, Role role);
// The agent a request acts for: an agent token acts only for its own agent.
Status RequireAgent(const Caller& caller, const std::string& agent_id);
// The request says its body is application/json.
bool JsonContentType(const httplib::Request& req);

// The body as `Request`: JSON by its Content-Type, no key twice, and each of `required` present
// and not null (proto3 would read a missing number as 0).
template <typename Request>
StatusOr<Request> ParseBody(const httplib::Request& req,
                            const std::vector<std::string>& required = {}) {
  Request message;
  if (req.body.empty()) return Status::InvalidArgument("the request needs a JSON body");
  if (!JsonContentType(req)) {
    return Status::InvalidArgument("the body must be sent as Content-Type: application/json");
  }
  auto shape = ScanJson(req.body);
  if (!shape.ok()) return shape.status();
  BIONIC_RETURN_IF_ERROR(RequireFields(*shape, required));
  BIONIC_RETURN_IF_ERROR(FromApiJson(req.body, &message));
  return message;
}
// Maps a URL path to a file under `root`, or NotFound: "..", encoded or not, backslashes and
// NUL never leave the root, and "/" or a directory means its index.html. Hidden files and the web
// app's development files (node_modules, test, package*.json, README.md) are not served.
StatusOr<std::string> StaticFilePath(const std::string& root, const std::string& url_path);

}  // namespace bionic::gateway
