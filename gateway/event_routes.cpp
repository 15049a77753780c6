#include "gateway/event_routes.h"

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/clock.h"

namespace bionic::gateway {

void RegisterEventRoutes(Routes& routes, Registry& registry, EventHub& hub,
                         std::shared_ptr<StreamCounter> streams, ConnectionGuard* guard,
                         int heartbeat_ms) {
  routes.Get(R"(/api/v1/sessions/([^/]+)/events)", [&registry, &hub, streams, guard, heartbeat_ms](
                                                       const httplib::Request& req,
                                                       httplib::Response& res) {
    const std::string id = req.matches[1];
    auto caller = Require(registry, req, id, Role::kJoin);
    if (!caller.ok()) return SendError(res, caller.status());
    auto ended = registry.EndedAt(id);
    if (ended.ok() && *ended != 0) {
      // Nothing more happens on an ended session: 204 tells an EventSource to stop trying.
      res.status = 204;
      return;
    }
    struct Stream {
      StreamFilter filter;
      uint64_t after = 0;
      bool started = false;
      std::shared_ptr<void> slot;  // in StreamCounter, until httplib drops the provider
      std::string token;           // what it was opened with: checked again on every wake
      bool loopback = false;
      Caller caller;
    };
    auto stream = std::make_shared<Stream>();
    stream->filter.session_id = id;
    stream->filter.agent_id = caller->role == Role::kAgent ? caller->agent_id : "";
    stream->token = TokenOf(req);
    stream->loopback = Loopback(req);
    stream->caller = *caller;
    auto slot = streams->Acquire(id, stream->filter.agent_id);
    if (!slot.ok()) {
      res.set_header("Retry-After", "10");
      return SendError(res, slot.status());
    }
    stream->slot = *slot;
    const std::string last = req.get_header_value("Last-Event-ID");
    stream->after = last.empty() ? 0 : std::strtoull(last.c_str(), nullptr, 10);
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    const int heartbeat = heartbeat_ms;
    res.set_chunked_content_provider("text/event-stream", [&registry, &hub, stream, heartbeat,
                                                           guard](size_t, httplib::DataSink& sink) {
      if (hub.closed()) return false;
      auto snapshot = [&] {
        const uint64_t now_id = hub.last_id();
        for (Event e :
             registry.Snapshot(stream->filter.session_id, stream->filter.agent_id, NowUnixMs())) {
          e.id = now_id;
          const std::string text = FormatEvent(e);
          if (!sink.write(text.data(), text.size())) return false;
        }
        stream->after = now_id;
        return true;
      };
      if (!stream->started) {
        stream->started = true;
        if (guard != nullptr) guard->OnStreaming();
        const std::string retry = "retry: 2000\n\n";
        if (!sink.write(retry.data(), retry.size())) return false;
        // A fresh stream starts from the current state; a resumed one replays what it missed.
        if (stream->after == 0 && !snapshot()) return false;
      }
      bool gap = false;
      std::vector<Event> events =
          hub.Next(stream->filter, stream->after, std::chrono::milliseconds(heartbeat), &gap);
      // A revoked agent, a replaced join token: the stream ends with the access (the registry
      // wakes every stream of the session when it changes, kAccessEvent).
      auto still = registry.Authorize(stream->filter.session_id, stream->token, stream->loopback);
      if (!still.ok() || still->role != stream->caller.role ||
          still->agent_id != stream->caller.agent_id) {
        return false;
      }
      if (gap) return snapshot();
      bool ended = false;
      for (const Event& e : events) {
        stream->after = e.id;
        if (e.type == kAccessEvent) continue;
        const std::string text = FormatEvent(e);
        if (!sink.write(text.data(), text.size())) return false;
        ended = ended || e.type == "session";
      }
      // The session's end was the last thing to tell.
      if (ended) {
        auto at = registry.EndedAt(stream->filter.session_id);
        if (!at.ok() || *at != 0) return false;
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
}

}  // namespace bionic::gateway
