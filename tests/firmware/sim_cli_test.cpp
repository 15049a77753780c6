// bionic-sensor-sim run as the web app's tests will run it: a child process, requests on
// stdin, JSON lines on stdout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

struct SimRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

SimRun RunSim(const std::string& args, const std::string& input) {
  // ctest runs the tests of this file in parallel processes: the files need unique names.
  const std::string prefix = ::testing::TempDir() + "/bionic_sensor_sim_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                             std::to_string(getpid());
  const std::string in_path = prefix + ".stdin";
  const std::string err_path = prefix + ".stderr";
  std::ofstream(in_path, std::ios::binary) << input;
  const std::string command = std::string("'") + BIONIC_SENSOR_SIM + "' " + args + " < '" +
                              in_path + "' 2> '" + err_path + "'";
  SimRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path, std::ios::binary);
  run.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::remove(in_path.c_str());
  std::remove(err_path.c_str());
  return run;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream stream(text);
  while (std::getline(stream, line)) lines.push_back(line);
  return lines;
}

std::vector<json> JsonLines(const std::string& text) {
  EXPECT_TRUE(text.empty() || text.back() == '\n');
  std::vector<json> lines;
  for (const std::string& line : Lines(text)) lines.push_back(json::parse(line));
  return lines;
}

// The responses of a run that must succeed.
std::vector<json> Responses(const std::string& args, const std::string& input) {
  const SimRun run = RunSim(args, input);
  EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
  return JsonLines(run.out);
}

TEST(SensorSim, HelpListsTheFlags) {
  const SimRun run = RunSim("--help", "");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* flag :
       {"--seed", "--mtu", "--address", "--no-crc", "--fault", "--fault-count", "--raw-counts",
        "--temperature-c", "--ec-us-cm", "--serial", "--trace", "--profile", "--ph"}) {
    EXPECT_NE(run.out.find(flag), std::string::npos) << flag;
  }
}

TEST(SensorSim, UsageErrorsExitWithTwo) {
  for (const char* args :
       {"--fault smoke", "--mtu 22", "--mtu 518", "--address 00", "--address '?'",
        "--serial 12345678901234", "--bogus", "--profile lysimeter", "--ph 6",
        "--profile soil-ph --raw-counts 2650", "--profile soil-ph --ec-us-cm 100"}) {
    const SimRun run = RunSim(args, "PING\n");
    EXPECT_EQ(run.exit_code, 2) << args;
    EXPECT_TRUE(run.out.empty()) << args;
    EXPECT_FALSE(run.err.empty()) << args;
  }
}

TEST(SensorSim, TheSoilPhProfileIsAProbeOfItsOwn) {
  const auto responses =
      Responses("--profile soil-ph --seed 21 --serial PH-7", "INFO\nREAD\nREAD\n");
  ASSERT_EQ(responses.size(), 3u);
  EXPECT_EQ(responses[0]["sensor_id"], "BIONIC-PH01-PH-7");
  EXPECT_EQ(responses[0]["profile"], "soil-ph");
  for (size_t i = 1; i < 3; ++i) {
    const double ph = responses[i]["channels"]["ph"].get<double>();
    EXPECT_GE(ph, 4.5);
    EXPECT_LE(ph, 8.5);
    EXPECT_EQ(responses[i]["raw"]["ph"].get<double>(), ph);
  }
  // Two readings, two draws.
  EXPECT_NE(responses[1]["channels"], responses[2]["channels"]);
  // A fixed pH leaves the temperature as it was drawn.
  const auto fixed = Responses("--profile soil-ph --seed 21 --ph 6.1", "READ\n");
  ASSERT_EQ(fixed.size(), 1u);
  EXPECT_DOUBLE_EQ(fixed[0]["channels"]["ph"].get<double>(), 6.1);
  EXPECT_EQ(fixed[0]["channels"]["temperature"], responses[1]["channels"]["temperature"]);
}

TEST(SensorSim, AnswersEachRequestWithOneJsonLine) {
  const SimRun run = RunSim("--seed 3", "PING a\nREAD b\nINFO c\nREAD\n");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto responses = JsonLines(run.out);
  ASSERT_EQ(responses.size(), 4u);
  EXPECT_EQ(responses[0]["type"], "pong");
  EXPECT_EQ(responses[1]["type"], "reading");
  EXPECT_EQ(responses[1]["id"], "b");
  EXPECT_EQ(responses[2]["type"], "info");
  EXPECT_EQ(responses[3]["seq"], 2);
  EXPECT_TRUE(run.err.empty());
}

TEST(SensorSim, TheSameSeedGivesTheSameBytes) {
  const std::string input = "READ\nREAD\nREAD\nPING\n";
  const SimRun first = RunSim("--seed 11", input);
  const SimRun again = RunSim("--seed 11", input);
  const SimRun other = RunSim("--seed 12", input);
  ASSERT_EQ(first.exit_code, 0);
  EXPECT_EQ(again.out, first.out);
  EXPECT_NE(other.out, first.out);
}

