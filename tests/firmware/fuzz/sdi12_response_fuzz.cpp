// libFuzzer target: arbitrary bytes as SDI-12 replies, to the parsers and to the reader's
// state machine. Checks what must hold for any input, then lets ASan/UBSan and the core's
// asserts catch the rest.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <string>
#include <string_view>

#include "sensor_core/protocol.h"
#include "sensor_core/sdi12_crc.h"
#include "sensor_core/sdi12_reader.h"
#include "sensor_core/sdi12_response.h"
#include "sensor_core/soil_ph.h"
#include "sensor_core/teros12.h"
#include "sim/manual_clock.h"

namespace {

using namespace bionic::firmware;

void Check(bool condition) {
  if (!condition) std::abort();
}

bool IsPrintableLine(const std::string& line) {
  if (line.empty() || line.back() != '\n' || line.size() > kMaxResponseLineBytes) return false;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    if (line[i] < 0x20 || line[i] > 0x7E) return false;
  }
  return true;
}

void FuzzParsers(std::string_view reply) {
  Result<MeasureAck> ack = ParseMeasureAck(reply, '0');
  if (ack.ok()) {
    Check(ack.value().ready_in_s <= 999 && ack.value().value_count <= 9);
  } else {
    Check(ack.status().code() == ErrorCode::kSensorGarbled);
  }

  for (bool with_crc : {false, true}) {
    Result<DataBlock> block = ParseDataBlock(reply, '0', with_crc);
    if (!block.ok()) {
      Check(block.status().code() == ErrorCode::kSensorGarbled ||
            (with_crc && block.status().code() == ErrorCode::kSensorCrc));
      continue;
    }
    Check(block.value().count <= kMaxSdi12Values);
    for (size_t i = 0; i < block.value().count; ++i) {
      const Sdi12Value& v = block.value().values[i];
      Check(v.value >= -9999999.0 && v.value <= 9999999.0 && v.decimals <= 7);
    }
    if (with_crc) {
      uint16_t sent = 0;
      Check(DecodeSdi12Crc(reply.substr(reply.size() - 3), &sent));
      Check(sent == Sdi12Crc16(reply.substr(0, reply.size() - 3)));
    }
    static const Teros12Profile teros12{Teros12Options{}};
    static const SoilPhProfile soil_ph{SoilPhOptions{}};
    for (const SensorProfile* profile : {static_cast<const SensorProfile*>(&teros12),
                                         static_cast<const SensorProfile*>(&soil_ph)}) {
      if (block.value().count != profile->value_count()) continue;
      ReadingReport report;
      report.reading = profile->Convert(block.value().values.data());
      Check(IsPrintableLine(FormatReading("id", report, *profile)));
    }
  }

  Result<Identification> id = ParseIdentification(reply, '0');
  if (id.ok()) {
    Check(id.value().vendor.size() <= 8 && id.value().model.size() <= 6 &&
          id.value().serial.size() <= 13);
    Check(IsPrintableLine(FormatInfo("", '0', id.value(), Teros12Profile{Teros12Options{}})));
  }
}

// Whatever the sensor sends, in whatever pieces, the reader must come to an outcome.
class FuzzBus : public Sdi12Bus {
 public:
  FuzzBus(Clock& clock, std::string_view bytes) : clock_(clock), bytes_(bytes) {}
  void SendCommand(std::string_view) override { ++commands; }
  int ReadByte() override {
    // One character per 5 ms: faster than 1200 baud, so timeouts see whole replies.
    if (next_ >= bytes_.size() || clock_.NowMs() < 5 * (next_ + 1)) return -1;
    return static_cast<unsigned char>(bytes_[next_++]);
  }
  int commands = 0;

 private:
  Clock& clock_;
  std::string_view bytes_;
  size_t next_ = 0;
};

void FuzzReader(bool measure, bool use_crc, std::string_view bytes) {
  ManualClock clock(0);
  FuzzBus bus(clock, bytes);
  Sdi12Options options;
  options.use_crc = use_crc;
  Sdi12Reader reader(options, bus, clock);
  reader.Start(measure ? Sdi12Job::kMeasure : Sdi12Job::kIdentify);
  Sdi12Outcome outcome;
  // The longest job: 10 s announced wait, then aD0!..aD9! with three attempts each.
  constexpr uint32_t kLimitMs = 60000;
  while (!reader.Poll(&outcome)) {
    Check(clock.NowMs() < kLimitMs);
    clock.AdvanceMs(5);
  }
  Check(!reader.busy());
  Check(bus.commands >= 1);
  if (outcome.status.ok() && measure) Check(outcome.value_count == 3);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  FuzzParsers(rest);
  FuzzReader((data[0] & 1) != 0, (data[0] & 2) != 0, rest);
  return 0;
}
