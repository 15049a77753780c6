// How a process joins DDS: which domain, which transports, which XML profile.
// Every service, the CLI and the tests build their participant from one of these.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic::dds {

struct DdsOptions {
  // DDS domain id, 0 … 232. Systems on different domains never see each other; each test and
  // each `bionic demo` picks its own. Environment: BIONIC_DOMAIN_ID.
  int domain_id = 0;

  // Optional Fast DDS XML profiles file. When set, its default participant profile is the
  // starting point (for example a Discovery Server client profile from deploy/).
  // Environment: BIONIC_DDS_PROFILES, else FASTRTPS_DEFAULT_PROFILES_FILE.
  std::string profiles_file;

  // Keep all traffic on this host: shared memory plus UDPv4 bound to 127.0.0.1, with unicast
  // discovery to 127.0.0.1 instead of multicast. Used by tests and the demo, so nothing leaves
  // the machine and nothing from the LAN joins. Environment: BIONIC_DDS_LOCALHOST=1.
  bool localhost_only = false;

  // With localhost_only, how many processes on this host can discover each other: Fast DDS
  // probes this many participant ports per peer address (its default of 4 stops the 5th
  // process from matching).
  int max_local_participants = 32;

  // Short discovery announcements and heartbeats, so that a late joiner matches in tens of
  // milliseconds rather than at the next 3 s announcement. Costs a little more discovery
  // traffic; worth it everywhere this project runs (a laptop and a few phones).
  bool fast_discovery = true;

  // Fault injection for tests of repair under loss: the percentage (0–100) of outgoing
  // DATA_FRAG submessages, the pieces of samples larger than a UDP datagram, that this process
  // drops. Needs localhost_only; Fast DDS's test UDPv4 transport then carries all traffic on
  // 127.0.0.1 with no shared memory, and in-process delivery is off for the whole process, so
  // that two participants of one process also meet the loss. 0 (no loss) outside tests.
  // Environment: BIONIC_DDS_DROP_FRAGMENTS.
  int drop_fragments_percent = 0;

  // Participant name shown by DDS tools (for example "kriging-0").
  std::string participant_name = "bionic";

  // Reads BIONIC_DOMAIN_ID, BIONIC_DDS_PROFILES / FASTRTPS_DEFAULT_PROFILES_FILE,
  // BIONIC_DDS_LOCALHOST and BIONIC_DDS_DROP_FRAGMENTS; fails with a message naming the variable
  // when one is malformed.
  static StatusOr<DdsOptions> FromEnvironment();

  // Checks every field; the message names the field and the rule it breaks.
  bool IsValid(std::string* error) const;
};

}  // namespace bionic::dds
