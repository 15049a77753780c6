#include "gateway/http_api.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "core/clock.h"
#include "core/log.h"
#include "core/options_check.h"
#include "gateway/agent_routes.h"
#include "gateway/event_routes.h"
#include "gateway/field_shape.h"
#include "gateway/json_check.h"
#include "gateway/map_routes.h"
#include "gateway/qr_svg.h"
#include "gateway/rate_limiter.h"
#include "gateway/refusals.h"
#include "gateway/session_routes.h"
#include "gateway/validation.h"

namespace bionic::gateway {

namespace fs = std::filesystem;

const char kContentSecurityPolicy[] =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; font-src 'self'; manifest-src 'self'; worker-src 'self'; "
    "object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

int HttpStatusFor(const Status& status) {
  // The refusals with a status of their own (gateway/refusals.h), then the codes.
  static const std::pair<const StatusTag*, int> kTagged[] = {
      {&kSessionEnded, 410},       {&kStateInTheWay, 409}, {&kBodyTooLarge, 413},
      {&kHeadTooLarge, 431},       {&kUrlTooLong, 414},    {&kLengthRequired, 411},
      {&kRangeNotSatisfiable, 416}};
  for (const auto& [tag, http] : kTagged) {
    if (status.Is(*tag)) return http;
  }
  switch (status.code()) {
    case Status::Code::kOk:
      return 200;
    case Status::Code::kInvalidArgument:
      return 400;
    case Status::Code::kUnauthenticated:
      return 401;
    case Status::Code::kPermissionDenied:
      return 403;
    case Status::Code::kNotFound:
      return 404;
    case Status::Code::kAlreadyExists:
      return 409;
    case Status::Code::kOutOfRange:
    case Status::Code::kFailedPrecondition:
      return 422;
    case Status::Code::kResourceExhausted:
      return 429;
    case Status::Code::kUnavailable:
    case Status::Code::kDeadlineExceeded:
      return 503;
    default:
      return 500;
  }
}

Status BodyTooLarge(size_t max_body) {
  return Status::ResourceExhausted("the body is larger than " + std::to_string(max_body) + " bytes")
      .WithTag(kBodyTooLarge);
}

StatusOr<std::string> StaticFilePath(const std::string& root, const std::string& url_path) {
  const Status not_found = Status::NotFound("no such file");
  if (url_path.empty() || url_path[0] != '/') return not_found;
  for (char c : url_path) {
    if (c == '\\' || c == '\0') return not_found;
  }
  std::string lowered = url_path;
  std::transform(lowered.begin(), lowered.end(), lowered.begin(), ::tolower);
  if (lowered.find("%2e") != std::string::npos || lowered.find("%2f") != std::string::npos ||
      lowered.find("%5c") != std::string::npos) {
    return not_found;
  }
  // Segment by segment: no "..", no hidden files, and none of the web app's development files
  // (its tests, its npm packages and their manifest are not for phones to read).
  static const std::set<std::string> kDevelopmentOnly = {"node_modules", "test", "package.json",
                                                         "package-lock.json", "README.md"};
  std::stringstream parts(url_path.substr(1));
  std::string part;
  fs::path relative;
  while (std::getline(parts, part, '/')) {
    if (part.empty() || part == ".") continue;
    if (part == ".." || part[0] == '.') return not_found;
    if (relative.empty() && kDevelopmentOnly.count(part)) return not_found;
    if (part == "node_modules") return not_found;
    relative /= part;
  }
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return Status::NotFound("the web app folder " + root + " does not exist");
  fs::path candidate = base / relative;
  if (fs::is_directory(candidate, ec)) candidate /= "index.html";
  const fs::path resolved = fs::canonical(candidate, ec);
  if (ec || !fs::is_regular_file(resolved)) return not_found;
  // A symbolic link pointing out of the root is refused too.
  const std::string b = base.string(), r = resolved.string();
  if (r.compare(0, b.size(), b) != 0 || (r.size() > b.size() && r[b.size()] != '/'))
    return not_found;
  return r;
}

namespace {

const char* ContentType(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".json") return "application/json";
  if (ext == ".webmanifest") return "application/manifest+json";
  if (ext == ".ico") return "image/x-icon";
  return "text/plain; charset=utf-8";
}

}  // namespace

