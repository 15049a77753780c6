#pragma once

#include <string>

namespace bionic::firmware {

// SDI-12 v1.3 addresses: '0'-'9', 'A'-'Z', 'a'-'z'. TEROS-12 ships with address '0'.
bool IsValidSdi12Address(char address);

// The commands the firmware issues. `address` must be valid.
std::string IdentifyCommand(char address);                // "0I!"
std::string MeasureCommand(char address, bool with_crc);  // "0M!" or "0MC!"
std::string DataCommand(char address, int index);         // "0D0!" … "0D9!"

}  // namespace bionic::firmware
