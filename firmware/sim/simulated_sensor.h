#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "sensor_core/clock.h"
#include "sensor_core/sdi12_bus.h"

namespace bionic::firmware {

// What can go wrong with the simulated sensor (bionic-sensor-sim --fault, docs/firmware.md).
enum class SensorFault : uint8_t {
  kNone,
  kAbsent,      // never answers: unplugged, or wired to another pin
  kGarbled,     // data replies break the SDI-12 grammar (with a CRC that matches them)
  kTruncated,   // data replies stop halfway, without CR LF
  kCrc,         // a digit of a data reply is changed after the CRC was computed (line noise)
  kTimeout,     // acknowledges measurements but never delivers their data
  kErrorValue,  // reports -9999 in every field, the probes' "no valid measurement"
};
const char* SensorFaultName(SensorFault fault);  // "none", "absent", … "error-value"
std::optional<SensorFault> ParseSensorFault(std::string_view name);

// The probes the simulator can be: each answers aI! with its own identification and delivers
// its own values, as the firmware profile of the same name expects.
enum class SimulatedProbe : uint8_t {
  kTeros12,  // METER TEROS-12: calibrated counts, °C, µS/cm
  kSoilPh,   // an SDI-12 soil pH probe with a temperature element: pH, °C
};
// The firmware profile's name: "teros12", "soil-ph".
const char* SimulatedProbeName(SimulatedProbe probe);
std::optional<SimulatedProbe> ParseSimulatedProbe(std::string_view name);

struct SimulatedSensorOptions {
  SimulatedProbe probe = SimulatedProbe::kTeros12;
  // The address it answers to.
  char address = '0';
  // Seeds the values it measures (and which character a fault damages).
  uint64_t seed = 1;
  SensorFault fault = SensorFault::kNone;
  // How many times the fault strikes before the sensor behaves; negative: always. absent
  // counts commands it leaves unanswered, timeout and error-value count measurements, garbled,
  // truncated and crc count replies to aD0!.
  int fault_count = -1;
  // Fixed values instead of random draws: calibrated counts and µS/cm (TEROS-12), pH
  // (soil pH probe), °C (both). Error values and out-of-range values go through unchanged.
  std::optional<double> raw_counts;
  std::optional<double> temperature_c;
  std::optional<double> ec_us_cm;
  std::optional<double> ph;
  // The identification fields after the vendor and model ("13METER   TER12 " for the
  // TEROS-12, "14BIONIC  PH01  " for the pH probe); unset, each probe's own: "412" and
  // "T12-00000001", "100" and "PH-00000001".
  std::optional<std::string> model_version;
  std::optional<std::string> serial;
  // Announced in "atttn" (both probes: 1 s)…
  uint16_t announced_ready_s = 1;
  // …and when the measurement really completes and the service request goes out.
  uint32_t measurement_ms = 150;
};

// A probe on the far end of an Sdi12Bus, in virtual time: a reply starts 10 ms after the
// command and its characters arrive at 1200 baud (8.33 ms each), as on the wire. It answers
// a!, aI!, aM!, aMC! and aD0!…aD9! at its address and ignores everything else, like the sensor.
class SimulatedSensor : public Sdi12Bus {
 public:
  // Reports each command and reply (with the virtual time) for --trace.
  class Observer {
   public:
    virtual ~Observer() = default;
    virtual void OnTraffic(uint32_t now_ms, const char* direction, std::string_view text) = 0;
  };

  SimulatedSensor(const SimulatedSensorOptions& options, Clock& clock);

  void SendCommand(std::string_view command) override;
  int ReadByte() override;

  void set_observer(Observer* observer) { observer_ = observer; }

 private:
  struct ScheduledCharacter {
    uint32_t due_ms;
    char c;
  };

  void Reply(const std::string& text, uint32_t delay_ms);
  void StartMeasurement(bool with_crc);
  std::string MeasuredValues();
  std::string DataReply(int index);
  bool SpoilThisReply();
  uint64_t NextRandom();
  uint64_t RandomBelow(uint64_t bound) { return NextRandom() % bound; }

  SimulatedSensorOptions options_;
  Clock& clock_;
  Observer* observer_ = nullptr;
  std::deque<ScheduledCharacter> outgoing_;
  uint64_t random_state_;
  int faults_left_;

  bool measuring_ = false;
  bool stalled_ = false;  // the current measurement never completes (fault timeout)
  uint32_t measurement_done_ms_ = 0;
  bool have_data_ = false;
  bool data_with_crc_ = false;
  std::string values_;  // "+2650.00+22.3+120" of the last measurement
};

}  // namespace bionic::firmware
