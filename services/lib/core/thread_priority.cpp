#include "core/thread_priority.h"

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

namespace bionic {
namespace {

id_t ThisThreadId() { return static_cast<id_t>(::syscall(SYS_gettid)); }

}  // namespace

int ThisThreadNice() {
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, ThisThreadId());
  return errno == 0 ? nice : 0;
}

bool ThisThreadIsIdleClass() { return ::sched_getscheduler(0) == SCHED_IDLE; }

bool LowerThisThreadPriority(int nice) {
  sched_param param{};
  param.sched_priority = 0;
  // pid 0: the calling thread (sched_setscheduler acts on threads, not processes).
  const bool idle = ThisThreadIsIdleClass() || ::sched_setscheduler(0, SCHED_IDLE, &param) == 0;
  const bool niced =
      ThisThreadNice() >= nice || ::setpriority(PRIO_PROCESS, ThisThreadId(), nice) == 0;
  return idle || niced;
}

}  // namespace bionic
