// fuzz_tick_format: the colorbar's tick-format strings. A format the check accepts must format
// any value without overrunning its buffer (ASan) and without a conversion the check refused.
#include "annotate/ticks.h"
#include "fuzz/fuzz_support.h"
#include "scene/tick_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  const std::string_view format = fuzz::textOf(data, size);
  if (scene::tickFormatProblem(format)) return 0;
  const double ticks[] = {0.0, -1.5, 1e300, -1e-300, 123456.789};
  (void)annotate::tickLabels(ticks, format);
  return 0;
}
