# flow: what a discharge's grains do, from the run file (docs/flow.md): velocity profiles and the
# section through the gate, the mass-flow index and its pattern, the stagnant zone, wall stresses
# from the recorded wall contacts with Janssen's fit.
silosense_module(flow
  SOURCES src/flow.cpp src/janssen.cpp src/flow_json.cpp
  DEPS silosense::io
  PRIVATE_DEPS fmt::fmt)