void SendError(httplib::Response& res, const Status& status) {
  res.status = HttpStatusFor(status);
  // Every 429 says when to try again; where waiting a second is not enough, the caller's own
  // header stays.
  if (res.status == 429 && !res.has_header("Retry-After")) res.set_header("Retry-After", "1");
  api::Error error;
  error.set_error(status.message());
  res.set_content(ToApiJson(error), "application/json");
}

void SendJson(httplib::Response& res, const google::protobuf::Message& message, int code) {
  res.status = code;
  res.set_content(ToApiJson(message), "application/json");
}

bool JsonContentType(const httplib::Request& req) {
  std::string type = req.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  std::transform(type.begin(), type.end(), type.begin(), ::tolower);
  while (!type.empty() && type.back() == ' ') type.pop_back();
  return type == "application/json";
}

// The laptop's own listener: plain HTTP, from loopback. The HTTPS listener is the phones', also
// when a phone is tested from the laptop.
bool Loopback(const httplib::Request& req) {
  const bool from_loopback = req.remote_addr == "127.0.0.1" || req.remote_addr == "::1" ||
                             req.remote_addr == "::ffff:127.0.0.1";
  return from_loopback && req.ssl == nullptr;
}

// From the Authorization header; `?token=` only on GET, for what browsers cannot send headers
// with (EventSource, <img src>, download links).
std::string TokenOf(const httplib::Request& req) {
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  return req.method == "GET" ? req.get_param_value("token") : "";
}

namespace {

std::string HostOnly(const std::string& host_header) {
  if (!host_header.empty() && host_header[0] == '[') {
    const size_t end = host_header.find(']');
    return end == std::string::npos ? host_header : host_header.substr(0, end + 1);
  }
  return host_header.substr(0, host_header.find(':'));
}

// A browser's request made by a page of another origin, or on its behalf (Sec-Fetch-Site is
// sent by current browsers on every request; Origin by all on cross-origin and POST ones).
bool FromAnotherOrigin(const httplib::Request& req, const std::string& own_origin) {
  const std::string site = req.get_header_value("Sec-Fetch-Site");
  if (!site.empty() && site != "same-origin" && site != "none") return true;
  if (req.has_header("Origin") && req.get_header_value("Origin") != own_origin) return true;
  return false;
}

}  // namespace

// Authorizes for a session and requires at least `role` (admin > agent > join).
StatusOr<Caller> Require(Registry& registry, const httplib::Request& req,
                         const std::string& session_id, Role role) {
  StatusOr<Caller> caller = registry.Authorize(session_id, TokenOf(req), Loopback(req));
  if (!caller.ok()) return caller;
  if (role == Role::kAdmin && caller->role != Role::kAdmin) {
    return Status::PermissionDenied("this needs the laptop key or the admin token");
  }
  // A cross-origin page can send a "simple" POST (text/plain, no preflight) but never one
  // with a JSON type, which the browser must first ask about (and this server never allows).
  // Its POST cannot carry a token either (no header, and ?token= counts only on GET): this
  // is the second fence.
  const bool has_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
  if (role == Role::kAdmin && has_body && !JsonContentType(req)) {
    return Status::InvalidArgument("this needs Content-Type: application/json");
  }
  if (role == Role::kAgent && caller->role == Role::kJoin) {
    return Status::PermissionDenied("this needs an agent token (join the session first)");
  }
  return caller;
}

// The agent a request acts for: an agent token acts only for its own agent.
Status RequireAgent(const Caller& caller, const std::string& agent_id) {
  if (caller.role == Role::kAgent && caller.agent_id != agent_id) {
    return Status::PermissionDenied("this token belongs to another agent");
  }
  if (caller.role != Role::kAgent) {
    return Status::PermissionDenied("this needs that agent's token (the admin is not an agent)");
  }
  return Status::Ok();
}

