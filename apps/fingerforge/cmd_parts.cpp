// placeholder: being written
#include "commands.hpp"
namespace fingerforge::cli { void add_parts_command(CLI::App&) {} }
