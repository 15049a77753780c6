// The gateway's routes, each registered through one list: what a server serves is what the list
// says. The gateway writes the list into listening.json, and tests/gateway/openapi_test.py checks
// it against docs/openapi.yaml both ways (every route described, every description served).
#pragma once

#include <string>
#include <vector>

#include <httplib.h>

namespace bionic::gateway {

struct Route {
  std::string method;   // "GET", "POST", "DELETE"
  std::string pattern;  // httplib's regular expression, exactly as registered
};

class Routes {
 public:
  explicit Routes(httplib::Server& server) : server_(server) {}

  void Get(const std::string& pattern, httplib::Server::Handler handler);
  void Post(const std::string& pattern, httplib::Server::Handler handler);
  void Delete(const std::string& pattern, httplib::Server::Handler handler);

  // In the order registered (httplib tries them in that order).
  const std::vector<Route>& registered() const { return registered_; }

 private:
  httplib::Server& server_;
  std::vector<Route> registered_;
};

// {"method": …, "pattern": …} objects, one per route, as a JSON array.
std::string RoutesJson(const std::vector<Route>& routes);

}  // namespace bionic::gateway
