#include "gateway/map_routes.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "core/mutex.h"
#include "core/png_image.h"
#include "gateway/http_api.h"

namespace bionic::gateway {
namespace {

// Rendered maps, one per (session, layer, scale) for the newest version: a crowd of phones
// asking for the same picture costs one rendering.
class MapCache {
 public:
  std::shared_ptr<const std::string> Get(const std::string& key, uint64_t version) {
    MutexLock lock(&mutex_);
    auto found = entries_.find(key);
    if (found == entries_.end() || found->second.first != version) return nullptr;
    return found->second.second;
  }
  void Put(const std::string& key, uint64_t version, std::shared_ptr<const std::string> value) {
    MutexLock lock(&mutex_);
    if (entries_.size() >= kMaxEntries && !entries_.count(key)) entries_.clear();
    entries_[key] = {version, std::move(value)};
  }

 private:
  static constexpr size_t kMaxEntries = 256;
  Mutex mutex_;
  std::map<std::string, std::pair<uint64_t, std::shared_ptr<const std::string>>> entries_
      GUARDED_BY(mutex_);
};

}  // namespace

void RegisterMapRoutes(Routes& routes, Registry& registry, int max_side_px) {
  auto maps = std::make_shared<MapCache>();
  routes.Get(R"(/api/v1/sessions/([^/]+)/map)", [&registry, maps](const httplib::Request& req,
                                                                  httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    auto map = registry.LatestMap(id);
    if (!map.ok()) return SendError(res, map.status());
    const std::string key = id + "/json";
    if (auto cached = maps->Get(key, map->version())) {
      return res.set_content(*cached, "application/json");
    }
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
    out.set_neighbourhood_nmax(map->neighbourhood_nmax());
    const auto [lo, hi] = std::minmax_element(map->estimate().begin(), map->estimate().end());
    out.set_estimate_min(*lo);
    out.set_estimate_max(*hi);
    out.set_variance_max(*std::max_element(map->variance().begin(), map->variance().end()));
    auto json = std::make_shared<const std::string>(ToApiJson(out));
    maps->Put(key, map->version(), json);
    res.set_content(*json, "application/json");
  });

  routes.Get(
      R"(/api/v1/sessions/([^/]+)/map\.png)",
      [&registry, maps, max_side_px](const httplib::Request& req, httplib::Response& res) {
        const std::string id = req.matches[1];
        auto caller = Require(registry, req, id, Role::kJoin);
        if (!caller.ok()) return SendError(res, caller.status());
        auto map = registry.LatestMap(id);
        if (!map.ok()) return SendError(res, map.status());
        const std::string layer =
            req.has_param("layer") ? req.get_param_value("layer") : "estimate";
        if (layer != "estimate" && layer != "variance") {
          return SendError(res, Status::InvalidArgument("layer must be estimate or variance"));
        }
        int scale = 8;
        if (req.has_param("scale")) scale = std::atoi(req.get_param_value("scale").c_str());
        if (scale < 1 || scale > 32)
          return SendError(res, Status::InvalidArgument("scale must be 1 to 32"));
        // A big grid at a big scale would be a picture of millions of pixels for every phone.
        const int side = static_cast<int>(std::max(map->width_cells(), map->height_cells()));
        scale = std::max(1, std::min(scale, max_side_px / std::max(1, side)));
        const std::string key = id + "/" + layer + "/" + std::to_string(scale);
        // RFC 9211: a client (or a test) can tell a rendering from a copy.
        if (auto cached = maps->Get(key, map->version())) {
          res.set_header("Cache-Status", "bionic-gateway; hit");
          return res.set_content(*cached, "image/png");
        }
        res.set_header("Cache-Status", "bionic-gateway; fwd=miss; stored");
        const std::vector<double>& values = layer == "estimate" ? map->estimate() : map->variance();
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        auto png = EncodeMapPng(values, static_cast<int>(map->width_cells()),
                                static_cast<int>(map->height_cells()), *lo, *hi, scale);
        if (!png.ok()) return SendError(res, png.status());
        auto shared = std::make_shared<const std::string>(std::move(*png));
        maps->Put(key, map->version(), shared);
        res.set_content(*shared, "image/png");
      });
}

}  // namespace bionic::gateway
