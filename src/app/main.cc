// formation: the command line of the formation testbed (app/command_line.h).

#include "app/command_line.h"

int main(int argc, char** argv) { return formation::CommandLine(argc, argv); }
