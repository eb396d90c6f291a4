// Report subcommands (report, reproduce): registered here.
#include "apps/commands.h"

namespace bearing_cert::apps {

std::vector<Command> RegisterReportCommands(CLI::App& /*app*/) { return {}; }

}  // namespace bearing_cert::apps
