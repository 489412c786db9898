// pil_pose_feed N: writes N pose frames (hal/stm32f4 pose_frame format, hovering at z = 1 m,
// seq 0..N-1, arm flag clear) to stdout, for the QEMU smoke test's USART1 (-serial stdio).
// Frame 10 has one corrupted payload byte, so the CRC path is exercised on the target.
#include <cstdio>
#include <cstdlib>

#include "qc/hal/stm32f4/pose_frame.hpp"

int main(int argc, char** argv) {
  using namespace qc::hal::stm32f4;
  const long n = argc > 1 ? std::atol(argv[1]) : 1000;
  for (long s = 0; s < n; ++s) {
    PoseFrame f;
    f.seq = static_cast<std::uint16_t>(s);
    f.t_us = static_cast<std::uint32_t>(s * 10000);
    f.pos[2] = 1.0f;
    std::uint8_t b[kPoseFrameSize];
    encode_pose_frame(f, b);
    if (s == 10) b[20] ^= 0x01;
    if (std::fwrite(b, 1, sizeof b, stdout) != sizeof b) return 0;  // QEMU exited: fine
  }
  return 0;
}
