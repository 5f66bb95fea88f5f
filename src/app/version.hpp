#pragma once
namespace mpspd {
const char* version();
}
