#include "gateway/http_api.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "core/clock.h"
#include "core/log.h"
#include "core/png_image.h"
#include "gateway/field_shape.h"
#include "gateway/qr_svg.h"
#include "gateway/validation.h"

namespace bionic::gateway {

namespace fs = std::filesystem;

int HttpStatusFor(const Status& status) {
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
  res.status = IsSessionEnded(status) ? 410 : HttpStatusFor(status);
  api::Error error;
  error.set_error(status.message());
  res.set_content(ToApiJson(error), "application/json");
}

void SendJson(httplib::Response& res, const google::protobuf::Message& message, int code) {
  res.status = code;
  res.set_content(ToApiJson(message), "application/json");
}

namespace {

bool Loopback(const httplib::Request& req) {
  return req.remote_addr == "127.0.0.1" || req.remote_addr == "::1" ||
         req.remote_addr == "::ffff:127.0.0.1";
}

std::string TokenOf(const httplib::Request& req) {
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  return req.get_param_value("token");
}

}  // namespace

StatusOr<Caller> Require(Registry& registry, const httplib::Request& req,
                         const std::string& session_id, Role role) {
  StatusOr<Caller> caller = registry.Authorize(session_id, TokenOf(req), Loopback(req));
  if (!caller.ok()) return caller;
  if (role == Role::kAdmin && caller->role != Role::kAdmin) {
    return Status::PermissionDenied("this needs the laptop or the admin token");
  }
  if (role == Role::kAgent && caller->role == Role::kJoin) {
    return Status::PermissionDenied("this needs an agent token (join the session first)");
  }
  return caller;
}

namespace {

// The agent a request acts for: an agent token acts only for its own agent.
Status RequireAgent(const Caller& caller, const std::string& agent_id) {
  if (caller.role == Role::kAgent && caller.agent_id != agent_id) {
    return Status::PermissionDenied("this token belongs to another agent");
  }
  if (caller.role == Role::kJoin) return Status::PermissionDenied("this needs an agent token");
  return Status::Ok();
}

template <typename Request>
StatusOr<Request> ParseBody(const httplib::Request& req) {
  Request message;
  if (req.body.empty()) return Status::InvalidArgument("the request needs a JSON body");
  BIONIC_RETURN_IF_ERROR(FromApiJson(req.body, &message));
  return message;
}

}  // namespace

void RegisterRoutes(httplib::Server& server, Registry& registry, EventHub& hub,
                    Publisher& publisher, const HttpApiOptions& options) {
  server.set_payload_max_length(options.max_body_bytes);
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    Status status = Status::NotFound("no such endpoint");
    if (res.status == 413) {
      status = Status::ResourceExhausted("the body is larger than " +
                                         std::to_string(kMaxBodyBytes) + " bytes");
    } else if (res.status == 400) {
      status = Status::InvalidArgument("malformed request");
    }
    api::Error error;
    error.set_error(status.message());
    res.set_content(ToApiJson(error), "application/json");
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        SendError(res, Status::Internal("the gateway failed on this request"));
      });

  server.Get("/healthz", [&](const httplib::Request&, httplib::Response& res) {
    SendJson(res, registry.Health(NowUnixMs()));
  });

  server.Post("/api/v1/sessions", [&](const httplib::Request& req, httplib::Response& res) {
    auto caller = Require(registry, req, "", Role::kAdmin);
    if (!caller.ok()) return SendError(res, caller.status());
    auto request = ParseBody<api::CreateSessionRequest>(req);
    if (!request.ok()) return SendError(res, request.status());
    if (Status s = ApplyFieldShape(&*request); !s.ok()) return SendError(res, s);
    Outbox out;
    auto created = registry.CreateSession(*request, NowUnixMs(), &out);
    if (!created.ok()) return SendError(res, created.status());
    const Status published = publisher.Publish(out);
    if (!published.ok()) BIONIC_LOG(Warning) << "publishing session: " << published.ToString();
    SendJson(res, *created, 201);
  });

  server.Get("/api/v1/sessions", [&](const httplib::Request& req, httplib::Response& res) {
    auto caller = Require(registry, req, "", Role::kAdmin);
    if (!caller.ok()) return SendError(res, caller.status());
    SendJson(res, registry.ListSessions());
  });

  server.Get(R"(/api/v1/sessions/([^/]+))",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               auto caller = Require(registry, req, id, Role::kJoin);
               if (!caller.ok()) return SendError(res, caller.status());
               auto session = registry.GetSession(id, caller->role == Role::kAdmin);
               if (!session.ok()) return SendError(res, session.status());
               SendJson(res, *session);
             });

  server.Get(R"(/api/v1/sessions/([^/]+)/qr\.svg)",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               // The picture only shows the join link, which a join token holder has anyway.
               auto caller = Require(registry, req, id, Role::kJoin);
               if (!caller.ok()) return SendError(res, caller.status());
               auto url = registry.JoinUrl(id);
               if (!url.ok()) return SendError(res, url.status());
               auto svg = QrSvg(*url);
               if (!svg.ok()) return SendError(res, svg.status());
               res.set_content(*svg, "image/svg+xml");
             });

  server.Post(R"(/api/v1/sessions/([^/]+)/agents)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1];
                auto caller = Require(registry, req, id, Role::kJoin);
                if (!caller.ok()) return SendError(res, caller.status());
                auto request = ParseBody<api::JoinRequest>(req);
                if (!request.ok()) return SendError(res, request.status());
                auto joined = registry.Join(id, *request, NowUnixMs());
                if (!joined.ok()) return SendError(res, joined.status());
                SendJson(res, *joined, 201);
              });

  server.Get(R"(/api/v1/sessions/([^/]+)/agents)",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               auto caller = Require(registry, req, id, Role::kJoin);
               if (!caller.ok()) return SendError(res, caller.status());
               auto agents = registry.Agents(id, NowUnixMs());
               if (!agents.ok()) return SendError(res, agents.status());
               SendJson(res, *agents);
             });

  server.Post(R"(/api/v1/sessions/([^/]+)/agents/([^/]+)/state)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1], agent = req.matches[2];
                auto caller = Require(registry, req, id, Role::kAgent);
                if (!caller.ok()) return SendError(res, caller.status());
                if (Status s = RequireAgent(*caller, agent); !s.ok()) return SendError(res, s);
                const int64_t now = NowUnixMs();
                if (Status s = registry.RateLimit(id, agent, now); !s.ok())
                  return SendError(res, s);
                auto request = ParseBody<api::AgentStateRequest>(req);
                if (!request.ok()) return SendError(res, request.status());
                Outbox out;
                auto response = registry.PostState(id, agent, *request, now, &out);
                if (!response.ok()) return SendError(res, response.status());
                const Status published = publisher.Publish(out);
                if (!published.ok())
                  BIONIC_LOG(Warning) << "publishing state: " << published.ToString();
                SendJson(res, *response);
              });

  server.Get(R"(/api/v1/sessions/([^/]+)/agents/([^/]+)/goal)",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1], agent = req.matches[2];
               auto caller = Require(registry, req, id, Role::kAgent);
               if (!caller.ok()) return SendError(res, caller.status());
               if (Status s = RequireAgent(*caller, agent); !s.ok()) return SendError(res, s);
               auto goal = registry.GetGoal(id, agent);
               if (!goal.ok()) return SendError(res, goal.status());
               SendJson(res, *goal);
             });

  server.Post(R"(/api/v1/sessions/([^/]+)/measurements)", [&](const httplib::Request& req,
                                                              httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kAgent);
    if (!caller.ok()) return SendError(res, caller.status());
    if (caller->role != Role::kAgent) {
      return SendError(res, Status::PermissionDenied("readings are posted with an agent token"));
    }
    const int64_t now = NowUnixMs();
    if (Status s = registry.RateLimit(id, caller->agent_id, now); !s.ok()) return SendError(res, s);
    auto request = ParseBody<api::MeasurementRequest>(req);
    if (!request.ok()) return SendError(res, request.status());
    Outbox out;
    auto outcome = registry.PostMeasurement(id, caller->agent_id, *request, now, &out);
    if (!outcome.ok()) return SendError(res, outcome.status());
    const Status published = publisher.Publish(out);
    if (!published.ok()) BIONIC_LOG(Warning) << "publishing reading: " << published.ToString();
    SendJson(res, outcome->response, outcome->created ? 201 : 200);
  });

  server.Get(
      R"(/api/v1/sessions/([^/]+)/map)", [&](const httplib::Request& req, httplib::Response& res) {
        const std::string id = req.matches[1];
        auto caller = Require(registry, req, id, Role::kJoin);
        if (!caller.ok()) return SendError(res, caller.status());
        auto map = registry.LatestMap(id);
        if (!map.ok()) return SendError(res, map.status());
        api::Map out;
        out.set_session_id(id);
        out.set_version(map->version());
        out.set_measurement_count(map->measurement_count());
        out.set_width_cells(map->width_cells());
        out.set_height_cells(map->height_cells());
        out.set_cell_size_m(map->cell_size_m());
        *out.mutable_estimate() = {map->estimate().begin(), map->estimate().end()};
        *out.mutable_variance() = {map->variance().begin(), map->variance().end()};
        out.mutable_variogram()->set_model(map->variogram().model());
        out.mutable_variogram()->set_nugget(map->variogram().nugget());
        out.mutable_variogram()->set_psill(map->variogram().psill());
        out.mutable_variogram()->set_range_m(map->variogram().range_m());
        out.mutable_variogram()->set_fitted(map->variogram_fitted());
        out.mutable_variogram()->set_converged(map->variogram_converged());
        out.set_computed_unix_ms(map->computed_unix_ms());
        out.set_provisional(map->provisional());
        const auto [lo, hi] = std::minmax_element(map->estimate().begin(), map->estimate().end());
        out.set_estimate_min(*lo);
        out.set_estimate_max(*hi);
        out.set_variance_max(*std::max_element(map->variance().begin(), map->variance().end()));
        SendJson(res, out);
      });

  server.Get(R"(/api/v1/sessions/([^/]+)/map\.png)", [&](const httplib::Request& req,
                                                         httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    auto map = registry.LatestMap(id);
    if (!map.ok()) return SendError(res, map.status());
    const std::string layer = req.has_param("layer") ? req.get_param_value("layer") : "estimate";
    if (layer != "estimate" && layer != "variance") {
      return SendError(res, Status::InvalidArgument("layer must be estimate or variance"));
    }
    int scale = 8;
    if (req.has_param("scale")) scale = std::atoi(req.get_param_value("scale").c_str());
    if (scale < 1 || scale > 32)
      return SendError(res, Status::InvalidArgument("scale must be 1 to 32"));
    const std::vector<double>& values = layer == "estimate" ? map->estimate() : map->variance();
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    auto png = EncodeMapPng(values, static_cast<int>(map->width_cells()),
                            static_cast<int>(map->height_cells()), *lo, *hi, scale);
    if (!png.ok()) return SendError(res, png.status());
    res.set_content(*png, "image/png");
  });

  server.Get(R"(/api/v1/sessions/([^/]+)/readings)", [&](const httplib::Request& req,
                                                         httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    const long after = req.has_param("after") ? std::atol(req.get_param_value("after").c_str()) : 0;
    const long limit =
        req.has_param("limit") ? std::atol(req.get_param_value("limit").c_str()) : 200;
    if (after < 0 || limit < 1 || limit > 1000) {
      return SendError(res, Status::InvalidArgument("after must be ≥ 0 and limit 1 to 1000"));
    }
    auto list = registry.Readings(id, static_cast<uint64_t>(after), static_cast<size_t>(limit));
    if (!list.ok()) return SendError(res, list.status());
    SendJson(res, *list);
  });

  server.Get(R"(/api/v1/sessions/([^/]+)/events)", [&](const httplib::Request& req,
                                                       httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    struct Stream {
      StreamFilter filter;
      uint64_t after = 0;
      bool started = false;
    };
    auto stream = std::make_shared<Stream>();
    stream->filter.session_id = id;
    stream->filter.agent_id = caller->role == Role::kAgent ? caller->agent_id : "";
    const std::string last = req.get_header_value("Last-Event-ID");
    stream->after = last.empty() ? 0 : std::strtoull(last.c_str(), nullptr, 10);
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    const int heartbeat = options.heartbeat_ms;
    res.set_chunked_content_provider(
        "text/event-stream", [&registry, &hub, stream, heartbeat](size_t, httplib::DataSink& sink) {
          if (hub.closed()) return false;
          auto snapshot = [&] {
            const uint64_t now_id = hub.last_id();
            for (Event e : registry.Snapshot(stream->filter.session_id, stream->filter.agent_id,
                                             NowUnixMs())) {
              e.id = now_id;
              const std::string text = FormatEvent(e);
              if (!sink.write(text.data(), text.size())) return false;
            }
            stream->after = now_id;
            return true;
          };
          if (!stream->started) {
            stream->started = true;
            const std::string retry = "retry: 2000\n\n";
            if (!sink.write(retry.data(), retry.size())) return false;
            // A fresh stream starts from the current state; a resumed one replays what it missed.
            if (stream->after == 0 && !snapshot()) return false;
          }
          bool gap = false;
          std::vector<Event> events =
              hub.Next(stream->filter, stream->after, std::chrono::milliseconds(heartbeat), &gap);
          if (gap) return snapshot();
          for (const Event& e : events) {
            const std::string text = FormatEvent(e);
            if (!sink.write(text.data(), text.size())) return false;
            stream->after = e.id;
          }
          if (events.empty()) {
            // A named event, not a comment: EventSource hides comments from the page, and the
            // page needs the beats to tell a live link from one that swallows packets.
            const std::string beat =
                "event: heartbeat\ndata: {\"intervalMs\":" + std::to_string(heartbeat) + "}\n\n";
            if (!sink.write(beat.data(), beat.size())) return false;
          }
          return !hub.closed();
        });
  });

  const std::string root = options.webapp_dir;
  server.Get("/.*", [root](const httplib::Request& req, httplib::Response& res) {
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
}

}  // namespace bionic::gateway
