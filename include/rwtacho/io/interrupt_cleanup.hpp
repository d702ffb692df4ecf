// SIGINT and SIGTERM (Ctrl-C, a supervisor stopping the tool) end a run without debris: the
// temporary files of io::AtomicFileWriter that are still open are removed, then the process dies
// of the same signal as it would have (exit status 128+N in a shell). The targets are untouched:
// an interrupted run leaves the previous outputs as they were. SIGKILL cannot be caught; its
// leftovers are removed by the next writer in the same directory (removeStaleTemporaries).
#pragma once

namespace rwtacho::io {

/// Installs the SIGINT/SIGTERM handlers (the CLI's main calls it once).
void removeTemporariesOnInterrupt();

/// The registry the handlers read (async-signal-safe: fixed slots, no allocation). Returns a
/// slot number, or -1 when all slots are taken (the file is then left to the stale cleanup).
int registerTemporary(const char* path);
void unregisterTemporary(int slot);

}  // namespace rwtacho::io
