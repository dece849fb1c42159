# ensemble: ensemble files (a base scenario and the axes to vary), their expansion into member
# scenarios and the runner that simulates the members as child processes (docs/ensemble.md).
silosense_module(ensemble
  SOURCES src/ensemble_spec.cpp src/member_edit.cpp src/expand.cpp src/runner.cpp
          src/member_commands.cpp src/workflow.cpp src/collect.cpp
  DEPS silosense::io silosense::scenario
  PRIVATE_DEPS fmt::fmt)
