#include "gateway/routes.h"

#include <nlohmann/json.hpp>

namespace bionic::gateway {

void Routes::Get(const std::string& pattern, httplib::Server::Handler handler) {
  server_.Get(pattern, std::move(handler));
  registered_.push_back({"GET", pattern});
}

void Routes::Post(const std::string& pattern, httplib::Server::Handler handler) {
  server_.Post(pattern, std::move(handler));
  registered_.push_back({"POST", pattern});
}

void Routes::Delete(const std::string& pattern, httplib::Server::Handler handler) {
  server_.Delete(pattern, std::move(handler));
  registered_.push_back({"DELETE", pattern});
}

std::string RoutesJson(const std::vector<Route>& routes) {
  nlohmann::json list = nlohmann::json::array();
  for (const Route& r : routes) list.push_back({{"method", r.method}, {"pattern", r.pattern}});
  return list.dump();
}

}  // namespace bionic::gateway
