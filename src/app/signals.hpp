#pragma once
// SIGINT / SIGTERM ask the run to stop at the end of the current step, after
// writing a checkpoint; a second signal ends the program at once.
namespace mpspd {
void install_stop_handlers();
bool stop_requested();
int stop_signal();  // the signal received, 0 if none
void reset_stop_request();
}  // namespace mpspd
