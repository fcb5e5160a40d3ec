// `kvp`: the KVP command line. See client/README.md.
#include <unistd.h>

#include <iostream>

#include "client/cli/app.h"

int main(int argc, char** argv) {
  return kvp::client::cli::run_app(argc, argv, std::cout, std::cerr, isatty(STDOUT_FILENO) == 1);
}
