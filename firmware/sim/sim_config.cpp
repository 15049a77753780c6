#include "sim/sim_config.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "sensor_core/printable.h"
#include "sensor_core/sdi12_command.h"

namespace bionic::firmware {

Status SimConfig::Validate() const {
  if (Status status = node.Validate(); !status.ok()) return status;
  if (!IsValidSdi12Address(sensor.address)) {
    return Status::Error(ErrorCode::kInvalidOptions, "--address must be 0-9, A-Z or a-z");
  }
  const std::string serial = sensor.serial.value_or("");
  if (serial.size() > 13) {
    return Status::Error(ErrorCode::kInvalidOptions,
                         "--serial holds at most 13 characters (the aI! reply has room for 13)");
  }
  for (char c : serial) {
    if (!IsPrintableAscii(c)) {
      return Status::Error(ErrorCode::kInvalidOptions, "--serial must be printable ASCII");
    }
  }
  return Status::Ok();
}

int ParseSimCommandLine(int argc, char** argv, SimConfig* config) {
  CLI::App app{
      "bionic-sensor-sim: the sensor firmware's core on stdin/stdout with a simulated SDI-12\n"
      "probe (a TEROS-12 unless --profile says otherwise).\n"
      "Write request lines (PING, INFO, READ [id]) to stdin; each gets one JSON line on stdout\n"
      "(docs/sensor-protocol.md). Time is virtual: output depends only on the input and the\n"
      "flags. Flags are described in docs/firmware.md.",
      "bionic-sensor-sim"};

  std::string address = "0";
  std::string fault = "none";
  std::string profile = SimulatedProbeName(config->sensor.probe);
  std::string serial;
  uint16_t mtu = 0;
  bool no_crc = false;
  double raw_counts = 0, temperature_c = 0, ec_us_cm = 0, ph = 0;

  std::vector<std::string> profiles(std::begin(kSensorProfileNames), std::end(kSensorProfileNames));
  app.add_option("--profile", profile,
                 "The probe: the simulated sensor and the firmware's profile for it (teros12: "
                 "METER TEROS-12; soil-ph: an SDI-12 soil pH and temperature probe)")
      ->check(CLI::IsMember(profiles))
      ->capture_default_str();
  app.add_option("--seed", config->sensor.seed,
                 "Seed of the simulated measurements (same seed, same output)")
      ->capture_default_str();
  app.add_option("--mtu", mtu,
                 "Emit one stdout line per BLE notification at this ATT MTU (23-517): each line "
                 "is a JSON string holding the notification's bytes. Without it, stdout carries "
                 "whole response lines.")
      ->check(CLI::Range(23, 517));
  app.add_option("--address", address, "SDI-12 address of the sensor and the firmware")
      ->capture_default_str();
  app.add_flag("--no-crc", no_crc, "Measure with aM! instead of aMC! (data without CRC)");
  app.add_option("--fault", fault, "Sensor fault")
      ->check(CLI::IsMember(
          {"none", "absent", "garbled", "truncated", "crc", "timeout", "error-value"}))
      ->capture_default_str();
  app.add_option("--fault-count", config->sensor.fault_count,
                 "How many times the fault strikes before the sensor behaves (negative: always)")
      ->capture_default_str();
  auto* counts_option = app.add_option("--raw-counts", raw_counts,
                                       "Fixed calibrated counts instead of random ones (teros12)");
  auto* temperature_option = app.add_option("--temperature-c", temperature_c,
                                            "Fixed temperature (°C) instead of a random one");
  auto* ec_option =
      app.add_option("--ec-us-cm", ec_us_cm, "Fixed EC (µS/cm) instead of a random one (teros12)");
  auto* ph_option = app.add_option("--ph", ph, "Fixed pH instead of a random one (soil-ph)");
  auto* serial_option = app.add_option("--serial", serial,
                                       "Serial number in the aI! reply (default: T12-00000001 for "
                                       "teros12, PH-00000001 for soil-ph)");
  app.add_flag("--trace", config->trace, "Write SDI-12 traffic with virtual times to stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (address.size() != 1) {
    std::fprintf(stderr, "bionic-sensor-sim: --address takes one character\n");
    return 2;
  }
  const bool teros12 = profile == Teros12Profile::kName;
  if ((*counts_option || *ec_option) && !teros12) {
    std::fprintf(stderr,
                 "bionic-sensor-sim: --raw-counts and --ec-us-cm are for --profile teros12\n");
    return 2;
  }
  if (*ph_option && profile != SoilPhProfile::kName) {
    std::fprintf(stderr, "bionic-sensor-sim: --ph is for --profile soil-ph\n");
    return 2;
  }
  config->sensor.probe = *ParseSimulatedProbe(profile);
  config->node.profile.name = profile;
  config->sensor.address = address[0];
  config->node.sdi12.address = address[0];
  config->node.sdi12.use_crc = !no_crc;
  config->sensor.fault = *ParseSensorFault(fault);
  if (*counts_option) config->sensor.raw_counts = raw_counts;
  if (*temperature_option) config->sensor.temperature_c = temperature_c;
  if (*ec_option) config->sensor.ec_us_cm = ec_us_cm;
  if (*ph_option) config->sensor.ph = ph;
  if (*serial_option) config->sensor.serial = serial;
  if (mtu != 0) {
    config->link.att_mtu = mtu;
    config->link.one_notification_per_line = true;
  }

  if (Status status = config->Validate(); !status.ok()) {
    std::fprintf(stderr, "bionic-sensor-sim: %s\n", status.message().c_str());
    return 2;
  }
  return -1;
}

}  // namespace bionic::firmware
