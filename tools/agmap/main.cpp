// agmap: the command-line front end. It parses arguments into pipeline settings and calls one
// pipeline function; all the work lives in src/agmap.
#include <iostream>

int main(int argc, char** argv) {
  (void)argc;
  (void)argv;
  std::cerr << "agmap: the command line is being built\n";
  return 2;
}
