#include "app/version.hpp"

namespace mpspd {
const char* version() { return MPSPD_VERSION; }
}  // namespace mpspd
