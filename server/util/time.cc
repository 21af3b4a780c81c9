#include "server/util/time.h"

#include "server/util/clock.h"

namespace hevcal::util {

std::string NowRfc3339() { return SystemClock().NowRfc3339(); }

}  // namespace hevcal::util
