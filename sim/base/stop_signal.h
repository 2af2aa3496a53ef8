// SIGTERM and SIGINT as a request to stop: a run that has caught them ends at its next
// physics step and records what it flew, marked `interrupted` (a batch's children
// receive SIGTERM when the batch dies, so they leave such a record too).
#pragma once

namespace saa::sim {

void CatchStopSignals();  // installs the handlers (idempotent)
int StopSignal();         // the signal that asked to stop, or 0

}  // namespace saa::sim
