#include "sim/sim_runner.h"

#include <string>

#include "sensor_core/printable.h"
#include "sensor_core/sensor_node.h"
#include "sim/manual_clock.h"
#include "sim/simulated_sensor.h"
#include "sim/stdio_link.h"

namespace bionic::firmware {
namespace {

// The longest a single request can take: identification and measurement with every attempt
// timing out stays below 10 s of virtual time; beyond a minute something is stuck.
constexpr uint32_t kMaxVirtualMsPerLine = 60000;

class TraceWriter : public SimulatedSensor::Observer {
 public:
  explicit TraceWriter(std::FILE* out) : out_(out) {}
  void OnTraffic(uint32_t at_ms, const char* direction, std::string_view text) override {
    std::fprintf(out_, "[%8u ms] %s %s\n", static_cast<unsigned>(at_ms), direction,
                 PrintableExcerpt(text, 96).c_str());
  }

 private:
  std::FILE* out_;
};

}  // namespace

int RunSimulator(const SimConfig& config, std::istream& in, std::FILE* out, std::FILE* trace) {
  ManualClock clock(0);
  SimulatedSensor sensor(config.sensor, clock);
  TraceWriter trace_writer(trace);
  if (config.trace) sensor.set_observer(&trace_writer);
  StdioLink link(config.link, out);
  SensorNode node(config.node, clock, sensor, link);

  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // the last line had no LF
    link.Deliver(line);
    link.Deliver("\n");
    uint32_t waited_ms = 0;
    for (node.Tick(); !node.Idle(); node.Tick()) {
      if (++waited_ms > kMaxVirtualMsPerLine) {
        std::fprintf(stderr, "bionic-sensor-sim: no response after %u ms of virtual time\n",
                     static_cast<unsigned>(kMaxVirtualMsPerLine));
        return 1;
      }
      clock.AdvanceMs(1);
    }
  }
  return 0;
}

}  // namespace bionic::firmware
