// `mimetic`: the project's command-line tool. Subcommands: model, mocap, imitate, train, recognize,
// generate, experiment.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "experiment_command.hpp"
#include "generate_command.hpp"
#include "recognize_command.hpp"
#include "train_command.hpp"

int main(int argc, char** argv) {
  try {
    CLI::App app{"mimetic: mimetic communication with compliant contact (Lee, Ott, Nakamura 2010)"};
    app.require_subcommand(1);
    mimetic::cli::addModelCommand(app);
    mimetic::cli::addMocapCommand(app);
    mimetic::cli::addImitateCommand(app);
    mimetic::cli::addTrainCommand(app);
    mimetic::cli::addRecognizeCommand(app);
    mimetic::cli::addGenerateCommand(app);
    mimetic::cli::addExperimentCommand(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
  } catch (const std::exception& e) {
    std::cerr << "mimetic: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "mimetic: error: unknown exception\n";
    return 1;
  }
  return 0;
}