TEST(SensorSim, NotificationModeReassemblesToTheLineStream) {
  const std::string input = "INFO i\nREAD r\nPING p\nFOO\nREAD q\n";
  const SimRun lines = RunSim("--seed 5", input);
  ASSERT_EQ(lines.exit_code, 0);
  for (int mtu : {23, 185, 247, 517}) {
    const SimRun chunks = RunSim("--seed 5 --mtu " + std::to_string(mtu), input);
    ASSERT_EQ(chunks.exit_code, 0) << chunks.err;
    std::string reassembled;
    for (const std::string& line : Lines(chunks.out)) {
      const std::string payload = json::parse(line).get<std::string>();
      EXPECT_LE(payload.size(), static_cast<size_t>(mtu - 3)) << mtu;
      EXPECT_FALSE(payload.empty());
      const size_t lf = payload.find('\n');
      EXPECT_TRUE(lf == std::string::npos || lf == payload.size() - 1) << mtu;
      reassembled += payload;
    }
    EXPECT_EQ(reassembled, lines.out) << mtu;
  }
}

TEST(SensorSim, FlagsSelectFaultsAndValues) {
  SimRun run = RunSim("--fault absent", "READ\n");
  EXPECT_EQ(JsonLines(run.out).at(0)["code"], "sensor_absent");

  run = RunSim("--fault crc --fault-count 1 --raw-counts 2650", "READ\n");
  json r = JsonLines(run.out).at(0);
  EXPECT_EQ(r["retries"], 1);
  EXPECT_DOUBLE_EQ(r["vwc_m3m3"].get<double>(), 0.332);

  run = RunSim("--temperature-c -9991 --ec-us-cm 25000", "READ\n");
  r = JsonLines(run.out).at(0);
  EXPECT_TRUE(r["temperature_c"].is_null());
  EXPECT_EQ(r["status"]["temperature"], "sensor_error");
  EXPECT_EQ(r["status"]["ec"], "out_of_range");
  EXPECT_EQ(r["status"]["vwc"], "ok");

  run = RunSim("--no-crc --address 5 --serial ABC", "READ\nINFO\n");
  const auto responses = JsonLines(run.out);
  EXPECT_EQ(responses.at(0)["crc"], false);
  EXPECT_EQ(responses.at(0)["address"], "5");
  EXPECT_EQ(responses.at(1)["sensor_id"], "METER-TER12-ABC");
}

TEST(SensorSim, TraceGoesToStderrOnly) {
  const SimRun plain = RunSim("--seed 2", "READ\n");
  const SimRun traced = RunSim("--seed 2 --trace", "READ\n");
  EXPECT_EQ(traced.out, plain.out);
  EXPECT_NE(traced.err.find("-> 0MC!"), std::string::npos) << traced.err;
  EXPECT_NE(traced.err.find("-> 0D0!"), std::string::npos);
}

TEST(SensorSim, AnUnterminatedLastLineIsNoRequest) {
  const SimRun run = RunSim("", "PING a\nPING b");
  ASSERT_EQ(run.exit_code, 0);
  const auto responses = JsonLines(run.out);
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["id"], "a");
}

// docs/sensor-protocol.md shows sessions as
//
//   <!-- transcript: bionic-sensor-sim ARGS -->
//   ```text
//   > request line
//   < response line
//   ```
//
// Each is replayed here, so the document cannot drift from what the firmware sends.
TEST(SensorSim, TheProtocolDocumentsTranscriptsAreExact) {
  std::ifstream doc(BIONIC_SENSOR_PROTOCOL_DOC);
  ASSERT_TRUE(doc.good()) << BIONIC_SENSOR_PROTOCOL_DOC;
  const std::string marker = "<!-- transcript: bionic-sensor-sim";
  std::string line;
  int transcripts = 0;
  while (std::getline(doc, line)) {
    if (line.rfind(marker, 0) != 0) continue;
    const size_t end = line.find("-->");
    ASSERT_NE(end, std::string::npos) << line;
    const std::string args = line.substr(marker.size(), end - marker.size());
    ASSERT_TRUE(std::getline(doc, line));
    ASSERT_EQ(line.rfind("```", 0), 0u) << "transcript block must follow its marker";
    std::string input, expected;
    while (std::getline(doc, line) && line.rfind("```", 0) != 0) {
      if (line.rfind("> ", 0) == 0) input += line.substr(2) + "\n";
      if (line.rfind("< ", 0) == 0) expected += line.substr(2) + "\n";
    }
    const SimRun run = RunSim(args, input);
    EXPECT_EQ(run.exit_code, 0) << args;
    EXPECT_EQ(run.out, expected) << "transcript with args:" << args;
    ++transcripts;
  }
  EXPECT_GE(transcripts, 3);
}

}  // namespace
