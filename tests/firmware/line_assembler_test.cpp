#include "sensor_core/line_assembler.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace bionic::firmware {
namespace {

struct Collected {
  std::vector<std::string> lines;
  int too_long = 0;
};

Collected Feed(LineAssembler& assembler, const std::string& bytes) {
  Collected collected;
  for (char c : bytes) {
    switch (assembler.Push(c)) {
      case LineAssembler::Event::kLine:
        collected.lines.emplace_back(assembler.line());
        break;
      case LineAssembler::Event::kTooLong:
        ++collected.too_long;
        break;
      case LineAssembler::Event::kNone:
        break;
    }
  }
  return collected;
}

TEST(LineAssembler, SplitsAtLfAndKeepsEverythingElse) {
  LineAssembler assembler(64);
  const Collected c = Feed(assembler, "PING\nREAD r1\r\n\nINF");
  EXPECT_EQ(c.lines, (std::vector<std::string>{"PING", "READ r1\r", ""}));
  EXPECT_EQ(assembler.pending_bytes(), 3u);
  EXPECT_EQ(Feed(assembler, "O\n").lines, (std::vector<std::string>{"INFO"}));
  EXPECT_EQ(assembler.pending_bytes(), 0u);
}

TEST(LineAssembler, ALineOfExactlyTheLimitPasses) {
  LineAssembler assembler(8);
  const Collected c = Feed(assembler, "12345678\n");
  EXPECT_EQ(c.lines, (std::vector<std::string>{"12345678"}));
  EXPECT_EQ(c.too_long, 0);
}

TEST(LineAssembler, AnOverlongLineIsDroppedWholeAndReportedOnceAtItsLf) {
  LineAssembler assembler(8);
  Collected c = Feed(assembler, "123456789");
  EXPECT_EQ(c.too_long, 0);  // not yet: its end has not arrived
  c = Feed(assembler, std::string(1000, 'x') + "\nPING\n");
  EXPECT_EQ(c.too_long, 1);
  EXPECT_EQ(c.lines, (std::vector<std::string>{"PING"}));
}

TEST(LineAssembler, ClearForgetsAPartialLine) {
  LineAssembler assembler(8);
  Feed(assembler, "REA");
  assembler.Clear();
  EXPECT_EQ(Feed(assembler, "PING\n").lines, (std::vector<std::string>{"PING"}));
  Feed(assembler, std::string(20, 'x'));
  assembler.Clear();
  const Collected c = Feed(assembler, "PING\n");
  EXPECT_EQ(c.too_long, 0);
  EXPECT_EQ(c.lines, (std::vector<std::string>{"PING"}));
}

}  // namespace
}  // namespace bionic::firmware
