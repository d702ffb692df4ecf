// SIGINT and SIGTERM (Ctrl-C, a supervisor stopping the tool) end a run without debris: the
// temporary files of io::AtomicFileWriter and the staging directories of io::StagedDirectory that
// still exist are removed, then the process dies of the same signal as it would have (exit status
// 128+N in a shell). The targets are untouched: an interrupted run leaves the previous outputs as
// they were. SIGKILL cannot be caught; its leftovers are removed by the next writer in the same
// directory (removeStaleTemporaries).
//
// No signal can find a temporary that exists but is not in the table: its creation and its
// registration happen inside a CleanupWindow (so do a commit's renames and their unregistration).
// In the window SIGINT/SIGTERM are blocked on the calling thread (a signal that comes is delivered
// when the window closes), and a handler that runs on another thread (the kernel hands a process
// signal to any thread that does not block it, e.g. an analysis fit worker) waits for every open
// window to close before it reads the table (at most 2 s), and no window opens after it started.
// A child forked by the process (the plots' gnuplot, until its exec) inherits the handlers and the
// table but removes nothing: the temporaries belong to the process that installed the handlers.
#pragma once

#include <signal.h>

namespace rwtacho::io {

/// Installs the SIGINT/SIGTERM handlers (the CLI's main calls it once).
void removeTemporariesOnInterrupt();

/// Brackets a temporary's creation and registration (or its replacement and unregistration);
/// nests. Keep it short: a handler on another thread waits for it. No allocation needed inside.
class CleanupWindow {
 public:
  CleanupWindow();
  ~CleanupWindow();
  CleanupWindow(const CleanupWindow&) = delete;
  CleanupWindow& operator=(const CleanupWindow&) = delete;
  /// false once a handler has started (the process is ending): create nothing.
  bool open() const { return open_; }

 private:
  sigset_t saved_;
  bool open_;
};

/// The registry the handlers read (async-signal-safe: fixed slots, no allocation). Returns a
/// slot number, or -1 when all slots are taken or a handler has started: the caller then removes
/// what it created and fails (a temporary the handlers cannot see would be left behind). The
/// tool never has more than a few writers open at once; the table has 16 slots.
int registerTemporary(const char* path);
/// As registerTemporary, for a directory: the handler removes the files in it, then it.
int registerTemporaryDirectory(const char* path);
void unregisterTemporary(int slot);

/// Test seam: the points where a signal could find a temporary and the registry out of step.
enum class CleanupPoint {
  kCreated,   ///< the temporary file (or staging directory) exists, before its registration
  kFilling,   ///< registerTemporary has claimed a slot and is copying the path into it
  kRenamed,   ///< a commit has renamed a temporary over its target, before the unregistration
  kUnlinked,  ///< a discard has removed its temporary, before the unregistration
};
/// Tests only: `hook` (nullptr: none) is called at each CleanupPoint. Production code never sets it.
void setCleanupTestHook(void (*hook)(CleanupPoint));
/// Calls the hook if one is set (the io layer's own files call this).
void cleanupTestPoint(CleanupPoint point);

}  // namespace rwtacho::io
