// silosense: where to hang level sensors over a grain silo, and how wrong the inventory will be.
#include <cstdio>
#include <exception>

#include "command.h"
#include "run_guarded.h"
#include "silosense/io/version.h"

int main(int argc, char** argv) {
  using namespace silosense::app;
  CLI::App app{"silosense: sensor placement and volume error for grain silos, from DEM physics"};
  app.set_version_flag("--version", silosense::io::version_string());
  app.require_subcommand(1);
  app.fallthrough(false);

  CommandAction action;
  add_simulate_command(app, action);
  add_volume_command(app, action);
  add_sensors_command(app, action);
  add_optimize_command(app, action);
  add_evaluate_command(app, action);
  add_report_command(app, action);
  add_demo_command(app, action);
  add_import_command(app, action);
  add_inspect_command(app, action);
  add_calibrate_command(app, action);
  add_ensemble_command(app, action);
  add_inventory_command(app, action);
  add_readings_command(app, action);
  add_export_command(app, action);
  add_flow_command(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  if (!action) return kExitBadInput;
  return run_guarded(action);
}
