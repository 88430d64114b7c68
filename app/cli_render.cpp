#include "app/commands.h"
namespace turf {
void addRenderCommands(CLI::App&, SetRun) {}
}  // namespace turf
