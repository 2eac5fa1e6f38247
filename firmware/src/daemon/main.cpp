// mimeticd: the firmware that runs on the robot's Linux controller (issue 9).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "mimetic/firmware/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mimeticd: mimetic communication firmware (2 ms loop, supervisor, shell)"};
  bool showVersion = false;
  app.add_flag("--version", showVersion, "print the firmware version and exit");
  CLI11_PARSE(app, argc, argv);
  if (showVersion) {
    std::printf("mimeticd %s\n", mimetic::firmware::version());
    return 0;
  }
  std::fprintf(stderr, "mimeticd: the runtime is not built yet (issue 9); try --version\n");
  return 2;
}
