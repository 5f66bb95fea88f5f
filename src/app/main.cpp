#include "app/cli.hpp"

int main(int argc, char** argv) { return mpspd::run_cli(argc, argv); }
