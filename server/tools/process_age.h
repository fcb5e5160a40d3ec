#pragma once
// How long this process has existed, so that a command-line time limit counts from the moment
// the user started the command and not from main(): loading kvp-plan's 47 shared libraries took
// 0.13-0.72 s on the 2-core test box under load, which a limit "honoured within 0.5 s" cannot
// leave out.

namespace kvp::server::tools {

/// Seconds since this process was created (/proc/self/stat `starttime` against
/// CLOCK_BOOTTIME); 0 when either cannot be read. Thread-safe.
double process_age_s();

}  // namespace kvp::server::tools
