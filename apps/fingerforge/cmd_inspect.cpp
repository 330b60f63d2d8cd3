// placeholder: being written
#include "commands.hpp"
namespace fingerforge::cli { void add_inspect_command(CLI::App&) {} }