namespace {

// Before routing (the head is read, the body not yet): bounds that do not need the body, and
// who may talk to this listener at all. Refuses with the answer, or leaves the request to the
// routes.
httplib::Server::HandlerWithResponse BeforeRouting(const HttpApiOptions& options,
                                                   std::shared_ptr<AddressRateLimiter> requests,
                                                   std::shared_ptr<AddressRateLimiter> failures) {
  ConnectionGuard* guard = options.guard;
  const bool loopback_listener = options.loopback_listener;
  const int port = options.port;
  const size_t max_headers = options.max_headers, max_body = options.max_body_bytes;
  const std::string scheme = options.https ? "https://" : "http://";
  return [=](const httplib::Request& req, httplib::Response& res) {
    if (guard != nullptr) guard->OnRequestHead();
    auto refuse = [&](const Status& status) {
      SendError(res, status);
      return httplib::Server::HandlerResponse::Handled;
    };
    if (req.headers.size() > max_headers) {
      if (guard != nullptr) guard->CloseAfterResponse();
      return refuse(
          Status::InvalidArgument("more than " + std::to_string(max_headers) + " header lines")
              .WithTag(kHeadTooLarge));
    }
    const std::string length = req.get_header_value("Content-Length");
    if (!length.empty() &&
        (length.size() > 12 || std::strtoull(length.c_str(), nullptr, 10) > max_body)) {
      // Answered before any of the body is read; the connection is closed after it.
      if (guard != nullptr) guard->CloseAfterResponse();
      return refuse(BodyTooLarge(max_body));
    }
    if (req.has_header("Transfer-Encoding")) {
      // cpp-httplib bounds a body by its Content-Length only: a chunked one would be read whole.
      if (guard != nullptr) guard->CloseAfterResponse();
      return refuse(Status::InvalidArgument("send the body with a Content-Length (at most " +
                                            std::to_string(max_body) + " bytes), not in chunks")
                        .WithTag(kLengthRequired));
    }
    // cpp-httplib builds a Range answer in memory, a part per range, however many overlap (and
    // applies the ranges it parsed to whatever is answered, an error too): a few kilobytes of
    // header would make megabytes of answer. The API and the health answer whole; a page may
    // be asked for one range. The request object is httplib's own, not const: dropping the
    // parsed ranges here is how it answers whole.
    if (!req.ranges.empty()) {
      const bool whole = req.path.rfind("/api/", 0) == 0 || req.path == "/healthz";
      const bool many = req.ranges.size() > 1 || req.get_header_value_count("Range") > 1;
      if (whole || many) const_cast<httplib::Request&>(req).ranges.clear();
      if (!whole && many) {
        res.set_header("Accept-Ranges", "bytes");
        return refuse(Status::InvalidArgument("one range at most").WithTag(kRangeNotSatisfiable));
      }
    }
    const std::string ip = req.remote_addr;
    const int64_t now = NowUnixMs();
    if (ip != "127.0.0.1" && !requests->Take(ip, now)) {
      res.set_header("Retry-After", "1");
      return refuse(Status::ResourceExhausted("too many requests from " + ip + "; wait a moment"));
    }
    if (ip != "127.0.0.1" && failures->Empty(ip, now)) {
      res.set_header("Retry-After", "10");
      return refuse(
          Status::ResourceExhausted("too many failed logins from " + ip + "; wait a moment"));
    }
    // Pages are public; what a rebinding or foreign page must not reach is the API.
    const bool api = req.path.rfind("/api/", 0) == 0;
    const std::string host = HostOnly(req.get_header_value("Host"));
    if (loopback_listener && api) {
      // A page on another site whose name was made to point at 127.0.0.1 (DNS rebinding)
      // arrives with its own name as Host. The port is not checked: a loopback relay or an ssh
      // forward reaches this listener under another port, and a page of another local origin
      // is refused by its Origin below.
      const bool ours = host == "127.0.0.1" || host == "localhost" || host == "[::1]";
      if (!ours) {
        return refuse(Status::PermissionDenied(
            "this listener answers only to 127.0.0.1, localhost or [::1] (port " +
            std::to_string(port) + ")"));
      }
    }
    if (!api) return httplib::Server::HandlerResponse::Unhandled;
    if (FromAnotherOrigin(req, scheme + req.get_header_value("Host"))) {
      return refuse(Status::PermissionDenied("requests from pages of another origin are refused"));
    }
    return httplib::Server::HandlerResponse::Unhandled;
  };
}

}  // namespace

