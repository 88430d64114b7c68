// Safe interruption: SIGINT and SIGTERM set a flag that long work polls
// between units (a bake view, a render tile). The unit in flight finishes or
// is dropped; no output file is committed (base/files.h writes via rename).
#pragma once

#include <stdexcept>
#include <string>

namespace turf {

void installInterruptHandlers();
bool interruptRequested();
void requestInterrupt();  // for tests
void clearInterrupt();    // for tests

// what(): what the interrupted work left behind, for the one message turf
// prints ("interrupted; <what>").
struct Interrupted : std::runtime_error {
    explicit Interrupted(const std::string& left = "nothing was written") : std::runtime_error(left) {}
};
inline void throwIfInterrupted() {
    if (interruptRequested()) throw Interrupted();
}

}  // namespace turf
