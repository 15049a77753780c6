#include "gateway/agent_routes.h"

#include <cstdlib>

#include "core/clock.h"
#include "core/log.h"

namespace bionic::gateway {

void RegisterAgentRoutes(Routes& routes, Registry& registry, Publisher& publisher) {
  routes.Post(R"(/api/v1/sessions/([^/]+)/agents)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1];
                auto caller = Require(registry, req, id, Role::kJoin);
                if (!caller.ok()) return SendError(res, caller.status());
                auto request = ParseBody<api::JoinRequest>(req, {"displayName"});
                if (!request.ok()) return SendError(res, request.status());
                auto joined = registry.Join(id, *request, NowUnixMs());
                if (!joined.ok()) return SendError(res, joined.status());
                SendJson(res, *joined, 201);
              });

  routes.Delete(R"(/api/v1/sessions/([^/]+)/agents/([^/]+))",
                [&](const httplib::Request& req, httplib::Response& res) {
                  const std::string id = req.matches[1], agent = req.matches[2];
                  auto caller = Require(registry, req, id, Role::kAdmin);
                  if (!caller.ok()) return SendError(res, caller.status());
                  Outbox out;
                  const Status revoked = registry.RevokeAgent(id, agent, NowUnixMs(), &out);
                  if (!revoked.ok()) return SendError(res, revoked);
                  const Status published = publisher.Publish(out);
                  if (!published.ok())
                    BIONIC_LOG(Warning) << "publishing revocation: " << published.ToString();
                  res.status = 204;
                });

  routes.Get(R"(/api/v1/sessions/([^/]+)/agents)",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               auto caller = Require(registry, req, id, Role::kJoin);
               if (!caller.ok()) return SendError(res, caller.status());
               auto agents = registry.Agents(id, NowUnixMs());
               if (!agents.ok()) return SendError(res, agents.status());
               SendJson(res, *agents);
             });

  routes.Post(R"(/api/v1/sessions/([^/]+)/agents/([^/]+)/state)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1], agent = req.matches[2];
                auto caller = Require(registry, req, id, Role::kAgent);
                if (!caller.ok()) return SendError(res, caller.status());
                if (Status s = RequireAgent(*caller, agent); !s.ok()) return SendError(res, s);
                const int64_t now = NowUnixMs();
                if (Status s = registry.RateLimit(id, agent, now); !s.ok())
                  return SendError(res, s);
                auto request = ParseBody<api::AgentStateRequest>(
                    req, {"fix.latDeg", "fix.lonDeg", "fix.accuracyM"});
                if (!request.ok()) return SendError(res, request.status());
                Outbox out;
                auto response = registry.PostState(id, agent, *request, now, &out);
                if (!response.ok()) return SendError(res, response.status());
                const Status published = publisher.Publish(out);
                if (!published.ok())
                  BIONIC_LOG(Warning) << "publishing state: " << published.ToString();
                SendJson(res, *response);
              });

  routes.Get(R"(/api/v1/sessions/([^/]+)/agents/([^/]+)/goal)",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1], agent = req.matches[2];
               auto caller = Require(registry, req, id, Role::kAgent);
               if (!caller.ok()) return SendError(res, caller.status());
               if (Status s = RequireAgent(*caller, agent); !s.ok()) return SendError(res, s);
               auto goal = registry.GetGoal(id, agent);
               if (!goal.ok()) return SendError(res, goal.status());
               SendJson(res, *goal);
             });

  routes.Post(R"(/api/v1/sessions/([^/]+)/measurements)", [&](const httplib::Request& req,
                                                              httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kAgent);
    if (!caller.ok()) return SendError(res, caller.status());
    if (caller->role != Role::kAgent) {
      return SendError(res, Status::PermissionDenied("readings are posted with an agent token"));
    }
    const int64_t now = NowUnixMs();
    if (Status s = registry.RateLimit(id, caller->agent_id, now); !s.ok()) return SendError(res, s);
    auto request = ParseBody<api::MeasurementRequest>(
        req, {"readingId", "takenUnixMs", "fix.latDeg", "fix.lonDeg", "fix.accuracyM", "value"});
    if (!request.ok()) return SendError(res, request.status());
    Outbox out;
    auto outcome = registry.PostMeasurement(id, caller->agent_id, *request, now, &out);
    if (!outcome.ok()) return SendError(res, outcome.status());
    const Status published = publisher.Publish(out);
    if (!published.ok()) BIONIC_LOG(Warning) << "publishing reading: " << published.ToString();
    SendJson(res, outcome->response, outcome->created ? 201 : 200);
  });

  routes.Get(R"(/api/v1/sessions/([^/]+)/readings)", [&](const httplib::Request& req,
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
}

}  // namespace bionic::gateway
