# Flow diagnostics: synthetic frames with known fields (unit) and Janssen on a settled DEM bed
# (verification).
silosense_test(flow_test SOURCES test_flow.cpp LIBS silosense::flow silosense::io LABEL unit)
silosense_test(flow_janssen_test SOURCES test_janssen_dem.cpp
               LIBS silosense::flow silosense::scenario silosense::io LABEL verification)
