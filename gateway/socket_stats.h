// Kernel counters of a TCP socket, kept apart from httplib.h: glibc's <netinet/tcp.h> (which
// httplib includes) has an older struct tcp_info without the byte counters.
#pragma once

#include <cstdint>

namespace bionic::gateway {

// Bytes the peer has sent on `fd` so far (TCP_INFO tcpi_bytes_received, Linux 4.1+); 0 when
// the socket cannot say.
uint64_t TcpBytesReceived(int fd);

}  // namespace bionic::gateway
