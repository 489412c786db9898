// ARM semihosting (bkpt 0xAB): console output and exit for the QEMU PIL image only
// (on a board without a debugger attached, bkpt faults).
#pragma once
#include <cstdint>

namespace qc::pil {

inline int semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline void sh_write0(const char* s) { semihost(0x04, s); }  // SYS_WRITE0

[[noreturn]] inline void sh_exit(int code) {
  const std::uint32_t block[2] = {0x20026u, std::uint32_t(code)};  // ADP_Stopped_ApplicationExit
  semihost(0x20, block);  // SYS_EXIT_EXTENDED: QEMU exits with `code`
  for (;;) {}
}

// Minimal formatting into a caller buffer (no stdio: it would pull in the allocator).
class Line {
 public:
  Line& str(const char* s) {
    while (*s && n_ < kCap - 1) buf_[n_++] = *s++;
    return *this;
  }
  Line& u(std::uint64_t v) {
    char t[21];
    int k = 0;
    do { t[k++] = char('0' + v % 10); v /= 10; } while (v);
    while (k && n_ < kCap - 1) buf_[n_++] = t[--k];
    return *this;
  }
  Line& hex(std::uint32_t v) {
    str("0x");
    for (int s = 28; s >= 0; s -= 4) put("0123456789abcdef"[(v >> s) & 0xF]);
    return *this;
  }
  // Fixed point with 9 decimals (|v| < 1e9); NaN/Inf printed as nan.
  Line& f9(double v) {
    if (!(v == v) || v > 1e9 || v < -1e9) return str("nan");
    if (v < 0) { put('-'); v = -v; }
    const auto scaled = static_cast<std::uint64_t>(v * 1e9 + 0.5);
    u(scaled / 1000000000u);
    put('.');
    std::uint64_t frac = scaled % 1000000000u;
    char t[9];
    for (int i = 8; i >= 0; --i) { t[i] = char('0' + frac % 10); frac /= 10; }
    for (char c : t) put(c);
    return *this;
  }
  Line& put(char c) {
    if (n_ < kCap - 1) buf_[n_++] = c;
    return *this;
  }
  const char* c_str() { buf_[n_] = 0; return buf_; }
  void emit() { put('\n'); sh_write0(c_str()); n_ = 0; }

 private:
  static constexpr int kCap = 200;
  char buf_[kCap];
  int n_ = 0;
};

}  // namespace qc::pil
