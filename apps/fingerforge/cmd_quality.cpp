// placeholder: being written
#include "commands.hpp"
namespace fingerforge::cli { void add_quality_command(CLI::App&) {} }
