#pragma once

#include <string_view>

namespace bionic::firmware {

// Returned by Sdi12Bus::ReadByte for a character that arrived damaged (parity error, receive
// buffer overflow). It is outside 0..255 so it can never be mistaken for a real character.
constexpr int kSdi12DamagedCharacter = 0x100;

// The SDI-12 data line as the core sees it: commands out, characters in. The board binds it to
// the EnviroDIY SDI-12 library, the simulator to a simulated TEROS-12, the tests to a script.
class Sdi12Bus {
 public:
  virtual ~Sdi12Bus() = default;
  // Sends a break, the marking and `command` (e.g. "0M!"). May block for the ~60 ms the
  // transmission takes at 1200 baud; characters the sensor sends meanwhile must be buffered.
  virtual void SendCommand(std::string_view command) = 0;
  // The next buffered character (7 data bits), kSdi12DamagedCharacter, or -1 when none is
  // buffered. Never blocks.
  virtual int ReadByte() = 0;
};

}  // namespace bionic::firmware
