// Clang's thread-safety annotations (https://clang.llvm.org/docs/ThreadSafetyAnalysis.html),
// as LevelDB and Abseil spell them. They let the compiler check that a member marked
// GUARDED_BY(mutex_) is only read or written with mutex_ held, and that a function marked
// REQUIRES(mutex_) is only called with it held. GCC ignores them; the Clang check in
// `./bionic test` (tests/thread_safety_check.sh) turns a violation into an error.
//
//   class Counter {
//    public:
//     void Add(int n) EXCLUDES(mutex_) {
//       MutexLock lock(&mutex_);
//       total_ += n;
//     }
//    private:
//     Mutex mutex_;
//     int total_ GUARDED_BY(mutex_) = 0;
//   };
#pragma once

#if defined(__clang__)
#define BIONIC_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define BIONIC_THREAD_ANNOTATION(x)
#endif

// A type that is a lock (a mutex), or an object that holds one for its scope.
#define CAPABILITY(x) BIONIC_THREAD_ANNOTATION(capability(x))
#define SCOPED_CAPABILITY BIONIC_THREAD_ANNOTATION(scoped_lockable)
// A member only touched with the given mutex held; a pointer whose target is.
#define GUARDED_BY(x) BIONIC_THREAD_ANNOTATION(guarded_by(x))
#define PT_GUARDED_BY(x) BIONIC_THREAD_ANNOTATION(pt_guarded_by(x))
// A function that must be called with the mutex held, or without it.
#define REQUIRES(...) BIONIC_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define EXCLUDES(...) BIONIC_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
// A function that takes or releases the mutex.
#define ACQUIRE(...) BIONIC_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define RELEASE(...) BIONIC_THREAD_ANNOTATION(release_capability(__VA_ARGS__))
#define TRY_ACQUIRE(...) BIONIC_THREAD_ANNOTATION(try_acquire_capability(__VA_ARGS__))
// A function that checks at run time that the mutex is held.
#define ASSERT_CAPABILITY(x) BIONIC_THREAD_ANNOTATION(assert_capability(x))
// A function that returns the given mutex (for annotations written through an accessor).
#define RETURN_CAPABILITY(x) BIONIC_THREAD_ANNOTATION(lock_returned(x))
// Opts one function out of the analysis; say why beside it.
#define NO_THREAD_SAFETY_ANALYSIS BIONIC_THREAD_ANNOTATION(no_thread_safety_analysis)
