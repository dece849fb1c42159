# report: the HTML/Markdown/CSV error report and its figures (docs/report.md).
silosense_module(report
  SOURCES src/beverloo.cpp src/document.cpp src/figures.cpp src/figures_summary.cpp
          src/gnuplot.cpp src/layouts_file_stats.cpp src/report.cpp src/report_data.cpp
          src/report_tables.cpp src/report_text.cpp src/table.cpp src/inventory_figure.cpp
          src/figures_flow.cpp
  DEPS silosense::io silosense::surface silosense::optimize silosense::inventory silosense::flow
  PRIVATE_DEPS fmt::fmt)
