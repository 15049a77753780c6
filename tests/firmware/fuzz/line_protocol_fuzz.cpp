// libFuzzer target: arbitrary bytes written by the phone, in arbitrary pieces, at an arbitrary
// MTU, to a SensorNode with a simulated TEROS-12 that may be faulty. Every response must be one
// valid JSON line within the documented limits, in notifications that fit the MTU, and the
// node must always come back to idle.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fake_phone_link.h"
#include "sensor_core/notification_framer.h"
#include "sensor_core/protocol.h"
#include "sensor_core/sensor_node.h"
#include "sim/manual_clock.h"
#include "sim/simulated_sensor.h"

namespace {

using namespace bionic::firmware;

void Check(bool condition) {
  if (!condition) std::abort();
}

// The test's fake phone, checking each notification as it arrives.
class FuzzLink : public testing::FakePhoneLink {
 public:
  bool Notify(const char* data, size_t size) override {
    Check(size > 0 && size <= NotificationPayloadBytes(att_mtu));
    const std::string_view chunk(data, size);
    const size_t lf = chunk.find('\n');
    Check(lf == std::string_view::npos || lf == size - 1);
    stream.append(data, size);
    return true;
  }

  std::string stream;
};

void CheckResponses(const std::string& stream, size_t request_lines) {
  size_t lines = 0;
  size_t start = 0;
  while (start < stream.size()) {
    const size_t lf = stream.find('\n', start);
    Check(lf != std::string::npos);
    const std::string line = stream.substr(start, lf - start);
    Check(line.size() + 1 <= kMaxResponseLineBytes);
    for (char c : line) Check(c >= 0x20 && c <= 0x7E);
    Check(line.rfind("{\"ok\":", 0) == 0);
    Check(nlohmann::json::accept(line));
    ++lines;
    start = lf + 1;
  }
  Check(lines <= request_lines);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  ManualClock clock(0);
  SimulatedSensorOptions sensor_options;
  sensor_options.fault = static_cast<SensorFault>(data[0] % 7);
  sensor_options.fault_count = (data[0] / 7) % 4 - 1;  // -1 (always) to 2
  sensor_options.seed = data[0];
  SensorNodeOptions node_options;
  node_options.sdi12.use_crc = (data[1] & 1) != 0;
  FuzzLink link;
  link.att_mtu = static_cast<uint16_t>(23 + (data[1] >> 1) * 4);
  const size_t write_size = 1 + data[2] % 32;

  SimulatedSensor sensor(sensor_options, clock);
  SensorNode node(node_options, clock, sensor, link);

  const std::string_view phone(reinterpret_cast<const char*>(data + 3), size - 3);
  size_t request_lines = 0;
  for (char c : phone) request_lines += c == '\n' ? 1 : 0;

  for (size_t offset = 0; offset < phone.size(); offset += write_size) {
    link.Write(phone.substr(offset, write_size));
    node.Tick();
    clock.AdvanceMs(1);
  }
  // Each request takes at most ~10 s of virtual time; the queue holds a handful.
  const uint32_t limit_ms = clock.NowMs() + 20000u * (1 + static_cast<uint32_t>(request_lines));
  for (node.Tick(); !node.Idle(); node.Tick()) {
    Check(static_cast<int32_t>(clock.NowMs() - limit_ms) < 0);
    clock.AdvanceMs(5);
  }
  CheckResponses(link.stream, request_lines);
  return 0;
}