std::vector<Route> RegisterRoutes(httplib::Server& server, Registry& registry, EventHub& hub,
                                  Publisher& publisher, const HttpApiOptions& options) {
  assert(options.IsValid(nullptr));
  auto streams =
      options.streams ? options.streams : std::make_shared<StreamCounter>(512, 4, 32, 192);
  auto requests = std::make_shared<AddressRateLimiter>(
      RateOptions{options.ip_rate_per_s, options.ip_rate_burst});
  auto failures = std::make_shared<AddressRateLimiter>(
      RateOptions{options.auth_failures_per_s, options.auth_failure_burst});
  ConnectionGuard* guard = options.guard;
  const std::vector<const ConnectionGuard*> guards = options.all_guards;
  server.set_payload_max_length(options.max_body_bytes);

  httplib::Headers security = {
      {"Content-Security-Policy", kContentSecurityPolicy},
      {"X-Content-Type-Options", "nosniff"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "no-referrer"},
      {"Cross-Origin-Opener-Policy", "same-origin"},
      {"Cross-Origin-Resource-Policy", "same-origin"},
  };
  if (options.https) security.emplace("Strict-Transport-Security", "max-age=31536000");
  server.set_default_headers(security);

  server.set_pre_routing_handler(BeforeRouting(options, requests, failures));
  // After each answer: the connection's next request (or idle time) starts; failed logins
  // count against their address.
  server.set_logger([guard, failures](const httplib::Request& req, const httplib::Response& res) {
    if (guard != nullptr) guard->OnResponseDone();
    if ((res.status == 401 || res.status == 403) && req.remote_addr != "127.0.0.1") {
      failures->Take(req.remote_addr, NowUnixMs());
    }
  });
  server.set_error_handler([guard](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    // httplib refused the request itself; its status says why.
    Status status = Status::NotFound("no such endpoint");
    if (res.status == 400 && guard != nullptr && guard->HeadOverBound()) {
      // The stream ended the head at its bound, and httplib took it for a malformed one.
      status =
          Status::InvalidArgument("the request head is larger than " +
                                  std::to_string(guard->limits().max_head_bytes / 1024) + " KiB")
              .WithTag(kHeadTooLarge);
      res.set_header("Connection", "close");
    } else if (res.status == 413) {
      status = BodyTooLarge(kMaxBodyBytes);
    } else if (res.status == 414) {
      status = Status::InvalidArgument("the URL is too long").WithTag(kUrlTooLong);
    } else if (res.status == 400) {
      status = Status::InvalidArgument("malformed request");
    }
    SendError(res, status);
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        SendError(res, Status::Internal("the gateway failed on this request"));
      });

  Routes routes(server);
  routes.Get("/healthz",
             [&registry, streams, guards](const httplib::Request&, httplib::Response& res) {
               std::vector<api::Limit> extra;
               api::Limit l;
               l.set_name("eventStreams");
               l.set_used(static_cast<uint32_t>(streams->open()));
               l.set_max(static_cast<uint32_t>(streams->max_total()));
               extra.push_back(l);
               for (size_t i = 0; i < guards.size(); ++i) {
                 const ConnectionStats stats = guards[i]->stats();
                 l.set_name(guards.size() > 1 && i == 0 ? "connectionsHttps" : "connections");
                 if (guards.size() > 1 && i == 1) l.set_name("connectionsLoopback");
                 l.set_used(static_cast<uint32_t>(stats.open));
                 l.set_max(static_cast<uint32_t>(guards[i]->limits().max_connections));
                 extra.push_back(l);
               }
               SendJson(res, registry.Health(NowUnixMs(), extra));
             });

  RegisterSessionRoutes(routes, registry, publisher);
  RegisterAgentRoutes(routes, registry, publisher);
  RegisterMapRoutes(routes, registry, options.max_map_png_side_px);

  RegisterEventRoutes(routes, registry, hub, streams, guard, options.heartbeat_ms);

  const std::string root = options.webapp_dir;
  routes.Get("/.*", [root](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) == 0)
      return SendError(res, Status::NotFound("no such endpoint"));
    auto path = StaticFilePath(root, req.path);
    if (!path.ok()) return SendError(res, path.status());
    std::ifstream file(*path, std::ios::binary);
    std::ostringstream content;
    content << file.rdbuf();
    res.set_header("Cache-Control", "no-cache");
    res.set_content(content.str(), ContentType(*path));
  });
  return routes.registered();
}

bool HttpApiOptions::IsValid(std::string* error) const {
  return OptionsCheck("HttpApiOptions", error)
      .Range("heartbeat_ms", heartbeat_ms, 100, 600000)
      .AtLeast("max_body_bytes", static_cast<double>(max_body_bytes), 1024)
      .Range("max_headers", static_cast<double>(max_headers), 8, 10000)
      .Range("port", port, 0, 65535)
      .Positive("ip_rate_per_s", ip_rate_per_s)
      .AtLeast("ip_rate_burst", ip_rate_burst, 1)
      .Positive("auth_failures_per_s", auth_failures_per_s)
      .AtLeast("auth_failure_burst", auth_failure_burst, 1)
      .Range("max_map_png_side_px", max_map_png_side_px, 64, 16384)
      .ok();
}

}  // namespace bionic::gateway
