#include "gateway/session_routes.h"

#include "core/clock.h"
#include "core/log.h"
#include "gateway/field_shape.h"
#include "gateway/qr_svg.h"
#include "gis/map_raster.h"
#include "gis/readings_layer.h"
#include "store/export.h"

namespace bionic::gateway {
namespace {

void Attach(httplib::Response& res, const std::string& file_name) {
  res.set_header("Content-Disposition", "attachment; filename=\"" + file_name + "\"");
}

gis::ReadingsContext ContextOf(const Registry::ExportInfo& info) {
  gis::ReadingsContext c;
  c.session_name = info.name;
  c.variable = info.variable;
  c.unit = info.unit;
  c.person = info.display_names;
  return c;
}

// Creating and listing sessions, one session's description and QR code, a new join token.
void RegisterSessionLifecycleRoutes(Routes& routes, Registry& registry, Publisher& publisher) {
  routes.Post("/api/v1/sessions", [&](const httplib::Request& req, httplib::Response& res) {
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

  routes.Get("/api/v1/sessions", [&](const httplib::Request& req, httplib::Response& res) {
    auto caller = Require(registry, req, "", Role::kAdmin);
    if (!caller.ok()) return SendError(res, caller.status());
    SendJson(res, registry.ListSessions());
  });

  routes.Get(R"(/api/v1/sessions/([^/]+))",
             [&](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               auto caller = Require(registry, req, id, Role::kJoin);
               if (!caller.ok()) return SendError(res, caller.status());
               auto session = registry.GetSession(id, caller->role == Role::kAdmin);
               if (!session.ok()) return SendError(res, session.status());
               SendJson(res, *session);
             });

  routes.Get(R"(/api/v1/sessions/([^/]+)/qr\.svg)",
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

  routes.Post(R"(/api/v1/sessions/([^/]+)/join-token)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1];
                auto caller = Require(registry, req, id, Role::kAdmin);
                if (!caller.ok()) return SendError(res, caller.status());
                auto rotated = registry.RotateJoinToken(id);
                if (!rotated.ok()) return SendError(res, rotated.status());
                SendJson(res, *rotated);
              });
}

}  // namespace

void RegisterSessionRoutes(Routes& routes, Registry& registry, Publisher& publisher) {
  RegisterSessionLifecycleRoutes(routes, registry, publisher);
  // What a session can be planned by: the dashboard's menu. The same for everyone, so open.
  routes.Get("/api/v1/strategies", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, StrategyListView());
  });
  routes.Post(R"(/api/v1/sessions/([^/]+)/end)",
              [&](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1];
                auto caller = Require(registry, req, id, Role::kAdmin);
                if (!caller.ok()) return SendError(res, caller.status());
                Outbox out;
                auto ended = registry.EndSession(id, NowUnixMs(), &out);
                if (!ended.ok()) return SendError(res, ended.status());
                const Status published = publisher.Publish(out);
                if (!published.ok())
                  BIONIC_LOG(Warning) << "publishing the end: " << published.ToString();
                api::EndSessionResponse response;
                *response.mutable_session() = *ended;
                SendJson(res, response);
              });

  // For good, so the caller repeats the id: `DELETE …/sessions/s-1?confirm=s-1`.
  routes.Delete(R"(/api/v1/sessions/([^/]+))", [&](const httplib::Request& req,
                                                   httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kAdmin);
    if (!caller.ok()) return SendError(res, caller.status());
    auto active = registry.IsActive(id);
    if (active.ok() && *active) {
      return SendError(
          res,
          Status::FailedPrecondition("end the session before deleting it").WithTag(kStateInTheWay));
    }
    Outbox out;
    const Status deleted = registry.DeleteSession(id, req.get_param_value("confirm"), &out);
    if (!deleted.ok()) return SendError(res, deleted);
    const Status published = publisher.Publish(out);
    if (!published.ok())
      BIONIC_LOG(Warning) << "taking the session off DDS: " << published.ToString();
    api::DeleteSessionResponse response;
    response.set_session_id(id);
    response.set_deleted(true);
    SendJson(res, response);
  });

  for (const char* format : {"csv", "geojson", "gpkg"}) {
    const std::string kind = format;
    routes.Get(
        "/api/v1/sessions/([^/]+)/export\\." + kind,
        [&registry, kind](const httplib::Request& req, httplib::Response& res) {
          const std::string id = req.matches[1];
          auto caller = Require(registry, req, id, Role::kJoin);
          if (!caller.ok()) return SendError(res, caller.status());
          auto info = registry.ExportInfoOf(id);
          if (!info.ok()) return SendError(res, info.status());
          auto readings = registry.AllReadings(id);
          if (!readings.ok()) return SendError(res, readings.status());
          const gis::ReadingsContext context = ContextOf(*info);
          if (kind == "csv") {
            res.set_content(store::ReadingsCsv(*readings, context), "text/csv; charset=utf-8");
          } else if (kind == "geojson") {
            res.set_content(store::ReadingsGeoJson(*readings, context), "application/geo+json");
          } else {
            // In the map's CRS, which exists once the field is placed (the first reading's
            // fix places a centred grid, so a session with readings always has one).
            if (!info->spec) return SendError(res, Status::NotFound("the field is not placed yet"));
            auto gpkg = gis::ReadingsGeoPackage(*info->spec, *readings, context);
            if (!gpkg.ok()) return SendError(res, gpkg.status());
            res.set_content(*gpkg, "application/geopackage+sqlite3");
          }
          Attach(res, store::ExportBaseName(info->name, id, info->created_ms) + "." + kind);
        });
  }

  // ?layout=cog: the same bands as a cloud-optimised GeoTIFF.
  routes.Get(R"(/api/v1/sessions/([^/]+)/export\.tif)", [&registry](const httplib::Request& req,
                                                                    httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    const std::string layout = req.get_param_value("layout");
    if (!layout.empty() && layout != "cog" && layout != "plain") {
      return SendError(res, Status::InvalidArgument("layout must be plain or cog (got '" +
                                                    layout.substr(0, 32) + "')"));
    }
    auto info = registry.ExportInfoOf(id);
    if (!info.ok()) return SendError(res, info.status());
    if (!info->spec) return SendError(res, Status::NotFound("the field is not placed yet"));
    auto map = registry.LatestMap(id);
    if (!map.ok()) return SendError(res, map.status());
    auto tiff = gis::MapGeoTiff(
        *info->spec, *map, {info->name, info->variable, info->unit},
        layout == "cog" ? gis::TiffLayout::kCloudOptimized : gis::TiffLayout::kStripped);
    if (!tiff.ok()) return SendError(res, tiff.status());
    res.set_content(*tiff, "image/tiff");
    Attach(res, store::ExportBaseName(info->name, id, info->created_ms) +
                    (layout == "cog" ? "_map_cog.tif" : "_map.tif"));
  });
}

}  // namespace bionic::gateway
