#pragma once

#include <string>

#include "sensor_core/result.h"
#include "sensor_core/sensor_node.h"
#include "sim/simulated_sensor.h"
#include "sim/stdio_link.h"

namespace bionic::firmware {

// Everything bionic-sensor-sim is configured with; filled from its command line.
struct SimConfig {
  SimulatedSensorOptions sensor;
  SensorNodeOptions node;
  StdioLinkOptions link;
  // Writes every SDI-12 command and reply, with its virtual time, to stderr.
  bool trace = false;

  Status Validate() const;
};

// Parses the command line. Returns the process exit code to use right away (0 after --help,
// 2 after a usage error, both already reported), or -1 when the simulator should run.
int ParseSimCommandLine(int argc, char** argv, SimConfig* config);

}  // namespace bionic::firmware
