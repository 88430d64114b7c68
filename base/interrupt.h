// Safe interruption: SIGINT and SIGTERM set a flag that long work polls
// between units (a bake view, a render tile). The unit in flight finishes or
// is dropped; no output file is committed (base/files.h writes via rename).
#pragma once

#include <stdexcept>

namespace turf {

void installInterruptHandlers();
bool interruptRequested();
void requestInterrupt();  // for tests
void clearInterrupt();    // for tests

struct Interrupted : std::runtime_error {
    Interrupted() : std::runtime_error("interrupted") {}
};
inline void throwIfInterrupted() {
    if (interruptRequested()) throw Interrupted();
}

}  // namespace turf
