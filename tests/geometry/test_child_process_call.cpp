// callInChildProcess (geometry/ChildProcessCall.h): how the Assimp reader survives a parser that
// crashes or hangs. Each way a child can end is reported as what it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>
#include <string>

#include "core/Processes.h"
#include "geometry/ChildProcessCall.h"

using softpath::geometry::callInChildProcess;
using softpath::geometry::ChildCallResult;

TEST(ChildProcessCall, ReturnsWhatTheWorkProducedByteForByte) {
  std::string big(3 << 20, '\0');  // larger than a pipe's buffer: read while the child writes
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7919 % 251);
  const ChildCallResult r = callInChildProcess([&] { return big; }, 30);
  ASSERT_EQ(r.status, ChildCallResult::Status::kDone) << r.error;
  EXPECT_EQ(r.output, big);
}

TEST(ChildProcessCall, ACrashEndsTheChildAndNotThisProcess) {
  const ChildCallResult r = callInChildProcess(
      [] {
        std::raise(SIGSEGV);
        return std::string("unreachable");
      },
      30);
  EXPECT_EQ(r.status, ChildCallResult::Status::kCrashed);
  EXPECT_EQ(r.signal, SIGSEGV);
  EXPECT_EQ(softpath::core::describeSignal(r.signal), "SIGSEGV (segmentation fault)");
}

TEST(ChildProcessCall, AnExceptionIsReportedWithItsMessage) {
  const ChildCallResult r = callInChildProcess(
      []() -> std::string { throw std::runtime_error("parser gave up at byte 12"); }, 30);
  EXPECT_EQ(r.status, ChildCallResult::Status::kFailed);
  EXPECT_EQ(r.error, "parser gave up at byte 12");
}

TEST(ChildProcessCall, AHangIsKilledAtTheTimeout) {
  const ChildCallResult r = callInChildProcess(
      [] {
        for (;;) ::pause();
        return std::string();
      },
      0.3);
  EXPECT_EQ(r.status, ChildCallResult::Status::kTimedOut);
}
