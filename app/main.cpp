// main() of the marsadcs binary: all of it is app/cli_main.cpp (compiled once, into marsadcs_cli).
#include "app/cli_main.hpp"

int main(int argc, char** argv) { return marsadcs::app::run_cli(argc, argv); }
