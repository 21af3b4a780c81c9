// Clang thread-safety annotations (https://clang.llvm.org/docs/ThreadSafetyAnalysis.html),
// checked when the build adds -Wthread-safety (CMake option HEVCAL_THREAD_SAFETY, the clang
// build of deploy/test.sh); empty for other compilers. Use them with hevcal::Mutex
// (core/mutex.h), whose lock functions carry the capability annotations that std::mutex
// lacks in libstdc++.
//
//   Mutex mu_;
//   int count_ GUARDED_BY(mu_);
//   void Bump() REQUIRES(mu_);
//
// Macros only; nothing to be thread-safe about.
#ifndef HEVCAL_CORE_THREAD_ANNOTATIONS_H_
#define HEVCAL_CORE_THREAD_ANNOTATIONS_H_

#if defined(__clang__)
#define HEVCAL_THREAD_ANNOTATION_(x) __attribute__((x))
#else
#define HEVCAL_THREAD_ANNOTATION_(x)
#endif

#define CAPABILITY(x) HEVCAL_THREAD_ANNOTATION_(capability(x))
#define SCOPED_CAPABILITY HEVCAL_THREAD_ANNOTATION_(scoped_lockable)
#define GUARDED_BY(x) HEVCAL_THREAD_ANNOTATION_(guarded_by(x))
#define PT_GUARDED_BY(x) HEVCAL_THREAD_ANNOTATION_(pt_guarded_by(x))
#define ACQUIRED_BEFORE(...) HEVCAL_THREAD_ANNOTATION_(acquired_before(__VA_ARGS__))
#define ACQUIRED_AFTER(...) HEVCAL_THREAD_ANNOTATION_(acquired_after(__VA_ARGS__))
#define REQUIRES(...) HEVCAL_THREAD_ANNOTATION_(requires_capability(__VA_ARGS__))
#define REQUIRES_SHARED(...) HEVCAL_THREAD_ANNOTATION_(requires_shared_capability(__VA_ARGS__))
#define ACQUIRE(...) HEVCAL_THREAD_ANNOTATION_(acquire_capability(__VA_ARGS__))
#define ACQUIRE_SHARED(...) HEVCAL_THREAD_ANNOTATION_(acquire_shared_capability(__VA_ARGS__))
#define RELEASE(...) HEVCAL_THREAD_ANNOTATION_(release_capability(__VA_ARGS__))
#define RELEASE_SHARED(...) HEVCAL_THREAD_ANNOTATION_(release_shared_capability(__VA_ARGS__))
#define RELEASE_GENERIC(...) HEVCAL_THREAD_ANNOTATION_(release_generic_capability(__VA_ARGS__))
#define EXCLUDES(...) HEVCAL_THREAD_ANNOTATION_(locks_excluded(__VA_ARGS__))
#define ASSERT_CAPABILITY(x) HEVCAL_THREAD_ANNOTATION_(assert_capability(x))
#define RETURN_CAPABILITY(x) HEVCAL_THREAD_ANNOTATION_(lock_returned(x))
#define NO_THREAD_SAFETY_ANALYSIS HEVCAL_THREAD_ANNOTATION_(no_thread_safety_analysis)

#endif  // HEVCAL_CORE_THREAD_ANNOTATIONS_H_
