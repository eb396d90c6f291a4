// Analysis subcommands (simulate, compare, campaign): registered here.
#include "apps/commands.h"

namespace bearing_cert::apps {

std::vector<Command> RegisterAnalysisCommands(CLI::App& /*app*/) { return {}; }

}  // namespace bearing_cert::apps
