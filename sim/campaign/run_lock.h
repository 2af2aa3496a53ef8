// The lock a batch keeps in a run folder while the run's process lives (lock.json:
// pid, host, start time and the kernel's start time of that pid), so a second batch
// (`--resume` after the first was killed) never starts a run that is still alive.
// A lock whose process is gone, or whose pid now belongs to another process, is
// stale and taken over.
#pragma once

#include <sys/types.h>

#include <string>

namespace saa::sim {

// Creates DIR/lock.json for process pid, exclusively; false if a lock is there
// already (another batch got the run first).
bool AcquireRunLock(const std::string& dir, pid_t pid);

// Points the lock at pid (the child, once forked).
void UpdateRunLock(const std::string& dir, pid_t pid);

// Removes DIR/lock.json (no error when it is gone).
void ReleaseRunLock(const std::string& dir);

// Who holds DIR's lock if that process is alive ("pid 123 on host h since T"); empty
// when there is no lock or it is stale. A lock taken on another host counts as alive:
// its pid cannot be checked from here.
std::string LiveRunLockHolder(const std::string& dir);

}  // namespace saa::sim
