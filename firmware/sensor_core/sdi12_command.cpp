#include "sensor_core/sdi12_command.h"

#include <cassert>

namespace bionic::firmware {

bool IsValidSdi12Address(char address) {
  return (address >= '0' && address <= '9') || (address >= 'A' && address <= 'Z') ||
         (address >= 'a' && address <= 'z');
}

std::string IdentifyCommand(char address) {
  assert(IsValidSdi12Address(address));
  return std::string{address, 'I', '!'};
}

std::string MeasureCommand(char address, bool with_crc) {
  assert(IsValidSdi12Address(address));
  return with_crc ? std::string{address, 'M', 'C', '!'} : std::string{address, 'M', '!'};
}

std::string DataCommand(char address, int index) {
  assert(IsValidSdi12Address(address));
  assert(index >= 0 && index <= 9);
  return std::string{address, 'D', static_cast<char>('0' + index), '!'};
}

}  // namespace bionic::firmware
