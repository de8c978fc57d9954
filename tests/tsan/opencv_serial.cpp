// linked into the tsan executables that run opencv: its parallel loops run in the calling thread.
// opencv's pool is libtbb's (not instrumented), so tsan would not see a loop's fork and join and
// would report whatever a loop body shares with its caller as a race.
#include <opencv2/core/utility.hpp>

namespace {
const bool kSerial = (cv::setNumThreads(0), true);
}  // namespace
