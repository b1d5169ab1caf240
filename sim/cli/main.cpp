#include "sim/cli/cli.h"

int main(int argc, char** argv) { return vwc::sim::RunCli(argc, argv); }
