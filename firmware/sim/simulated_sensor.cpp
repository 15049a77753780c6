#include "sim/simulated_sensor.h"

#include <algorithm>
#include <cstdio>

#include "sensor_core/sdi12_crc.h"

namespace bionic::firmware {
namespace {

// SDI-12: a sensor starts its reply within 15 ms of the command's stop bit.
constexpr uint32_t kReplyStartMs = 10;
// Characters that never occur in an SDI-12 value, used to garble one.
constexpr char kGarbage[] = {'?', ':', '*', 'x'};

// 1200 baud and 10 bits a character: character `index` is complete 25/3 ms after the last.
uint32_t CharacterDoneMs(size_t index) { return static_cast<uint32_t>(((index + 1) * 25 + 2) / 3); }

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// "+2650.00", "-3.2", "+120": a sign, then the value with `decimals` digits after the point.
std::string FormatValue(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof(text), "%+.*f", decimals, value);
  bool all_zero = true;
  for (const char* p = text; *p != '\0'; ++p) {
    if (*p >= '1' && *p <= '9') all_zero = false;
  }
  if (all_zero) text[0] = '+';  // the sensor never sends -0.0
  return text;
}

// What differs between the simulated probes; the SDI-12 behaviour is the same.
struct ProbeModel {
  const char* name;
  const char* identification;  // aI! after the address, before the model version
  const char* model_version;
  const char* serial;
  int value_count;
};

constexpr ProbeModel kTeros12Model = {"teros12", "13METER   TER12 ", "412", "T12-00000001", 3};
constexpr ProbeModel kSoilPhModel = {"soil-ph", "14BIONIC  PH01  ", "100", "PH-00000001", 2};

const ProbeModel& ModelOf(SimulatedProbe probe) {
  return probe == SimulatedProbe::kSoilPh ? kSoilPhModel : kTeros12Model;
}

}  // namespace

const char* SimulatedProbeName(SimulatedProbe probe) { return ModelOf(probe).name; }

std::optional<SimulatedProbe> ParseSimulatedProbe(std::string_view name) {
  for (SimulatedProbe probe : {SimulatedProbe::kTeros12, SimulatedProbe::kSoilPh}) {
    if (name == SimulatedProbeName(probe)) return probe;
  }
  return std::nullopt;
}

const char* SensorFaultName(SensorFault fault) {
  switch (fault) {
    case SensorFault::kNone:
      return "none";
    case SensorFault::kAbsent:
      return "absent";
    case SensorFault::kGarbled:
      return "garbled";
    case SensorFault::kTruncated:
      return "truncated";
    case SensorFault::kCrc:
      return "crc";
    case SensorFault::kTimeout:
      return "timeout";
    case SensorFault::kErrorValue:
      return "error-value";
  }
  return "none";
}

std::optional<SensorFault> ParseSensorFault(std::string_view name) {
  for (SensorFault fault :
       {SensorFault::kNone, SensorFault::kAbsent, SensorFault::kGarbled, SensorFault::kTruncated,
        SensorFault::kCrc, SensorFault::kTimeout, SensorFault::kErrorValue}) {
    if (name == SensorFaultName(fault)) return fault;
  }
  return std::nullopt;
}

SimulatedSensor::SimulatedSensor(const SimulatedSensorOptions& options, Clock& clock)
    : options_(options),
      clock_(clock),
      random_state_(options.seed),
      faults_left_(options.fault_count) {}

