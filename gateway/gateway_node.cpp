#include "gateway/gateway_node.h"

#include <chrono>
#include <memory>

#include "core/clock.h"
#include "dds/service_pump.h"
#include "gateway/gateway_service.h"
#include "session/map_subscription.h"

namespace bionic::gateway {

Status RunGatewayNode(dds::Participant& participant, const GatewayOptions& options,
                      const std::function<bool()>& stop, std::ostream& out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  dds::ServicePump pump(participant);
  const GatewayWriters writers{pump.MakeWriter<msg::SessionConfig>(),
                               pump.MakeWriter<msg::AgentState>(),
                               pump.MakeWriter<msg::Measurement>()};
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  if (!pump.status().ok()) return pump.status();
  std::unique_ptr<GatewayService> gateway;  // the handlers run only in pump.Run, once it is made
  session::MapAssembler maps;
  session::OnMaps(pump, &maps, [&](const msg::MapEstimate& map, const node::SampleMeta&) {
    gateway->OnMap(map);
  });
  pump.On<msg::GoalAssignment>([&](auto& s) {
    if (s.meta.valid_data) gateway->OnGoal(s.data);
  });
  pump.On<msg::Measurement>([&](auto& s) {
    if (s.meta.valid_data) gateway->OnReading(s.data, !pump.FromOwnWriter(s.meta));
  });
  pump.On<msg::ServiceStatus>([&](auto& s) {
    if (s.meta.valid_data) gateway->OnServiceSeen(s.data, NowUnixMs());
  });
  if (!pump.status().ok()) return pump.status();
  auto started = GatewayService::Start(options, writers, out);
  if (!started.ok()) return started.status();
  gateway = std::move(started).value();
  pump.EachTurn([&] { gateway->Turn(NowUnixMs()); });
  pump.Every(std::chrono::seconds(1), [&] {
    // A heartbeat DDS refuses is replaced by the next one, a second later.
    (void)status->Write(gateway->Heartbeat(NowUnixMs()));
  });
  pump.Every(std::chrono::seconds(5), [&] { gateway->ExpireSilentAgents(NowUnixMs()); });
  const Status ran = pump.Run(stop, std::chrono::milliseconds(200));
  gateway->Stop();
  return ran;
}

}  // namespace bionic::gateway
