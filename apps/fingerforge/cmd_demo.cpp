// placeholder: being written
#include "commands.hpp"
namespace fingerforge::cli { void add_demo_command(CLI::App&) {} }
