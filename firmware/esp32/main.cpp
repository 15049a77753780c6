// Entry point of the sensor firmware on the ESP32-S3 (PlatformIO, Arduino core). Everything
// but the pins is in core/ and tested on the host; this file only wires it to the hardware.
#include <Arduino.h>

#include "esp32/arduino_clock.h"
#include "esp32/board_config.h"
#include "esp32/nus_link.h"
#include "esp32/sdi12_arduino_bus.h"
#include "sensor_core/sensor_node.h"
#include "sensor_core/version.h"

namespace {

bionic::firmware::ArduinoClock board_clock;
bionic::firmware::Sdi12ArduinoBus sdi12_bus(bionic::firmware::board::kSdi12DataPin);
bionic::firmware::NusLink phone_link;
bionic::firmware::SensorNode* node = nullptr;

}  // namespace

void setup() {
  using namespace bionic::firmware;
  Serial.begin(board::kSerialBaud);

  static SensorNodeOptions options{};  // the documented defaults, address 0
  options.profile.name = board::kSensorProfile;
  if (Status status = options.Validate(); !status.ok()) {
    // A node that cannot run says so on the serial log instead of advertising as if it could.
    for (;;) {
      Serial.println(status.ToString().c_str());
      delay(5000);
    }
  }
  sdi12_bus.Begin();
  phone_link.Begin(board::kDeviceName, board::kPreferredAttMtu);
  static SensorNode sensor_node(options, board_clock, sdi12_bus, phone_link);
  node = &sensor_node;
  Serial.printf("bionic sensor firmware %s, protocol %d: advertising as \"%s\"\n", kFirmwareVersion,
                kProtocolVersion, board::kDeviceName);
}

void loop() {
  node->Tick();
  // Lets the idle task run; 1 ms is far below every SDI-12 timing the core keeps.
  delay(1);
}
