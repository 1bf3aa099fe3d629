// The serial port on a real pseudo-terminal (the kernel's tty layer, as a USB-serial
// adapter has it) and through FaultySerialIo's injected kernel errors.

#include "link/serial_port.hpp"

#include <cerrno>
#include <thread>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.hpp"
#include "link/faulty_serial_io.hpp"
#include "link/kernel_serial_io.hpp"
#include "tests/link/pty_peer.hpp"

namespace gyrod::link {
namespace {

using namespace std::chrono_literals;
using testing::PtyPeer;
using testing::TempDir;

Deadline in(std::chrono::milliseconds ms) {
  return Clock::now() + ms;
}

std::string read_all(SerialPort& port, std::size_t count, std::chrono::milliseconds timeout = 2000ms) {
  std::string out;
  const Deadline deadline = in(timeout);
  char buffer[512];
  while (out.size() < count) {
    const PortResult r = port.read_some(buffer, sizeof buffer, deadline);
    if (r.status != PortStatus::ok) break;
    out.append(buffer, r.bytes);
  }
  return out;
}

TEST(SerialPort, TalksThroughAPty) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  SerialPort port(kernel, path, 19200);
  EXPECT_EQ(port.path(), path);
  ASSERT_EQ(port.write_all("%R1Q,0:\r\n", in(1000ms)).status, PortStatus::ok);
  EXPECT_EQ(peer.receive(9), "%R1Q,0:\r\n");
  peer.send("%R1P,0,0:0\r\n");
  EXPECT_EQ(read_all(port, 12), "%R1P,0,0:0\r\n");
}

TEST(SerialPort, ReadTimesOutAtTheDeadline) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  SerialPort port(kernel, path, 9600);
  char buffer[16];
  const auto start = Clock::now();
  const PortResult r = port.read_some(buffer, sizeof buffer, in(150ms));
  const auto waited = Clock::now() - start;
  EXPECT_EQ(r.status, PortStatus::timeout);
  EXPECT_GE(waited, 140ms);
  EXPECT_LT(waited, 1000ms);
}

TEST(SerialPort, AHangUpIsLostNotAHang) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  SerialPort port(kernel, path, 19200);
  std::thread unplug([&] {
    std::this_thread::sleep_for(50ms);
    peer.close();
  });
  char buffer[16];
  const auto start = Clock::now();
  const PortResult r = port.read_some(buffer, sizeof buffer, in(5000ms));
  unplug.join();
  EXPECT_EQ(r.status, PortStatus::lost) << r.what;
  EXPECT_LT(Clock::now() - start, 2000ms);
  EXPECT_EQ(port.write_all("x", in(500ms)).status, PortStatus::lost);
  EXPECT_EQ(port.discard_input().status, PortStatus::lost);
  // The name is gone with the device, as udev removes /dev/serial/by-id links.
  try {
    SerialPort again(kernel, path, 19200);
    FAIL() << "opened a port that is gone";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(SerialPort, DiscardsWhatIsWaiting) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  SerialPort port(kernel, path, 19200);
  peer.send("%R1P,0,3:0\r\n");
  std::this_thread::sleep_for(50ms);
  const PortResult r = port.discard_input();
  EXPECT_EQ(r.status, PortStatus::ok);
  EXPECT_EQ(r.bytes, 12u);
  EXPECT_EQ(port.discard_input().bytes, 0u);
}

TEST(SerialPort, RefusesWhatIsNotASerialPortOrRate) {
  KernelSerialIo kernel;
  try {
    SerialPort null(kernel, "/dev/null", 19200);
    FAIL() << "/dev/null taken for a tty";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), ENOTTY);
  }
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  EXPECT_THROW(SerialPort(kernel, path, 12345), InputError);
  FaultySerialIo keeps_baud(kernel, SerialFaults{.keep_baud = true});
  EXPECT_THROW(SerialPort(keeps_baud, path, 19200), InputError);
  FaultySerialIo refuses(kernel, SerialFaults{.tcsetattr_errno = EINVAL});
  try {
    SerialPort p(refuses, path, 19200);
    FAIL() << "tcsetattr's refusal ignored";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), EINVAL);
  }
  FaultySerialIo denied(kernel, SerialFaults{.open_errno = EACCES});
  try {
    SerialPort p(denied, path, 19200);
    FAIL() << "open's refusal ignored";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), EACCES);
  }
}

TEST(SerialPort, ASecondOpenerIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "root passes TIOCEXCL";
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  SerialPort first(kernel, path, 19200);
  try {
    SerialPort second(kernel, path, 19200);
    FAIL() << "two openers";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), EBUSY);
  }
}

TEST(SerialPort, SurvivesInterruptedShortAndRefusedCalls) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  FaultySerialIo faulty(kernel, SerialFaults{.eintr = 0.3, .eagain = 0.3, .short_io = 0.5, .seed = 7});
  SerialPort port(faulty, path, 115200);
  std::string payload;
  for (int i = 0; i < 300; ++i) payload += "%R1Q,2107," + std::to_string(i % 7 + 1) + ":1\r\n";
  std::thread echo([&] { peer.send(peer.receive(payload.size())); });
  ASSERT_EQ(port.write_all(payload, in(5000ms)).status, PortStatus::ok);
  EXPECT_EQ(read_all(port, payload.size(), 5000ms), payload);
  echo.join();
  // How many calls the kernel needs depends on the pty's timing; some faults always hit.
  EXPECT_GT(faulty.injected(), 20u);
}

TEST(SerialPort, AWriteErrorIsLost) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyTEST";
  PtyPeer peer(path);
  KernelSerialIo kernel;
  FaultySerialIo faulty(kernel, SerialFaults{.write_eio = 1.0});
  SerialPort port(faulty, path, 19200);
  const PortResult r = port.write_all("%R1Q,0:\r\n", in(500ms));
  EXPECT_EQ(r.status, PortStatus::lost);
  EXPECT_EQ(r.error_number, EIO);
}

}  // namespace
}  // namespace gyrod::link
