#include "base/interrupt.h"

#include <atomic>
#include <csignal>

namespace turf {

namespace {
std::atomic<bool> gInterrupted{false};
extern "C" void onSignal(int) {
    gInterrupted.store(true);
}
}  // namespace

void installInterruptHandlers() {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
}
bool interruptRequested() {
    return gInterrupted.load(std::memory_order_relaxed);
}
void requestInterrupt() {
    gInterrupted.store(true);
}
void clearInterrupt() {
    gInterrupted.store(false);
}

}  // namespace turf
