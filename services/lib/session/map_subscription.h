// A service's maps as whole versions: it subscribes to MapEstimate and MapPatch on a pump and
// hands `use` each session's map whenever it changes, put together by a MapAssembler. A
// MapEstimate instance that was disposed or unregistered by every writer (its session left
// DDS) lets the session's map go; a restarted kriging service's first map is whole.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "dds/service_pump.h"
#include "node/instance_tracker.h"
#include "session/map_patch.h"

namespace bionic::session {

// `use(map, meta)`: the map (valid during the call) and the sample that completed it.
using MapUse = std::function<void(const msg::MapEstimate&, const node::SampleMeta&)>;

// `maps` and `use` must outlive the pump's run.
inline void OnMaps(dds::ServicePump& pump, MapAssembler* maps, MapUse use) {
  auto seen = std::make_shared<node::InstanceTracker<std::string>>();
  pump.On<msg::MapEstimate>([maps, use, seen](dds::Received<msg::MapEstimate>& s) {
    if (!s.meta.valid_data) {
      if (auto id = seen->Of(s.meta); id && !s.meta.instance_alive) {
        maps->Forget(*id);
        seen->Forget(s.meta);
      }
      return;
    }
    seen->Seen(s.meta, s.data.session_id());
    if (const msg::MapEstimate* map = maps->OnMap(std::move(s.data))) use(*map, s.meta);
  });
  pump.On<msg::MapPatch>([maps, use](dds::Received<msg::MapPatch>& s) {
    if (!s.meta.valid_data) return;
    if (const msg::MapEstimate* map = maps->OnPatch(std::move(s.data))) use(*map, s.meta);
  });
}

}  // namespace bionic::session