uint64_t SimulatedSensor::NextRandom() {
  // splitmix64: the same sequence for a seed on every platform, unlike <random>'s
  // distributions, whose output the standard leaves to the library.
  uint64_t z = (random_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

bool SimulatedSensor::SpoilThisReply() {
  if (options_.fault == SensorFault::kNone) return false;
  if (faults_left_ < 0) return true;
  if (faults_left_ == 0) return false;
  --faults_left_;
  return true;
}

void SimulatedSensor::SendCommand(std::string_view command) {
  const uint32_t now = clock_.NowMs();
  if (observer_ != nullptr) observer_->OnTraffic(now, "->", command);
  // The break before a command ends whatever the sensor was sending.
  outgoing_.clear();

  if (command.size() < 2 || command.back() != '!' || command[0] != options_.address) return;
  const std::string_view body = command.substr(1, command.size() - 2);
  const bool known = body.empty() || body == "I" || body == "M" || body == "MC" ||
                     (body.size() == 2 && body[0] == 'D' && IsDigit(body[1]));
  if (!known) return;
  if (options_.fault == SensorFault::kAbsent && SpoilThisReply()) return;

  const std::string address(1, options_.address);
  if (body == "M" || body == "MC") {
    StartMeasurement(body == "MC");
    return;
  }
  if (body[0] == 'D') {
    const std::string reply = DataReply(body[1] - '0');
    if (!reply.empty()) Reply(reply, kReplyStartMs);
    return;
  }
  // SDI-12: any other command aborts a measurement in progress.
  measuring_ = false;
  stalled_ = false;
  if (body.empty()) {
    Reply(address + "\r\n", kReplyStartMs);
  } else {
    const ProbeModel& model = ModelOf(options_.probe);
    Reply(address + model.identification + options_.model_version.value_or(model.model_version) +
              options_.serial.value_or(model.serial) + "\r\n",
          kReplyStartMs);
  }
}

int SimulatedSensor::ReadByte() {
  if (outgoing_.empty()) return -1;
  const uint32_t now = clock_.NowMs();
  if (static_cast<int32_t>(now - outgoing_.front().due_ms) < 0) return -1;
  const char c = outgoing_.front().c;
  outgoing_.pop_front();
  return static_cast<unsigned char>(c);
}

void SimulatedSensor::Reply(const std::string& text, uint32_t delay_ms) {
  const uint32_t start = clock_.NowMs() + delay_ms;
  if (observer_ != nullptr) observer_->OnTraffic(start, "<-", text);
  for (size_t i = 0; i < text.size(); ++i) {
    outgoing_.push_back({start + CharacterDoneMs(i), text[i]});
  }
}

std::string SimulatedSensor::MeasuredValues() {
  // Every draw is made even when a value is fixed, so fixing one leaves the others unchanged.
  if (options_.probe == SimulatedProbe::kSoilPh) {
    const double ph = options_.ph.value_or(4.5 + RandomBelow(401) / 100.0);
    const double temperature = options_.temperature_c.value_or(12.0 + RandomBelow(161) / 10.0);
    return FormatValue(ph, 2) + FormatValue(temperature, 1);
  }
  const double counts = options_.raw_counts.value_or(1900.0 + RandomBelow(140001) / 100.0);
  const double temperature = options_.temperature_c.value_or(12.0 + RandomBelow(161) / 10.0);
  const double ec = options_.ec_us_cm.value_or(50.0 + static_cast<double>(RandomBelow(1451)));
  return FormatValue(counts, 2) + FormatValue(temperature, 1) + FormatValue(ec, 0);
}

void SimulatedSensor::StartMeasurement(bool with_crc) {
  const int value_count = ModelOf(options_.probe).value_count;
  values_ = MeasuredValues();
  if (options_.fault == SensorFault::kErrorValue && SpoilThisReply()) {
    values_.clear();
    for (int i = 0; i < value_count; ++i) values_ += "-9999";
  }
  data_with_crc_ = with_crc;
  have_data_ = false;
  stalled_ = options_.fault == SensorFault::kTimeout && SpoilThisReply();
  measuring_ = !stalled_;
  measurement_done_ms_ = clock_.NowMs() + options_.measurement_ms;

  char ack[16];
  std::snprintf(ack, sizeof(ack), "%c%03u%d\r\n", options_.address,
                static_cast<unsigned>(options_.announced_ready_s), value_count);
  Reply(ack, kReplyStartMs);
  if (measuring_) {
    // The service request follows the acknowledgement, never overlaps it.
    const uint32_t ack_done_ms = kReplyStartMs + CharacterDoneMs(6);
    Reply(std::string(1, options_.address) + "\r\n",
          std::max(options_.measurement_ms, ack_done_ms));
  }
}

std::string SimulatedSensor::DataReply(int index) {
  if (stalled_) return "";  // the measurement that never completes leaves aDn! unanswered
  if (measuring_) {
    measuring_ = false;
    // Data requested before the measurement completed aborts it (SDI-12 §4.4.6).
    have_data_ = static_cast<int32_t>(clock_.NowMs() - measurement_done_ms_) >= 0;
  }

  std::string text(1, options_.address);
  if (have_data_ && index == 0) text += values_;

  SensorFault spoil = SensorFault::kNone;
  if (have_data_ && index == 0 &&
      (options_.fault == SensorFault::kGarbled || options_.fault == SensorFault::kTruncated ||
       options_.fault == SensorFault::kCrc) &&
      SpoilThisReply()) {
    spoil = options_.fault;
  }
  if (spoil == SensorFault::kGarbled) {
    text[1 + RandomBelow(values_.size())] = kGarbage[RandomBelow(sizeof(kGarbage))];
  }
  if (data_with_crc_) {
    const auto crc = EncodeSdi12Crc(Sdi12Crc16(text));
    text.append(crc.data(), crc.size());
  }
  if (spoil == SensorFault::kCrc) {
    size_t digits = 0;
    for (size_t i = 1; i < 1 + values_.size(); ++i) digits += IsDigit(text[i]) ? 1 : 0;
    size_t pick = RandomBelow(digits);
    for (size_t i = 1; i < 1 + values_.size(); ++i) {
      if (IsDigit(text[i]) && pick-- == 0) {
        text[i] = static_cast<char>('0' + (text[i] - '0' + 1) % 10);
        break;
      }
    }
  }
  text += "\r\n";
  if (spoil == SensorFault::kTruncated) text.resize(text.size() / 2);
  return text;
}

}  // namespace bionic::firmware
