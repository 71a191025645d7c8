// Built only in the sanitizer build (PNEUMO_SANITIZE): the cast below is undefined behaviour,
// and the test passes only when UBSan reports it ("... is outside the range of representable
// values of type 'unsigned long'"). A 1e300 s trajectory at a 4 ms sample time is such a cast in
// every `duration / Ts` sample count; without -fsanitize=float-cast-overflow nothing would say so.
#include <cmath>
#include <cstddef>
#include <cstdio>

int main() {
  volatile double duration_s = 1e300;  // volatile: the compiler cannot fold the cast away
  const double sample_time_s = 0.004;
  const auto samples = static_cast<std::size_t>(std::floor(duration_s / sample_time_s)) + 1;
  std::printf("%zu samples (UBSan did not report the cast)\n", samples);
  return 0;
}
